#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <limits>
#include <memory>
#include <numbers>

#include "concord/core/random.h"
#include "concord/radar_gicp/gicp_factor.h"
#include "concord/radar_gicp/point_covariance.h"
#include "concord/radar_gicp/registration_cost.h"
#include "support/test_support.h"

namespace concord::radar_gicp {
namespace {

// The same residual written plainly, for Ceres' numeric differentiation.
struct PlainResidual {
  Eigen::Vector3d p, q;
  Eigen::Matrix3d l;
  bool operator()(const double* quat, const double* trans, double* r) const {
    const Eigen::Map<const Eigen::Quaterniond> rot(quat);
    const Eigen::Map<const Eigen::Vector3d> t(trans);
    Eigen::Map<Eigen::Vector3d> out(r);
    out = l * (q - (rot.normalized() * p + t));
    return true;
  }
};

TEST(GicpFactor, AnalyticJacobiansMatchNumericDifferentiation) {
  Rng rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Quaterniond rot(rng.normal(), rng.normal(), rng.normal(), rng.normal());
    rot.normalize();
    double quat[4] = {rot.x(), rot.y(), rot.z(), rot.w()};
    double trans[3] = {rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5)};
    const Eigen::Vector3d p(rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-5, 5));
    const Eigen::Vector3d q(rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-5, 5));
    Eigen::Matrix3d l;
    ASSERT_TRUE(GicpFactor::sqrt_information(test::random_covariance(rng, 0.05, 1.0),
                                             test::random_covariance(rng, 0.05, 1.0),
                                             rot.toRotationMatrix(), &l));
    const GicpFactor analytic(p, q, l);
    ceres::NumericDiffOptions options;
    const ceres::NumericDiffCostFunction<PlainResidual, ceres::RIDDERS, 3, 4, 3> numeric(
        new PlainResidual{p, q, l}, ceres::TAKE_OWNERSHIP, 3, options);
    const double* params[2] = {quat, trans};
    double r1[3], r2[3], jq1[12], jt1[9], jq2[12], jt2[9];
    double* j1[2] = {jq1, jt1};
    double* j2[2] = {jq2, jt2};
    ASSERT_TRUE(analytic.Evaluate(params, r1, j1));
    ASSERT_TRUE(numeric.Evaluate(params, r2, j2));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(r1[k], r2[k], 1e-9);
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(jt1[k], jt2[k], 1e-6);
    // On the unit sphere the plain residual's normalisation removes the radial direction, so
    // compare along tangent directions (what the quaternion manifold uses): J * (dq) for
    // dq orthogonal to q.
    const Eigen::Map<const Eigen::Matrix<double, 3, 4, Eigen::RowMajor>> a(jq1), b(jq2);
    const Eigen::Vector4d qv(quat[0], quat[1], quat[2], quat[3]);
    for (int d = 0; d < 4; ++d) {
      Eigen::Vector4d dq = Eigen::Vector4d::Unit(d);
      dq -= qv * qv.dot(dq);
      const double scale = std::max(1.0, (b * dq).norm());
      EXPECT_LT(((a - b) * dq).norm() / scale, 1e-6) << "trial " << trial;
    }
  }
}

// The condensed block against the per-match factors it replaces, on random matches (full GICP
// whitening, and rank-one point-to-plane rows so that A is singular) at random poses far from
// the optimum: the same cost, gradient and Gauss-Newton Hessian; and its own Jacobian against
// numeric differentiation of its residual.
TEST(CondensedGicpFactor, EqualsTheSumOfPerMatchFactors) {
  Rng rng(8);
  for (int trial = 0; trial < 40; ++trial) {
    const bool planar = trial % 2 == 1;
    std::vector<CondensedGicpFactor::Match> matches;
    std::vector<std::unique_ptr<GicpFactor>> singles;
    const std::size_t n = 3 + rng.below(60);
    for (std::size_t k = 0; k < n; ++k) {
      const Eigen::Vector3d p(rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-5, 5));
      const Eigen::Vector3d q(rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-5, 5));
      Eigen::Matrix3d l;
      ASSERT_TRUE(match_whitening(
          planar ? RegistrationCost::kPointToPlane : RegistrationCost::kGicp,
          test::random_covariance(rng, 0.02, 1.0), test::random_covariance(rng, 0.02, 1.0),
          Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()), Eigen::Matrix3d::Identity(),
          &l));
      matches.push_back({p, q, l});
      singles.push_back(std::make_unique<GicpFactor>(p, q, l));
    }
    const CondensedGicpFactor condensed(matches);
    for (int pose = 0; pose < 5; ++pose) {
      const Eigen::Quaterniond rot =
          Eigen::Quaterniond(rng.normal(), rng.normal(), rng.normal(), rng.normal()).normalized();
      double quat[4] = {rot.x(), rot.y(), rot.z(), rot.w()};
      double trans[3] = {rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5)};
      const double* params[2] = {quat, trans};
      double cost = 0.0;
      Eigen::Matrix<double, 7, 1> gradient = Eigen::Matrix<double, 7, 1>::Zero();
      Eigen::Matrix<double, 7, 7> hessian = Eigen::Matrix<double, 7, 7>::Zero();
      for (const std::unique_ptr<GicpFactor>& f : singles) {
        double r[3], jq[12], jt[9];
        double* j[2] = {jq, jt};
        ASSERT_TRUE(f->Evaluate(params, r, j));
        Eigen::Matrix<double, 3, 7> jac;
        jac.leftCols<4>() = Eigen::Map<Eigen::Matrix<double, 3, 4, Eigen::RowMajor>>(jq);
        jac.rightCols<3>() = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(jt);
        const Eigen::Map<Eigen::Vector3d> res(r);
        cost += res.squaredNorm();
        gradient += jac.transpose() * res;
        hessian += jac.transpose() * jac;
      }
      double r[13], jq[52], jt[39];
      double* j[2] = {jq, jt};
      ASSERT_TRUE(condensed.Evaluate(params, r, j));
      Eigen::Matrix<double, 13, 7> jac;
      jac.leftCols<4>() = Eigen::Map<Eigen::Matrix<double, 13, 4, Eigen::RowMajor>>(jq);
      jac.rightCols<3>() = Eigen::Map<Eigen::Matrix<double, 13, 3, Eigen::RowMajor>>(jt);
      const Eigen::Map<Eigen::Matrix<double, 13, 1>> res(r);
      EXPECT_NEAR(res.squaredNorm(), cost, 1e-8 * cost) << "trial " << trial;
      EXPECT_LT((jac.transpose() * res - gradient).norm(), 1e-7 * gradient.norm()) << trial;
      EXPECT_LT((jac.transpose() * jac - hessian).norm(), 1e-8 * hessian.norm()) << trial;

      // Numeric differentiation of the condensed residual itself, along tangent directions.
      struct Residual {
        const CondensedGicpFactor* f;
        bool operator()(const double* qv, const double* tv, double* out) const {
          const double* p[2] = {qv, tv};
          return f->Evaluate(p, out, nullptr);
        }
      };
      ceres::NumericDiffOptions options;
      const ceres::NumericDiffCostFunction<Residual, ceres::RIDDERS, 13, 4, 3> numeric(
          new Residual{&condensed}, ceres::TAKE_OWNERSHIP, 13, options);
      double r2[13], jq2[52], jt2[39];
      double* j2[2] = {jq2, jt2};
      ASSERT_TRUE(numeric.Evaluate(params, r2, j2));
      const Eigen::Map<Eigen::Matrix<double, 13, 3, Eigen::RowMajor>> jt_num(jt2);
      EXPECT_LT((jac.rightCols<3>() - jt_num).norm(), 1e-6 * std::max(1.0, jt_num.norm()));
      const Eigen::Map<Eigen::Matrix<double, 13, 4, Eigen::RowMajor>> jq_num(jq2);
      const Eigen::Vector4d qv(quat[0], quat[1], quat[2], quat[3]);
      for (int d = 0; d < 4; ++d) {
        Eigen::Vector4d dq = Eigen::Vector4d::Unit(d);
        dq -= qv * qv.dot(dq);
        // The condensed residual uses toRotationMatrix (not normalised): compare on the
        // tangent space only, where both agree to first order.
        const double scale = std::max(1.0, (jq_num * dq).norm());
        EXPECT_LT(((jac.leftCols<4>() - jq_num) * dq).norm() / scale, 1e-5) << trial;
      }
    }
  }
}

TEST(GicpFactor, RotatePointJacobianAtIdentity) {
  // At q = identity, d(Rp)/dv = -2 [p]x (a rotation by a small axis-angle 2 dv).
  const Eigen::Vector3d p(1, 2, 3);
  const Eigen::Matrix<double, 3, 4> j = rotate_point_jacobian(Eigen::Quaterniond::Identity(), p);
  Eigen::Matrix3d expected;
  expected << 0, 6, -4, -6, 0, 2, 4, -2, 0;  // -2 [p]x
  EXPECT_TRUE(j.leftCols<3>().isApprox(expected));
  EXPECT_TRUE(j.col(3).isZero());
}

TEST(GicpFactor, SqrtInformationWhitens) {
  Rng rng(4);
  const Eigen::Matrix3d cp = test::random_covariance(rng, 0.1, 0.5);
  const Eigen::Matrix3d cq = test::random_covariance(rng, 0.1, 0.5);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Matrix3d l;
  ASSERT_TRUE(GicpFactor::sqrt_information(cp, cq, r, &l));
  const Eigen::Matrix3d combined = cq + r * cp * r.transpose();
  EXPECT_TRUE((l * combined * l.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_FALSE(
      GicpFactor::sqrt_information(Eigen::Matrix3d::Zero(), Eigen::Matrix3d::Zero(), r, &l));
}

// Each cost's whitening against its definition written out (registration_cost.h), at random
// covariances, normals and rotations.
TEST(RegistrationCost, WhiteningMatchesEachDefinition) {
  Rng rng(5);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Matrix3d cp = test::random_covariance(rng, 0.01, 0.5);
    const Eigen::Matrix3d cq = test::random_covariance(rng, 0.01, 0.5);
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(rng.uniform(-3, 3),
                          Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized())
            .toRotationMatrix();
    const Eigen::Vector3d normal = 3.0 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
    const Eigen::Vector3d e(rng.normal(), rng.normal(), rng.normal());
    const Eigen::Matrix3d c = cq + r * cp * r.transpose();
    Eigen::Matrix3d l;
    // GICP: the Mahalanobis norm of e under C.
    ASSERT_TRUE(match_whitening(RegistrationCost::kGicp, cp, cq, normal, r, &l));
    EXPECT_NEAR((l * e).squaredNorm(), e.dot(c.inverse() * e), 1e-9 * e.dot(c.inverse() * e));
    // Point-to-plane: one residual, the distance along the unit normal in its own sigmas.
    ASSERT_TRUE(match_whitening(RegistrationCost::kPointToPlane, cp, cq, normal, r, &l));
    const Eigen::Vector3d n = normal.normalized();
    const Eigen::Vector3d residual = l * e;
    EXPECT_NEAR(residual(0) * residual(0), std::pow(n.dot(e), 2) / n.dot(c * n), 1e-9);
    EXPECT_EQ(residual(1), 0.0);
    EXPECT_EQ(residual(2), 0.0);
    // Point-to-point: the Euclidean distance over the mean standard deviation.
    ASSERT_TRUE(match_whitening(RegistrationCost::kPointToPoint, cp, cq, normal, r, &l));
    EXPECT_NEAR((l * e).squaredNorm(), e.squaredNorm() / (c.trace() / 3.0), 1e-9);
  }
  Eigen::Matrix3d l;
  const Eigen::Matrix3d cov = 0.1 * Eigen::Matrix3d::Identity();
  EXPECT_FALSE(match_whitening(RegistrationCost::kPointToPlane, cov, cov, Eigen::Vector3d::Zero(),
                               Eigen::Matrix3d::Identity(), &l))
      << "no normal, no point-to-plane residual";
  EXPECT_FALSE(match_whitening(RegistrationCost::kPointToPoint, Eigen::Matrix3d::Zero(),
                               Eigen::Matrix3d::Zero(), Eigen::Vector3d::UnitZ(),
                               Eigen::Matrix3d::Identity(), &l));
}

TEST(RegistrationCost, NamesRoundTripAndUnknownNamesListTheValidOnes) {
  for (RegistrationCost cost : {RegistrationCost::kGicp, RegistrationCost::kPointToPlane,
                                RegistrationCost::kPointToPoint}) {
    const Result<RegistrationCost> parsed = parse_registration_cost(to_string(cost));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, cost);
  }
  const Result<RegistrationCost> bad = parse_registration_cost("plane");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("point-to-plane"), std::string::npos);
}

TEST(PointCovariance, PlaneRegularisedOnAPlane) {
  std::vector<Eigen::Vector3d> points;
  for (int x = 0; x < 10; ++x) {
    for (int y = 0; y < 10; ++y) points.emplace_back(0.1 * x, 0.1 * y, 0.0);
  }
  const geometry::KdTree tree(points);
  CovarianceParams params;
  const SurfaceEstimate surface = estimate_surface(points, tree, params);
  const std::vector<Eigen::Matrix3d>& covs = surface.covariances;
  ASSERT_EQ(surface.normals.size(), points.size());
  for (const Eigen::Vector3d& n : surface.normals) EXPECT_NEAR(std::abs(n.z()), 1.0, 1e-9);
  // The neighbour rows and radii: every point outside a row is at least the radius away; the
  // separation is the distance to the nearest other point.
  ASSERT_EQ(surface.k, 10u);
  for (std::size_t i = 0; i < points.size(); ++i) {
    double separation = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < points.size(); ++j) {
      if (j != i) separation = std::min(separation, (points[j] - points[i]).norm());
    }
    EXPECT_NEAR(surface.separation[i], separation, 1e-12);
    const std::uint32_t* row = surface.neighbors.data() + i * surface.k;
    for (std::size_t j = 0; j < points.size(); ++j) {
      if (std::find(row, row + surface.k, j) != row + surface.k) {
        EXPECT_LE((points[j] - points[i]).norm(), surface.neighbor_radius[i] + 1e-12);
      } else {
        EXPECT_GE((points[j] - points[i]).norm(), surface.neighbor_radius[i] - 1e-12);
      }
    }
  }
  for (const Eigen::Matrix3d& c : covs) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(c);
    // Normal along z with relative variance plane_epsilon.
    EXPECT_NEAR(std::abs(eig.eigenvectors().col(0).z()), 1.0, 1e-6);
    EXPECT_NEAR(eig.eigenvalues()(0) / eig.eigenvalues()(2), params.plane_epsilon, 1e-9);
  }
  params.add_measurement = true;
  const std::vector<Eigen::Matrix3d> with_radar = estimate_covariances(points, tree, params);
  EXPECT_GT(with_radar[5].trace(), covs[5].trace());
  params.k_neighbors = 2;
  EXPECT_FALSE(params.validate().ok());
}

// The nearest-sample in-plane variance against its definition, by Monte Carlo: random points
// uniform on a plane; the offset from a random point of the plane to its nearest sample has
// per-axis variance 1 / (2 pi density). The mean of the k-NN estimates of it (2k/(k-1)^2 of each
// neighbourhood's spread) should be within 10% of that, and the spread itself (k-1)^2/(2k) times
// larger.
TEST(PointCovariance, NearestSampleVarianceMatchesTheNearestNeighbourOffset) {
  Rng rng(11);
  const double side = 40.0;
  const int n = 8000;  // density 5 per m^2
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) points.emplace_back(side * rng.uniform(), side * rng.uniform(), 0.0);
  const geometry::KdTree tree(points);
  CovarianceParams params;
  params.in_plane = InPlaneVariance::kNearestSample;
  const std::vector<Eigen::Matrix3d> nearest = estimate_covariances(points, tree, params);
  params.in_plane = InPlaneVariance::kNeighbourhoodSpread;
  const std::vector<Eigen::Matrix3d> spread = estimate_covariances(points, tree, params);
  // The in-plane variance (largest eigenvalue) of points away from the border, mean.
  auto interior_mean = [&](const std::vector<Eigen::Matrix3d>& covs) {
    double sum = 0.0;
    int count = 0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d& p = points[static_cast<std::size_t>(i)];
      if (p.x() < 5 || p.y() < 5 || p.x() > side - 5 || p.y() > side - 5) continue;
      sum += Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covs[static_cast<std::size_t>(i)])
                 .eigenvalues()(2);
      ++count;
    }
    return sum / count;
  };
  // Monte Carlo of the offset to the nearest sample, queries away from the border.
  double sum = 0.0;
  const int queries = 20000;
  for (int i = 0; i < queries; ++i) {
    const Eigen::Vector3d q(5 + (side - 10) * rng.uniform(), 5 + (side - 10) * rng.uniform(), 0.0);
    const geometry::Neighbor nn = tree.nearest(q, 10.0);
    ASSERT_NE(nn.index, UINT32_MAX);
    sum += nn.squared_distance / 2.0;  // per axis
  }
  const double monte_carlo = sum / queries;
  const double density = n / (side * side);
  EXPECT_NEAR(monte_carlo, 1.0 / (2.0 * std::numbers::pi * density), 0.05 * monte_carlo);
  const double estimated = interior_mean(nearest);
  EXPECT_GT(estimated, 0.9 * monte_carlo);
  EXPECT_LT(estimated, 1.1 * monte_carlo);
  const double k = params.k_neighbors;
  EXPECT_NEAR(interior_mean(spread) / estimated, (k - 1) * (k - 1) / (2 * k), 1e-6);
  // A fixed scale overrides either model.
  params.surface_scale_m2 = 0.3;
  params.in_plane = InPlaneVariance::kNearestSample;
  const Eigen::Matrix3d fixed = estimate_covariances(points, tree, params)[0];
  EXPECT_NEAR(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(fixed).eigenvalues()(2), 0.3, 1e-9);
}

TEST(PointCovariance, InPlaneVarianceNamesRoundTrip) {
  for (InPlaneVariance v :
       {InPlaneVariance::kNeighbourhoodSpread, InPlaneVariance::kNearestSample}) {
    const Result<InPlaneVariance> parsed = parse_in_plane_variance(to_string(v));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, v);
  }
  const Result<InPlaneVariance> bad = parse_in_plane_variance("nearest");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("nearest-sample"), std::string::npos);
}

}  // namespace
}  // namespace concord::radar_gicp
