// Issue #5's accuracy claim on simulated radar scan pairs with gross outliers: GICP with the
// uncertainty-aware PCM recovers the relative pose better, by mean translation error over many
// pairs, than plain GICP and than every M-estimator. The setting of benchmarks/radar_pairs.cpp
// (seeds 1-5, pairs (k, k + 3) every 10 frames, initial guess perturbed by 0.5 m / 1 deg, gate
// 2 m, k-NN plane + radar measurement covariances), at 30% and 60% outliers; the benchmark prints
// the full table (docs/benchmarks.md).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "concord/core/random.h"
#include "concord/geometry/se3.h"
#include "concord/radar_gicp/gicp.h"
#include "concord/sim/simulator.h"

namespace concord::radar_gicp {
namespace {

// Mean translation error (m) of each strategy over the pairs of seeds 1-5 at outlier fraction f.
std::map<std::string, double> mean_translation_errors(double f,
                                                      const std::vector<std::string>& strategies) {
  std::map<std::string, double> sum;
  std::map<std::string, int> count;
  for (int seed = 1; seed <= 5; ++seed) {
    sim::SimParams p;
    p.seed = static_cast<std::uint64_t>(seed);
    p.frames = 60;
    p.radar.ghost_rate = p.radar.clutter_rate = f / (2.0 * (1.0 - f));
    const Result<sim::SimulatedSequence> seq = sim::simulate_open_pit(p);
    EXPECT_TRUE(seq.ok()) << seq.status().to_string();
    if (!seq.ok()) return {};
    CovarianceParams cp;
    cp.add_measurement = true;
    cp.noise = radar::RadarNoise::from_degrees(p.radar.sigma_range_m, p.radar.sigma_azimuth_deg,
                                               p.radar.sigma_elevation_deg);
    Rng rng(static_cast<std::uint64_t>(seed) * 7919);
    for (std::size_t k = 0; k + 3 < seq->scans.size(); k += 10) {
      const Result<PreparedCloud> source = prepare_cloud(seq->scans[k + 3], cp);
      const Result<PreparedCloud> target = prepare_cloud(seq->scans[k], cp);
      EXPECT_TRUE(source.ok() && target.ok());
      if (!source.ok() || !target.ok()) continue;
      const Eigen::Isometry3d truth =
          seq->groundtruth[k].T_world_sensor.inverse() * seq->groundtruth[k + 3].T_world_sensor;
      geometry::Vector6d noise;
      for (int d = 0; d < 3; ++d) noise[d] = 0.5 / std::sqrt(3.0) * rng.normal();
      for (int d = 3; d < 6; ++d) noise[d] = (M_PI / 180) / std::sqrt(3.0) * rng.normal();
      const Eigen::Isometry3d guess = truth * geometry::se3_from_vector(noise);
      for (const std::string& s : strategies) {
        GicpParams gp;
        gp.strategy = *RejectionStrategy::parse(s);
        gp.max_correspondence_distance_m = 2.0;
        const GicpResult res = align(*source, *target, guess, gp);
        EXPECT_TRUE(res.status.ok() || res.status.code() == StatusCode::kNotConverged)
            << s << ": " << res.status.to_string();
        sum[s] += (truth.inverse() * res.T_target_source).translation().norm();
        ++count[s];
      }
    }
  }
  for (auto& [s, total] : sum) total /= count[s];
  return sum;
}

TEST(SimulatedPairs, UncertaintyAwarePcmBeatsGicpAndEveryMEstimator) {
  const std::vector<std::string> m_estimators{"mest:huber", "mest:cauchy", "mest:gm", "mest:tukey"};
  std::vector<std::string> strategies{"none", "pcm:mahalanobis:exact"};
  strategies.insert(strategies.end(), m_estimators.begin(), m_estimators.end());
  for (const double f : {0.3, 0.6}) {
    const std::map<std::string, double> error = mean_translation_errors(f, strategies);
    ASSERT_EQ(error.size(), strategies.size());
    const double pcm = error.at("pcm:mahalanobis:exact");
    EXPECT_LT(pcm, error.at("none")) << "outliers " << f;
    for (const std::string& m : m_estimators) {
      EXPECT_LT(pcm, error.at(m)) << "outliers " << f << ", " << m;
    }
  }
}

}  // namespace
}  // namespace concord::radar_gicp
