#include "concord/radar_gicp/doppler_sign.h"

namespace concord::radar_gicp {

bool DopplerSignCheck::looks_reversed() const {
  const std::size_t judged = forward + backward;
  return judged >= kMinJudged && double(backward) > kMaxBackwardShare * double(judged);
}

DopplerSignCheck check_doppler_sign(const std::vector<Eigen::Vector3d>& velocities) {
  DopplerSignCheck out;
  for (const Eigen::Vector3d& v : velocities) {
    const double speed = v.norm();
    if (!(speed >= DopplerSignCheck::kMinSpeedMps)) continue;  // also skips NaN
    ++out.moving;
    // cos(60 deg) = 0.5: within 60 degrees of +x or of -x.
    if (v.x() >= 0.5 * speed) ++out.forward;
    if (v.x() <= -0.5 * speed) ++out.backward;
  }
  return out;
}

}  // namespace concord::radar_gicp
