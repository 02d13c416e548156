#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "concord/io/sequence.h"
#include "concord/radar/measurement_model.h"
#include "concord/sim/drive_path.h"
#include "concord/sim/open_pit_mine.h"
#include "concord/sim/sim_source.h"
#include "concord/sim/simulator.h"

namespace concord::sim {
namespace {

namespace fs = std::filesystem;

SimParams short_run(std::uint64_t seed, int frames = 60) {
  SimParams p;
  p.seed = seed;
  p.frames = frames;
  return p;
}

std::string slurp(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// Every file of folder a equals the same file of folder b, byte for byte.
bool same_folders(const fs::path& a, const fs::path& b) {
  std::size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(a)) {
    if (!entry.is_regular_file()) continue;
    const fs::path other = b / fs::relative(entry.path(), a);
    if (!fs::exists(other) || slurp(entry.path()) != slurp(other)) return false;
    ++files;
  }
  return files > 0;
}

class SimFolders : public ::testing::Test {
 protected:
  fs::path dir(const std::string& name) {
    const fs::path p = fs::temp_directory_path() /
                       ("concord_sim_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(p);
    made_.push_back(p);
    return p;
  }
  void TearDown() override {
    for (const fs::path& p : made_) fs::remove_all(p);
  }
  std::vector<fs::path> made_;
};

TEST_F(SimFolders, SameSeedIsByteIdenticalDifferentSeedsDiffer) {
  const SimParams params = short_run(7, 30);
  const fs::path a = dir("a"), b = dir("b"), c = dir("c");
  const Result<SimulatedSequence> first = simulate_open_pit(params);
  const Result<SimulatedSequence> second = simulate_open_pit(params);
  ASSERT_TRUE(first.ok() && second.ok()) << first.status().message();
  ASSERT_TRUE(write_simulated_sequence(*first, params, a.string()).ok());
  ASSERT_TRUE(write_simulated_sequence(*second, params, b.string()).ok());
  EXPECT_TRUE(same_folders(a, b));
  const SimParams other = short_run(8, 30);
  ASSERT_TRUE(write_simulated_sequence(*simulate_open_pit(other), other, c.string()).ok());
  EXPECT_NE(slurp(a / "scans" / "000010.bin"), slurp(c / "scans" / "000010.bin"));
}

TEST_F(SimFolders, WrittenSequenceOpensWithLabelsAndGroundTruth) {
  const SimParams params = short_run(3, 20);
  const fs::path out = dir("open");
  const Result<SimulatedSequence> seq = simulate_open_pit(params);
  ASSERT_TRUE(seq.ok());
  ASSERT_TRUE(write_simulated_sequence(*seq, params, out.string()).ok());
  const Result<io::Sequence> opened = io::Sequence::open(out.string());
  ASSERT_TRUE(opened.ok()) << opened.status().message();
  EXPECT_EQ(opened->size(), 20u);
  EXPECT_TRUE(opened->has_labels());
  ASSERT_TRUE(opened->groundtruth().has_value());
  const Result<PointCloud> scan = opened->load_scan(5);
  ASSERT_TRUE(scan.ok());
  EXPECT_EQ(scan->size(), opened->load_labels(5)->size());
  EXPECT_TRUE(scan->has_doppler());
  EXPECT_TRUE(fs::exists(out / "stats.json"));
}

// Defaults look like a 4D radar: a few hundred detections per scan, 10-40% outliers; the
// default drive is >= 500 m long and descends (the drive alone is cheap: checked in full).
TEST(Simulator, DefaultsAreRadarLike) {
  const SimParams defaults;
  const OpenPitMine mine(defaults.mine, defaults.trajectory, defaults.seed);
  const DrivePath path = DrivePath::build(mine, defaults.trajectory);
  const Result<std::vector<SensorState>> states =
      drive(path, defaults.trajectory, defaults.frames, defaults.rate_hz);
  ASSERT_TRUE(states.ok()) << states.status().message();
  double length = 0.0;
  for (std::size_t i = 1; i < states->size(); ++i) {
    length += ((*states)[i].T_world_sensor.translation() -
               (*states)[i - 1].T_world_sensor.translation()).norm();
  }
  EXPECT_GE(length, 500.0);
  EXPECT_LT(states->back().T_world_sensor.translation().z(),
            states->front().T_world_sensor.translation().z() - 10.0);

  SimParams params = defaults;
  params.frames = 200;
  const Result<SimulatedSequence> seq = simulate_open_pit(params);
  ASSERT_TRUE(seq.ok()) << seq.status().message();
  const SimStats& s = seq->stats;
  const double mean = double(s.detections) / double(s.frames);
  EXPECT_GT(mean, 100.0);
  EXPECT_LT(mean, 800.0);
  const double outliers = double(s.ghost_count + s.clutter_count + s.dynamic_count) / s.detections;
  EXPECT_GT(outliers, 0.10);
  EXPECT_LT(outliers, 0.40);
  EXPECT_GT(s.ghost_count, 0u);
}

// Measured outlier rates match the configured ones (Poisson counts; ghosts whose mirror image
// falls outside the field of view are redrawn, rarely lost).
TEST(Simulator, LabelStatisticsMatchConfiguredRates) {
  SimParams params = short_run(11, 150);
  params.radar.ghost_rate = 0.2;
  params.radar.clutter_rate = 0.3;
  const Result<SimulatedSequence> seq = simulate_open_pit(params);
  ASSERT_TRUE(seq.ok());
  const SimStats& s = seq->stats;
  const double ghost_rate = double(s.ghost_count) / double(s.static_count);
  const double clutter_rate = double(s.clutter_count) / double(s.static_count + s.dynamic_count);
  EXPECT_NEAR(ghost_rate, 0.2, 0.2 * 0.05);
  EXPECT_NEAR(clutter_rate, 0.3, 0.3 * 0.05);
  params.radar.ghost_rate = 0.0;
  params.radar.clutter_rate = 0.0;
  params.radar.trucks = 0;
  const SimStats clean = simulate_open_pit(params)->stats;
  EXPECT_EQ(clean.ghost_count + clean.clutter_count + clean.dynamic_count, 0u);
}

// Physics oracle: a static detection's Doppler is -(u . v_sensor) for the ground-truth sensor
// velocity (finite differences of the ground truth), within the Doppler noise and the angular
// error of u; trucks' detections disagree with it.
TEST(Simulator, DopplerAgreesWithGroundTruthEgoMotionForStaticPoints) {
  const SimParams params = short_run(5, 200);
  const Result<SimulatedSequence> seq = simulate_open_pit(params);
  ASSERT_TRUE(seq.ok());
  double static_error = 0.0, dynamic_error = 0.0;
  std::size_t static_n = 0, dynamic_n = 0;
  for (std::size_t k = 1; k + 1 < seq->scans.size(); ++k) {
    const Eigen::Isometry3d& prev = seq->groundtruth[k - 1].T_world_sensor;
    const Eigen::Isometry3d& next = seq->groundtruth[k + 1].T_world_sensor;
    const Eigen::Isometry3d& now = seq->groundtruth[k].T_world_sensor;
    const Eigen::Vector3d v_world = (next.translation() - prev.translation()) * params.rate_hz / 2;
    const Eigen::Vector3d v = now.linear().transpose() * v_world;
    for (std::size_t i = 0; i < seq->scans[k].size(); ++i) {
      const double predicted = radar::static_point_doppler(seq->scans[k].points[i], v);
      const double error = std::abs(predicted - seq->scans[k].doppler[i]);
      if (seq->labels[k][i] == io::DetectionLabel::kStatic) {
        static_error += error;
        ++static_n;
      } else if (seq->labels[k][i] == io::DetectionLabel::kDynamic) {
        dynamic_error += error;
        ++dynamic_n;
      }
    }
  }
  ASSERT_GT(static_n, 1000u);
  EXPECT_LT(static_error / static_n, 0.25);
  if (dynamic_n > 0) {
    EXPECT_GT(dynamic_error / dynamic_n, 5.0);  // oncoming at 9 m/s
  }
}

// With zero measurement noise every detection lies on the ground (terrain only: no objects,
// no outliers). On cliffs (ramp edges) the height jumps, so the check is that the point's height
// lies within the ground heights of its +-5 cm neighbourhood, give or take 2 cm.
TEST(Simulator, NoiseFreeDetectionsLieOnTheSurface) {
  SimParams params = short_run(2, 5);
  params.radar.sigma_range_m = 0.0;
  params.radar.sigma_azimuth_deg = 0.0;
  params.radar.sigma_elevation_deg = 0.0;
  params.radar.ghost_rate = 0.0;
  params.radar.clutter_rate = 0.0;
  params.radar.trucks = 0;
  params.mine.boulders = 0;
  params.mine.machines = 0;
  const Result<SimulatedSequence> seq = simulate_open_pit(params);
  ASSERT_TRUE(seq.ok());
  const OpenPitMine mine(params.mine, params.trajectory, params.seed);
  for (std::size_t k = 0; k < seq->scans.size(); ++k) {
    for (const Eigen::Vector3d& p : seq->scans[k].points) {
      const Eigen::Vector3d w = seq->groundtruth[k].T_world_sensor * p;
      double lo = 1e9, hi = -1e9;
      for (double dx = -0.05; dx <= 0.05; dx += 0.025) {
        for (double dy = -0.05; dy <= 0.05; dy += 0.025) {
          const double h = mine.height(w.x() + dx, w.y() + dy);
          lo = std::min(lo, h);
          hi = std::max(hi, h);
        }
      }
      EXPECT_GE(w.z(), lo - 0.02);
      EXPECT_LE(w.z(), hi + 0.02);
    }
  }
}

TEST(SimParams, SetValidateAndDescribe) {
  SimParams p;
  EXPECT_TRUE(p.validate().ok());
  EXPECT_TRUE(p.set("radar.clutter_rate", "0.25").ok());
  EXPECT_EQ(p.radar.clutter_rate, 0.25);
  EXPECT_TRUE(p.set("frames", "12").ok());
  EXPECT_EQ(p.frames, 12);
  const Status unknown = p.set("radar.clutter", "1");
  EXPECT_NE(unknown.message().find("unknown simulator parameter 'radar.clutter'"),
            std::string::npos);
  EXPECT_NE(unknown.message().find("radar.clutter_rate"), std::string::npos);
  EXPECT_FALSE(p.set("frames", "many").ok());
  p.radar.detection_probability = 1.5;
  EXPECT_FALSE(p.validate().ok());
  EXPECT_GE(describe_sim_params().size(), 30u);
  SimParams too_long;
  too_long.frames = 100000;
  EXPECT_NE(simulate_open_pit(too_long).status().message().find("the drive needs"),
            std::string::npos);
}

TEST_F(SimFolders, ScenarioFilesJsonAndYaml) {
  const fs::path d = dir("scenario");
  fs::create_directories(d);
  std::ofstream(d / "s.json") << R"({"seed": 9, "radar": {"clutter_rate": 0.5}, "mine.benches": 5})";
  SimParams p;
  ASSERT_TRUE(apply_scenario_file((d / "s.json").string(), p).ok());
  EXPECT_EQ(p.seed, 9u);
  EXPECT_EQ(p.radar.clutter_rate, 0.5);
  EXPECT_EQ(p.mine.benches, 5);
  std::ofstream(d / "s.yaml") << "radar:\n  ghost_rate: 0.3\nframes: 40\n";
  ASSERT_TRUE(apply_scenario_file((d / "s.yaml").string(), p).ok());
  EXPECT_EQ(p.radar.ghost_rate, 0.3);
  EXPECT_EQ(p.frames, 40);
  std::ofstream(d / "bad.yaml") << "radar:\n  ghost: 0.3\n";
  const Status bad = apply_scenario_file((d / "bad.yaml").string(), p);
  EXPECT_NE(bad.message().find("bad.yaml:2: unknown simulator parameter 'radar.ghost'"),
            std::string::npos);
}

TEST(SimSource, ParsesQuery) {
  const Result<SimParams> p = parse_sim_source("sim:open_pit?seed=4&frames=50&radar.ghost_rate=0.1");
  ASSERT_TRUE(p.ok()) << p.status().message();
  EXPECT_EQ(p->seed, 4u);
  EXPECT_EQ(p->frames, 50);
  EXPECT_EQ(p->radar.ghost_rate, 0.1);
  EXPECT_TRUE(parse_sim_source("sim:open_pit").ok());
  EXPECT_NE(parse_sim_source("sim:tunnel").status().message().find("valid: open_pit"),
            std::string::npos);
  EXPECT_NE(parse_sim_source("sim:open_pit?seed").status().message().find("key=value"),
            std::string::npos);
  EXPECT_FALSE(is_sim_source("/data/seq"));
}

}  // namespace
}  // namespace concord::sim
