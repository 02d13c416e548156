// Doppler ego-velocity, the Doppler motion prior, radar odometry and the PCL GICP baseline.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "concord/core/random.h"
#include "concord/eval/trajectory_metrics.h"
#include "concord/geometry/se3.h"
#include "concord/radar/measurement_model.h"
#include "concord/radar_gicp/doppler_sign.h"
#include "concord/radar_gicp/ego_velocity.h"
#include "concord/radar_gicp/odometry.h"
#include "concord/radar_gicp/pcl_gicp.h"
#include "concord/radar_gicp/pcl_gicp_plugin.h"
#include "concord/sim/simulator.h"

namespace concord::radar_gicp {
namespace {

// Static detections in a 120 deg x 30 deg field of view with the exact Doppler of velocity v
// plus noise, and a fraction of detections with random Doppler (movers, clutter).
PointCloud doppler_scan(const Eigen::Vector3d& v, double outlier_fraction, std::uint64_t seed,
                        std::vector<bool>* is_static = nullptr) {
  Rng rng(seed);
  PointCloud c;
  for (int i = 0; i < 300; ++i) {
    const radar::SphericalPoint s{rng.uniform(5.0, 100.0), rng.uniform(-1.05, 1.05),
                                  rng.uniform(-0.26, 0.26)};
    const Eigen::Vector3d p = radar::spherical_to_cartesian(s);
    const bool outlier = rng.uniform() < outlier_fraction;
    const double d = outlier ? rng.uniform(-12.0, 12.0)
                             : radar::static_point_doppler(p, v) + 0.05 * rng.normal();
    c.points.push_back(p);
    c.doppler.push_back(static_cast<float>(d));
    if (is_static) is_static->push_back(!outlier);
  }
  return c;
}

TEST(EgoVelocity, RecoversTheVelocityDespiteMovingDetections) {
  for (const double fraction : {0.0, 0.3, 0.6}) {
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const Eigen::Vector3d v(8.0, 0.4 * std::sin(seed), 0.1);
      std::vector<bool> truth;
      const Result<EgoVelocity> est =
          estimate_ego_velocity(doppler_scan(v, fraction, seed, &truth), EgoVelocityParams{});
      ASSERT_TRUE(est.ok()) << est.status().message();
      // 0.05 m/s Doppler noise over ~100-300 detections, mostly in front: a few cm/s.
      EXPECT_LT((est->velocity - v).norm(), 0.1) << "fraction " << fraction << " seed " << seed;
      // The reported covariance is consistent with that error (within 5 sigma per axis).
      for (int k = 0; k < 3; ++k) {
        EXPECT_LT(std::abs(est->velocity(k) - v(k)), 5.0 * std::sqrt(est->covariance(k, k)) + 1e-3);
      }
      std::size_t wrong = 0;
      for (std::size_t i = 0; i < truth.size(); ++i) wrong += est->is_static[i] != truth[i];
      // Random Doppler values within the inlier band of 0.3 m/s are indistinguishable: allow 5%.
      EXPECT_LT(wrong, truth.size() / 20) << "fraction " << fraction;
    }
  }
}

// A rigid mover that outnumbers the static scene (a haul truck passing close): its detections
// all agree on the velocity relative to it, so plain RANSAC takes it for the ground. Gated by
// the previous scan's velocity, the estimate stays on the static scene; ungated it does not.
TEST(EgoVelocity, PredictionGateIgnoresAMoverThatOutnumbersTheScene) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const Eigen::Vector3d v(8.0, 0.2, 0.0), truck(-9.0, 0.0, 0.0);  // an oncoming truck
    Rng rng(seed);
    PointCloud c;
    std::vector<bool> truth;
    for (int i = 0; i < 400; ++i) {
      const bool on_truck = i < 300;  // 75% of the detections
      const radar::SphericalPoint s =
          on_truck ? radar::SphericalPoint{rng.uniform(8.0, 14.0), rng.uniform(-0.5, 0.5),
                                           rng.uniform(-0.2, 0.25)}
                   : radar::SphericalPoint{rng.uniform(5.0, 100.0), rng.uniform(-1.05, 1.05),
                                           rng.uniform(-0.26, 0.26)};
      const Eigen::Vector3d p = radar::spherical_to_cartesian(s);
      const double d = radar::static_point_doppler(p, on_truck ? Eigen::Vector3d(v - truck) : v) +
                       0.05 * rng.normal();
      c.points.push_back(p);
      c.doppler.push_back(static_cast<float>(d));
      truth.push_back(!on_truck);
    }
    const Result<EgoVelocity> plain = estimate_ego_velocity(c, {});
    ASSERT_TRUE(plain.ok());
    EXPECT_GT((plain->velocity - v).norm(), 5.0) << "seed " << seed;  // the trap is real
    // The previous scan's velocity, 0.1 s ago and 1 m/s off in speed and 5 degrees in direction.
    const Eigen::Vector3d previous =
        7.0 * (Eigen::AngleAxisd(0.087, Eigen::Vector3d::UnitZ()) * v.normalized());
    const Result<EgoVelocity> gated =
        estimate_ego_velocity(c, {}, VelocityPrediction{previous, 0.1});
    ASSERT_TRUE(gated.ok()) << gated.status().message();
    EXPECT_LT((gated->velocity - v).norm(), 0.1) << "seed " << seed;
    std::size_t wrong = 0;
    for (std::size_t i = 0; i < truth.size(); ++i) wrong += gated->is_static[i] != truth[i];
    EXPECT_LT(wrong, truth.size() / 20) << "seed " << seed;
  }
  // Nothing near the prediction: a clear status, not the mover's velocity.
  const Result<EgoVelocity> lost = estimate_ego_velocity(
      doppler_scan({8, 0, 0}, 0.0, 3), {}, VelocityPrediction{Eigen::Vector3d(20, 0, 0), 0.1});
  EXPECT_EQ(lost.status().code(), StatusCode::kTooFewCorrespondences);
  EXPECT_NE(lost.status().message().find("prediction"), std::string::npos);
  EXPECT_EQ(estimate_ego_velocity(doppler_scan({8, 0, 0}, 0.0, 3), {},
                                  VelocityPrediction{Eigen::Vector3d(NAN, 0, 0), 0.1})
                .status()
                .code(),
            StatusCode::kInvalidArgument);
}

TEST(EgoVelocity, BadInputGivesAClearStatus) {
  PointCloud no_doppler;
  no_doppler.points = {{10, 0, 0}, {0, 10, 0}, {0, 0, 10}, {10, 10, 0}};
  EXPECT_EQ(estimate_ego_velocity(no_doppler, {}).status().code(), StatusCode::kInvalidInput);
  PointCloud two = doppler_scan({5, 0, 0}, 0.0, 1);
  two.points.resize(2);
  two.doppler.resize(2);
  EXPECT_EQ(estimate_ego_velocity(two, {}).status().code(), StatusCode::kTooFewCorrespondences);
  // Every detection in one direction: the lateral velocity is unobservable.
  PointCloud line;
  for (int i = 1; i <= 50; ++i) {
    line.points.push_back({10.0 * i, 0, 0});
    line.doppler.push_back(-5.0f);
  }
  EXPECT_EQ(estimate_ego_velocity(line, {}).status().code(), StatusCode::kDegenerate);
}

// A corridor: floor and two long parallel walls along x. Geometry fixes y, z, roll, pitch and
// yaw but leaves translation along x free.
PointCloud corridor(std::uint64_t seed) {
  Rng rng(seed);
  PointCloud c;
  for (int i = 0; i < 600; ++i) {
    const double x = rng.uniform(-40.0, 40.0);
    switch (i % 3) {
      case 0:
        c.points.push_back({x, rng.uniform(-4.0, 4.0), -2.0});
        break;
      case 1:
        c.points.push_back({x, -4.0, rng.uniform(-2.0, 3.0)});
        break;
      default:
        c.points.push_back({x, 4.0, rng.uniform(-2.0, 3.0)});
        break;
    }
  }
  return c;
}

TEST(MotionPrior, ResolvesTheAlongTrackDegeneracyOfACorridor) {
  const Result<PreparedCloud> target = prepare_cloud(corridor(1), {});
  const Result<PreparedCloud> source = prepare_cloud(corridor(2), {});
  ASSERT_TRUE(target.ok() && source.ok());
  // Truth: the source frame is 0.8 m further along x; the guess is 0.3 m short of it.
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.translation() = Eigen::Vector3d(0.8, 0.0, 0.0);
  Eigen::Isometry3d guess = truth;
  guess.translation().x() -= 0.3;
  GicpParams params;
  const GicpResult geometry_only = align(*source, *target, guess, params);
  // Different samples of the same walls: nothing pulls x towards the truth.
  EXPECT_GT(std::abs(geometry_only.T_target_source.translation().x() - 0.8), 0.1);
  EXPECT_LT(geometry_only.hessian_eigenvalues(0), 1e-3 * geometry_only.hessian_eigenvalues(5));

  MotionPrior prior;  // velocity 8 m/s over 0.1 s, trapezoid halves from the same velocity
  prior.origin = Eigen::Vector3d(0.4, 0.0, 0.0);
  prior.body_offset = Eigen::Vector3d(0.4, 0.0, 0.0);
  prior.sqrt_information = Eigen::Matrix3d::Identity() / 0.02;
  params.motion_prior = prior;
  const GicpResult with_prior = align(*source, *target, guess, params);
  ASSERT_TRUE(with_prior.status.ok()) << with_prior.status.message();
  EXPECT_LT((with_prior.T_target_source.translation() - truth.translation()).norm(), 0.03);
  EXPECT_FALSE(with_prior.degenerate);
  // The prior's information enters the Hessian: the along-track variance can be no larger than
  // the prior's own (0.02 m)^2, and the geometry adds next to nothing to it.
  EXPECT_GT(with_prior.covariance(0, 0), 0.0);
  EXPECT_LE(with_prior.covariance(0, 0), 0.02 * 0.02 * 1.0001);
  EXPECT_GT(with_prior.covariance(0, 0), 0.5 * 0.02 * 0.02);

  params.motion_prior->origin.x() = NAN;
  EXPECT_EQ(align(*source, *target, guess, params).status.code(), StatusCode::kInvalidArgument);
}

// A flat floor with gentle relief: geometry fixes z, roll and pitch (and, through the relief,
// barely anything else); the yaw is nearly free.
PointCloud floor_patch(std::uint64_t seed) {
  Rng rng(seed);
  PointCloud c;
  for (int i = 0; i < 600; ++i) {
    const double x = rng.uniform(2.0, 40.0), y = rng.uniform(-20.0, 20.0);
    c.points.push_back({x, y, -2.0 + 0.01 * rng.normal()});
  }
  return c;
}

Eigen::Isometry3d yawed(double yaw_deg) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).matrix();
  return t;
}

double yaw_deg(const Eigen::Isometry3d& t) {
  return std::atan2(t.linear()(1, 0), t.linear()(0, 0)) * 180.0 / M_PI;
}

// A constant body twist (a circle at constant speed, climbing): equal intervals extrapolate to the
// next pose exactly; an interval twice as long turns twice as far.
TEST(MotionModel, ExtrapolatesAConstantTwist) {
  geometry::Vector6d twist;
  twist << 0.8, 0.05, 0.02, 0.01, -0.02, 0.06;  // per 0.1 s
  const Eigen::Isometry3d step = geometry::se3_from_vector(twist);
  Eigen::Isometry3d p0 = Eigen::Isometry3d::Identity();
  p0.translation() = Eigen::Vector3d(3, -2, 1);
  const Eigen::Isometry3d p1 = p0 * step, p2 = p1 * step;
  const Eigen::Isometry3d predicted = extrapolate_motion(p0, 0.0, p1, 0.1, 0.2);
  EXPECT_LT((predicted.matrix() - p2.matrix()).norm(), 1e-12);
  const Eigen::Isometry3d longer = extrapolate_motion(p0, 0.0, p1, 0.1, 0.3);
  EXPECT_NEAR(Eigen::AngleAxisd(p1.linear().transpose() * longer.linear()).angle(),
              2.0 * Eigen::AngleAxisd(step.linear()).angle(), 1e-12);
  EXPECT_NEAR((longer.translation() - p1.translation()).norm(), 2.0 * step.translation().norm(),
              1e-12);
}

// The trapezoid of two velocities, each in its own sensor frame, lands on the true position of a
// motion whose world velocity changes linearly; the covariance is (dt/2)^2 (C1 + C2) + sigma^2 I
// with the velocities' covariances rotated into the world.
TEST(MotionModel, DopplerDisplacementIsTheTrapezoidWithItsCovariance) {
  const Eigen::Matrix3d r1 = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d r2 = Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d w1(6.0, 2.0, 0.1), w2(6.4, 2.6, 0.0);  // world velocities
  const double dt = 0.1;
  EgoVelocity first, current;
  first.velocity = r1.transpose() * w1;
  current.velocity = r2.transpose() * w2;
  first.covariance = Eigen::Vector3d(0.04, 0.01, 0.09).asDiagonal();
  current.covariance = Eigen::Vector3d(0.01, 0.04, 0.01).asDiagonal();
  const Eigen::Vector3d last(10, 20, 3);
  const std::optional<MotionPrior> prior =
      doppler_displacement_prior(last, first, r1, current, r2, dt, 0.02);
  ASSERT_TRUE(prior.has_value());
  const Eigen::Vector3d truth = last + 0.5 * (w1 + w2) * dt;
  EXPECT_LT((prior->origin + r2 * prior->body_offset - truth).norm(), 1e-12);
  const Eigen::Matrix3d expected =
      0.25 * dt * dt *
          (r1 * first.covariance * r1.transpose() + r2 * current.covariance * r2.transpose()) +
      0.02 * 0.02 * Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d information = prior->sqrt_information.transpose() * prior->sqrt_information;
  EXPECT_LT((information * expected - Eigen::Matrix3d::Identity()).norm(), 1e-9);
  // Nothing uncertain: no finite information, no prior.
  EgoVelocity exact = current;
  exact.covariance.setZero();
  EXPECT_FALSE(doppler_displacement_prior(last, exact, r2, exact, r2, dt, 0.0).has_value());
}

TEST(MotionModel, ConstantTurnPriorSpreadIsHalfTheAccelerationTimesDtSquared) {
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const RotationPrior prior = constant_turn_prior(r, 0.1, 2.0);
  EXPECT_LT((prior.rotation.toRotationMatrix() - r).norm(), 1e-12);
  const Eigen::Matrix3d covariance =
      (prior.sqrt_information.transpose() * prior.sqrt_information).inverse();
  EXPECT_LT((covariance - 0.01 * 0.01 * Eigen::Matrix3d::Identity()).norm(), 1e-15);
}

TEST(RotationPrior, HoldsTheYawAFlatFloorLeavesFreeAndYieldsToGeometry) {
  const Result<PreparedCloud> floor_target = prepare_cloud(floor_patch(1), {});
  const Result<PreparedCloud> floor_source = prepare_cloud(floor_patch(2), {});
  ASSERT_TRUE(floor_target.ok() && floor_source.ok());
  // Point-to-plane: only the floor's normal carries information (GICP's in-plane terms would
  // add some from how the two samplings happen to pair up).
  GicpParams params;
  params.cost = RegistrationCost::kPointToPlane;
  const GicpResult geometry_only = align(*floor_source, *floor_target, yawed(3.0), params);
  // Different samples of one plane: the yaw stays wherever the guess put it, and the Hessian
  // says so.
  EXPECT_GT(std::abs(yaw_deg(geometry_only.T_target_source)), 1.0);
  EXPECT_LT(geometry_only.hessian_eigenvalues(0), 1e-3 * geometry_only.hessian_eigenvalues(5));

  // With the translation held (the odometry's Doppler prior: here at the truth, zero) and a
  // rotation prior at yaw 0.5 deg, 0.01 rad (0.57 deg) wide, the estimate takes the prior's yaw
  // and the yaw variance is the prior's.
  MotionPrior still;
  still.sqrt_information = Eigen::Matrix3d::Identity() / 0.02;
  params.motion_prior = still;
  const double sigma = 0.01;
  params.rotation_prior =
      RotationPrior{Eigen::Quaterniond(yawed(0.5).linear()), Eigen::Matrix3d::Identity() / sigma};
  const GicpResult held = align(*floor_source, *floor_target, yawed(3.0), params);
  ASSERT_TRUE(held.status.ok()) << held.status.message();
  // (Within 0.1 deg, not exactly: the noisy floor's normals tilt a little, so point-to-plane
  // keeps a trace of yaw information; the guess was 2.5 deg away.)
  EXPECT_NEAR(yaw_deg(held.T_target_source), 0.5, 0.1);
  EXPECT_LE(held.covariance(5, 5), sigma * sigma * 1.0001);
  EXPECT_GT(held.covariance(5, 5), 0.5 * sigma * sigma);

  // Where geometry constrains the yaw (the corridor's walls), the same prior 1 deg off the truth
  // moves the estimate by a small fraction of that.
  const Result<PreparedCloud> target = prepare_cloud(corridor(1), {});
  const Result<PreparedCloud> source = prepare_cloud(corridor(2), {});
  ASSERT_TRUE(target.ok() && source.ok());
  params.cost = RegistrationCost::kGicp;
  params.rotation_prior->rotation = Eigen::Quaterniond(yawed(1.0).linear());
  const GicpResult walls = align(*source, *target, yawed(1.0), params);
  ASSERT_TRUE(walls.status.ok()) << walls.status.message();
  EXPECT_LT(std::abs(yaw_deg(walls.T_target_source)), 0.05);

  params.rotation_prior->sqrt_information(2, 2) = NAN;
  EXPECT_EQ(align(*source, *target, yawed(1.0), params).status.code(),
            StatusCode::kInvalidArgument);
}

// The corridor with a truck in it: a box 8 m x 3 m x 3 m (its top and four sides, 900 points:
// more than the corridor's 600), in world coordinates, seen from `sensor` (the cloud is in the
// sensor frame); its rear face at x = truck_x.
PointCloud corridor_with_truck(std::uint64_t seed, const Eigen::Isometry3d& sensor,
                               double truck_x) {
  PointCloud world = corridor(seed);
  Rng rng(seed + 100);
  for (int i = 0; i < 900; ++i) {
    const double u = rng.uniform(0.0, 1.0), v = rng.uniform(0.0, 1.0);
    const double x = truck_x + 8.0 * u, y = -2.5 + 3.0 * u, z = -2.0 + 3.0 * v;
    switch (i % 5) {
      case 0:  // top
        world.points.push_back({truck_x + 8.0 * u, -2.5 + 3.0 * v, 1.0});
        break;
      case 1:  // the two long sides
        world.points.push_back({x, -2.5, z});
        break;
      case 2:
        world.points.push_back({x, 0.5, z});
        break;
      case 3:  // rear and front
        world.points.push_back({truck_x, y, z});
        break;
      default:
        world.points.push_back({truck_x + 8.0, y, z});
        break;
    }
  }
  PointCloud out;
  for (const Eigen::Vector3d& p : world.points) out.points.push_back(sensor.inverse() * p);
  return out;
}

// The two gate tests' scene: the corridor with the truck seen from two poses 0.8 m apart (the
// truck 0.6 m further on in the second), the same corridor without it, and the odometry's
// priors at the truth: 8 m/s over 0.1 s, 2 cm; the rotation 0.01 rad.
struct TruckScene {
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  Result<PreparedCloud> source = Status(), target = Status();
  Result<PreparedCloud> static_source = Status(), static_target = Status();
  GicpParams params;  // the priors only
  bool ok() const { return source.ok() && target.ok() && static_source.ok() && static_target.ok(); }
  double error_m(const GicpResult& r) const {
    return (r.T_target_source.translation() - truth.translation()).norm();
  }
};
TruckScene truck_scene() {
  TruckScene scene;
  scene.truth.translation() = Eigen::Vector3d(0.8, 0.0, 0.0);
  scene.target = prepare_cloud(corridor_with_truck(1, Eigen::Isometry3d::Identity(), 6.0), {});
  scene.source = prepare_cloud(corridor_with_truck(2, scene.truth, 6.6), {});
  PointCloud moved;
  for (const Eigen::Vector3d& p : corridor(2).points) {
    moved.points.push_back(scene.truth.inverse() * p);
  }
  scene.static_source = prepare_cloud(moved, {});
  scene.static_target = prepare_cloud(corridor(1), {});
  scene.params.motion_prior =
      MotionPrior{Eigen::Vector3d(0.4, 0.0, 0.0), Eigen::Vector3d(0.4, 0.0, 0.0),
                  Eigen::Matrix3d::Identity() / 0.02};
  scene.params.rotation_prior =
      RotationPrior{Eigen::Quaterniond::Identity(), Eigen::Matrix3d::Identity() / 0.01};
  return scene;
}

// A haul truck that outnumbers the static scene drags the registration along with it: its rear
// and front faces pull the along-track translation, which the corridor's walls leave free, and
// a maximum clique follows the larger consistent set, the truck. The prediction gate holds back
// the rear and front faces' matches (0.6 m off the prediction along the faces' normals). The
// truck's sides and top move within their own planes: nothing in a nearest-neighbour match tells
// them from a static surface, so they pass the gate and still pull a little through GICP's
// in-plane terms. On the scene without a mover the gate holds back next to nothing.
TEST(PredictionGate, HoldsBackAMoverThatOutnumbersTheScene) {
  const TruckScene scene = truck_scene();
  ASSERT_TRUE(scene.ok());
  const Eigen::Isometry3d& truth = scene.truth;
  const PreparedCloud &source = *scene.source, &target = *scene.target;
  GicpParams params = scene.params;
  const auto error_m = [&](const GicpResult& r) { return scene.error_m(r); };
  for (const char* strategy : {"none", "pcm:mahalanobis:exact"}) {
    SCOPED_TRACE(strategy);
    params.strategy = *RejectionStrategy::parse(strategy);
    params.prediction_gate = false;
    const GicpResult dragged = align(source, target, truth, params);
    EXPECT_GT(error_m(dragged), 0.4);  // nearly all of the truck's 0.6 m
    EXPECT_EQ(dragged.prediction_gated, 0u);
    params.prediction_gate = true;
    const GicpResult gated = align(source, target, truth, params);
    ASSERT_TRUE(gated.status.ok()) << gated.status.message();
    EXPECT_LT(error_m(gated), 0.3 * error_m(dragged));
    // Most of the rear and front faces' 360 matches are held back (rear-face points near an
    // edge match the target truck's sides, off the prediction only in those sides' planes).
    std::size_t rear_and_front_kept = 0;
    for (const std::size_t i : gated.inliers) {
      rear_and_front_kept += i >= 600 && (i - 600) % 5 >= 3 ? 1 : 0;
    }
    EXPECT_GT(gated.prediction_gated, 250u);
    EXPECT_LT(rear_and_front_kept, 120u);
  }

  // Without the truck the gate changes nothing that matters.
  const PreparedCloud &static_source = *scene.static_source, &static_target = *scene.static_target;
  params.strategy = RejectionStrategy{};
  params.prediction_gate = false;
  const GicpResult open = align(static_source, static_target, truth, params);
  params.prediction_gate = true;
  const GicpResult gated = align(static_source, static_target, truth, params);
  ASSERT_TRUE(open.status.ok() && gated.status.ok());
  EXPECT_LT(gated.prediction_gated, open.correspondences / 50);
  EXPECT_LT((gated.T_target_source.translation() - open.T_target_source.translation()).norm(),
            0.005);

  // Bad settings are errors, never a silent no-op.
  params.prediction_gate_chi2 = 0.0;
  EXPECT_EQ(align(source, target, truth, params).status.code(), StatusCode::kInvalidArgument);
  params.prediction_gate_chi2 = 16.27;
  params.rotation_prior->sqrt_information(2, 2) = 0.0;  // no information on the yaw
  EXPECT_EQ(align(source, target, truth, params).status.code(), StatusCode::kInvalidArgument);
  OdometryParams odometry;
  odometry.gicp.prediction_gate = true;
  odometry.doppler_prior = true;
  const Status status = odometry.validate();
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("rotation_prior"), std::string::npos);
}

// What passes the prediction gate of the truck above, its sides and top moving within their own
// planes, is still 0.6 m off the prediction as a whole: the body gate holds those matches back
// too, and the estimate lands closer still (plain GICP: 12 cm -> 3.0 cm; PCM 5.6 -> 2.6 cm). On
// the scene without a mover it holds back nothing.
TEST(BodyGate, HoldsBackTheMoverThePredictionGateLetsThrough) {
  const TruckScene scene = truck_scene();
  ASSERT_TRUE(scene.ok());
  const Eigen::Isometry3d& truth = scene.truth;
  const PreparedCloud &source = *scene.source, &target = *scene.target;
  GicpParams params = scene.params;
  params.prediction_gate = true;
  const auto error_m = [&](const GicpResult& r) { return scene.error_m(r); };
  for (const char* strategy : {"none", "pcm:mahalanobis:exact"}) {
    SCOPED_TRACE(strategy);
    params.strategy = *RejectionStrategy::parse(strategy);
    params.body_gate = false;
    const GicpResult gated = align(source, target, truth, params);
    params.body_gate = true;
    const GicpResult bodies = align(source, target, truth, params);
    ASSERT_TRUE(gated.status.ok()) << gated.status.message();
    ASSERT_TRUE(bodies.status.ok()) << bodies.status.message();  // converged: held back for good
    EXPECT_EQ(gated.body_gated, 0u);
    EXPECT_GT(bodies.body_gated, 500u);  // of the truck's 900 points
    std::size_t truck_kept = 0;
    for (const std::size_t i : bodies.inliers) truck_kept += i >= 600 ? 1 : 0;
    EXPECT_LT(truck_kept, 20u);
    EXPECT_LT(error_m(bodies), 0.6 * error_m(gated));
  }

  const PreparedCloud &static_source = *scene.static_source, &static_target = *scene.static_target;
  params.strategy = RejectionStrategy{};
  params.body_gate = false;
  const GicpResult gated = align(static_source, static_target, truth, params);
  params.body_gate = true;
  const GicpResult bodies = align(static_source, static_target, truth, params);
  ASSERT_TRUE(gated.status.ok() && bodies.status.ok());
  EXPECT_EQ(bodies.body_gated, 0u);
  EXPECT_TRUE(bodies.T_target_source.matrix() == gated.T_target_source.matrix());

  params.body_gate_radius_m = 0.0;
  EXPECT_EQ(align(source, target, truth, params).status.code(), StatusCode::kInvalidArgument);
  params.body_gate_radius_m = 1.0;
  params.prediction_gate = false;  // the body gate tests what the prediction gate admits
  const GicpResult alone = align(source, target, truth, params);
  EXPECT_EQ(alone.status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(alone.status.message().find("prediction_gate"), std::string::npos);
}

// Range and field-of-view crop: detections placed at known range, azimuth and elevation.
TEST(ScanFilter, CropsRangeAndFieldOfView) {
  PointCloud scan;
  struct Placed {
    double range, azimuth_deg, elevation_deg;
  };
  std::vector<Placed> placed;
  for (double range : {0.5, 10.0, 90.0}) {
    for (double azimuth : {-170.0, -60.0, -30.0, 0.0, 45.0, 100.0}) {
      for (double elevation : {-20.0, -5.0, 0.0, 12.0, 40.0}) {
        placed.push_back({range, azimuth, elevation});
        const double a = azimuth * M_PI / 180, e = elevation * M_PI / 180;
        scan.points.emplace_back(range * std::cos(e) * std::cos(a),
                                 range * std::cos(e) * std::sin(a), range * std::sin(e));
      }
    }
  }
  ScanFilterParams params;
  params.max_range_m = 50.0;
  params.max_azimuth_deg = 50.0;
  params.max_elevation_deg = 15.0;
  const Result<FilteredScan> filtered = filter_scan(scan, params);
  ASSERT_TRUE(filtered.ok());
  std::size_t expected = 0;
  for (const Placed& p : placed) {
    expected += p.range >= 1.0 && p.range <= 50.0 && std::abs(p.azimuth_deg) <= 50.0 &&
                std::abs(p.elevation_deg) <= 15.0;
  }
  EXPECT_EQ(filtered->cloud.size(), expected);
  EXPECT_EQ(expected, 1u * 3u * 3u);  // range 10; azimuth -30, 0, 45; elevation -5, 0, 12
  ASSERT_EQ(filtered->scan_index.size(), filtered->cloud.size());
  for (std::size_t k = 0; k < filtered->cloud.size(); ++k) {
    EXPECT_EQ(filtered->cloud.points[k], scan.points[filtered->scan_index[k]]);
  }
  params.max_azimuth_deg = 0.0;
  EXPECT_FALSE(filter_scan(scan, params).ok());
  params.max_azimuth_deg = 180.0;
  params.max_elevation_deg = 95.0;
  EXPECT_FALSE(filter_scan(scan, params).ok());
}

sim::SimulatedSequence clean_drive(int frames) {
  sim::SimParams p;
  p.frames = frames;
  p.radar.clutter_rate = 0.0;
  p.radar.ghost_rate = 0.0;
  p.radar.trucks = 0;
  Result<sim::SimulatedSequence> seq = sim::simulate_open_pit(p);
  EXPECT_TRUE(seq.ok());
  return std::move(*seq);
}

// The Doppler alone integrates to the distance the ground truth travelled (the simulated drive:
// radial Doppler noise, no outliers), with no scan matching; a scan without Doppler is named.
TEST(DopplerDistance, MatchesTheGroundTruthPathLength) {
  const sim::SimulatedSequence seq = clean_drive(40);
  const Result<DopplerDistance> d = doppler_distance(seq.scans, seq.times, EgoVelocityParams{});
  ASSERT_TRUE(d.ok()) << d.status().message();
  const double truth = eval::path_length_m(seq.groundtruth);
  ASSERT_GT(truth, 20.0);
  EXPECT_NEAR(d->distance_m, truth, 0.02 * truth);
  EXPECT_EQ(d->scans_estimated, seq.scans.size());
  EXPECT_EQ(d->intervals_skipped, 0u);

  // Two empty scans in a row: the interval between them is skipped, the ones around them use the
  // neighbouring estimate.
  std::vector<PointCloud> gappy = seq.scans;
  gappy[10] = PointCloud{};
  gappy[11] = PointCloud{};
  const Result<DopplerDistance> gap = doppler_distance(gappy, seq.times, EgoVelocityParams{});
  ASSERT_TRUE(gap.ok()) << gap.status().message();
  EXPECT_EQ(gap->scans_estimated, seq.scans.size() - 2);
  EXPECT_EQ(gap->intervals_skipped, 1u);
  EXPECT_LT(gap->distance_m, d->distance_m);

  std::vector<PointCloud> stripped = seq.scans;
  stripped[3].doppler.clear();
  const Result<DopplerDistance> bad = doppler_distance(stripped, seq.times, EgoVelocityParams{});
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidInput);
  EXPECT_NE(bad.status().message().find("scan 3"), std::string::npos);
  EXPECT_EQ(doppler_distance(seq.scans, {}, EgoVelocityParams{}).status().code(),
            StatusCode::kInvalidArgument);
}

// The thresholds of the sign check, on velocities built by hand.
TEST(DopplerSign, JudgesOnlyMotionAlongTheBoresight) {
  const auto many = [](std::size_t n, const Eigen::Vector3d& v) {
    return std::vector<Eigen::Vector3d>(n, v);
  };
  EXPECT_FALSE(check_doppler_sign({}).looks_reversed());
  // Backing away, but only 9 scans: not enough to judge.
  EXPECT_FALSE(check_doppler_sign(many(9, {-8.0, 0.0, 0.0})).looks_reversed());
  const DopplerSignCheck backwards = check_doppler_sign(many(10, {-8.0, 0.0, 0.0}));
  EXPECT_EQ(backwards.backward, 10u);
  EXPECT_TRUE(backwards.looks_reversed());
  // Slower than 0.5 m/s: noise, not counted.
  const DopplerSignCheck standing = check_doppler_sign(many(50, {-0.4, 0.0, 0.0}));
  EXPECT_EQ(standing.moving, 0u);
  EXPECT_FALSE(standing.looks_reversed());
  // Sideways (70 degrees off the boresight): moving, but neither way along it.
  const DopplerSignCheck sideways = check_doppler_sign(many(50, {-2.0, -5.5, 0.0}));
  EXPECT_EQ(sideways.moving, 50u);
  EXPECT_EQ(sideways.forward + sideways.backward, 0u);
  EXPECT_FALSE(sideways.looks_reversed());
  // A vehicle that reverses for a while: 30 of 40 backwards is 75%, not more.
  std::vector<Eigen::Vector3d> mixed = many(30, {-3.0, 1.0, 0.0});
  for (const Eigen::Vector3d& v : many(10, {5.0, 0.0, 0.5})) mixed.push_back(v);
  EXPECT_FALSE(check_doppler_sign(mixed).looks_reversed());
  mixed.push_back({-3.0, 0.0, 0.0});
  EXPECT_TRUE(check_doppler_sign(mixed).looks_reversed());
  const std::vector<Eigen::Vector3d> nan(20, Eigen::Vector3d::Constant(std::nan("")));
  EXPECT_EQ(check_doppler_sign(nan).moving, 0u);
}

// On the simulated drive (ghosts, clutter and trucks in; the ground truth drives forward along the
// radar's boresight) the Doppler's ego-velocities have concord's sign; the same scans with every
// Doppler value negated, as a driver of the other convention reports them, look reversed.
TEST(DopplerSign, TellsANegatedDopplerOnASimulatedDrive) {
  sim::SimParams p;
  p.frames = 40;
  Result<sim::SimulatedSequence> seq = sim::simulate_open_pit(p);
  ASSERT_TRUE(seq.ok()) << seq.status().message();
  const Result<DopplerDistance> as_recorded =
      doppler_distance(seq->scans, seq->times, EgoVelocityParams{});
  ASSERT_TRUE(as_recorded.ok()) << as_recorded.status().message();
  EXPECT_EQ(as_recorded->velocities.size(), as_recorded->scans_estimated);
  const DopplerSignCheck check = check_doppler_sign(as_recorded->velocities);
  EXPECT_GE(check.forward, 30u);
  EXPECT_EQ(check.backward, 0u);
  EXPECT_FALSE(check.looks_reversed());

  std::vector<PointCloud> negated = seq->scans;
  for (PointCloud& scan : negated) {
    for (float& d : scan.doppler) d = -d;
  }
  const Result<DopplerDistance> flipped =
      doppler_distance(negated, seq->times, EgoVelocityParams{});
  ASSERT_TRUE(flipped.ok()) << flipped.status().message();
  // The same speeds, so the same distance; the opposite direction.
  EXPECT_NEAR(flipped->distance_m, as_recorded->distance_m, 1e-6 * as_recorded->distance_m);
  const DopplerSignCheck reversed = check_doppler_sign(flipped->velocities);
  EXPECT_EQ(reversed.backward, check.forward);
  EXPECT_TRUE(reversed.looks_reversed());
}

OdometryParams odometry_params(const sim::SimulatedSequence& seq) {
  OdometryParams params;
  params.covariance.noise = radar::RadarNoise::from_degrees(
      seq.meta.sigma_range_m, seq.meta.sigma_azimuth_deg, seq.meta.sigma_elevation_deg);
  params.doppler_prior = true;
  return params;
}

std::vector<Eigen::Isometry3d> run(const sim::SimulatedSequence& seq, const OdometryParams& params,
                                   std::unique_ptr<ScanAligner> aligner = nullptr) {
  Result<RadarOdometry> odometry =
      RadarOdometry::create(params, seq.groundtruth.front().T_world_sensor, std::move(aligner));
  EXPECT_TRUE(odometry.ok());
  std::vector<Eigen::Isometry3d> poses;
  for (std::size_t i = 0; i < seq.scans.size(); ++i) {
    Result<OdometryFrame> frame = odometry->process(seq.scans[i], seq.times[i]);
    EXPECT_TRUE(frame.ok()) << frame.status().message();
    if (!frame.ok()) break;
    poses.push_back(frame->T_world_sensor);
  }
  return poses;
}

TEST(RadarOdometry, TracksACleanSimulatedDriveWithTheDopplerPrior) {
  const sim::SimulatedSequence seq = clean_drive(40);
  const std::vector<Eigen::Isometry3d> poses = run(seq, odometry_params(seq));
  ASSERT_EQ(poses.size(), seq.scans.size());
  // 40 frames of a 8 m/s drive (31 m): the end point within 1% of the distance travelled.
  const Eigen::Isometry3d error = seq.groundtruth.back().T_world_sensor.inverse() * poses.back();
  EXPECT_LT(error.translation().norm(), 0.31);
  EXPECT_LT(Eigen::AngleAxisd(error.linear()).angle() * 180.0 / M_PI, 2.0);
}

// The rotation prior changes nothing where geometry holds the rotation (the start of the drive:
// berm, bench wall, ramp edges) beyond the estimate's own spread, and keeps the run deterministic.
TEST(RadarOdometry, RotationPriorKeepsACleanDriveOnTrack) {
  const sim::SimulatedSequence seq = clean_drive(40);
  OdometryParams params = odometry_params(seq);
  params.rotation_prior = true;
  const std::vector<Eigen::Isometry3d> poses = run(seq, params);
  ASSERT_EQ(poses.size(), seq.scans.size());
  EXPECT_TRUE(run(seq, params).back().matrix() == poses.back().matrix());
  const Eigen::Isometry3d error = seq.groundtruth.back().T_world_sensor.inverse() * poses.back();
  EXPECT_LT(error.translation().norm(), 0.31);
  EXPECT_LT(Eigen::AngleAxisd(error.linear()).angle() * 180.0 / M_PI, 2.0);
}

TEST(RadarOdometry, IsDeterministicAndScanToScanRuns) {
  const sim::SimulatedSequence seq = clean_drive(15);
  OdometryParams params = odometry_params(seq);
  params.gicp.strategy = *RejectionStrategy::parse("pcm:mahalanobis:exact");
  const auto a = run(seq, params), b = run(seq, params);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(a[i].matrix() == b[i].matrix());
  params.mode = OdometryMode::kScanToScan;
  EXPECT_EQ(run(seq, params).size(), seq.scans.size());
}

// clean_map: a keyframe maps exactly the detections the registration did not reject; without
// it, all of them. On a drive with ghosts and clutter, PCM rejects some at most keyframes.
TEST(RadarOdometry, CleanMapLeavesTheRejectedDetectionsOut) {
  sim::SimParams p;
  p.frames = 20;
  p.radar.ghost_rate = 0.2;
  p.radar.clutter_rate = 0.2;
  const Result<sim::SimulatedSequence> seq = sim::simulate_open_pit(p);
  ASSERT_TRUE(seq.ok());
  OdometryParams params = odometry_params(*seq);
  params.gicp.strategy = *RejectionStrategy::parse("pcm:mahalanobis:exact");
  for (const bool clean : {false, true}) {
    params.clean_map = clean;
    Result<RadarOdometry> odometry =
        RadarOdometry::create(params, seq->groundtruth.front().T_world_sensor);
    ASSERT_TRUE(odometry.ok());
    int keyframes = 0, cleaned = 0;
    for (std::size_t i = 0; i < seq->scans.size(); ++i) {
      const Result<OdometryFrame> frame = odometry->process(seq->scans[i], seq->times[i]);
      ASSERT_TRUE(frame.ok());
      if (!frame->keyframe || i == 0) continue;
      ++keyframes;
      ASSERT_TRUE(frame->status.ok() || frame->status.code() == StatusCode::kNotConverged);
      ASSERT_LE(frame->map_points, frame->points);
      if (!clean) {
        EXPECT_EQ(frame->map_points, frame->points) << "scan " << i;
      }
      cleaned += frame->map_points < frame->points;
      // Only rejections leave: the inliers and the unmatched detections stay.
      EXPECT_GE(frame->map_points, frame->inliers) << "scan " << i;
    }
    ASSERT_GT(keyframes, 3);
    if (clean) {
      EXPECT_GT(cleaned, keyframes / 2);
    }
  }
}

// A frame's trace names detections of the raw scan, not points of the filtered cloud: with a
// 10 m range crop (which drops a good share of every scan before registration), every traced
// detection is at least 10 m out, the trace holds as many matches and inliers as the frame
// counts, kept within matched; plain GICP keeps every match. A voxel grid leaves no trace.
TEST(RadarOdometry, TracesTheMatchedAndKeptDetectionsOfTheRawScan) {
  sim::SimParams p;
  p.frames = 12;
  const Result<sim::SimulatedSequence> seq = sim::simulate_open_pit(p);
  ASSERT_TRUE(seq.ok());
  OdometryParams params = odometry_params(*seq);
  params.filter.min_range_m = 10.0;
  for (const std::string strategy : {"none", "pcm:mahalanobis:exact"}) {
    params.gicp.strategy = *RejectionStrategy::parse(strategy);
    Result<RadarOdometry> odometry =
        RadarOdometry::create(params, seq->groundtruth.front().T_world_sensor);
    ASSERT_TRUE(odometry.ok());
    std::size_t near = 0, raw = 0, traced_frames = 0;
    for (std::size_t i = 0; i < seq->scans.size(); ++i) {
      const PointCloud& scan = seq->scans[i];
      for (const Eigen::Vector3d& q : scan.points) near += q.norm() < 10.0;
      raw += scan.size();
      const Result<OdometryFrame> frame = odometry->process(scan, seq->times[i]);
      ASSERT_TRUE(frame.ok());
      if (i == 0) {
        EXPECT_FALSE(frame->trace.has_value());  // the first scan starts the map
        continue;
      }
      const bool accepted = frame->status.ok() || frame->status.code() == StatusCode::kNotConverged;
      ASSERT_EQ(frame->trace.has_value(), accepted) << strategy << " scan " << i;
      if (!accepted) continue;
      ++traced_frames;
      const OdometryFrame::DetectionTrace& trace = *frame->trace;
      EXPECT_EQ(trace.matched.size(), frame->correspondences);
      EXPECT_EQ(trace.kept.size(), frame->inliers);
      EXPECT_TRUE(std::is_sorted(trace.matched.begin(), trace.matched.end()));
      EXPECT_TRUE(std::includes(trace.matched.begin(), trace.matched.end(), trace.kept.begin(),
                                trace.kept.end()));
      if (strategy == "none") {
        EXPECT_EQ(trace.kept, trace.matched);
      }
      for (const std::size_t d : trace.matched) {
        ASSERT_LT(d, scan.size());
        EXPECT_GE(scan.points[d].norm(), 10.0) << strategy << " scan " << i << " detection " << d;
      }
    }
    EXPECT_GT(traced_frames, seq->scans.size() / 2);
    EXPECT_GT(near, raw / 10);  // the crop drops enough for a filtered index to be wrong
  }
  params.filter.voxel_m = 0.5;
  Result<RadarOdometry> odometry =
      RadarOdometry::create(params, seq->groundtruth.front().T_world_sensor);
  ASSERT_TRUE(odometry.ok());
  for (std::size_t i = 0; i < 3; ++i) {
    const Result<OdometryFrame> frame = odometry->process(seq->scans[i], seq->times[i]);
    ASSERT_TRUE(frame.ok());
    EXPECT_FALSE(frame->trace.has_value());
  }
}

TEST(RadarOdometry, BadScansAreReportedNotFatal) {
  const sim::SimulatedSequence seq = clean_drive(4);
  Result<RadarOdometry> odometry =
      RadarOdometry::create(odometry_params(seq), Eigen::Isometry3d::Identity());
  ASSERT_TRUE(odometry.ok());
  ASSERT_TRUE(odometry->process(seq.scans[0], 0.0).ok());
  // An empty scan: the prediction is kept, the frame says why.
  Result<OdometryFrame> empty = odometry->process(PointCloud{}, 0.1);
  ASSERT_TRUE(empty.ok());
  EXPECT_FALSE(empty->status.ok());
  EXPECT_TRUE(empty->T_world_sensor.matrix().allFinite());
  // Time going backwards and NaN points are input errors.
  EXPECT_EQ(odometry->process(seq.scans[1], 0.05).status().code(), StatusCode::kInvalidArgument);
  PointCloud nan_scan = seq.scans[1];
  nan_scan.points[3].x() = NAN;
  EXPECT_EQ(odometry->process(nan_scan, 0.2).status().code(), StatusCode::kInvalidInput);
  EXPECT_TRUE(odometry->process(seq.scans[2], 0.2).ok());
  OdometryParams bad = odometry_params(seq);
  bad.submap_keyframes = 0;
  EXPECT_EQ(RadarOdometry::create(bad, Eigen::Isometry3d::Identity()).status().code(),
            StatusCode::kInvalidArgument);
  for (const double alpha : {0.0, -1.0, double(NAN)}) {
    OdometryParams bad_prior = odometry_params(seq);
    bad_prior.rotation_prior = true;
    bad_prior.angular_acceleration_radps2 = alpha;
    const Status status = RadarOdometry::create(bad_prior, Eigen::Isometry3d::Identity()).status();
    EXPECT_EQ(status.code(), StatusCode::kInvalidArgument) << alpha;
    EXPECT_NE(status.message().find("angular_acceleration"), std::string::npos) << alpha;
  }
}

TEST(RadarOdometry, PclGicpPlugsInAsTheAligner) {
  const sim::SimulatedSequence seq = clean_drive(10);
  const std::vector<Eigen::Isometry3d> poses =
      run(seq, odometry_params(seq), make_pcl_gicp_aligner(PclGicpParams{}));
  ASSERT_EQ(poses.size(), seq.scans.size());
  for (const Eigen::Isometry3d& p : poses) EXPECT_TRUE(p.matrix().allFinite());
  // Tiny clouds give a status, not a crash.
  const GicpResult tiny = pcl_gicp_align({{0, 0, 0}, {1, 0, 0}}, {{0, 0, 0}, {1, 0, 0}},
                                         Eigen::Isometry3d::Identity(), PclGicpParams{});
  EXPECT_EQ(tiny.status.code(), StatusCode::kTooFewCorrespondences);
}

// PCL does not return its iterations or matches; the baseline reports them: the matches are the
// source points within the gate of their nearest target point at the returned pose (checked by
// brute force), so points far off the target are not counted, and stopping at the iteration
// limit is reported as not converged (PCL itself flags that run converged).
TEST(PclGicpBaseline, ReportsItsIterationsAndTheMatchesInsideTheGate) {
  const sim::SimulatedSequence seq = clean_drive(2);
  std::vector<Eigen::Vector3d> source = seq.scans[1].points;
  const std::size_t on_scene = source.size();
  for (int i = 0; i < 7; ++i) source.push_back(Eigen::Vector3d(500.0 + 3.0 * i, -400.0, 50.0));
  const std::vector<Eigen::Vector3d>& target = seq.scans[0].points;
  Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
  guess.translation() = Eigen::Vector3d(0.3, -0.2, 0.05);
  const PclGicpParams params;
  const GicpResult r = pcl_gicp_align(source, target, guess, params);
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  EXPECT_GE(r.iterations, 1);
  EXPECT_LT(r.iterations, params.max_iterations);
  std::vector<std::size_t> expected;
  for (std::size_t i = 0; i < source.size(); ++i) {
    // PCL registers in single precision: compare the distance with the gate in float too.
    const Eigen::Vector3f p = (r.T_target_source * source[i]).cast<float>();
    float nearest = std::numeric_limits<float>::infinity();
    for (const Eigen::Vector3d& q : target)
      nearest = std::min(nearest, (q.cast<float>() - p).norm());
    if (nearest < params.max_correspondence_distance_m) expected.push_back(i);
  }
  ASSERT_GT(expected.size(), on_scene / 2);
  EXPECT_LE(expected.back(), on_scene - 1);  // the far points are not matches
  EXPECT_EQ(r.inliers, expected);
  EXPECT_EQ(r.correspondences, expected.size());

  PclGicpParams one = params;
  one.max_iterations = 1;
  const GicpResult stopped = pcl_gicp_align(source, target, guess, one);
  EXPECT_EQ(stopped.status.code(), StatusCode::kNotConverged) << stopped.status.message();
  EXPECT_EQ(stopped.iterations, 1);
  EXPECT_TRUE(stopped.T_target_source.matrix().allFinite());
}

// The CLI runs the baseline through the plugin (pcl_gicp_plugin.h): a missing plugin is an
// error naming where it was looked for; the loaded one is the same code as the linked library,
// so it gives the same answer bit for bit, and odometry runs with its aligner.
TEST(PclGicpPlugin, LoadsFromItsDirectoryAndMatchesTheLinkedBaseline) {
  const Result<const PclGicpPlugin*> missing = load_pcl_gicp_plugin({"/nonexistent/plugins"});
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kIoError);
  EXPECT_NE(missing.status().message().find("/nonexistent/plugins/libconcord_pcl_gicp_plugin.so"),
            std::string::npos)
      << missing.status().message();
  const Result<const PclGicpPlugin*> plugin =
      load_pcl_gicp_plugin({"/nonexistent/plugins", CONCORD_TEST_PLUGIN_DIR});
  ASSERT_TRUE(plugin.ok()) << plugin.status().message();
  const Result<const PclGicpPlugin*> again = load_pcl_gicp_plugin({});
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(*again, *plugin);  // loaded once per process

  const sim::SimulatedSequence seq = clean_drive(3);
  Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
  guess.translation() = Eigen::Vector3d(0.3, -0.2, 0.05);
  const GicpResult linked =
      pcl_gicp_align(seq.scans[1].points, seq.scans[0].points, guess, PclGicpParams{});
  const GicpResult loaded =
      (*plugin)->align(seq.scans[1].points, seq.scans[0].points, guess, PclGicpParams{});
  ASSERT_TRUE(linked.status.ok()) << linked.status.message();
  EXPECT_EQ(loaded.status.code(), linked.status.code());
  EXPECT_EQ(loaded.T_target_source.matrix(), linked.T_target_source.matrix());
  const std::vector<Eigen::Isometry3d> poses =
      run(seq, odometry_params(seq), (*plugin)->make_aligner(PclGicpParams{}));
  const std::vector<Eigen::Isometry3d> linked_poses =
      run(seq, odometry_params(seq), make_pcl_gicp_aligner(PclGicpParams{}));
  ASSERT_EQ(poses.size(), linked_poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(poses[i].matrix(), linked_poses[i].matrix()) << "scan " << i;
  }
}

}  // namespace
}  // namespace concord::radar_gicp
