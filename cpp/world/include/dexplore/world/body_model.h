#pragma once
/// @file body_model.h
/// A real robot's body, as opposed to the ideal point of motion.h: a
/// differential-drive base with speed and acceleration limits that follows
/// its path with pure pursuit, and wheel odometry whose error grows with
/// distance and turning, so each robot's pose estimate drifts from the truth
/// until an optional SLAM-like correction (a loop closure) pulls it back.
/// The robot maps and plans on its estimate; the world moves it on the truth.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "dexplore/common/angles.h"  // WrapAngle, used with the bodies' headings
#include "dexplore/common/param_list.h"
#include "dexplore/common/rng.h"
#include "dexplore/map/occupancy_grid.h"

namespace dexplore {

/// The base (config group "base"). All limits 0: the ideal point (turns instantly,
/// drives at robot.speed_mps), which is motion.h's FollowPath.
struct BaseParams {
  double max_angular_speed_rps = 0.0;   ///< 0 = turns instantly; > 0: a differential drive
  double max_linear_accel_mps2 = 0.0;   ///< 0 = no limit
  double max_angular_accel_rps2 = 0.0;  ///< 0 = no limit
  double lookahead_m = 0.0;             ///< pure pursuit's look-ahead; 0 = 2 robot diameters
  double rotate_in_place_rad = 0.8;     ///< a heading error above this turns on the spot first

  bool differential() const { return max_angular_speed_rps > 0.0; }

  template <class V>
  static void Fields(V&& v) {
    v("max_angular_speed_rps", &BaseParams::max_angular_speed_rps, "rad/s",
      "largest turn rate; 0 = an ideal point that turns instantly, > 0 = a differential drive with pure pursuit",
      AtLeast(0));
    v("max_linear_accel_mps2", &BaseParams::max_linear_accel_mps2, "m/s^2",
      "largest linear acceleration and deceleration; 0 = no limit (differential drive only)", AtLeast(0));
    v("max_angular_accel_rps2", &BaseParams::max_angular_accel_rps2, "rad/s^2",
      "largest angular acceleration; 0 = no limit (differential drive only)", AtLeast(0));
    v("lookahead_m", &BaseParams::lookahead_m, "metres",
      "pure pursuit look-ahead distance along the path; 0 = two robot diameters", AtLeast(0));
    v("rotate_in_place_rad", &BaseParams::rotate_in_place_rad, "rad",
      "heading error above which the base turns on the spot before driving", InRange(0, 3.15));
  }
};

/// Odometry and localisation (config group "localization"). All 0: the robot knows its
/// true pose.
struct LocalizationParams {
  double odom_distance_noise = 0.0;  ///< std of the distance error, metres per sqrt(metre) driven
  double odom_turn_noise = 0.0;      ///< std of the heading error, rad per sqrt(rad) turned
  double odom_heading_drift = 0.0;   ///< std of the heading error, rad per sqrt(metre) driven
  double correction_period_s = 0.0;  ///< a SLAM-like correction every so often; 0 = never
  double correction_residual_m = 0.0;    ///< std of the position error a correction leaves, metres
  double correction_residual_rad = 0.0;  ///< std of the heading error a correction leaves, rad

  bool drifts() const { return odom_distance_noise > 0.0 || odom_turn_noise > 0.0 || odom_heading_drift > 0.0; }

  template <class V>
  static void Fields(V&& v) {
    v("odom_distance_noise", &LocalizationParams::odom_distance_noise, "m/sqrt(m)",
      "wheel odometry: std of the distance error per sqrt(metre) driven", InRange(0, 1));
    v("odom_turn_noise", &LocalizationParams::odom_turn_noise, "rad/sqrt(rad)",
      "wheel odometry: std of the heading error per sqrt(radian) turned", InRange(0, 1));
    v("odom_heading_drift", &LocalizationParams::odom_heading_drift, "rad/sqrt(m)",
      "wheel odometry: std of the heading error per sqrt(metre) driven", InRange(0, 1));
    v("correction_period_s", &LocalizationParams::correction_period_s, "seconds",
      "a SLAM-like correction (loop closure) resets the estimate to the truth plus a residual this often; 0 = never",
      AtLeast(0));
    v("correction_residual_m", &LocalizationParams::correction_residual_m, "metres",
      "std of the position error each correction leaves", InRange(0, 10));
    v("correction_residual_rad", &LocalizationParams::correction_residual_rad, "rad",
      "std of the heading error each correction leaves", InRange(0, 3.15));
  }
};

/// A planar pose.
struct Pose2 {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double heading_rad = 0.0;
};

/// The body's moving state (true pose and speeds; the estimate is the odometry's).
struct BodyMotion {
  Pose2 truth;
  Pose2 estimate;
  double linear_mps = 0.0;
  double angular_rps = 0.0;
};

/// What one step of driving did, in the body's own frame (what odometry measures).
struct DriveStep {
  double distance_m = 0.0;  ///< driven along the heading (true)
  double turn_rad = 0.0;    ///< turned (true)
};

/// Drives `body` for `dt_s` along `path` (points in the robot's *estimated* frame, as its
/// agent planned them), advancing `*next` past every point its estimate reached. The ideal
/// base (BaseParams all 0) turns on the spot to face each point and drives `speed_mps`; a
/// differential drive follows pure pursuit within its limits. The true pose moves by the
/// body-frame motion; a step whose true end lies on an occupied truth cell (or off the map)
/// is not driven (the robot stops in front of an obstacle it has not seen, or that its
/// misaligned map misplaced). Odometry measures every motion with `loc`'s noise (drawn from
/// `rng` only if it is noisy) and moves `body->estimate`. Returns the true motion.
DriveStep Drive(const OccupancyGrid& truth, const std::vector<Eigen::Vector2d>& path, size_t* next,
                const BaseParams& base, double speed_mps, double diameter_m, double dt_s,
                const LocalizationParams& loc, Rng& rng, BodyMotion* body);

/// Wheel odometry: integrates the body-frame motion `step` with its noise into `*estimate`.
/// Draws from `rng` only if the odometry is noisy.
void IntegrateOdometry(const DriveStep& step, const LocalizationParams& params, Rng& rng, Pose2* estimate);

/// A SLAM-like correction: the estimate becomes the truth plus the residual error.
Pose2 CorrectedEstimate(const Pose2& truth, const LocalizationParams& params, Rng& rng);

}  // namespace dexplore
