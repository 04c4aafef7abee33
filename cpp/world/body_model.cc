#include "dexplore/world/body_model.h"

#include <algorithm>
#include <cmath>

namespace dexplore {
namespace {

// Moves `pose` by a body-frame motion (midpoint heading: exact for straight lines, and
// within millimetres of the arc for the turns one step makes).
void Advance(double distance_m, double turn_rad, Pose2* pose) {
  const double mid = pose->heading_rad + 0.5 * turn_rad;
  pose->position += distance_m * Eigen::Vector2d(std::cos(mid), std::sin(mid));
  pose->heading_rad = WrapAngle(pose->heading_rad + turn_rad);
}

bool Blocked(const OccupancyGrid& truth, const Eigen::Vector2d& p) {
  const GridGeometry& g = truth.geometry();
  const Eigen::Vector2i c = g.WorldToCell(p);
  return !g.InBounds(c.x(), c.y()) || truth.IsOccupied(g.Index(c.x(), c.y()));
}

// One body-frame motion, on the truth and (measured) on the estimate. False if the true end
// is blocked: then only the turn happens.
bool Move(const OccupancyGrid& truth, double distance_m, double turn_rad, const LocalizationParams& loc, Rng& rng,
          BodyMotion* body, DriveStep* total) {
  Pose2 end = body->truth;
  Advance(distance_m, turn_rad, &end);
  const bool blocked = distance_m != 0.0 && Blocked(truth, end.position);
  if (blocked) {
    distance_m = 0.0;
    end = body->truth;
    Advance(0.0, turn_rad, &end);
  }
  body->truth = end;
  const DriveStep step{distance_m, turn_rad};
  IntegrateOdometry(step, loc, rng, &body->estimate);
  total->distance_m += distance_m;
  total->turn_rad += turn_rad;
  return !blocked;
}

double Clamp(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

// Toward `target` at most `limit` per step (limit 0: no limit).
double Ramp(double current, double target, double limit) {
  return limit > 0.0 ? Clamp(target, current - limit, current + limit) : target;
}

DriveStep TurnAndDrive(const OccupancyGrid& truth, const std::vector<Eigen::Vector2d>& path, size_t* next,
                       double budget_m, const LocalizationParams& loc, Rng& rng, BodyMotion* body) {
  DriveStep total;
  while (budget_m > 1e-12 && *next < path.size()) {
    const Eigen::Vector2d delta = path[*next] - body->estimate.position;
    const double dist = delta.norm();
    if (dist <= 1e-9) {
      ++*next;
      continue;
    }
    const double turn = WrapAngle(std::atan2(delta.y(), delta.x()) - body->estimate.heading_rad);
    const double d = std::min(dist, budget_m);
    Move(truth, 0.0, turn, loc, rng, body, &total);  // on the spot, then straight
    if (!Move(truth, d, 0.0, loc, rng, body, &total)) break;
    budget_m -= d;
    if (d >= dist) ++*next;
  }
  return total;
}

DriveStep Pursue(const OccupancyGrid& truth, const std::vector<Eigen::Vector2d>& path, size_t* next,
                 const BaseParams& base, double speed_mps, double diameter_m, double dt_s,
                 const LocalizationParams& loc, Rng& rng, BodyMotion* body) {
  const double lookahead = base.lookahead_m > 0.0 ? base.lookahead_m : 2.0 * diameter_m;
  const Pose2& est = body->estimate;
  // The carrot: the first point beyond the look-ahead (the last point at the end).
  while (*next + 1 < path.size() && (path[*next] - est.position).norm() < lookahead) ++*next;
  double v_cmd = 0.0, w_cmd = 0.0;
  if (*next < path.size()) {
    const Eigen::Vector2d delta = path[*next] - est.position;
    const double dist = delta.norm();
    const bool last = *next + 1 == path.size();
    const double arrived = 0.25 * diameter_m;  // as close as a base stops on its goal
    if (last && dist <= arrived) {
      ++*next;
    } else {
      const double alpha = WrapAngle(std::atan2(delta.y(), delta.x()) - est.heading_rad);
      const double w_max = base.max_angular_speed_rps;
      if (std::fabs(alpha) > base.rotate_in_place_rad) {
        w_cmd = Clamp(alpha / dt_s, -w_max, w_max);
      } else {
        v_cmd = speed_mps;
        if (last) {  // stop on the point: no faster than braking allows
          v_cmd = std::min(v_cmd, dist / dt_s);
          if (base.max_linear_accel_mps2 > 0.0) v_cmd = std::min(v_cmd, std::sqrt(2.0 * base.max_linear_accel_mps2 * dist));
        }
        w_cmd = 2.0 * v_cmd * std::sin(alpha) / std::max(dist, 1e-6);  // pure pursuit: curvature 2 sin(a) / L
        if (std::fabs(w_cmd) > w_max) {
          v_cmd *= w_max / std::fabs(w_cmd);
          w_cmd = std::copysign(w_max, w_cmd);
        }
      }
    }
  }
  body->linear_mps = Ramp(body->linear_mps, v_cmd, base.max_linear_accel_mps2 * dt_s);
  body->angular_rps = Ramp(body->angular_rps, w_cmd, base.max_angular_accel_rps2 * dt_s);
  DriveStep total;
  if (!Move(truth, body->linear_mps * dt_s, body->angular_rps * dt_s, loc, rng, body, &total)) body->linear_mps = 0.0;
  return total;
}

}  // namespace

DriveStep Drive(const OccupancyGrid& truth, const std::vector<Eigen::Vector2d>& path, size_t* next,
                const BaseParams& base, double speed_mps, double diameter_m, double dt_s,
                const LocalizationParams& loc, Rng& rng, BodyMotion* body) {
  if (!base.differential()) return TurnAndDrive(truth, path, next, speed_mps * dt_s, loc, rng, body);
  return Pursue(truth, path, next, base, speed_mps, diameter_m, dt_s, loc, rng, body);
}

void IntegrateOdometry(const DriveStep& step, const LocalizationParams& params, Rng& rng, Pose2* estimate) {
  double distance = step.distance_m, turn = step.turn_rad;
  if (params.drifts() && (distance != 0.0 || turn != 0.0)) {
    const double d = std::fabs(distance), t = std::fabs(turn);
    distance += rng.Normal() * params.odom_distance_noise * std::sqrt(d);
    turn += rng.Normal() * std::sqrt(params.odom_turn_noise * params.odom_turn_noise * t +
                                     params.odom_heading_drift * params.odom_heading_drift * d);
  }
  Advance(distance, turn, estimate);
}

Pose2 CorrectedEstimate(const Pose2& truth, const LocalizationParams& params, Rng& rng) {
  Pose2 out = truth;
  out.position.x() += rng.Normal() * params.correction_residual_m;
  out.position.y() += rng.Normal() * params.correction_residual_m;
  out.heading_rad = WrapAngle(out.heading_rad + rng.Normal() * params.correction_residual_rad);
  return out;
}

}  // namespace dexplore
