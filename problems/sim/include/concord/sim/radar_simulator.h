// The simulated 4D radar: one scan from one sensor state. A grid of rays over the field of
// view (angular resolution) is cast into the mine; each hit is detected with a probability
// falling with range and incidence (objects reflect more), then measured with Gaussian noise in
// (range, azimuth, elevation) and Doppler. Added outliers, labelled as such:
//   clutter  Poisson(clutter_rate x true detections), uniform in the field of view and range,
//            with random Doppler;
//   ghost    Poisson(ghost_rate x static detections): a static detection mirrored in the plane
//            of a wall detection (multipath), up to two mirrors per scan, so ghosts form rigid,
//            mutually consistent clusters whose Doppler is that of a static point where they
//            appear;
//   dynamic  detections of the moving trucks, whose Doppler disagrees with the ego motion.
// The detections of a scan are returned in a seeded random order.
#pragma once

#include <vector>

#include "concord/core/random.h"
#include "concord/geometry/point_cloud.h"
#include "concord/io/sequence.h"
#include "concord/sim/drive_path.h"
#include "concord/sim/open_pit_mine.h"

namespace concord::sim {

struct MovingBox {
  Box box;
  Eigen::Vector3d velocity_world;
};

struct SimulatedScan {
  PointCloud cloud;  // sensor frame, with doppler and intensity
  std::vector<io::DetectionLabel> labels;
};

SimulatedScan simulate_scan(const OpenPitMine& mine, const SensorState& sensor,
                            const std::vector<MovingBox>& trucks, const RadarParams& radar,
                            Rng& rng);

// Poisson-distributed count (Knuth's method below mean 30, a rounded normal above).
int poisson(Rng& rng, double mean);

}  // namespace concord::sim
