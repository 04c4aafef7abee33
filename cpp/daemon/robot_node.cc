#include "dexplore/daemon/robot_node.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <dexplore_msgs/goal_result_t.hpp>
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

#include "dexplore/gossip/plan_codec.h"
#include "dexplore/planners/decision_csv.h"
#include "dexplore/planners/planner_factory.h"

namespace dexplore {

namespace {
constexpr double kNever = -1e300;
constexpr int kMaxBeams = 100000;

int64_t Micros(double s) { return static_cast<int64_t>(std::llround(s * 1e6)); }

int64_t WallMicros(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration_cast<std::chrono::microseconds>(b - a).count();
}

// test.throw_at_decision (test-only): the planner, except that its n-th
// Decide() throws, as a planner bug would, so tests can hold the daemon's
// containment and the bridge's watchdog against a real process.
class ThrowingPlanner final : public Planner {
 public:
  ThrowingPlanner(std::unique_ptr<Planner> inner, int throw_at) : inner_(std::move(inner)), throw_at_(throw_at) {}
  std::string name() const override { return inner_->name(); }
  void Think(const PlannerContext& ctx, int iterations) override { inner_->Think(ctx, iterations); }
  double think_period_s() const override { return inner_->think_period_s(); }
  Decision Decide(const PlannerContext& ctx) override {
    if (++calls_ == throw_at_)
      throw std::runtime_error("test.throw_at_decision: planner exception injected at decision " +
                               std::to_string(throw_at_));
    return inner_->Decide(ctx);
  }
  std::vector<Eigen::Vector2d> CurrentPlan() const override { return inner_->CurrentPlan(); }
  void OnGoalUnreachable(const Eigen::Vector2d& goal) override { inner_->OnGoalUnreachable(goal); }
  bool GoalExhausted(const PlannerContext& ctx) override { return inner_->GoalExhausted(ctx); }
  double replan_period_s() const override { return inner_->replan_period_s(); }
  const std::vector<DecisionRecord>& DecisionLog() const override { return inner_->DecisionLog(); }
  const std::vector<RolloutRecord>& RolloutLog() const override { return inner_->RolloutLog(); }
  std::map<std::string, double> Diagnostics() const override { return inner_->Diagnostics(); }

 private:
  std::unique_ptr<Planner> inner_;
  int throw_at_;
  int calls_ = 0;
};

std::unique_ptr<Planner> MakeDaemonPlanner(const DaemonConfig& c) {
  std::unique_ptr<Planner> planner = MakePlanner(c.method, c.method_params, c.robot, c.robot_id);
  if (c.test_throw_at_decision > 0) planner = std::make_unique<ThrowingPlanner>(std::move(planner), c.test_throw_at_decision);
  return planner;
}

template <typename Msg>
std::vector<uint8_t> Encode(const Msg& msg) {
  std::vector<uint8_t> out(static_cast<size_t>(msg.getEncodedSize()));
  msg.encode(out.data(), 0, static_cast<int>(out.size()));
  return out;
}
}  // namespace

static_assert(kNumInputs == dexplore_msgs::status_t::INPUT_COUNT, "Input must mirror status_t INPUT_");
static_assert(static_cast<int>(Input::kGoalResult) == dexplore_msgs::status_t::INPUT_GOAL_RESULT, "");

int64_t NodeCounters::rejected_total() const {
  int64_t sum = 0;
  for (int64_t r : rejects) sum += r;
  return sum;
}

RobotNode::RobotNode(const DaemonConfig& config, Transport* transport)
    : config_((config.Validate(), config)), transport_(transport), reported_belief_(config.map) {
  if (transport_ == nullptr) throw std::invalid_argument("RobotNode: transport must not be null");
  channels_.prefix = config_.channel_prefix;
  log_ = [](const std::string& line) { std::cerr << line << std::endl; };
  agent_ = std::make_unique<RobotAgent>(
      config_.robot_id, config_.num_robots, config_.method, config_.method_params, config_.robot, config_.agent,
      config_.map, MakeDaemonPlanner(config_), config_.seed);
  if (Authenticator* auth = agent_->authenticator()) {
    // Sequences continue from the wall clock, so a restarted daemon's messages are still new to its peers.
    const auto now = std::chrono::system_clock::now().time_since_epoch();
    auth->set_next_sequence(std::chrono::duration_cast<std::chrono::microseconds>(now).count());
  }
  if (!config_.decisions_csv.empty()) {
    decisions_out_.open(config_.decisions_csv, std::ios::out | std::ios::trunc);
    if (!decisions_out_)
      throw std::invalid_argument("decisions_csv: cannot write " + config_.decisions_csv +
                                  " (does its directory exist and is it writable?)");
    decisions_out_ << DecisionCsvHeader() << '\n' << std::flush;
  }
}

void RobotNode::WriteNewDecisions() {
  const std::vector<DecisionRecord>& log = agent_->planner().DecisionLog();
  if (!decisions_out_.is_open() || decisions_written_ >= log.size()) return;
  for (; decisions_written_ < log.size(); ++decisions_written_)
    decisions_out_ << DecisionCsvRow(config_.robot_id, log[decisions_written_]) << '\n';
  decisions_out_.flush();
}

RobotNode::~RobotNode() = default;

std::vector<std::string> RobotNode::Subscriptions() const {
  const int me = config_.robot_id;
  std::vector<std::string> subs = {channels_.Pose(me)};
  subs.push_back(config_.input == "scan" ? channels_.Scan(me) : channels_.LocalMap(me));
  subs.push_back(channels_.GoalResult(me));
  const std::string kinds = agent_->gossip() ? "(PLAN|MAP|BEACON)" : "(MAP|BEACON)";
  if (config_.radio == "world")
    subs.push_back(channels_.prefix + std::to_string(me) + "_RX[0-9]+_" + kinds);
  else
    subs.push_back(channels_.prefix + "[0-9]+_TX_" + kinds);
  return subs;
}

void RobotNode::Log(const std::string& line) const {
  if (!log_) return;
  char head[96];
  std::snprintf(head, sizeof head, "dexplored[r%d t=%.2f] ", config_.robot_id, agent_->time_s());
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

void RobotNode::OnMessage(const std::string& channel, const uint8_t* data, size_t size) noexcept {
  try {
    Dispatch(channel, data, size);
    return;
  } catch (const std::exception& e) {
    ReportError(channel.substr(0, 63), e.what());
  } catch (...) {
    ReportError(channel.substr(0, 63), "unknown exception");
  }
  // The failed tick is still answered (a world waits for it; the count shows the failure).
  try {
    if (started())
      PublishStatus(agent_->counters().decisions > 0 ? dexplore_msgs::status_t::STATE_EXPLORING
                                                     : dexplore_msgs::status_t::STATE_WAITING);
  } catch (...) {
    ++counters_.errors;
  }
}

void RobotNode::ReportError(const std::string& where, const char* what) noexcept {
  const int64_t n = ++counters_.errors;
  if (n > 5 && n % 1000 != 0) return;  // a planner failing every tick cannot fill the log
  try {
    Log("error handling " + where + ": " + (what != nullptr ? std::string(what).substr(0, 200) : "?") + " (" +
        std::to_string(n) + " so far; running on)");
  } catch (...) {
  }
}

void RobotNode::Heartbeat() {
  transport_->Publish(channels_.Status(config_.robot_id),
                      EncodeStatus(started() && agent_->counters().decisions > 0
                                       ? dexplore_msgs::status_t::STATE_EXPLORING
                                       : dexplore_msgs::status_t::STATE_WAITING));
}

void RobotNode::Dispatch(const std::string& channel, const uint8_t* data, size_t size) {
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
  } else if (channel == channels_.GoalResult(me)) {
    input = Input::kGoalResult;
  } else if ((config_.radio == "world" && channels_.ParseRx(channel, &receiver, &transmitter, &kind) &&
              receiver == me) ||
             (config_.radio == "direct" && channels_.ParseTx(channel, &transmitter, &kind))) {
    if (config_.radio == "direct" && transmitter == me) {
      ++counters_.ignored;  // our own multicast echo
      return;
    }
    input = kind == RadioKind::kPlan ? Input::kPlan : kind == RadioKind::kMap ? Input::kMap : Input::kBeacon;
    if (kind == RadioKind::kPlan && !agent_->gossip()) {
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
    case Input::kGoalResult: HandleGoalResult(data, size); break;
    default: {
      const Reject r = agent_->ReceiveRadio(transmitter, kind, data, size);
      if (r != Reject::kNone)
        Rejected(input, r, config_.radio == "world" ? channels_.Rx(me, transmitter, kind) : channels_.Tx(transmitter, kind));
      break;
    }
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
  if (r == Reject::kNone && started() && scan_.utime == last_utime_) {
    // A repeat of the last scan (a simulator re-sending a tick it saw no status for): acknowledge only.
    ++counters_.duplicates;
    PublishStatus(agent_->counters().decisions > 0 ? dexplore_msgs::status_t::STATE_EXPLORING
                                                   : dexplore_msgs::status_t::STATE_WAITING);
    return;
  }
  if (r == Reject::kNone) r = CheckOwnTime(scan_.utime, last_utime_, &scan_jump_);
  if (r != Reject::kNone) {
    Rejected(Input::kScan, r, channels_.Scan(config_.robot_id));
    return;
  }
  agent_->InsertScan(scan_.scan);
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
  agent_->MergeLocalMap(patch_);
}

void RobotNode::HandleGoalResult(const uint8_t* data, size_t size) {
  GoalResultInput result;
  Reject r = DecodeGoalResult(data, size, config_.map, &result);
  if (r == Reject::kNone && result.robot_id != config_.robot_id) r = Reject::kBadId;
  if (r == Reject::kNone) {
    // Only an answer to a recent goal, as published, is believed: otherwise a
    // stale or forged report could blacklist any point of the map (and push
    // real ones out of the planner's bounded blacklist). A sequence not
    // published yet answers nothing; an idle goal has no point to reach; a
    // result about another point than its goal's contradicts itself.
    const SentGoal* sent = FindSentGoal(result.sequence);
    if (sent == nullptr)
      r = result.sequence > goal_sequence_sent_ ? Reject::kFromFuture : Reject::kStale;
    else if (!sent->active || (result.goal - sent->point).norm() > config_.agent.goal_tolerance_m)
      r = Reject::kMalformed;
  }
  if (r != Reject::kNone) {
    Rejected(Input::kGoalResult, r, channels_.GoalResult(config_.robot_id));
    return;
  }
  ++counters_.goal_results;
  // Reached: the agent sees arrival in the poses. Canceled (e.g. preempted by
  // the next goal): says nothing about the goal itself.
  if (result.outcome != GoalOutcome::kUnreachable) return;
  ++counters_.goals_unreachable;
  const bool dropped = agent_->ReportGoalUnreachable(result.goal);
  // Logged whenever it drops the goal (at most once per goal published); other
  // reports rate limited like rejects, so a looping bridge cannot fill the log.
  if (!dropped) {
    const int64_t n = ++unreachable_not_current_;
    if (n > 5 && n % 1000 != 0) return;
  }
  char line[160];
  std::snprintf(line, sizeof line, "navigation reported goal %lld at (%.2f, %.2f) unreachable (code %d: ",
                (long long)result.sequence, result.goal.x(), result.goal.y(), (int)result.error_code);
  Log(line + result.reason + (dropped ? "): blacklisted, deciding again" : "): blacklisted; not the current goal"));
}

const RobotNode::SentGoal* RobotNode::FindSentGoal(int64_t sequence) const {
  const int64_t held = std::min(sent_goal_count_, kGoalsRemembered);
  for (int64_t k = 0; k < held; ++k)
    if (sent_goals_[static_cast<size_t>(k)].sequence == sequence) return &sent_goals_[static_cast<size_t>(k)];
  return nullptr;
}

void RobotNode::Tick(int64_t utime) {
  last_utime_ = utime;
  const int64_t decisions = agent_->counters().decisions;
  const auto t0 = std::chrono::steady_clock::now();
  agent_->Tick(utime, position_, heading_);
  WriteNewDecisions();
  if (agent_->counters().decisions != decisions) {  // wall time of ticks with a decision
    const int64_t wall = WallMicros(t0, std::chrono::steady_clock::now());
    counters_.plan_wall_us_last = wall;
    counters_.plan_wall_us_max = std::max(counters_.plan_wall_us_max, wall);
    counters_.plan_wall_us_sum += wall;
    if (config_.verbose >= 1) {
      const AgentGoal& g = agent_->goal();
      char line[160];
      std::snprintf(line, sizeof line, "decision %lld at (%.2f, %.2f): %s (%.2f, %.2f), %lld us",
                    (long long)agent_->counters().decisions, position_.x(), position_.y(),
                    g.active ? "goal" : "no goal", g.goal.x(), g.goal.y(), (long long)wall);
      Log(line);
    }
  }
  // Broadcasts first, then the goal, the belief (lockstep) and the status:
  // a world that has the status has everything the tick produced.
  for (const RadioMessage& m : agent_->TakeOutbox()) transport_->Publish(channels_.Tx(config_.robot_id, m.kind), m.bytes);
  const double now = agent_->time_s();
  if (agent_->goal().sequence != goal_sequence_sent_ || now + 1e-9 >= next_goal_repeat_s_) PublishGoal();
  if (config_.lockstep) PublishBelief();
  if (config_.status_period_s <= 0.0 || now + 1e-9 >= next_status_s_) {
    next_status_s_ = now + config_.status_period_s;
    PublishStatus(agent_->counters().decisions > 0 ? dexplore_msgs::status_t::STATE_EXPLORING
                                                   : dexplore_msgs::status_t::STATE_WAITING);
  }
}

void RobotNode::PublishGoal() {
  const AgentGoal& g = agent_->goal();
  goal_sequence_sent_ = g.sequence;
  dexplore_msgs::goal_t msg;
  msg.utime = Micros(agent_->time_s());
  msg.robot_id = config_.robot_id;
  msg.sequence = g.sequence;
  msg.state = g.active ? dexplore_msgs::goal_t::STATE_ACTIVE : dexplore_msgs::goal_t::STATE_IDLE;
  msg.x = g.active ? g.goal.x() : position_.x();
  msg.y = g.active ? g.goal.y() : position_.y();
  const Eigen::Vector2d d = g.goal - position_;
  msg.yaw = g.active && d.norm() > 1e-6 ? std::atan2(d.y(), d.x()) : heading_;
  // A repeat carries the rest of the path, so a controller that restarts on
  // every goal_t does not drive back to its start.
  const size_t begin = std::min(agent_->path_next(), g.path.size());
  msg.num_path = g.active ? static_cast<int32_t>(g.path.size() - begin) : 0;
  msg.path_x.resize(static_cast<size_t>(msg.num_path));
  msg.path_y.resize(static_cast<size_t>(msg.num_path));
  for (size_t k = 0; k < static_cast<size_t>(msg.num_path); ++k) {
    msg.path_x[k] = static_cast<float>(g.path[begin + k].x());
    msg.path_y[k] = static_cast<float>(g.path[begin + k].y());
  }
  // Remembered as published, for the goal results that will name it. A repeat
  // (same sequence, same goal) keeps its slot, so repeats push nothing out.
  const auto slot = [&](int64_t n) -> SentGoal& { return sent_goals_[static_cast<size_t>(n % kGoalsRemembered)]; };
  if (sent_goal_count_ == 0 || slot(sent_goal_count_ - 1).sequence != g.sequence) ++sent_goal_count_;
  SentGoal& sent = slot(sent_goal_count_ - 1);
  sent.sequence = g.sequence;
  sent.active = g.active;
  sent.point = {msg.x, msg.y};
  transport_->Publish(channels_.Goal(config_.robot_id), Encode(msg));
  ++counters_.goals_sent;
  next_goal_repeat_s_ = agent_->time_s() + config_.goal_repeat_s;
}

void RobotNode::PublishBelief() {
  // Every tile that differs from what the world was last sent (cells only
  // ever become known, or free -> occupied, so the world merges them).
  const OccupancyGrid& b = agent_->belief();
  const int t = config_.agent.tile_cells, w = config_.map.width, h = config_.map.height;
  for (int y0 = 0; y0 < h; y0 += t) {
    for (int x0 = 0; x0 < w; x0 += t) {
      bool differs = false;
      for (int y = y0; y < std::min(y0 + t, h) && !differs; ++y)
        for (int x = x0; x < std::min(x0 + t, w) && !differs; ++x) {
          const int i = config_.map.Index(x, y);
          differs = b.at(i) != reported_belief_.at(i);
        }
      if (!differs) continue;
      for (int y = y0; y < std::min(y0 + t, h); ++y)
        for (int x = x0; x < std::min(x0 + t, w); ++x) {
          const int i = config_.map.Index(x, y);
          reported_belief_.Set(i, b.at(i));
        }
      EncodePatch(b, x0, y0, std::min(t, w - x0), std::min(t, h - y0), config_.robot_id,
                  ++counters_.belief_patches_sent, Micros(agent_->time_s()), &wire_);
      transport_->Publish(channels_.Belief(config_.robot_id), wire_);
    }
  }
}

std::vector<uint8_t> RobotNode::EncodeStatus(int8_t state) const {
  const AgentCounters& c = agent_->counters();
  const GossipCounters none;
  const GossipCounters& g = agent_->gossip_counters() ? *agent_->gossip_counters() : none;
  const AgentGoal& goal = agent_->goal();
  dexplore_msgs::status_t msg;
  msg.utime = Micros(agent_->time_s());
  msg.robot_id = config_.robot_id;
  msg.state = state;
  msg.method = config_.method;
  msg.ticks = c.ticks;
  msg.decisions = c.decisions;
  msg.iterations = c.iterations;
  const std::map<std::string, double> diagnostics = agent_->planner().Diagnostics();
  const auto it = diagnostics.find("iterations");
  msg.planner_iterations = it != diagnostics.end() ? static_cast<int64_t>(it->second) : -1;
  msg.plan_wall_us_last = counters_.plan_wall_us_last;
  msg.plan_wall_us_mean = c.decisions > 0 ? counters_.plan_wall_us_sum / c.decisions : 0;
  msg.plan_wall_us_max = counters_.plan_wall_us_max;
  msg.rss_kb = ProcessRssKb();
  msg.known_cells = agent_->belief().known_count();
  msg.known_fraction = static_cast<float>(agent_->belief().known_fraction());
  msg.goal_x = static_cast<float>(goal.goal.x());
  msg.goal_y = static_cast<float>(goal.goal.y());
  msg.has_goal = goal.active ? 1 : 0;
  msg.plans_sent = g.own_sent;
  msg.plans_relayed = g.relayed_sent;
  msg.plans_received = g.received;
  msg.plans_accepted = g.accepted_new;
  msg.plans_accepted_relayed = g.accepted_relayed;
  msg.patches_sent = c.patches_sent;
  msg.patches_merged = c.patches_merged;
  msg.cells_from_peers = c.cells_from_peers;
  msg.num_neighbors = static_cast<int32_t>(agent_->Neighbors().size());
  msg.num_robots = config_.num_robots;
  msg.plan_age_s.assign(static_cast<size_t>(config_.num_robots), -1.0f);
  msg.plan_hops.assign(static_cast<size_t>(config_.num_robots), -1);
  if (const PlanStore* store = this->store()) {
    for (int j = 0; j < config_.num_robots; ++j) {
      const PeerPlan* p = store->NewestFrom(j);
      if (p == nullptr || j == config_.robot_id) continue;
      const double age = agent_->time_s() - p->generation_time_s;
      if (store->mode() == StoreMode::kLatestPerSource && age > store->fresh_s()) continue;  // expired
      msg.plan_age_s[static_cast<size_t>(j)] = static_cast<float>(age);
      msg.plan_hops[static_cast<size_t>(j)] = p->hop_count;
    }
  }
  msg.num_rejects = kNumRejects;
  msg.rejects.assign(counters_.rejects.begin(), counters_.rejects.end());
  msg.num_inputs = kNumInputs;
  msg.rejects_by_input.assign(counters_.rejects_by_input.begin(), counters_.rejects_by_input.end());
  msg.goal_sequence = goal.sequence;
  msg.goals_unreachable = counters_.goals_unreachable;
  msg.beacons_sent = c.beacons_sent;
  msg.radio_received = c.radio_received;
  msg.plans_rejected = g.rejects.total();
  msg.belief_patches_sent = counters_.belief_patches_sent;
  msg.kernel_drops = transport_->KernelDrops();
  msg.errors = counters_.errors;
  const Authenticator* auth = agent_->authenticator();
  msg.authenticate = auth != nullptr ? 1 : 0;
  msg.key_id = auth != nullptr ? auth->keys().current().id : -1;
  msg.num_diagnostics = static_cast<int32_t>(diagnostics.size());
  for (const auto& [name, value] : diagnostics) {
    msg.diagnostic_names.push_back(name);
    msg.diagnostic_values.push_back(value);
  }
  return Encode(msg);
}

void RobotNode::PublishStatus(int8_t state) {
  if (PlanStore* store = agent_->gossip() ? &agent_->gossip()->store() : nullptr) store->DropStale(agent_->time_s());
  transport_->Publish(channels_.Status(config_.robot_id), EncodeStatus(state));
}

void RobotNode::Announce() { PublishStatus(dexplore_msgs::status_t::STATE_WAITING); }

void RobotNode::Shutdown() {
  dexplore_msgs::goal_t stop;
  stop.utime = Micros(agent_->time_s());
  stop.robot_id = config_.robot_id;
  stop.sequence = agent_->goal().sequence + 1;
  stop.state = dexplore_msgs::goal_t::STATE_STOP;
  stop.x = position_.x();
  stop.y = position_.y();
  stop.yaw = heading_;
  stop.num_path = 0;
  transport_->Publish(channels_.Goal(config_.robot_id), Encode(stop));
  PublishStatus(dexplore_msgs::status_t::STATE_STOPPED);
  const GossipCounters none;
  const GossipCounters& g = agent_->gossip_counters() ? *agent_->gossip_counters() : none;
  char line[200];
  std::snprintf(line, sizeof line,
                "stopping: %lld ticks, %lld decisions, %lld plans sent, %lld relayed, %lld accepted, %lld rejected",
                (long long)agent_->counters().ticks, (long long)agent_->counters().decisions, (long long)g.own_sent,
                (long long)g.relayed_sent, (long long)g.accepted_new, (long long)counters_.rejected_total());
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
