// Helpers shared by the test suites: random graphs, random correspondence sets, data paths.
#pragma once

#include <Eigen/Core>
#include <Eigen/QR>
#include <cstdint>
#include <string>

#include "concord/core/consistency_graph.h"
#include "concord/core/correspondence.h"
#include "concord/core/random.h"

namespace concord::test {

// Erdos-Renyi G(n, p), seeded.
inline ConsistencyGraph random_graph(std::size_t n, double p, std::uint64_t seed) {
  Rng rng(seed);
  ConsistencyGraph g(n);
  for (std::size_t u = 0; u < n; ++u) {
    for (std::size_t v = u + 1; v < n; ++v) {
      if (rng.uniform() < p) g.add_edge(u, v);
    }
  }
  return g;
}

// Random SPD covariance with eigenvalues in [lo^2, hi^2] (standard deviations lo..hi).
inline Eigen::Matrix3d random_covariance(Rng& rng, double lo, double hi) {
  Eigen::Matrix3d a;
  for (int i = 0; i < 9; ++i) a(i / 3, i % 3) = rng.normal();
  const Eigen::HouseholderQR<Eigen::Matrix3d> qr(a);
  const Eigen::Matrix3d q = qr.householderQ();
  Eigen::Vector3d sigma(rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi));
  return q * sigma.cwiseAbs2().asDiagonal() * q.transpose();
}

// Path of a file in ../shared/data (relative to the repository root).
inline std::string shared_data(const std::string& relative) {
  return std::string(CONCORD_SOURCE_DIR) + "/../shared/data/" + relative;
}

}  // namespace concord::test
