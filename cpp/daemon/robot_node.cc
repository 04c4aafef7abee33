#include "dexplore/daemon/robot_node.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <dexplore_msgs/goal_t.hpp>
#include <dexplore_msgs/plan_t.hpp>
#include <dexplore_msgs/status_t.hpp>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

#include "dexplore/gossip/comms_factory.h"
#include "dexplore/gossip/plan_codec.h"
#include "dexplore/planners/planner_factory.h"
#include "dexplore/sensing/scan_insertion.h"

namespace dexplore {

const std::vector<PeerPlan> RobotNode::kNoPlans;

namespace {
constexpr double kNever = -1e300;
constexpr int kMaxBeams = 100000;

int64_t Micros(double s) { return static_cast<int64_t>(std::llround(s * 1e6)); }

int64_t WallMicros(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration_cast<std::chrono::microseconds>(b - a).count();
}

template <typename Msg>
std::vector<uint8_t> Encode(const Msg& msg) {
  std::vector<uint8_t> out(static_cast<size_t>(msg.getEncodedSize()));
  msg.encode(out.data(), 0, static_cast<int>(out.size()));
  return out;
}
}  // namespace

int64_t NodeCounters::rejected_total() const {
  int64_t sum = 0;
  for (int64_t r : rejects) sum += r;
  return sum;
}

RobotNode::RobotNode(const DaemonConfig& config, Transport* transport)
    : config_((config.Validate(), config)),
      transport_(transport),
      belief_(config.map),
      rng_(Rng::Derive(config.seed, static_cast<uint64_t>(config.robot_id))) {
  if (transport_ == nullptr) throw std::invalid_argument("RobotNode: transport must not be null");
  channels_.prefix = config_.channel_prefix;
  log_ = [](const std::string& line) { std::cerr << line << std::endl; };
  planner_ = MakePlanner(config_.method, config_.method_params, config_.robot, config_.robot_id);
  if (TraitsOf(config_.method).shares_plans) {
    const GossipParams& g = config_.method_params.gossip;
    const MethodTraits& traits = TraitsOf(config_.method);
    const bool latest = traits.latest_per_source;
    store_ = std::make_unique<PlanStore>(config_.robot_id, config_.num_robots,
                                         latest ? StoreMode::kLatestPerSource : StoreMode::kBufferPerSource,
                                         g.buffer_per_peer, g.fresh_s);
    relay_ = MakeRelayPolicy(!g.relay_policy.empty() ? g.relay_policy : std::string(traits.default_relay),
                             g.hop_limit, g.bytes_per_s);
    plan_limits_.num_robots = config_.num_robots;
    plan_limits_.max_waypoints = g.max_waypoints;
    plan_limits_.max_hop_count = g.max_hop_count;
    plan_limits_.future_tolerance_s = g.future_tolerance_s;
    plan_limits_.check_map = true;
    plan_limits_.map = config_.map;
  }
  const int t = config_.tile_cells;
  tiles_x_ = (config_.map.width + t - 1) / t;
  tiles_y_ = (config_.map.height + t - 1) / t;
  tile_dirty_.assign(static_cast<size_t>(tiles_x_ * tiles_y_), 0);
  last_heard_s_.assign(static_cast<size_t>(config_.num_robots), kNever);
  peer_position_.assign(static_cast<size_t>(config_.num_robots), Eigen::Vector2d::Zero());
}

RobotNode::~RobotNode() = default;

std::vector<std::string> RobotNode::Subscriptions() const {
  const int me = config_.robot_id;
  std::vector<std::string> subs = {channels_.Pose(me)};
  subs.push_back(config_.input == "scan" ? channels_.Scan(me) : channels_.LocalMap(me));
  const std::string kinds = store_ ? "(PLAN|MAP|BEACON)" : "(MAP|BEACON)";
  if (config_.radio == "world")
    subs.push_back(channels_.prefix + std::to_string(me) + "_RX[0-9]+_" + kinds);
  else
    subs.push_back(channels_.prefix + "[0-9]+_TX_" + kinds);
  return subs;
}

void RobotNode::Log(const std::string& line) const {
  if (!log_) return;
  char head[96];
  std::snprintf(head, sizeof head, "dexplored[r%d t=%.2f] ", config_.robot_id, time_s_);
  log_(head + line);
}

void RobotNode::Rejected(Input input, Reject reason, const std::string& channel) {
  const size_t r = static_cast<size_t>(reason);
  ++counters_.rejects[r];
  ++counters_.rejects_by_input[static_cast<size_t>(input)];
  // The first few of each reason, then every 1000th, so a flood cannot fill the log.
  const int64_t n = ++logged_[r];
  if (n <= 5 || n % 1000 == 0)
    Log(std::string("rejected a message on ") + channel.substr(0, 63) + ": " + RejectName(reason) + " (" +
        std::to_string(counters_.rejects[r]) + " so far)");
}

void RobotNode::OnMessage(const std::string& channel, const uint8_t* data, size_t size) {
  ++counters_.messages_received;
  const int me = config_.robot_id;
  Input input;
  int transmitter = -1, receiver = -1;
  RadioKind kind = RadioKind::kPlan;
  if (channel == channels_.Pose(me)) {
    input = Input::kPose;
  } else if (config_.input == "scan" && channel == channels_.Scan(me)) {
    input = Input::kScan;
  } else if (config_.input == "map" && channel == channels_.LocalMap(me)) {
    input = Input::kLocalMap;
  } else if ((config_.radio == "world" && channels_.ParseRx(channel, &receiver, &transmitter, &kind) &&
              receiver == me) ||
             (config_.radio == "direct" && channels_.ParseTx(channel, &transmitter, &kind))) {
    if (config_.radio == "direct" && transmitter == me) {
      ++counters_.ignored;  // our own multicast echo
      return;
    }
    input = kind == RadioKind::kPlan ? Input::kPlan : kind == RadioKind::kMap ? Input::kMap : Input::kBeacon;
    if (kind == RadioKind::kPlan && !store_) {
      ++counters_.ignored;
      return;
    }
    if (transmitter >= config_.num_robots || transmitter == me) {
      Rejected(input, Reject::kBadId, channel);
      return;
    }
  } else {
    ++counters_.ignored;
    return;
  }
  if (size > static_cast<size_t>(config_.max_message_bytes)) {
    Rejected(input, Reject::kOversized, channel);
    return;
  }
  switch (input) {
    case Input::kPose: HandlePose(data, size); break;
    case Input::kScan: HandleScan(data, size); break;
    case Input::kLocalMap: HandleLocalMap(data, size); break;
    default: HandleRadio(transmitter, kind, data, size); break;
  }
}

void RobotNode::HandlePose(const uint8_t* data, size_t size) {
  PoseInput pose;
  Reject r = DecodePose(data, size, config_.map, &pose);
  if (r == Reject::kNone && pose.robot_id != config_.robot_id) r = Reject::kBadId;
  if (r == Reject::kNone) r = CheckOwnTime(pose.utime, last_pose_utime_, &pose_jump_);
  if (r != Reject::kNone) {
    Rejected(Input::kPose, r, channels_.Pose(config_.robot_id));
    return;
  }
  last_pose_utime_ = pose.utime;
  have_pose_ = true;
  position_ = pose.position;
  heading_ = pose.yaw;
  if (config_.input == "map") {
    if (pose.utime < last_utime_) {
      Rejected(Input::kPose, Reject::kStale, channels_.Pose(config_.robot_id));
      return;
    }
    Tick(pose.utime);
  }
}

Reject RobotNode::CheckOwnTime(int64_t utime, int64_t last, JumpVotes* jump) {
  if (utime < last) return Reject::kStale;
  if (last == INT64_MIN || static_cast<double>(utime - last) * 1e-6 <= config_.max_clock_jump_s) {
    jump->votes = 0;
    return Reject::kNone;
  }
  const bool agrees = jump->votes > 0 && utime >= jump->utime &&
                      static_cast<double>(utime - jump->utime) * 1e-6 <= config_.max_clock_jump_s;
  jump->votes = agrees ? jump->votes + 1 : 1;
  jump->utime = utime;
  if (jump->votes < 3) return Reject::kFromFuture;
  jump->votes = 0;
  Log("sensor clock jumped by " + std::to_string(static_cast<double>(utime - last) * 1e-6) + " s; following it");
  return Reject::kNone;
}

void RobotNode::HandleScan(const uint8_t* data, size_t size) {
  Reject r = DecodeScan(data, size, config_.map, kMaxBeams, &scan_);
  if (r == Reject::kNone && scan_.robot_id != config_.robot_id) r = Reject::kBadId;
  if (r == Reject::kNone && counters_.ticks > 0 && scan_.utime == last_utime_) {
    // A repeat of the last scan (a simulator re-sending a tick it saw no status for): acknowledge only.
    ++counters_.duplicates;
    PublishStatus(counters_.decisions > 0 ? dexplore_msgs::status_t::STATE_EXPLORING
                                          : dexplore_msgs::status_t::STATE_WAITING);
    return;
  }
  if (r == Reject::kNone) r = CheckOwnTime(scan_.utime, last_utime_, &scan_jump_);
  if (r != Reject::kNone) {
    Rejected(Input::kScan, r, channels_.Scan(config_.robot_id));
    return;
  }
  changed_.clear();
  InsertScan(scan_.scan, &belief_, &changed_);
  MarkChanged(changed_);
  if (!have_pose_) {
    position_ = scan_.scan.origin;
    heading_ = scan_.scan.yaw;
  }
  Tick(scan_.utime);
}

void RobotNode::HandleLocalMap(const uint8_t* data, size_t size) {
  Reject r = DecodePatch(data, size, config_.map, config_.map.size(), &patch_);
  if (r == Reject::kNone && patch_.robot_id != config_.robot_id) r = Reject::kBadId;
  if (r != Reject::kNone) {
    Rejected(Input::kLocalMap, r, channels_.LocalMap(config_.robot_id));
    return;
  }
  changed_.clear();
  MergePatch(patch_, &belief_, &changed_);
  MarkChanged(changed_);
}

void RobotNode::HandleRadio(int transmitter, RadioKind kind, const uint8_t* data, size_t size) {
  const std::string channel = config_.radio == "world" ? channels_.Rx(config_.robot_id, transmitter, kind)
                                                       : channels_.Tx(transmitter, kind);
  const double now = time_s_;
  const double future = config_.method_params.gossip.future_tolerance_s;
  if (kind == RadioKind::kPlan) {
    ++counters_.plans_received;
    // A wrong type is "malformed" whatever its bytes would mean as a plan header.
    PlanReject pr = FingerprintIs(data, size, dexplore_msgs::plan_t::getHash())
                        ? DecodePlan(data, size, plan_limits_, now, &decoded_plan_, transmitter)
                        : PlanReject::kMalformed;
    if (pr == PlanReject::kNone) {
      switch (store_->Offer(decoded_plan_, now)) {
        case OfferResult::kNew:
          ++counters_.plans_accepted;
          if (decoded_plan_.hop_count >= 1) ++counters_.plans_accepted_relayed;
          break;
        case OfferResult::kStale: pr = PlanReject::kStale; break;
        default: break;
      }
    }
    if (pr != PlanReject::kNone) {
      Rejected(Input::kPlan, FromPlanReject(pr), channel);
      return;
    }
    Heard(transmitter);
  } else if (kind == RadioKind::kMap) {
    Reject r = DecodePatch(data, size, config_.map, config_.tile_cells * config_.tile_cells * 4, &patch_);
    if (r == Reject::kNone && patch_.robot_id != transmitter) r = Reject::kBadId;
    if (r == Reject::kNone && static_cast<double>(patch_.utime) * 1e-6 > now + future) r = Reject::kFromFuture;
    if (r != Reject::kNone) {
      Rejected(Input::kMap, r, channel);
      return;
    }
    changed_.clear();
    counters_.cells_from_peers += MergePatch(patch_, &belief_, &changed_);
    ++counters_.patches_merged;
    MarkChanged(changed_);
    Heard(transmitter);
  } else {
    PoseInput pose;
    Reject r = DecodePose(data, size, config_.map, &pose);
    if (r == Reject::kNone && pose.robot_id != transmitter) r = Reject::kBadId;
    if (r == Reject::kNone && static_cast<double>(pose.utime) * 1e-6 > now + future) r = Reject::kFromFuture;
    if (r != Reject::kNone) {
      Rejected(Input::kBeacon, r, channel);
      return;
    }
    peer_position_[static_cast<size_t>(transmitter)] = pose.position;
    Heard(transmitter);
  }
}

void RobotNode::Heard(int peer) {
  double& last = last_heard_s_[static_cast<size_t>(peer)];
  if (!(time_s_ - last <= config_.neighbor_timeout_s)) {
    send_all_tiles_ = true;  // a new encounter: give the peer our whole map
    if (config_.verbose >= 1) Log("peer " + std::to_string(peer) + " in range");
  }
  last = time_s_;
}

std::vector<int> RobotNode::Neighbors() const {
  std::vector<int> out;
  for (int j = 0; j < config_.num_robots; ++j)
    if (j != config_.robot_id && time_s_ - last_heard_s_[static_cast<size_t>(j)] <= config_.neighbor_timeout_s)
      out.push_back(j);
  return out;
}

void RobotNode::MarkChanged(const std::vector<int32_t>& cells) {
  if (cells.empty()) return;
  inflated_dirty_ = true;
  const int w = config_.map.width, t = config_.tile_cells;
  for (int32_t c : cells) tile_dirty_[static_cast<size_t>((c / w / t) * tiles_x_ + (c % w) / t)] = 1;
}

void RobotNode::EnsureInflated() {
  if (!inflated_dirty_) return;
  inflated_ = InflateObstacles(belief_, config_.robot.inflation_radius_m());
  inflated_dirty_ = false;
}

PlannerContext RobotNode::Context() {
  PlannerContext ctx;
  ctx.robot_id = config_.robot_id;
  ctx.num_robots = config_.num_robots;
  ctx.time_s = time_s_;
  ctx.position = position_;
  ctx.heading_rad = heading_;
  ctx.belief = &belief_;
  ctx.robot = &config_.robot;
  neighbor_positions_.clear();
  for (int j : Neighbors()) neighbor_positions_.push_back(peer_position_[static_cast<size_t>(j)]);
  ctx.neighbor_positions = &neighbor_positions_;
  ctx.peer_plans = store_ ? &store_->Plans(time_s_) : &kNoPlans;
  ctx.rng = &rng_;
  return ctx;
}

void RobotNode::Tick(int64_t utime) {
  last_utime_ = utime;
  time_s_ = static_cast<double>(utime) * 1e-6;
  const double dt = counters_.ticks == 0 ? 0.0 : std::max(0.0, time_s_ - last_tick_s_);
  if (counters_.ticks == 0) {
    last_progress_s_ = time_s_;
    last_position_ = position_;
  }
  last_tick_s_ = time_s_;
  ++counters_.ticks;
  if ((position_ - last_position_).norm() > 1e-3) {
    last_progress_s_ = time_s_;
    last_position_ = position_;
  }
  if (has_goal_) {
    // Reached: near the goal, or at the end of its path (the path ends at the
    // centre of the goal's cell, which need not be the goal point).
    const double tol = config_.goal_tolerance_m;
    if ((position_ - goal_).norm() <= tol || path_.empty() || (position_ - path_.back()).norm() <= tol) {
      has_goal_ = false;  // reached: decide now
      path_.clear();
    } else {
      CheckPath();
    }
  }
  // Cap the grant so a long gap in sensor time (a stalled robot) cannot stall the daemon.
  iteration_carry_ += config_.iterations_per_s * std::min(dt, 1.0);
  const int iterations = static_cast<int>(std::floor(iteration_carry_ + 1e-9));
  iteration_carry_ -= iterations;
  if (iterations > 0) {
    const auto t0 = std::chrono::steady_clock::now();
    planner_->Think(Context(), iterations);
    think_wall_us_ += WallMicros(t0, std::chrono::steady_clock::now());
    counters_.iterations += iterations;
  }
  DecideIfNeeded();
  if (time_s_ + 1e-9 >= next_goal_repeat_s_) PublishGoal(false);
  if (store_ && time_s_ + 1e-9 >= next_plan_s_) {
    next_plan_s_ = time_s_ + config_.method_params.gossip.publish_period_s;
    PublishPlans();
  }
  if (time_s_ + 1e-9 >= next_beacon_s_) {
    next_beacon_s_ = time_s_ + config_.beacon_period_s;
    PublishBeacon();
  }
  if (time_s_ + 1e-9 >= next_map_s_) {
    next_map_s_ = time_s_ + config_.map_share_period_s;
    PublishMap();
  }
  if (config_.status_period_s <= 0.0 || time_s_ + 1e-9 >= next_status_s_) {
    next_status_s_ = time_s_ + config_.status_period_s;
    PublishStatus(counters_.decisions > 0 ? dexplore_msgs::status_t::STATE_EXPLORING
                                          : dexplore_msgs::status_t::STATE_WAITING);
  }
}

void RobotNode::CheckPath() {
  // Follow the robot along its path: the nearest point among the next few.
  const size_t n = path_.size();
  size_t best = path_next_;
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t k = path_next_; k < std::min(n, path_next_ + 32); ++k) {
    const double d = (path_[k] - position_).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  path_next_ = best;
  const GridGeometry& g = belief_.geometry();
  const auto occupied = [&](int x, int y) { return g.InBounds(x, y) && belief_.IsOccupied(g.Index(x, y)); };
  Eigen::Vector2i prev = g.WorldToCell(position_);
  for (size_t k = path_next_; k < n; ++k) {
    const Eigen::Vector2i c = g.WorldToCell(path_[k]);
    const int dx = c.x() - prev.x(), dy = c.y() - prev.y();
    // A step into a cell seen occupied, or a diagonal past one (no corner cutting).
    const bool blocked = occupied(c.x(), c.y()) ||
                         (dx != 0 && dy != 0 && (occupied(prev.x() + dx, prev.y()) || occupied(prev.x(), prev.y() + dy)));
    prev = c;
    if (!blocked) continue;
    // Seen occupied since planning: replan to the same goal once, else give it up.
    if (!PlanPath(goal_)) {
      planner_->OnGoalUnreachable(goal_);
      has_goal_ = false;
      path_.clear();
      next_decision_allowed_s_ = time_s_ + config_.idle_retry_s;
    }
    PublishGoal(true);
    return;
  }
}

bool RobotNode::PlanPath(const Eigen::Vector2d& goal) {
  EnsureInflated();
  PathOptions options;
  options.unknown_passable = true;
  std::vector<Eigen::Vector2d> path;
  if (!paths_.Plan(belief_, inflated_, position_, goal, options, &path)) return false;
  path_ = std::move(path);
  path_next_ = 0;
  return true;
}

void RobotNode::DecideIfNeeded() {
  const double period = planner_->replan_period_s();
  const bool due = !has_goal_ || (period > 0.0 && time_s_ - last_decision_s_ >= period - 1e-9) ||
                   time_s_ - last_progress_s_ >= config_.stuck_timeout_s || planner_->GoalExhausted(Context());
  if (!due || time_s_ < next_decision_allowed_s_) return;
  EnsureInflated();
  PlannerContext ctx = Context();
  ctx.inflated = &inflated_;
  const auto t0 = std::chrono::steady_clock::now();
  if (config_.iterations_per_decision > 0) {
    planner_->Think(ctx, config_.iterations_per_decision);
    counters_.iterations += config_.iterations_per_decision;
  }
  const Decision decision = planner_->Decide(ctx);
  const int64_t wall = think_wall_us_ + WallMicros(t0, std::chrono::steady_clock::now());
  think_wall_us_ = 0;
  ++counters_.decisions;
  counters_.plan_wall_us_last = wall;
  counters_.plan_wall_us_max = std::max(counters_.plan_wall_us_max, wall);
  counters_.plan_wall_us_sum += wall;
  last_decision_s_ = time_s_;
  last_progress_s_ = time_s_;
  const bool had_goal = has_goal_;
  if (decision.has_goal && PlanPath(decision.goal)) {
    has_goal_ = true;
    goal_ = decision.goal;
  } else {
    if (decision.has_goal) planner_->OnGoalUnreachable(decision.goal);
    has_goal_ = false;
    path_.clear();
    next_decision_allowed_s_ = time_s_ + config_.idle_retry_s;
  }
  if (config_.verbose >= 1) {
    char line[160];
    const Eigen::Vector2d shown = decision.has_goal ? decision.goal : goal_;
    std::snprintf(line, sizeof line, "decision %lld at (%.2f, %.2f): %s (%.2f, %.2f), %lld us",
                  (long long)counters_.decisions, position_.x(), position_.y(),
                  has_goal_ ? "goal" : decision.has_goal ? "unreachable goal" : "no goal", shown.x(), shown.y(),
                  (long long)wall);
    Log(line);
  }
  if (has_goal_ || had_goal || goal_active_sent_) PublishGoal(true);  // a new path, or active -> idle
}

void RobotNode::PublishGoal(bool changed) {
  if (changed) ++goal_sequence_;
  dexplore_msgs::goal_t msg;
  msg.utime = Micros(time_s_);
  msg.robot_id = config_.robot_id;
  msg.sequence = goal_sequence_;
  msg.state = has_goal_ ? dexplore_msgs::goal_t::STATE_ACTIVE : dexplore_msgs::goal_t::STATE_IDLE;
  msg.x = has_goal_ ? goal_.x() : position_.x();
  msg.y = has_goal_ ? goal_.y() : position_.y();
  const Eigen::Vector2d d = goal_ - position_;
  msg.yaw = has_goal_ && d.norm() > 1e-6 ? std::atan2(d.y(), d.x()) : heading_;
  if (has_goal_) {
    const size_t begin = std::min(path_next_, path_.size());
    const size_t count = std::min(path_.size() - begin, static_cast<size_t>(config_.max_path_points));
    msg.num_path = static_cast<int32_t>(count);
    msg.path_x.resize(count);
    msg.path_y.resize(count);
    for (size_t k = 0; k < count; ++k) {
      msg.path_x[k] = static_cast<float>(path_[begin + k].x());
      msg.path_y[k] = static_cast<float>(path_[begin + k].y());
    }
  } else {
    msg.num_path = 0;
  }
  goal_active_sent_ = has_goal_;
  const std::vector<uint8_t> bytes = Encode(msg);
  transport_->Publish(channels_.Goal(config_.robot_id), bytes);
  ++counters_.goals_sent;
  next_goal_repeat_s_ = time_s_ + config_.goal_repeat_s;
}

void RobotNode::PublishPlans() {
  const int me = config_.robot_id;
  const GossipParams& g = config_.method_params.gossip;
  RelayContext ctx;
  ctx.robot_id = me;
  ctx.time_s = time_s_;
  ctx.publish_period_s = g.publish_period_s;
  const std::vector<Eigen::Vector2d> plan = planner_->CurrentPlan();
  ctx.has_own_plan = !plan.empty();
  if (ctx.has_own_plan) {
    PeerPlan& own = ctx.own_plan;
    own.source_id = own.sender_id = me;
    own.hop_count = 0;
    own.sequence = ++plan_sequence_;
    own.generation_time_s = time_s_;
    own.received_time_s = time_s_;
    const size_t count = std::min(plan.size(), static_cast<size_t>(g.max_waypoints));
    own.waypoints.assign(plan.begin(), plan.begin() + static_cast<std::ptrdiff_t>(count));
  }
  ctx.neighbors = Neighbors();
  RelayChoice choice;  // nobody heard yet: still announce the own plan
  if (!ctx.neighbors.empty()) {
    for (const PeerPlan* p : store_->Latest(time_s_)) ctx.stored.push_back(*p);
    choice = relay_->Select(ctx);
  }
  const std::string channel = channels_.Tx(me, RadioKind::kPlan);
  if (choice.send_own && ctx.has_own_plan) {
    EncodePlan(ctx.own_plan, &wire_);
    transport_->Publish(channel, wire_);
    ++counters_.plans_sent;
  }
  for (int i : choice.relay) {
    if (i < 0 || i >= static_cast<int>(ctx.stored.size())) {
      Log("relay policy '" + relay_->name() + "' chose an invalid plan index " + std::to_string(i) + "; ignored");
      continue;
    }
    EncodePlan(RelayCopy(ctx.stored[static_cast<size_t>(i)], me), &wire_);
    transport_->Publish(channel, wire_);
    ++counters_.plans_relayed;
  }
}

void RobotNode::PublishBeacon() {
  transport_->Publish(channels_.Tx(config_.robot_id, RadioKind::kBeacon),
                      EncodePose(Micros(time_s_), config_.robot_id, position_, heading_));
  ++counters_.beacons_sent;
}

void RobotNode::PublishMap() {
  const int t = config_.tile_cells, w = config_.map.width, h = config_.map.height;
  const int num_tiles = tiles_x_ * tiles_y_;
  std::vector<uint8_t> send(tile_dirty_);
  const auto known = [&](int tile) {
    const int x0 = (tile % tiles_x_) * t, y0 = (tile / tiles_x_) * t;
    for (int y = y0; y < std::min(y0 + t, h); ++y)
      for (int x = x0; x < std::min(x0 + t, w); ++x)
        if (belief_.IsKnown(belief_.geometry().Index(x, y))) return true;
    return false;
  };
  if (send_all_tiles_) {
    for (int i = 0; i < num_tiles; ++i)
      if (!send[static_cast<size_t>(i)] && known(i)) send[static_cast<size_t>(i)] = 1;
    send_all_tiles_ = false;
  } else {
    int added = 0;
    for (int tries = 0; tries < num_tiles && added < config_.refresh_tiles; ++tries) {
      const int i = refresh_cursor_;
      refresh_cursor_ = (refresh_cursor_ + 1) % num_tiles;
      if (!send[static_cast<size_t>(i)] && known(i)) {
        send[static_cast<size_t>(i)] = 1;
        ++added;
      }
    }
  }
  const std::string channel = channels_.Tx(config_.robot_id, RadioKind::kMap);
  for (int i = 0; i < num_tiles; ++i) {
    if (!send[static_cast<size_t>(i)]) continue;
    const int x0 = (i % tiles_x_) * t, y0 = (i / tiles_x_) * t;
    EncodePatch(belief_, x0, y0, std::min(t, w - x0), std::min(t, h - y0), config_.robot_id, ++patch_sequence_,
                Micros(time_s_), &wire_);
    transport_->Publish(channel, wire_);
    ++counters_.patches_sent;
  }
  std::fill(tile_dirty_.begin(), tile_dirty_.end(), 0);
}

std::vector<uint8_t> RobotNode::EncodeStatus(int8_t state) const {
  dexplore_msgs::status_t msg;
  msg.utime = Micros(time_s_);
  msg.robot_id = config_.robot_id;
  msg.state = state;
  msg.method = config_.method;
  msg.ticks = counters_.ticks;
  msg.decisions = counters_.decisions;
  msg.iterations = counters_.iterations;
  const std::map<std::string, double> diagnostics = planner_->Diagnostics();
  const auto it = diagnostics.find("iterations");
  msg.planner_iterations = it != diagnostics.end() ? static_cast<int64_t>(it->second) : -1;
  msg.plan_wall_us_last = counters_.plan_wall_us_last;
  msg.plan_wall_us_mean = counters_.decisions > 0 ? counters_.plan_wall_us_sum / counters_.decisions : 0;
  msg.plan_wall_us_max = counters_.plan_wall_us_max;
  msg.rss_kb = ProcessRssKb();
  msg.known_cells = belief_.known_count();
  msg.known_fraction = static_cast<float>(belief_.known_fraction());
  msg.goal_x = static_cast<float>(goal_.x());
  msg.goal_y = static_cast<float>(goal_.y());
  msg.has_goal = has_goal_ ? 1 : 0;
  msg.plans_sent = counters_.plans_sent;
  msg.plans_relayed = counters_.plans_relayed;
  msg.plans_received = counters_.plans_received;
  msg.plans_accepted = counters_.plans_accepted;
  msg.plans_accepted_relayed = counters_.plans_accepted_relayed;
  msg.patches_sent = counters_.patches_sent;
  msg.patches_merged = counters_.patches_merged;
  msg.cells_from_peers = counters_.cells_from_peers;
  msg.num_neighbors = static_cast<int32_t>(Neighbors().size());
  msg.num_robots = config_.num_robots;
  msg.plan_age_s.assign(static_cast<size_t>(config_.num_robots), -1.0f);
  msg.plan_hops.assign(static_cast<size_t>(config_.num_robots), -1);
  if (store_) {
    for (int j = 0; j < config_.num_robots; ++j) {
      const PeerPlan* p = store_->NewestFrom(j);
      if (p == nullptr || j == config_.robot_id) continue;
      const double age = time_s_ - p->generation_time_s;
      if (store_->mode() == StoreMode::kLatestPerSource && age > store_->fresh_s()) continue;  // expired
      msg.plan_age_s[static_cast<size_t>(j)] = static_cast<float>(age);
      msg.plan_hops[static_cast<size_t>(j)] = p->hop_count;
    }
  }
  msg.num_rejects = kNumRejects;
  msg.rejects.assign(counters_.rejects.begin(), counters_.rejects.end());
  msg.num_inputs = kNumInputs;
  msg.rejects_by_input.assign(counters_.rejects_by_input.begin(), counters_.rejects_by_input.end());
  return Encode(msg);
}

void RobotNode::PublishStatus(int8_t state) {
  if (store_) store_->DropStale(time_s_);
  transport_->Publish(channels_.Status(config_.robot_id), EncodeStatus(state));
}

void RobotNode::Announce() { PublishStatus(dexplore_msgs::status_t::STATE_WAITING); }

void RobotNode::Shutdown() {
  has_goal_ = false;
  path_.clear();
  dexplore_msgs::goal_t stop;
  stop.utime = Micros(time_s_);
  stop.robot_id = config_.robot_id;
  stop.sequence = ++goal_sequence_;
  stop.state = dexplore_msgs::goal_t::STATE_STOP;
  stop.x = position_.x();
  stop.y = position_.y();
  stop.yaw = heading_;
  stop.num_path = 0;
  transport_->Publish(channels_.Goal(config_.robot_id), Encode(stop));
  PublishStatus(dexplore_msgs::status_t::STATE_STOPPED);
  char line[200];
  std::snprintf(line, sizeof line,
                "stopping: %lld ticks, %lld decisions, %lld plans sent, %lld relayed, %lld accepted, %lld rejected",
                (long long)counters_.ticks, (long long)counters_.decisions, (long long)counters_.plans_sent,
                (long long)counters_.plans_relayed, (long long)counters_.plans_accepted,
                (long long)counters_.rejected_total());
  Log(line);
}

int64_t RobotNode::ProcessRssKb() {
  std::ifstream statm("/proc/self/statm");
  long long pages_total = 0, pages_resident = 0;
  if (!(statm >> pages_total >> pages_resident)) return -1;
  const long page = sysconf(_SC_PAGESIZE);
  return page > 0 ? pages_resident * page / 1024 : -1;
}

}  // namespace dexplore
