#include "dexplore/agent/robot_agent.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "dexplore/common/method_traits.h"
#include "dexplore/sensing/scan_insertion.h"

namespace dexplore {

namespace {
constexpr double kNever = -1e300;
/// How far ahead along the path the follower looks for the robot, points.
constexpr size_t kFollowWindow = 32;

void Require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

/// Length of the rest of a path from `position` through path[next..], metres.
double RemainingLength(const Eigen::Vector2d& position, const std::vector<Eigen::Vector2d>& path, size_t next) {
  double length = 0.0;
  Eigen::Vector2d at = position;
  for (size_t i = next; i < path.size(); ++i) {
    length += (path[i] - at).norm();
    at = path[i];
  }
  return length;
}

/// The point of the grid nearest to p, at least half a cell inside its edge.
Eigen::Vector2d HeldOnMap(const GridGeometry& map, const Eigen::Vector2d& p) {
  const double half = 0.5 * map.resolution;
  const Eigen::Vector2d lo = map.origin + Eigen::Vector2d(half, half);
  const Eigen::Vector2d hi = map.origin + Eigen::Vector2d(map.width * map.resolution - half,
                                                          map.height * map.resolution - half);
  return p.cwiseMax(lo).cwiseMin(hi);
}
}  // namespace

RobotAgent::RobotAgent(int robot_id, int num_robots, const std::string& method, const MethodParams& method_params,
                       const RobotParams& robot, const AgentParams& params, const GridGeometry& map,
                       std::unique_ptr<Planner> planner, uint64_t seed, const OccupancyGrid* initial_belief,
                       int64_t boot_epoch)
    : robot_id_(robot_id),
      num_robots_(num_robots),
      method_(method),
      robot_(robot),
      params_((params.Validate(), params)),
      map_(map),
      planner_(std::move(planner)),
      rng_(Rng::Derive(seed, static_cast<uint64_t>(robot_id))),
      belief_(initial_belief != nullptr ? *initial_belief : OccupancyGrid(map)) {
  Require(num_robots >= 1, "the team needs at least one robot, got " + std::to_string(num_robots));
  Require(robot_id >= 0 && robot_id < num_robots,
          "robot id " + std::to_string(robot_id) + " is outside the team [0, " + std::to_string(num_robots) + ")");
  Require(planner_ != nullptr, "RobotAgent: no planner");
  Require(belief_.geometry() == map_, "RobotAgent: the initial belief has another geometry than the map");
  const MethodTraits& traits = TraitsOf(method);
  global_plans_ = traits.global_plans;
  if (traits.shares_plans) {
    const GossipParams& g = method_params.gossip;
    endpoint_ = std::make_unique<GossipEndpoint>(
        robot_id, num_robots, g,
        StoresLatestPerSource(traits, method_params.mcts.peer_replay) ? StoreMode::kLatestPerSource
                                                                      : StoreMode::kBufferPerSource,
        MakeRelayPolicy(!g.relay_policy.empty() ? g.relay_policy : std::string(traits.default_relay),
                        g.hop_limit, g.bytes_per_s, g.relayers),
        &map_);
  }
  if (method_params.gossip.authenticate) {
    const GossipParams& g = method_params.gossip;
    KeyRing keys;
    try {
      keys = g.key_file.empty() ? KeyRing::ForSimulation() : KeyRing::Load(g.key_file);
    } catch (const std::runtime_error& err) {
      throw std::invalid_argument(err.what());
    }
    auth_ = std::make_unique<Authenticator>(robot_id, num_robots, std::move(keys),
                                            AuthParams{g.auth_max_rate_hz, g.auth_max_burst}, boot_epoch);
  }
  const int t = params_.tile_cells;
  tiles_x_ = (map_.width + t - 1) / t;
  tiles_y_ = (map_.height + t - 1) / t;
  tile_dirty_.assign(static_cast<size_t>(tiles_x_ * tiles_y_), 0);
  merged_tile_bytes_.assign(tile_dirty_.size(), {});
  last_heard_s_.assign(static_cast<size_t>(num_robots), kNever);
  peer_position_.assign(static_cast<size_t>(num_robots), Eigen::Vector2d::Zero());
}

RobotAgent::~RobotAgent() = default;

// -- inputs ---------------------------------------------------------------------------------

Reject RobotAgent::Rejected(RadioKind kind, Reject reason) {
  ++counters_.rejects[static_cast<size_t>(reason)];
  ++counters_.rejects_by_kind[static_cast<size_t>(kind)];
  return reason;
}

Reject RobotAgent::ReceiveRadio(int transmitter, RadioKind kind, const uint8_t* data, size_t size) {
  return ReceiveRadio(transmitter, kind, data, size, time_s_);
}

Reject RobotAgent::ReceiveRadio(int transmitter, RadioKind kind, const uint8_t* data, size_t size, double now_s) {
  ++counters_.radio_received;
  if (transmitter < 0 || transmitter >= num_robots_ || transmitter == robot_id_) return Rejected(kind, Reject::kBadId);
  const double now = std::max(now_s, time_s_);
  if (auth_) {  // only what is authentic and new gets further (and so only that is ever relayed)
    const Reject r = auth_->Open(transmitter, kind, data, size, now, &data, &size);
    if (r != Reject::kNone) return Rejected(kind, r);
  }
  switch (kind) {
    case RadioKind::kPlan: {
      if (!endpoint_) return Reject::kNone;  // this method ignores plans
      const PlanReject verdict = endpoint_->Receive(transmitter, data, size, now);
      if (verdict != PlanReject::kNone) return Rejected(kind, FromPlanReject(verdict));
      break;
    }
    case RadioKind::kMap: {
      // DecodePatch, but the cells are unpacked only if they are not a repeat of the
      // tile's last merged ones (those were checked then, and merging them again
      // changes nothing).
      const uint8_t* packed = nullptr;
      size_t packed_size = 0;
      Reject r = DecodePatchHeader(data, size, map_, params_.tile_cells * params_.tile_cells * 4, &patch_, &packed,
                                   &packed_size);
      const int tile = r == Reject::kNone ? TileOf(patch_) : -1;
      std::vector<uint8_t>* last = tile >= 0 ? &merged_tile_bytes_[static_cast<size_t>(tile)] : nullptr;
      const bool repeat = last != nullptr && last->size() == packed_size &&
                          std::memcmp(last->data(), packed, packed_size) == 0;
      if (r == Reject::kNone && !repeat) r = UnpackPatchCells(packed, &patch_);
      // Its utime is on the peer's clock, which need not agree with ours: not judged here.
      if (r == Reject::kNone && patch_.robot_id != transmitter) r = Reject::kBadId;
      if (r != Reject::kNone) return Rejected(kind, r);
      ++counters_.patches_merged;
      if (!repeat) {
        changed_.clear();
        counters_.cells_from_peers += MergePatch(patch_, &belief_, &changed_);
        MarkChanged(changed_);
        if (last != nullptr) last->assign(packed, packed + packed_size);
      }
      break;
    }
    case RadioKind::kBeacon: {
      PoseInput pose;
      Reject r = DecodePose(data, size, map_, &pose);
      if (r == Reject::kNone && pose.robot_id != transmitter) r = Reject::kBadId;  // utime: the peer's clock
      if (r != Reject::kNone) return Rejected(kind, r);
      peer_position_[static_cast<size_t>(transmitter)] = pose.position;
      break;
    }
  }
  Heard(transmitter);
  return Reject::kNone;
}

int RobotAgent::TileOf(const PatchInput& patch) const {
  const int t = params_.tile_cells;
  if (patch.ix0 % t != 0 || patch.iy0 % t != 0) return -1;
  if (patch.width != std::min(t, map_.width - patch.ix0) || patch.height != std::min(t, map_.height - patch.iy0))
    return -1;
  return (patch.iy0 / t) * tiles_x_ + patch.ix0 / t;
}

void RobotAgent::InsertScan(const RangeScan& scan) {
  const bool same = have_last_scan_ && scan.origin == last_scan_.origin && scan.yaw == last_scan_.yaw &&
                    scan.angle_min == last_scan_.angle_min && scan.angle_increment == last_scan_.angle_increment &&
                    scan.range_min == last_scan_.range_min && scan.range_max == last_scan_.range_max &&
                    scan.num_ranges == last_ranges_.size() &&
                    (scan.num_ranges == 0 || (scan.ranges != nullptr &&
                     std::memcmp(scan.ranges, last_ranges_.data(), scan.num_ranges * sizeof(float)) == 0));
  if (same) return;
  changed_.clear();
  dexplore::InsertScan(scan, &belief_, &changed_);
  MarkChanged(changed_);
  last_scan_ = scan;
  last_ranges_.assign(scan.ranges, scan.ranges + scan.num_ranges);
  last_scan_.ranges = last_ranges_.data();
  have_last_scan_ = true;
}

void RobotAgent::MergeLocalMap(const PatchInput& patch) {
  changed_.clear();
  MergePatch(patch, &belief_, &changed_);
  MarkChanged(changed_);
}

void RobotAgent::Heard(int peer) {
  double& last = last_heard_s_[static_cast<size_t>(peer)];
  if (!(time_s_ - last <= params_.neighbor_timeout_s)) send_all_tiles_ = true;  // a new encounter: send the whole map
  last = time_s_;
}

bool RobotAgent::IsNeighbor(int j) const {
  return j != robot_id_ && time_s_ - last_heard_s_[static_cast<size_t>(j)] <= params_.neighbor_timeout_s;
}

std::vector<int> RobotAgent::Neighbors() const {
  std::vector<int> out;
  for (int j = 0; j < num_robots_; ++j)
    if (IsNeighbor(j)) out.push_back(j);
  return out;
}

void RobotAgent::MarkChanged(const std::vector<int32_t>& cells) {
  if (cells.empty()) return;
  inflated_dirty_ = true;
  const int w = map_.width, t = params_.tile_cells;
  for (int32_t c : cells) tile_dirty_[static_cast<size_t>((c / w / t) * tiles_x_ + (c % w) / t)] = 1;
}

void RobotAgent::EnsureInflated() {
  if (!inflated_dirty_) return;
  inflated_ = InflateObstacles(belief_, robot_.inflation_radius_m());
  inflated_dirty_ = false;
}

const std::vector<PeerPlan>& RobotAgent::PeerPlans() {
  static const std::vector<PeerPlan> kNone;
  return endpoint_ ? endpoint_->Plans(time_s_) : kNone;
}

PlannerContext RobotAgent::Context() {
  PlannerContext ctx;
  ctx.robot_id = robot_id_;
  ctx.num_robots = num_robots_;
  ctx.time_s = time_s_;
  ctx.position = position_;
  ctx.heading_rad = heading_;
  ctx.belief = &belief_;
  ctx.robot = &robot_;
  neighbor_positions_.clear();
  for (int j = 0; j < num_robots_; ++j)  // Neighbors(), without building the list every tick
    if (IsNeighbor(j)) neighbor_positions_.push_back(peer_position_[static_cast<size_t>(j)]);
  ctx.neighbor_positions = &neighbor_positions_;
  ctx.peer_plans = &PeerPlans();
  ctx.rng = &rng_;
  return ctx;
}

// -- the loop -------------------------------------------------------------------------------

void RobotAgent::Tick(int64_t utime, const Eigen::Vector2d& position, double heading_rad) {
  if (counters_.ticks > 0 && utime < utime_)
    throw std::invalid_argument("RobotAgent::Tick: the clock went backwards (" + std::to_string(utime) + " us after " +
                                std::to_string(utime_) + " us)");
  const double dt = counters_.ticks == 0 ? 0.0 : static_cast<double>(utime - utime_) * 1e-6;
  utime_ = utime;
  time_s_ = static_cast<double>(utime) * 1e-6;
  // The belief map's bounds are fixed. A pose estimate past them (odometry drift at the
  // border, or a robot driven off its map) is held on the map's edge, where a real
  // robot's map would grow instead: planners start from a cell of their map.
  position_ = map_.Contains(position) || !position.allFinite() ? position : HeldOnMap(map_, position);
  heading_ = heading_rad;
  if (counters_.ticks == 0) last_progress_s_ = time_s_;
  ++counters_.ticks;
  const bool had_goal = has_goal_;
  path_changed_ = false;
  if (has_goal_) FollowPath();
  // Cap the grant so a long gap in sensor time (a stalled robot) cannot stall the loop.
  iteration_carry_ += params_.iterations_per_s * std::min(dt, 1.0);
  if (time_s_ + 1e-9 >= next_think_s_) {
    const int iterations = static_cast<int>(std::floor(iteration_carry_ + 1e-9));
    if (iterations > 0) {
      iteration_carry_ -= iterations;
      next_think_s_ = time_s_ + planner_->think_period_s();
      planner_->Think(Context(), iterations);
      counters_.iterations += iterations;
    }
  }
  DecideIfNeeded();
  // A new goal output whenever the path changed or the robot stops (here, or
  // since the last tick: had_goal is already false after a dropped goal).
  if (path_changed_ || had_goal != has_goal_ || goal_dropped_) SetGoal(has_goal_);
  goal_dropped_ = false;
  if (endpoint_ && time_s_ + 1e-9 >= next_plan_s_) {
    next_plan_s_ = time_s_ + endpoint_->params().publish_period_s;
    PublishPlans();
  }
  if (time_s_ + 1e-9 >= next_beacon_s_) {
    next_beacon_s_ = time_s_ + params_.beacon_period_s;
    PublishBeacon();
  }
  if (time_s_ + 1e-9 >= next_map_s_) {
    next_map_s_ = time_s_ + params_.map_share_period_s;
    PublishMap();
  }
}

bool RobotAgent::ReportGoalUnreachable(const Eigen::Vector2d& goal) {
  if (!goal.allFinite()) return false;
  planner_->OnGoalUnreachable(goal);
  if (!has_goal_ || (goal_.goal - goal).norm() > params_.goal_tolerance_m) return false;
  // As when a replan fails (FollowPath).
  has_goal_ = false;
  path_.clear();
  next_decision_allowed_s_ = time_s_ + params_.idle_retry_s;
  goal_dropped_ = true;
  return true;
}

int RobotAgent::ExpectedTickWork(int64_t utime, const Eigen::Vector2d& position) const {
  // The conditions of Tick(): FollowPath()'s arrival, DecideIfNeeded()'s due decision (but
  // for an exhausted goal, which needs the planner), the think period.
  const double t = static_cast<double>(utime) * 1e-6, tol = params_.goal_tolerance_m;
  const bool arrives = has_goal_ && (path_.empty() || (position - goal_.goal).norm() <= tol ||
                                     (position - path_.back()).norm() <= tol);
  const double period = planner_->replan_period_s();
  const bool due = deferred_ || !has_goal_ || arrives || (period > 0.0 && t - last_decision_s_ >= period - 1e-9) ||
                   t - last_progress_s_ >= params_.stuck_timeout_s;
  if (due && t >= next_decision_allowed_s_) return 2;
  const double dt = counters_.ticks == 0 ? 0.0 : t - time_s_;
  const bool thinks = t + 1e-9 >= next_think_s_ &&
                      iteration_carry_ + params_.iterations_per_s * std::min(dt, 1.0) + 1e-9 >= 1.0;
  return thinks ? 1 : 0;
}

void RobotAgent::FollowPath() {
  const size_t n = path_.size();
  const double tol = params_.goal_tolerance_m;
  if (n == 0 || (position_ - goal_.goal).norm() <= tol || (position_ - path_.back()).norm() <= tol) {
    has_goal_ = false;  // reached: decide now
    path_.clear();
    return;
  }
  // Where the robot is along its path: the nearest of the next few points,
  // or the one after it once the robot has passed it.
  size_t best = path_next_;
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t k = path_next_; k < std::min(n, path_next_ + kFollowWindow); ++k) {
    const double d = (path_[k] - position_).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  if (best + 1 < n && (position_ - path_[best]).dot(path_[best + 1] - path_[best]) > 0.0) ++best;
  path_next_ = best;
  // Blocked: a step into a cell seen occupied since planning, or a diagonal
  // step past one (no corner cutting). Replan to the same goal once, else give it up.
  const GridGeometry& g = belief_.geometry();
  const auto occupied = [&](int x, int y) { return g.InBounds(x, y) && belief_.IsOccupied(g.Index(x, y)); };
  Eigen::Vector2i prev = g.WorldToCell(position_);
  for (size_t k = path_next_; k < n; ++k) {
    const Eigen::Vector2i c = g.WorldToCell(path_[k]);
    const int dx = c.x() - prev.x(), dy = c.y() - prev.y();
    const bool blocked = occupied(c.x(), c.y()) || (dx != 0 && dy != 0 && (occupied(prev.x() + dx, prev.y()) ||
                                                                            occupied(prev.x(), prev.y() + dy)));
    prev = c;
    if (!blocked) continue;
    ++counters_.replans;
    if (!PlanPath(goal_.goal)) {
      planner_->OnGoalUnreachable(goal_.goal);
      has_goal_ = false;
      path_.clear();
      next_decision_allowed_s_ = time_s_ + params_.idle_retry_s;
    }
    return;
  }
  // Progress means getting closer to the goal than ever before: a robot that
  // keeps moving on ever longer detours is stuck just the same.
  const double remaining = RemainingLength(position_, path_, path_next_);
  if (remaining < best_remaining_m_ - 1e-6) {
    best_remaining_m_ = remaining;
    last_progress_s_ = time_s_;
  }
}

bool RobotAgent::PlanPath(const Eigen::Vector2d& goal) {
  EnsureInflated();
  PathOptions options;
  options.unknown_passable = true;
  std::vector<Eigen::Vector2d> path;
  if (!paths_.Plan(belief_, inflated_, position_, goal, options, &path)) return false;
  UsePath(std::move(path));
  return true;
}

void RobotAgent::UsePath(std::vector<Eigen::Vector2d> path) {
  // The controller gets float coordinates (goal_t) and at most max_path_points:
  // the agent follows exactly what it hands out.
  if (path.size() > static_cast<size_t>(params_.max_path_points)) path.resize(static_cast<size_t>(params_.max_path_points));
  for (Eigen::Vector2d& p : path) p = p.cast<float>().cast<double>();
  path_ = std::move(path);
  path_next_ = 0;
  path_changed_ = true;
}

void RobotAgent::DecideIfNeeded() {
  const double period = planner_->replan_period_s();
  const bool due = deferred_ || !has_goal_ || (period > 0.0 && time_s_ - last_decision_s_ >= period - 1e-9) ||
                   time_s_ - last_progress_s_ >= params_.stuck_timeout_s || planner_->GoalExhausted(Context());
  if (!due || time_s_ < next_decision_allowed_s_) return;
  EnsureInflated();
  PlannerContext ctx = Context();
  ctx.inflated = &inflated_;
  if (params_.iterations_per_decision > 0) {
    planner_->Think(ctx, params_.iterations_per_decision);
    counters_.iterations += params_.iterations_per_decision;
  }
  const Decision decision = planner_->Decide(ctx);
  deferred_ = decision.deferred;
  if (deferred_) return;  // keeps the current goal; asks again next tick
  ++counters_.decisions;
  last_decision_s_ = time_s_;
  last_progress_s_ = time_s_;
  if (!decision.plan.empty()) last_plan_ = decision.plan;
  const bool routed = decision.has_goal && (decision.path.empty() ? PlanPath(decision.goal) : (UsePath(decision.path), true));
  if (routed) {
    has_goal_ = true;
    goal_.goal = decision.goal;
    best_remaining_m_ = RemainingLength(position_, path_, 0);
    return;
  }
  if (decision.has_goal) planner_->OnGoalUnreachable(decision.goal);
  has_goal_ = false;
  path_.clear();
  next_decision_allowed_s_ = time_s_ + params_.idle_retry_s;
}

void RobotAgent::SetGoal(bool active) {
  ++goal_.sequence;
  goal_.active = active;
  if (active) {
    goal_.path = path_;
  } else {
    goal_.path.clear();
  }
}

// -- broadcasting ---------------------------------------------------------------------------

std::vector<RadioMessage> RobotAgent::TakeOutbox() {
  std::vector<RadioMessage> out;
  out.swap(outbox_);
  if (auth_) {
    for (RadioMessage& m : out) {
      auth_->Seal(m.kind, m.bytes, &sealed_);
      m.bytes.swap(sealed_);
    }
  }
  return out;
}

void RobotAgent::PublishPlans() {
  recipients_.clear();
  if (global_plans_) {
    for (int j = 0; j < num_robots_; ++j)
      if (j != robot_id_) recipients_.push_back(j);
  } else {
    for (int j = 0; j < num_robots_; ++j)  // Neighbors(), into the list's kept storage
      if (IsNeighbor(j)) recipients_.push_back(j);
  }
  plan_bytes_.clear();
  if (planner_->SharesIntent()) {
    const GoalIntent intent = planner_->CurrentIntent();
    endpoint_->Publish(time_s_, planner_->CurrentPlan(), recipients_, &plan_bytes_, &intent);
  } else {
    endpoint_->Publish(time_s_, planner_->CurrentPlan(), recipients_, &plan_bytes_);
  }
  for (std::vector<uint8_t>& bytes : plan_bytes_) outbox_.push_back({RadioKind::kPlan, std::move(bytes)});
}

void RobotAgent::PublishBeacon() {
  outbox_.push_back({RadioKind::kBeacon, EncodePose(utime_, robot_id_, position_, heading_)});
  ++counters_.beacons_sent;
}

void RobotAgent::PublishMap() {
  const int t = params_.tile_cells, w = map_.width, h = map_.height;
  const int num_tiles = tiles_x_ * tiles_y_;
  std::vector<uint8_t> send(tile_dirty_);
  const auto known = [&](int tile) {
    const int x0 = (tile % tiles_x_) * t, y0 = (tile / tiles_x_) * t;
    for (int y = y0; y < std::min(y0 + t, h); ++y)
      for (int x = x0; x < std::min(x0 + t, w); ++x)
        if (belief_.IsKnown(map_.Index(x, y))) return true;
    return false;
  };
  if (send_all_tiles_) {
    for (int i = 0; i < num_tiles; ++i)
      if (!send[static_cast<size_t>(i)] && known(i)) send[static_cast<size_t>(i)] = 1;
    send_all_tiles_ = false;
  } else {
    int added = 0;
    for (int tries = 0; tries < num_tiles && added < params_.refresh_tiles; ++tries) {
      const int i = refresh_cursor_;
      refresh_cursor_ = (refresh_cursor_ + 1) % num_tiles;
      if (!send[static_cast<size_t>(i)] && known(i)) {
        send[static_cast<size_t>(i)] = 1;
        ++added;
      }
    }
  }
  for (int i = 0; i < num_tiles; ++i) {
    if (!send[static_cast<size_t>(i)]) continue;
    const int x0 = (i % tiles_x_) * t, y0 = (i / tiles_x_) * t;
    RadioMessage m;
    m.kind = RadioKind::kMap;
    EncodePatch(belief_, x0, y0, std::min(t, w - x0), std::min(t, h - y0), robot_id_, ++patch_sequence_, utime_,
                &m.bytes);
    outbox_.push_back(std::move(m));
    ++counters_.patches_sent;
  }
  std::fill(tile_dirty_.begin(), tile_dirty_.end(), 0);
}

}  // namespace dexplore
