// Se3EdgeFactor against independent references: its residual against the edge error composed
// from isometries, its Jacobians against central differences taken through the quaternion
// manifold (the tangent space the solver steps in) at random poses, measurements and weights.
#include <ceres/manifold.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "concord/core/random.h"
#include "concord/pose_graph/edge_factor.h"

namespace concord::pose_graph {
namespace {

Eigen::Quaterniond random_rotation(Rng& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  return q.normalized();
}

Eigen::Isometry3d random_pose(Rng& rng, double extent) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = random_rotation(rng).toRotationMatrix();
  t.translation() = Eigen::Vector3d(rng.uniform(-extent, extent), rng.uniform(-extent, extent),
                                    rng.uniform(-extent, extent));
  return t;
}

struct Block {
  double q[4];
  double t[3];
  explicit Block(const Eigen::Quaterniond& rotation, const Eigen::Vector3d& translation)
      : q{rotation.x(), rotation.y(), rotation.z(), rotation.w()},
        t{translation.x(), translation.y(), translation.z()} {}
};

Eigen::Matrix<double, 6, 1> residual(const Se3EdgeFactor& f, const Block& i, const Block& j) {
  const double* params[4] = {i.q, i.t, j.q, j.t};
  Eigen::Matrix<double, 6, 1> r;
  EXPECT_TRUE(f.Evaluate(params, r.data(), nullptr));
  return r;
}

TEST(Se3EdgeFactor, ResidualIsTheEdgeErrorOfTheIsometries) {
  Rng rng(11);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Isometry3d z = random_pose(rng, 5.0);
    const Eigen::Quaterniond qi = random_rotation(rng), qj = random_rotation(rng);
    const Eigen::Vector3d ti(rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(-20, 20));
    const Eigen::Vector3d tj(rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(-20, 20));
    const Se3EdgeFactor f(z, Eigen::Matrix<double, 6, 6>::Identity());
    const Eigen::Matrix<double, 6, 1> r = residual(f, Block(qi, ti), Block(qj, tj));
    Eigen::Isometry3d pi = Eigen::Isometry3d::Identity(), pj = Eigen::Isometry3d::Identity();
    pi.linear() = qi.toRotationMatrix();
    pi.translation() = ti;
    pj.linear() = qj.toRotationMatrix();
    pj.translation() = tj;
    const Eigen::Isometry3d err = z.inverse() * pi.inverse() * pj;
    EXPECT_LT((r.head<3>() - err.translation()).norm(), 1e-9 * (1 + err.translation().norm()));
    // The rotation part is 2 vec(q) of the error rotation, q up to its sign.
    const Eigen::Vector3d v = Eigen::Quaterniond(err.linear()).vec();
    EXPECT_LT(std::min((r.tail<3>() - 2 * v).norm(), (r.tail<3>() + 2 * v).norm()), 1e-9);
  }
}

TEST(Se3EdgeFactor, JacobiansMatchCentralDifferencesOnTheManifold) {
  Rng rng(12);
  const ceres::EigenQuaternionManifold manifold;
  for (int trial = 0; trial < 200; ++trial) {
    // A random information (full, so translation and rotation rows mix) and its upper factor.
    Eigen::Matrix<double, 6, 6> g;
    for (int a = 0; a < 36; ++a) g.data()[a] = rng.normal();
    const Eigen::Matrix<double, 6, 6> information =
        g * g.transpose() + 0.1 * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::Matrix<double, 6, 6> l =
        Eigen::LLT<Eigen::Matrix<double, 6, 6>>(information).matrixU();
    const Se3EdgeFactor f(random_pose(rng, 3.0), l);
    Block blocks[2] = {Block(random_rotation(rng), random_pose(rng, 30.0).translation()),
                       Block(random_rotation(rng), random_pose(rng, 30.0).translation())};
    const double* params[4] = {blocks[0].q, blocks[0].t, blocks[1].q, blocks[1].t};
    double r[6], jq[2][24], jt[2][18];
    double* jacobians[4] = {jq[0], jt[0], jq[1], jt[1]};
    ASSERT_TRUE(f.Evaluate(params, r, jacobians));
    const double h = 1e-6;
    for (int side = 0; side < 2; ++side) {
      // Rotation: the ambient Jacobian times the manifold's PlusJacobian against differences of
      // the residual at q (+) (+-h e_k).
      Eigen::Matrix<double, 4, 3, Eigen::RowMajor> plus;
      ASSERT_TRUE(manifold.PlusJacobian(blocks[side].q, plus.data()));
      const Eigen::Matrix<double, 6, 3> analytic =
          Eigen::Map<const Eigen::Matrix<double, 6, 4, Eigen::RowMajor>>(jq[side]) * plus;
      for (int k = 0; k < 3; ++k) {
        auto moved_residual = [&](double step) {
          Block moved[2] = {blocks[0], blocks[1]};
          const Eigen::Vector3d delta = step * Eigen::Vector3d::Unit(k);
          EXPECT_TRUE(manifold.Plus(blocks[side].q, delta.data(), moved[side].q));
          return residual(f, moved[0], moved[1]);
        };
        const Eigen::Matrix<double, 6, 1> up = moved_residual(h), down = moved_residual(-h);
        const Eigen::Matrix<double, 6, 1> numeric = (up - down) / (2 * h);
        EXPECT_LT((analytic.col(k) - numeric).norm(), 1e-5 * (1 + numeric.norm()))
            << "trial " << trial << ", rotation " << side << ", axis " << k;
      }
      // Translation: plain central differences.
      const Eigen::Map<const Eigen::Matrix<double, 6, 3, Eigen::RowMajor>> jt_analytic(jt[side]);
      for (int k = 0; k < 3; ++k) {
        Block up_blocks[2] = {blocks[0], blocks[1]}, down_blocks[2] = {blocks[0], blocks[1]};
        up_blocks[side].t[k] += h;
        down_blocks[side].t[k] -= h;
        const Eigen::Matrix<double, 6, 1> numeric = (residual(f, up_blocks[0], up_blocks[1]) -
                                                     residual(f, down_blocks[0], down_blocks[1])) /
                                                    (2 * h);
        EXPECT_LT((jt_analytic.col(k) - numeric).norm(), 1e-5 * (1 + numeric.norm()))
            << "trial " << trial << ", translation " << side << ", axis " << k;
      }
    }
  }
}

// Ceres asks for some Jacobians only (constant blocks): each is written alone and equal to the
// full evaluation's.
TEST(Se3EdgeFactor, PartialJacobiansEqualTheFullOnes) {
  Rng rng(13);
  const Se3EdgeFactor f(random_pose(rng, 3.0), Eigen::Matrix<double, 6, 6>::Identity());
  const Block i(random_rotation(rng), Eigen::Vector3d(1, 2, 3));
  const Block j(random_rotation(rng), Eigen::Vector3d(-4, 5, 0.5));
  const double* params[4] = {i.q, i.t, j.q, j.t};
  double r[6], full[4][24];
  double* all[4] = {full[0], full[1], full[2], full[3]};
  ASSERT_TRUE(f.Evaluate(params, r, all));
  const int sizes[4] = {24, 18, 24, 18};
  for (int only = 0; only < 4; ++only) {
    double part[24];
    double* some[4] = {nullptr, nullptr, nullptr, nullptr};
    some[only] = part;
    ASSERT_TRUE(f.Evaluate(params, r, some));
    for (int k = 0; k < sizes[only]; ++k) EXPECT_EQ(part[k], full[only][k]) << only;
  }
}

}  // namespace
}  // namespace concord::pose_graph
