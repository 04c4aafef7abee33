#include "dexplore/world/episode.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>

#include "dexplore/common/method_traits.h"
#include "dexplore/gossip/auth.h"
#include "dexplore/planners/planner_factory.h"
#include "dexplore/world/motion.h"

namespace dexplore {

namespace {
void Require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}
// The radio's loss draws: one stream per receiver, derived from the episode seed.
constexpr uint64_t kRadioLossStream = 0x524144494F4C4F53ULL;
// A realistic robot's odometry and lidar draws: one stream each per robot.
constexpr uint64_t kOdometryStream = 0x4F444F4D45545259ULL;
constexpr uint64_t kLidarNoiseStream = 0x4C494441524E5345ULL;
std::string Num(double v) {  // shortest readable form, e.g. "450" or "0.25", not "450.000000"
  std::ostringstream out;
  out << v;
  return out.str();
}
}  // namespace

void EpisodeParams::Validate() const {
  ValidateFields(*this, "episode");
  agent.Validate();
  ValidateFields(radio, "radio");
  robot.Validate();
  ValidateFields(base, "base");
  ValidateFields(localization, "localization");
  if (robot.lidar.motion_distortion && robot.lidar.rate_hz <= 0.0)
    throw std::invalid_argument("lidar.motion_distortion needs lidar.rate_hz > 0 (a scan takes 1 / rate_hz)");
}

Episode::Episode(OccupancyGrid truth, std::vector<Eigen::Vector2d> starts, const EpisodeParams& params,
                 const std::string& method, const MethodParams& method_params, uint64_t seed,
                 std::vector<std::shared_ptr<AgentPort>> ports)
    : truth_(std::move(truth)),
      params_(params),
      method_(method),
      lidar_((params.Validate(), params.robot.lidar), truth_.geometry()),
      coverage_(
          [&] {
            Require(!starts.empty(), "an episode needs at least one robot");
            Require(starts.size() <= static_cast<size_t>(CoverageTracker::kMaxRobots),
                    "at most " + std::to_string(CoverageTracker::kMaxRobots) + " robots are supported, got " + std::to_string(starts.size()));
            std::vector<int> cells;
            for (size_t i = 0; i < starts.size(); ++i) {
              const Eigen::Vector2i c = truth_.geometry().WorldToCell(starts[i]);
              Require(truth_.geometry().InBounds(c.x(), c.y()),
                      "start of robot " + std::to_string(i) + " lies outside the map");
              const int index = truth_.geometry().Index(c.x(), c.y());
              Require(truth_.at(index) == Cell::kFree,
                      "start of robot " + std::to_string(i) + " is not on a free cell");
              cells.push_back(index);
            }
            return ExplorableSet(truth_, cells);
          }(),
          static_cast<int>(starts.size())) {
  const int n = static_cast<int>(starts.size());
  const MethodTraits& traits = TraitsOf(method_);
  radio_ = MakeRadio(params_.radio, traits.global_plans, traits.global_maps);
  const GridGeometry& tg = truth_.geometry();
  belief_geometry_ = BeliefGeometry(tg, PlanningResolution(params_, tg.resolution));
  // Coverage is exact on truth cells; a robot knows a truth cell when it knows
  // the belief cell containing that cell's centre.
  knowledge_weights_.assign(static_cast<size_t>(belief_geometry_.size()), 0);
  mapped_.assign(static_cast<size_t>(belief_geometry_.size()) * static_cast<size_t>(coverage_.words_per_cell()), 0);
  const std::vector<uint8_t>& explorable = coverage_.explorable();
  for (int i = 0; i < tg.size(); ++i) {
    if (!explorable[static_cast<size_t>(i)]) continue;
    const Eigen::Vector2i c = belief_geometry_.WorldToCell(tg.CellCenter(i));
    ++knowledge_weights_[static_cast<size_t>(belief_geometry_.Index(c.x(), c.y()))];
  }
  if (!knowledge_weights_.empty() && *std::max_element(knowledge_weights_.begin(), knowledge_weights_.end()) <= 255u)
    knowledge_weight_bytes_.assign(knowledge_weights_.begin(), knowledge_weights_.end());
  // Belief cells the truth does not reach (its extent rounded up to whole
  // planning cells) are walls: nobody may plan or drive into them.
  initial_belief_ = OccupancyGrid(belief_geometry_);
  const Eigen::Vector2d hi = tg.origin + tg.resolution * Eigen::Vector2d(tg.width, tg.height);
  for (int i = 0; i < belief_geometry_.size(); ++i) {
    const Eigen::Vector2d c = belief_geometry_.CellCenter(i);
    if (c.x() > hi.x() || c.y() > hi.y()) initial_belief_.Set(i, Cell::kOccupied);
  }
  if (ports.empty()) {
    MakePlanner(method_, method_params, params_.robot, 0);  // fail fast on unknown methods / bad parameters
    for (int i = 0; i < n; ++i)
      ports.push_back(std::make_shared<LocalAgentPort>(std::make_unique<RobotAgent>(
          i, n, method_, method_params, params_.robot, params_.agent, belief_geometry_,
          MakePlanner(method_, method_params, params_.robot, i), seed, &initial_belief_)));
  }
  Require(static_cast<int>(ports.size()) == n, "expected one agent port per robot (" + std::to_string(n) +
                                                   "), got " + std::to_string(ports.size()));
  for (const auto& p : ports) Require(p != nullptr, "an agent port is null");
  ports_ = std::move(ports);
  for (const auto& p : ports_)
    if (p->local() == nullptr) parallel_ok_ = all_local_ = false;  // agents elsewhere keep their own order (lockstep)
  inputs_.assign(static_cast<size_t>(n), CacheAligned<TickInput>{});
  stopped_.assign(static_cast<size_t>(n), 0);
  receivers_.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    receivers_[static_cast<size_t>(i)].loss_rng = Rng::Derive(seed ^ kRadioLossStream, static_cast<uint64_t>(i));
    receivers_[static_cast<size_t>(i)].links.resize(static_cast<size_t>(n));
  }
  knowledge_series_.assign(static_cast<size_t>(n), {});
  realistic_ = params_.realistic();
  noise_.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    BodyNoise& b = noise_[static_cast<size_t>(i)];
    b.odometry = Rng::Derive(seed ^ kOdometryStream, static_cast<uint64_t>(i));
    b.lidar = Rng::Derive(seed ^ kLidarNoiseStream, static_cast<uint64_t>(i));
    b.next_correction_s = params_.localization.correction_period_s;
  }
  // The truth each belief cell is judged by (map_error).
  truth_at_belief_.assign(static_cast<size_t>(belief_geometry_.size()), 0);
  for (int t = 0; t < tg.size(); ++t) {
    if (!truth_.IsOccupied(t)) continue;
    const Eigen::Vector2i b = belief_geometry_.WorldToCell(tg.CellCenter(t));
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (belief_geometry_.InBounds(b.x() + dx, b.y() + dy))
          truth_at_belief_[static_cast<size_t>(belief_geometry_.Index(b.x() + dx, b.y() + dy))] |= 2;
  }
  for (int b = 0; b < belief_geometry_.size(); ++b) {
    const Eigen::Vector2i t = tg.WorldToCell(belief_geometry_.CellCenter(b));
    if (tg.InBounds(t.x(), t.y()) && truth_.IsOccupied(tg.Index(t.x(), t.y()))) truth_at_belief_[static_cast<size_t>(b)] |= 1;
  }
  for (int i = 0; i < n; ++i) {
    RobotState r;
    r.id = i;
    r.position = r.start = starts[static_cast<size_t>(i)];
    r.motion.truth.position = r.motion.estimate.position = r.position;
    r.trajectory.push_back(r.position);
    if (realistic_) r.estimated_trajectory.push_back(r.position);
    bodies_.push_back(std::move(r));
  }
  next_trajectory_s_ = params_.trajectory_period_s;
  SenseAll();
  prev_coverage_ = coverage_.coverage();
  Sample();
}

Episode::~Episode() = default;

size_t Episode::CheckedRobot(int id) const {
  const size_t n = bodies_.size();
  if (id < 0 || static_cast<size_t>(id) >= n)
    throw std::out_of_range("no robot " + std::to_string(id) + ": the team is robots 0-" + std::to_string(n - 1));
  return static_cast<size_t>(id);
}

RobotAgent& Episode::agent(int id) const {
  RobotAgent* a = Port(id).local();
  if (a == nullptr) throw std::logic_error("robot " + std::to_string(id) + " runs in another process");
  return *a;
}

void Episode::SetRelayPolicy(std::shared_ptr<RelayPolicy> relay) {
  if (!TraitsOf(method_).shares_plans)
    throw std::invalid_argument("method " + method_ + " exchanges no plans: it has no relay policy");
  for (int i = 0; i < num_robots(); ++i)
    if (GossipEndpoint* g = agent(i).gossip()) g->SetRelayPolicy(relay);
  if (relay && !relay->stateless()) parallel_ok_ = false;  // one instance with state serves every robot
}

void Episode::SetRadio(std::shared_ptr<const Radio> radio) {
  Require(radio != nullptr, "the radio is null");
  radio_ = std::move(radio);
  for (ReceiverLog& rx : receivers_) rx.links.assign(rx.links.size(), LinkState{});  // the old radio's memory
}

void Episode::StopAgent(int id) {
  const size_t i = CheckedRobot(id);
  if (stopped_[i]) return;
  stopped_[i] = 1;
  ++stopped_count_;
  RobotState& r = bodies_[i];
  r.goal.active = false;
  r.goal.path.clear();
  inputs_[i].value.inbox.clear();
  receivers_[i].pending.clear();
}

RadioCounters Episode::radio_counters() const {
  RadioCounters c = sent_;
  for (const ReceiverLog& rx : receivers_) {
    c.lost += rx.lost;
    c.delivered += rx.delivered;
  }
  return c;
}

void Episode::ForEachRobot(const std::function<void(int)>& fn, bool calls_agents) {
  const int n = num_robots();
  const int threads = calls_agents && !parallel_ok_ ? 1 : std::min(EpisodeThreads(), n);
  if (threads > 1) {
    if (!pool_ || pool_->threads() != threads) pool_ = std::make_unique<TickPool>(threads);
    pool_->Run(n, fn);
  } else {
    for (int i = 0; i < n; ++i) fn(i);
  }
}

void Episode::OrderTicks() {
  // The pool gives thread k the k-th of equal blocks of indices, which it runs from the front
  // while the other threads take from its back once their own are done. A decision costs as
  // much as dozens of ticks that only follow a path: one begun last keeps the step waiting
  // while the other threads idle. So within each block the ticks expected to cost most go
  // first (a robot stays in its block, so mostly on its thread). The order changes no result:
  // each agent ticks on its own input alone.
  const int n = num_robots();
  tick_order_.resize(static_cast<size_t>(n));
  std::iota(tick_order_.begin(), tick_order_.end(), 0);
  const int threads = parallel_ok_ ? std::min(EpisodeThreads(), n) : 1;
  if (threads <= 1) return;
  tick_work_.assign(static_cast<size_t>(n), 0);
  for (int i = 0; i < n; ++i) {
    RobotAgent* agent = stopped_[static_cast<size_t>(i)] ? nullptr : Port(i).local();
    const TickInput& in = inputs_[static_cast<size_t>(i)].value;
    if (agent != nullptr) tick_work_[static_cast<size_t>(i)] = agent->ExpectedTickWork(in.utime, in.position);
  }
  for (int k = 0; k < threads; ++k) {
    const auto begin = tick_order_.begin() + static_cast<std::ptrdiff_t>(static_cast<int64_t>(n) * k / threads);
    const auto end = tick_order_.begin() + static_cast<std::ptrdiff_t>(static_cast<int64_t>(n) * (k + 1) / threads);
    std::stable_sort(begin, end, [&](int a, int b) {
      return tick_work_[static_cast<size_t>(a)] > tick_work_[static_cast<size_t>(b)];
    });
  }
}

void Episode::SenseAll() {
  // Each robot scans the truth from its cell centre; coverage counts the
  // cells its beams observed, and its agent gets the ranges (a real scan).
  // The truth is static, so a robot still in its last cell gets the same
  // scan: its ranges stay, and its coverage marks are already counted (a
  // robot marks a cell once). Scans run in parallel; coverage is counted
  // after, in robot order.
  const GridGeometry& tg = truth_.geometry();
  const size_t n = bodies_.size();
  scan_cell_.resize(n, -1);
  observed_.resize(n);
  newly_mapped_.resize(n);
  rescanned_.assign(n, 0);
  const size_t words = static_cast<size_t>(coverage_.words_per_cell());
  const bool same_grid = belief_geometry_ == tg;
  const int64_t utime = static_cast<int64_t>(std::llround(time_s_ * 1e6));
  ForEachRobot(
      [&](int i) {
        const RobotState& r = bodies_[static_cast<size_t>(i)];
        TickInput& in = inputs_[static_cast<size_t>(i)].value;
        in.utime = utime;
        const Pose2 pose = EstimatedPose(i);
        in.position = pose.position;
        in.heading_rad = pose.heading_rad;
        const Eigen::Vector2i c = tg.WorldToCell(r.position);
        int32_t& scanned = scan_cell_[static_cast<size_t>(i)];
        if (!tg.InBounds(c.x(), c.y())) {  // outside the truth the lidar sees nothing
          in.ranges.clear();
          scanned = -1;
          return;
        }
        const int32_t cell = tg.Index(c.x(), c.y());
        if (realistic_) {  // a real lidar scans at its rate, and every scan is new (noise)
          BodyNoise& noise = noise_[static_cast<size_t>(i)];
          const double rate = params_.robot.lidar.rate_hz;
          if (rate > 0.0 && time_s_ + 1e-9 < noise.next_scan_s) {
            in.ranges.clear();
            return;
          }
          if (rate > 0.0) noise.next_scan_s = std::max(noise.next_scan_s + 1.0 / rate, time_s_ + 0.5 / rate);
        } else if (cell == scanned) {
          return;
        }
        scanned = cell;
        std::vector<int32_t>& observed = observed_[static_cast<size_t>(i)].value;
        observed.clear();
        lidar_.Observe(truth_, r.position, &observed, &in.ranges);
        // Only cells this robot has not observed yet need the (serial, ordered) marking
        // below; masks are only read while the scans run. Most cells of a scan are marked
        // already: the masks, word and bit are locals (remove_if's stores into the list made
        // the compiler reload the tracker's word count for every cell), one word per cell
        // up to 64 robots.
        const uint64_t* masks = coverage_.masks().data();
        const size_t word = static_cast<size_t>(i) >> 6;
        const uint64_t bit = uint64_t{1} << (i & 63);
        size_t kept = 0;
        if (words == 1) {
          for (const int32_t c : observed)
            if ((masks[static_cast<size_t>(c)] & bit) == 0) observed[kept++] = c;
        } else {
          for (const int32_t c : observed)
            if ((masks[static_cast<size_t>(c) * words + word] & bit) == 0) observed[kept++] = c;
        }
        observed.resize(kept);
        // The belief cells of those truth cells (the seed's overlap; see below).
        std::vector<int32_t>& mapped = newly_mapped_[static_cast<size_t>(i)].value;
        mapped.clear();
        for (const int32_t c : observed) {
          int32_t b = c;
          if (!same_grid) {
            const Eigen::Vector2i bc = belief_geometry_.WorldToCell(tg.CellCenter(c));
            b = belief_geometry_.Index(bc.x(), bc.y());
          }
          mapped.push_back(b);
        }
        in.scan_origin = tg.CellCenter(c.x(), c.y());
        in.angle_increment = 2.0 * M_PI / params_.robot.lidar.beams;
        in.range_max = static_cast<float>(params_.robot.lidar.range_m);  // scan_t carries it as float
        if (realistic_) SenseRealistic(i, &in);
        rescanned_[static_cast<size_t>(i)] = 1;
      },
      false);
  // A robot maps the belief cells its scan observes while its belief does not know them
  // yet (it inserts the scan at its next tick). Read here, serially: a belief held in
  // another process may only be read from this thread (lockstep ports call into Python).
  for (size_t i = 0; i < n; ++i)
    if (rescanned_[i]) {
      for (int32_t cell : observed_[i].value) coverage_.Mark(cell, static_cast<int>(i));
      const OccupancyGrid& own = belief(static_cast<int>(i));
      const uint64_t bit = uint64_t{1} << (i & 63);
      for (int32_t cell : newly_mapped_[i].value)
        if (!own.IsKnown(cell)) mapped_[static_cast<size_t>(cell) * words + (i >> 6)] |= bit;
    }
}

double Episode::KnowledgeOf(int robot) const {
  const int64_t total = coverage_.explorable_count();
  if (total <= 0) return 0.0;
  // Sampled for every robot at every sample: a whole-grid sum, masked rather than branched (a
  // branch on each cell's knownness mispredicts along every frontier and does not vectorise).
  const uint8_t* cells = belief(robot).cells().data();
  const size_t n = knowledge_weights_.size();
  uint64_t known = 0;
  if (!knowledge_weight_bytes_.empty()) {
    // Byte weights summed in 16-bit lanes: 256 cells of at most 255 each fit.
    const uint8_t* weights = knowledge_weight_bytes_.data();
    for (size_t begin = 0; begin < n; begin += 256) {
      const size_t end = std::min(n, begin + 256);
      uint16_t block = 0;
      for (size_t i = begin; i < end; ++i)
        block = static_cast<uint16_t>(block + (weights[i] & static_cast<uint8_t>(-(cells[i] != 0))));
      known += block;
    }
  } else {
    const uint32_t* weights = knowledge_weights_.data();
    for (size_t i = 0; i < n; ++i) known += weights[i] & static_cast<uint32_t>(-(cells[i] != 0));
  }
  return static_cast<double>(known) / static_cast<double>(total);
}

void Episode::Broadcast(int sender, std::vector<RadioMessage>* outbox) {
  const int n = num_robots();
  const uint8_t* in_range = can_talk_.data() + static_cast<size_t>(sender) * static_cast<size_t>(n);
  int in_range_count = 0;
  for (int j = 0; j < n; ++j) in_range_count += in_range[j];
  SenderLog& log = senders_[static_cast<size_t>(sender)];
  for (RadioMessage& m : *outbox) {
    const bool global = radio_->Global(m.kind);
    const int receivers = global ? n - stopped_count_ - 1 : in_range_count;
    const size_t k = static_cast<size_t>(m.kind);
    ++log.transmissions[k];
    if (receivers == 0) continue;
    log.copies[k] += receivers;
    log.copy_bytes[k] += static_cast<int64_t>(receivers) * static_cast<int64_t>(m.bytes.size());
    // One copy of the bytes for every receiver.
    OnAir air{m.kind, global, nullptr, log.arena.size(), nullptr, m.bytes.size()};
    if (all_local_)
      log.arena.insert(log.arena.end(), m.bytes.begin(), m.bytes.end());
    else
      air.bytes = std::make_shared<const std::vector<uint8_t>>(std::move(m.bytes));
    log.on_air.push_back(std::move(air));
  }
  for (OnAir& air : log.on_air) air.data = air.bytes ? air.bytes->data() : log.arena.data() + air.offset;
}

void Episode::Deliver(int receiver) {
  const size_t n = bodies_.size();
  if (stopped_[static_cast<size_t>(receiver)]) return;
  std::vector<Delivery>& inbox = inputs_[static_cast<size_t>(receiver)].value.inbox;
  ReceiverLog& rx = receivers_[static_cast<size_t>(receiver)];
  const bool perfect = radio_->Perfect();
  const double next_tick_s = static_cast<double>(step_ + 1) * params_.dt_s;
  if (!rx.pending.empty()) {  // delayed copies now due first: they were sent at earlier ticks
    std::stable_sort(rx.pending.begin(), rx.pending.end(), [](const PendingCopy& a, const PendingCopy& b) {
      return a.due_s < b.due_s || (a.due_s == b.due_s && a.order < b.order);
    });
    size_t due = 0;
    while (due < rx.pending.size() && rx.pending[due].due_s <= next_tick_s + 1e-9)
      inbox.push_back(std::move(rx.pending[due++].delivery));
    rx.delivered += static_cast<int64_t>(due);
    rx.pending.erase(rx.pending.begin(), rx.pending.begin() + static_cast<std::ptrdiff_t>(due));
  }
  for (size_t i = 0; i < n; ++i) {  // in sender order, as the sender queued them
    if (static_cast<int>(i) == receiver) continue;
    const bool in_range = can_talk_[i * n + static_cast<size_t>(receiver)] != 0;
    for (const OnAir& b : senders_[i].on_air) {
      if (!b.global && !in_range) continue;
      Delivery d{static_cast<int>(i), b.kind, b.data, b.size, b.bytes};  // an owner only for agents elsewhere
      if (!perfect) {
        const CopyFate fate =
            radio_->Fate(truth_, positions_, static_cast<int>(i), receiver, b.kind, rx.links[i], rx.loss_rng);
        if (fate.lost) {
          ++rx.lost;
          continue;
        }
        if (time_s_ + fate.delay_s > next_tick_s + 1e-9) {  // later than the next tick: keep it (and its bytes)
          if (!d.bytes) d.bytes = std::make_shared<const std::vector<uint8_t>>(b.data, b.data + b.size);
          d.data = d.bytes->data();
          rx.pending.push_back({time_s_ + fate.delay_s, rx.next_order++, std::move(d)});
          continue;
        }
      }
      inbox.push_back(std::move(d));
      ++rx.delivered;
    }
  }
}

void Episode::OwnPlanOf(int robot, const std::vector<RadioMessage>& outbox) {
  for (const RadioMessage& m : outbox) {
    if (m.kind != RadioKind::kPlan) continue;
    PeerPlan own;
    PlanLimits limits;
    limits.num_robots = num_robots();
    limits.max_waypoints = 1 << 20;
    // The own plan (hop 0) is what pictures show as the robot's plan (inside its seal, if sealed).
    const uint8_t* data = m.bytes.data();
    size_t size = m.bytes.size();
    SealedPayload(m.bytes.data(), m.bytes.size(), &data, &size);
    int32_t hop = -1;  // relays (hop >= 1) are most of a large team's outbox: not decoded
    if (!PeekPlanHop(data, size, &hop) || hop != 0) continue;
    if (DecodePlan(data, size, limits, 1e300, &own) == PlanReject::kNone && own.hop_count == 0)
      bodies_[static_cast<size_t>(robot)].last_plan = own.waypoints;
  }
}

Pose2 Episode::EstimatedPose(int id) const {
  const RobotState& r = robot(id);
  return realistic_ ? r.motion.estimate : Pose2{r.position, r.heading_rad};
}

void Episode::SenseRealistic(int i, TickInput* in) {
  const LidarParams& lidar = params_.robot.lidar;
  const RobotState& r = bodies_[static_cast<size_t>(i)];
  BodyNoise& noise = noise_[static_cast<size_t>(i)];
  // The scan in the robot's estimated frame: a truth point q lies, for the robot, at
  // estimate + R(heading error) (q - truth). Beams keep their world-frame order (beam j
  // along j x increment in the truth), so the heading error is the scan's yaw.
  const Pose2& est = r.motion.estimate;
  const Pose2& truth = r.motion.truth;
  const double yaw_error = WrapAngle(est.heading_rad - truth.heading_rad);
  const Eigen::Rotation2Dd rotate(yaw_error);
  in->scan_origin = est.position + rotate * (in->scan_origin - truth.position);
  in->scan_yaw = yaw_error;
  // Dropouts read 0, which must not count as a return: a minimum range rejects it.
  in->range_min = lidar.range_min_m > 0.0 ? lidar.range_min_m : (lidar.dropout > 0.0 ? 1e-3 : 0.0);
  const int beams = static_cast<int>(in->ranges.size());
  const float range_max = static_cast<float>(in->range_max);  // the ranges are floats
  // Motion distortion: beam k (of the robot's sweep, from its heading) is taken at k / beams
  // of the scan time, the scan is stamped at its end, so a robot turning at w measured it
  // w (T - t_k) behind where its end pose says. De-skewing by odometry leaves the odometry's error.
  if (lidar.motion_distortion) {
    const double w = noise.turn_true_rps - (lidar.deskew ? noise.turn_measured_rps : 0.0);
    const double period = 1.0 / lidar.rate_hz;
    if (w != 0.0) {
      std::vector<float>& skewed = noise.scratch;
      skewed.resize(static_cast<size_t>(beams));
      const double increment = in->angle_increment;
      const double heading_beams = truth.heading_rad / increment;
      for (int j = 0; j < beams; ++j) {
        double k = std::fmod(j - heading_beams, beams);
        if (k < 0) k += beams;
        const double behind = w * period * (1.0 - k / beams);  // radians the sweep lags at beam k
        int from = j - static_cast<int>(std::lround(behind / increment));
        from %= beams;
        if (from < 0) from += beams;
        skewed[static_cast<size_t>(j)] = in->ranges[static_cast<size_t>(from)];
      }
      in->ranges.swap(skewed);
    }
  }
  for (float& range : in->ranges) {
    if (lidar.dropout > 0.0 && noise.lidar.Uniform() < lidar.dropout) {
      range = 0.0f;
      continue;
    }
    if (!(range < range_max)) continue;  // no return: nothing to be noisy about
    double measured = range;
    if (lidar.noise_sigma_m > 0.0) measured += noise.lidar.Normal() * lidar.noise_sigma_m;
    if (measured < lidar.range_min_m || measured < 0.0) measured = 0.0;  // too close: the LDS-01 reads 0
    range = static_cast<float>(std::min<double>(measured, std::nextafter(range_max, 0.0f)));
  }
}

void Episode::MoveRealistic(int id) {
  RobotState& r = bodies_[static_cast<size_t>(id)];
  BodyNoise& noise = noise_[static_cast<size_t>(id)];
  static const std::vector<Eigen::Vector2d> kNoPath;
  if (!r.goal.active) r.idle_s += params_.dt_s;
  const double heading_before = r.motion.estimate.heading_rad;
  // Without a goal a differential base still brakes; the ideal point just stands.
  const DriveStep step = Drive(truth_, r.goal.active ? r.goal.path : kNoPath, &r.path_next, params_.base,
                               params_.robot.speed_mps, params_.robot.diameter_m, params_.dt_s, params_.localization,
                               noise.odometry, &r.motion);
  r.distance_m += step.distance_m;
  noise.turn_true_rps = step.turn_rad / params_.dt_s;
  noise.turn_measured_rps = WrapAngle(r.motion.estimate.heading_rad - heading_before) / params_.dt_s;
  const double period = params_.localization.correction_period_s;
  if (period > 0.0 && time_s_ + params_.dt_s + 1e-9 >= noise.next_correction_s) {
    r.motion.estimate = CorrectedEstimate(r.motion.truth, params_.localization, noise.odometry);
    noise.next_correction_s += period;
  }
  r.position = r.motion.truth.position;
  r.heading_rad = r.motion.truth.heading_rad;
}

void Episode::Move(int id) {
  if (realistic_) return MoveRealistic(id);
  RobotState& r = bodies_[static_cast<size_t>(id)];
  if (!r.goal.active) {
    r.idle_s += params_.dt_s;
    return;
  }
  r.distance_m += FollowPath(truth_, r.goal.path, &r.path_next, &r.position, &r.heading_rad,
                             params_.robot.speed_mps * params_.dt_s);
}

void Episode::Sample() {
  sample_times_.push_back(time_s_);
  coverage_series_.push_back(coverage_.coverage());
  std::vector<double> knowledge(static_cast<size_t>(num_robots()));
  ForEachRobot([&](int i) { knowledge[static_cast<size_t>(i)] = KnowledgeOf(i); }, true);
  for (int i = 0; i < num_robots(); ++i) knowledge_series_[static_cast<size_t>(i)].push_back(knowledge[static_cast<size_t>(i)]);
  next_sample_s_ = time_s_ + params_.sample_period_s;
}

void Episode::Step() {
  if (done()) return;
  const int n = num_robots();
  std::vector<std::vector<RadioMessage>> outboxes(static_cast<size_t>(n));
  const auto send = [this](int i) {
    if (!stopped_[static_cast<size_t>(i)]) Port(i).Send(inputs_[static_cast<size_t>(i)].value);
    inputs_[static_cast<size_t>(i)].value.inbox.clear();
  };
  OrderTicks();
  ForEachRobot([&](int k) { send(tick_order_[static_cast<size_t>(k)]); }, true);
  for (int i = 0; i < n; ++i) {
    if (stopped_[static_cast<size_t>(i)]) continue;
    TickOutput out = Port(i).Collect();
    RobotState& r = bodies_[static_cast<size_t>(i)];
    if (out.goal.sequence != r.goal.sequence) {
      r.goal = std::move(out.goal);
      r.path_next = 0;
    }
    outboxes[static_cast<size_t>(i)] = std::move(out.outbox);
  }
  // The radio, in parallel: per sender, its own plan (for pictures), who hears
  // it now and what it puts on the air; then per receiver, its inbox.
  can_talk_.resize(static_cast<size_t>(n) * static_cast<size_t>(n));
  senders_.resize(static_cast<size_t>(n));
  positions_.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) positions_[static_cast<size_t>(i)] = bodies_[static_cast<size_t>(i)].position;
  ForEachRobot(
      [&](int i) {
        std::vector<RadioMessage>& outbox = outboxes[static_cast<size_t>(i)];
        SenderLog& log = senders_[static_cast<size_t>(i)];
        log.on_air.clear();
        log.arena.clear();
        log.transmissions.fill(0);
        log.copies.fill(0);
        log.copy_bytes.fill(0);
        if (outbox.empty()) return;
        OwnPlanOf(i, outbox);
        uint8_t* row = can_talk_.data() + static_cast<size_t>(i) * static_cast<size_t>(n);
        radio_->Route(truth_, positions_, i, row);
        if (stopped_count_ > 0)
          for (int j = 0; j < n; ++j) row[j] = row[j] && !stopped_[static_cast<size_t>(j)];
        Broadcast(i, &outbox);
      },
      false);
  for (const SenderLog& log : senders_) {
    for (size_t k = 0; k < static_cast<size_t>(kNumRadioKinds); ++k) {
      sent_.transmissions[k] += log.transmissions[k];
      sent_.copies[k] += log.copies[k];
      sent_.copy_bytes[k] += log.copy_bytes[k];
    }
    plan_copies_ += log.copies[static_cast<size_t>(RadioKind::kPlan)];
    plan_copy_bytes_ += log.copy_bytes[static_cast<size_t>(RadioKind::kPlan)];
  }
  ForEachRobot([this](int j) { Deliver(j); }, false);
  for (int i = 0; i < n; ++i) Move(i);
  ++step_;
  time_s_ = static_cast<double>(step_) * params_.dt_s;  // no accumulated rounding
  SenseAll();

  const double cov = coverage_.coverage();
  t90_.Update(prev_coverage_, cov, time_s_, params_.dt_s);
  if (t95_.Update(prev_coverage_, cov, time_s_, params_.dt_s)) {
    overlap_t95_ = coverage_.overlap();
    overlap_mapped_t95_ = OverlapMapped();
    knowledge_at_t95_.clear();
    for (int i = 0; i < n; ++i) knowledge_at_t95_.push_back(KnowledgeOf(i));
  }
  prev_coverage_ = cov;
  if (time_s_ + 1e-9 >= next_trajectory_s_) {
    for (RobotState& r : bodies_) {
      r.trajectory.push_back(r.position);
      if (realistic_) r.estimated_trajectory.push_back(r.motion.estimate.position);
    }
    next_trajectory_s_ = time_s_ + params_.trajectory_period_s;
  }
  if (time_s_ + 1e-9 >= next_sample_s_ || done()) Sample();
}

void Episode::RunUntil(double t_s) {
  while (!done() && time_s_ + 1e-9 < t_s) Step();
}

bool Episode::done() const {
  return time_s_ + 1e-9 >= params_.duration_s || coverage_.coverage() >= params_.stop_coverage;
}

std::pair<double, double> Episode::TransitShares() const {
  if (transit_.empty()) transit_ = TransitCells(truth_, params_.transit_width_m);
  const std::vector<uint8_t>& explorable = coverage_.explorable();
  const int words = coverage_.words_per_cell();
  const uint64_t* masks = coverage_.masks().data();
  int64_t cells = 0, transit = 0, overlapped = 0, overlapped_transit = 0;
  for (size_t c = 0; c < explorable.size(); ++c) {
    if (!explorable[c]) continue;
    ++cells;
    transit += transit_[c];
    if (ObserversUpToTwo(masks + c * static_cast<size_t>(words), words) < 2) continue;
    ++overlapped;
    overlapped_transit += transit_[c];
  }
  return {cells > 0 ? static_cast<double>(transit) / static_cast<double>(cells) : 0.0,
          overlapped > 0 ? static_cast<double>(overlapped_transit) / static_cast<double>(overlapped) : 0.0};
}

double Episode::OverlapMapped() const {
  const size_t words = static_cast<size_t>(coverage_.words_per_cell());
  uint64_t once = 0, twice = 0;
  for (size_t c = 0; c < knowledge_weights_.size(); ++c) {
    const uint32_t w = knowledge_weights_[c];
    if (w == 0) continue;
    const int by = ObserversUpToTwo(mapped_.data() + c * words, static_cast<int>(words));
    if (by >= 1) once += w;
    if (by >= 2) twice += w;
  }
  return once > 0 ? static_cast<double>(twice) / static_cast<double>(once) : 0.0;
}

double Episode::MapErrorOf(int robot) const {
  // A known cell is wrong if the robot thinks it free while the truth at its centre is
  // occupied, or occupied with no occupied truth cell within one belief cell (the lidar marks
  // the cell a beam enters a wall in, which may hold only the wall's edge). Cells beyond the
  // truth's extent (walls of the initial belief) are not counted.
  const OccupancyGrid& b = belief(robot);
  int64_t known = 0, wrong = 0;
  for (int c = 0; c < b.geometry().size(); ++c) {
    if (!b.IsKnown(c) || initial_belief_.IsKnown(c)) continue;
    ++known;
    const uint8_t t = truth_at_belief_[static_cast<size_t>(c)];
    wrong += b.IsOccupied(c) ? (t & 2) == 0 : (t & 1) != 0;
  }
  return known > 0 ? static_cast<double>(wrong) / static_cast<double>(known) : 0.0;
}

OccupancyGrid Episode::TeamMap() const {
  OccupancyGrid team(belief_geometry_);
  for (int i = 0; i < num_robots(); ++i) team.MergeFrom(belief(i));
  return team;
}

std::map<std::string, double> Episode::Metrics() const {
  std::map<std::string, double> m;
  m["sim_s"] = time_s_;
  m["t90_s"] = t90_.time_s();
  m["t95_s"] = t95_.time_s();
  m["coverage_final"] = coverage_.coverage();
  m["overlap"] = coverage_.overlap();
  // Overlap among the cells observed by T95, and the time from T95 to the end
  // (both negative if T95 was not reached): lifetime overlap keeps growing in
  // the tail, while robots look for the last few cells.
  m["overlap_t95"] = overlap_t95_;
  // The same over what robots mapped: a belief cell counts for a robot only when its lidar
  // observed the cell while its belief did not know it (not when it saw again what a
  // teammate's map had told it): "the area redundantly mapped by multiple robots" (the seed).
  m["overlap_mapped"] = OverlapMapped();
  m["overlap_mapped_t95"] = overlap_mapped_t95_;
  m["tail_s"] = t95_.reached() ? time_s_ - t95_.time_s() : -1.0;
  // Where the overlap is: passages narrower than 3 m (corridors, doors, junctions; metrics/transit.h)
  // are where robots must pass each other, the rest is where they explore the same ground.
  const auto [transit_share, overlap_transit_share] = TransitShares();
  m["transit_share"] = transit_share;
  m["overlap_transit_share"] = overlap_transit_share;
  m["explorable_cells"] = static_cast<double>(coverage_.explorable_count());
  std::vector<double> knowledge = knowledge_at_t95_;
  if (knowledge.empty())
    for (int i = 0; i < num_robots(); ++i) knowledge.push_back(KnowledgeOf(i));
  double sum = 0.0, worst = 1.0, best = 0.0;
  for (double k : knowledge) {
    sum += k;
    worst = std::min(worst, k);
    best = std::max(best, k);
  }
  m["knowledge_mean"] = sum / static_cast<double>(knowledge.size());
  m["knowledge_worst"] = worst;
  m["knowledge_gap"] = best - worst;
  double distance = 0.0, idle = 0.0;
  for (const RobotState& r : bodies_) {
    distance += r.distance_m;
    idle += r.idle_s;
  }
  m["distance_mean_m"] = distance / num_robots();
  // Map quality: of what each robot's belief knows, the fraction that is wrong (mean over robots).
  double map_error = 0.0;
  for (int i = 0; i < num_robots(); ++i) map_error += MapErrorOf(i);
  m["map_error"] = map_error / num_robots();
  // Share of robot-time spent waiting for a goal (the rest is travel): how much deciding costs.
  m["idle_fraction"] = time_s_ > 0 ? idle / (time_s_ * num_robots()) : 0.0;
  int64_t decisions = 0, accepted = 0, relayed = 0, rejected = 0;
  int64_t unauthenticated = 0, wrong_key = 0, replayed = 0;
  std::map<std::string, double> diagnostics;
  for (int i = 0; i < num_robots(); ++i) {
    const AgentReport report = Port(i).Report();
    decisions += report.decisions;
    unauthenticated += report.auth_unauthenticated;
    wrong_key += report.auth_wrong_key;
    replayed += report.auth_replayed;
    accepted += report.plans_accepted;
    relayed += report.plans_accepted_relayed;
    rejected += report.plans_rejected;
    for (const auto& [key, value] : report.diagnostics) diagnostics[key] += value;
  }
  m["decisions"] = static_cast<double>(decisions);
  m["plan_messages"] = static_cast<double>(plan_copies_);
  m["plan_bytes"] = static_cast<double>(plan_copy_bytes_);
  m["payload_kBps"] = time_s_ > 0 ? static_cast<double>(plan_copy_bytes_) / 1000.0 / time_s_ : 0.0;
  // A radio budget is per robot: the plan copies the radio carried, per robot of the team.
  m["payload_kBps_per_robot"] = m["payload_kBps"] / num_robots();
  m["plans_accepted"] = static_cast<double>(accepted);
  m["plans_relayed"] = static_cast<double>(relayed);
  m["plans_rejected"] = static_cast<double>(rejected);
  m["relay_fraction"] = accepted > 0 ? double(relayed) / double(accepted) : 0.0;
  // The seed's relay share: of the source plans in use when planning (each MCTS
  // iteration's fresh peer plans), the fraction that arrived through a relay.
  const double used = diagnostics.count("fresh_peer_plans_sum") ? diagnostics["fresh_peer_plans_sum"] : 0.0;
  const double used_relayed =
      diagnostics.count("fresh_relayed_plans_sum") ? diagnostics["fresh_relayed_plans_sum"] : 0.0;
  m["relay_fraction_used"] = used > 0.0 ? used_relayed / used : 0.0;
  m["auth_unauthenticated"] = static_cast<double>(unauthenticated);
  m["auth_wrong_key"] = static_cast<double>(wrong_key);
  m["auth_replayed"] = static_cast<double>(replayed);
  for (const auto& [key, value] : diagnostics) m["diag_" + key] = value;
  return m;
}

double PlanningResolution(const EpisodeParams& params, double truth_resolution_m) {
  if (params.planning_resolution_m > 0.0) {
    Require(params.planning_resolution_m >= truth_resolution_m - 1e-9,
            "episode.planning_resolution_m (" + Num(params.planning_resolution_m) +
                " m) is finer than the map's resolution (" + Num(truth_resolution_m) +
                " m); use a value >= the map's, or 0 for the automatic choice");
    return params.planning_resolution_m;
  }
  return std::max(truth_resolution_m, std::min(0.5, 0.5 * params.robot.diameter_m));
}

GridGeometry BeliefGeometry(const GridGeometry& truth, double resolution_m) {
  if (std::abs(resolution_m - truth.resolution) <= 1e-9 * truth.resolution) return truth;
  GridGeometry g;
  g.origin = truth.origin;
  g.resolution = resolution_m;
  g.width = static_cast<int>(std::ceil(truth.width * truth.resolution / resolution_m - 1e-9));
  g.height = static_cast<int>(std::ceil(truth.height * truth.resolution / resolution_m - 1e-9));
  return g;
}

std::vector<Eigen::Vector2d> SampleStarts(const OccupancyGrid& truth, const Eigen::Vector2d& centre, double area_m,
                                          int count, double diameter_m, Rng& rng) {
  Require(count >= 1, "the team needs at least one robot, got " + std::to_string(count));
  const GridGeometry& g = truth.geometry();
  const double half = area_m / 2.0;
  const double radius = diameter_m / 2.0;
  const int r_cells = static_cast<int>(std::ceil(radius / g.resolution));
  std::vector<int> candidates;
  const Eigen::Vector2i lo = g.WorldToCell(centre - Eigen::Vector2d(half, half));
  const Eigen::Vector2i hi = g.WorldToCell(centre + Eigen::Vector2d(half, half));
  for (int y = std::max(lo.y(), 0); y <= std::min(hi.y(), g.height - 1); ++y) {
    for (int x = std::max(lo.x(), 0); x <= std::min(hi.x(), g.width - 1); ++x) {
      const Eigen::Vector2d c = g.CellCenter(x, y);
      if (std::abs(c.x() - centre.x()) > half || std::abs(c.y() - centre.y()) > half) continue;
      bool clear = true;
      for (int dy = -r_cells; dy <= r_cells && clear; ++dy)
        for (int dx = -r_cells; dx <= r_cells && clear; ++dx) {
          if ((dx * dx + dy * dy) * g.resolution * g.resolution > radius * radius + 1e-9) continue;
          clear = g.InBounds(x + dx, y + dy) && truth.at(x + dx, y + dy) == Cell::kFree;
        }
      if (clear) candidates.push_back(g.Index(x, y));
    }
  }
  // Seeded shuffle (Fisher-Yates), then greedy picks at least a diameter apart.
  for (size_t i = candidates.size(); i > 1; --i) std::swap(candidates[i - 1], candidates[rng.UniformInt(i)]);
  std::vector<Eigen::Vector2d> starts;
  for (int c : candidates) {
    const Eigen::Vector2d p = g.CellCenter(c);
    bool apart = true;
    for (const auto& q : starts) apart = apart && (p - q).norm() >= diameter_m - 1e-9;
    if (apart) starts.push_back(p);
    if (static_cast<int>(starts.size()) == count) return starts;
  }
  throw std::invalid_argument("the start area (" + Num(area_m) + " m square around (" + Num(centre.x()) + ", " +
                              Num(centre.y()) + ")) holds only " +
                              std::to_string(starts.size()) + (starts.size() == 1 ? " robot" : " robots") + " but " +
                              std::to_string(count) +
                              " were asked for; use fewer robots, a larger episode.start_area_m, or a start elsewhere (--start X,Y)");
}

}  // namespace dexplore
