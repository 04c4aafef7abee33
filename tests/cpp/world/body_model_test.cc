#include "dexplore/world/body_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "testing/grids.h"

namespace dexplore {
namespace {

OccupancyGrid OpenRoom() {
  OccupancyGrid truth(fixtures::Geometry(200, 200, 0.05), Cell::kFree);  // 10 x 10 m
  return truth;
}

BaseParams Burger() {
  BaseParams b;
  b.max_angular_speed_rps = 2.84;
  b.max_linear_accel_mps2 = 2.5;
  b.max_angular_accel_rps2 = 3.2;
  return b;
}

BodyMotion At(double x, double y, double heading) {
  BodyMotion m;
  m.truth.position = m.estimate.position = Eigen::Vector2d(x, y);
  m.truth.heading_rad = m.estimate.heading_rad = heading;
  return m;
}

TEST(BodyModel, IdealPointTurnsInstantlyAndDrivesAtSpeed) {
  const OccupancyGrid truth = OpenRoom();
  const std::vector<Eigen::Vector2d> path{{5.0, 7.0}};
  BodyMotion body = At(5.0, 5.0, 0.0);
  size_t next = 0;
  Rng rng(1);
  const DriveStep step = Drive(truth, path, &next, BaseParams{}, 1.0, 0.5, 0.1, LocalizationParams{}, rng, &body);
  EXPECT_NEAR(step.distance_m, 0.1, 1e-12);
  EXPECT_NEAR(body.truth.heading_rad, M_PI / 2, 1e-12);
  EXPECT_NEAR(body.truth.position.y(), 5.1, 1e-12);
  EXPECT_EQ(body.truth.position, body.estimate.position);  // no drift without noise
}

TEST(BodyModel, DifferentialDriveTakesTimeToTurnAndRespectsItsLimits) {
  const OccupancyGrid truth = OpenRoom();
  const std::vector<Eigen::Vector2d> path{{3.0, 5.0}};  // straight behind the robot
  BodyMotion body = At(5.0, 5.0, 0.0);
  size_t next = 0;
  Rng rng(1);
  const BaseParams base = Burger();
  double prev_w = 0.0, prev_v = 0.0, t = 0.0;
  while (std::fabs(WrapAngle(body.truth.heading_rad - M_PI)) > 0.7 && t < 10.0) {
    Drive(truth, path, &next, base, 0.22, 0.21, 0.1, LocalizationParams{}, rng, &body);
    EXPECT_LE(std::fabs(body.angular_rps), base.max_angular_speed_rps + 1e-9);
    EXPECT_LE(std::fabs(body.angular_rps - prev_w), base.max_angular_accel_rps2 * 0.1 + 1e-9);
    EXPECT_LE(std::fabs(body.linear_mps - prev_v), base.max_linear_accel_mps2 * 0.1 + 1e-9);
    prev_w = body.angular_rps;
    prev_v = body.linear_mps;
    t += 0.1;
  }
  // Turning on the spot first: about pi / 2.84 rad/s plus the ramp, not instantly.
  EXPECT_GE(t, 0.7);
  EXPECT_LE(t, 2.0);
  EXPECT_LT((body.truth.position - Eigen::Vector2d(5.0, 5.0)).norm(), 0.05);  // it turned, barely drove
  // It then arrives and stops on the point.
  for (int k = 0; k < 200 && next < path.size(); ++k)
    Drive(truth, path, &next, base, 0.22, 0.21, 0.1, LocalizationParams{}, rng, &body);
  EXPECT_EQ(next, path.size());
  EXPECT_LT((body.truth.position - path.back()).norm(), 0.1);
}

TEST(BodyModel, StopsInFrontOfAWallInTheTruth) {
  OccupancyGrid truth = OpenRoom();
  for (int y = 0; y < 200; ++y) truth.Set(truth.geometry().Index(120, y), Cell::kOccupied);  // a wall at x = 6 m
  const std::vector<Eigen::Vector2d> path{{8.0, 5.0}};
  for (const BaseParams& base : {BaseParams{}, Burger()}) {
    BodyMotion body = At(5.0, 5.0, 0.0);
    size_t next = 0;
    Rng rng(1);
    for (int k = 0; k < 400; ++k) Drive(truth, path, &next, base, 0.5, 0.21, 0.1, LocalizationParams{}, rng, &body);
    EXPECT_LT(body.truth.position.x(), 6.0);
    EXPECT_GT(body.truth.position.x(), 5.8);
  }
}

TEST(BodyModel, OdometryDriftGrowsWithDistanceAndACorrectionBoundsIt) {
  LocalizationParams loc;
  loc.odom_distance_noise = 0.02;
  loc.odom_heading_drift = 0.02;
  loc.odom_turn_noise = 0.02;
  // Many robots' estimates after 10 m and after 40 m of straight driving.
  auto spread = [&](int steps) {
    double sum = 0.0;
    for (uint64_t seed = 1; seed <= 200; ++seed) {
      Rng rng(seed);
      Pose2 est;
      for (int k = 0; k < steps; ++k) IntegrateOdometry(DriveStep{0.1, 0.0}, loc, rng, &est);
      sum += (est.position - Eigen::Vector2d(0.1 * steps, 0.0)).squaredNorm();
    }
    return std::sqrt(sum / 200.0);
  };
  const double at10 = spread(100), at40 = spread(400);
  EXPECT_GT(at10, 0.01);
  EXPECT_GT(at40, 2.0 * at10);  // heading drift makes it grow faster than sqrt(distance)
  loc.correction_residual_m = 0.05;
  loc.correction_residual_rad = 0.0;
  Rng rng(7);
  double sum = 0.0;
  for (int k = 0; k < 1000; ++k) sum += (CorrectedEstimate(Pose2{}, loc, rng).position).squaredNorm();
  EXPECT_NEAR(std::sqrt(sum / 1000.0), 0.05 * std::sqrt(2.0), 0.01);
}

TEST(BodyModel, NoiselessOdometryDrawsNothing) {
  Rng a(3), b(3);
  Pose2 est;
  IntegrateOdometry(DriveStep{0.1, 0.2}, LocalizationParams{}, a, &est);
  EXPECT_EQ(a.Uniform(), b.Uniform());
  EXPECT_NEAR(est.heading_rad, 0.2, 1e-12);
}

TEST(BodyModel, WrapAngle) {
  EXPECT_NEAR(WrapAngle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(WrapAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(WrapAngle(0.5), 0.5, 1e-12);
}

}  // namespace
}  // namespace dexplore
