#include "dexplore/world/episode.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "dexplore/sensing/scan_insertion.h"

namespace dexplore {

const std::vector<PeerPlan> Episode::kNoPlans;

namespace {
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

void Require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}
std::string Num(double v) {  // shortest readable form, e.g. "450" or "0.25", not "450.000000"
  std::ostringstream out;
  out << v;
  return out.str();
}
bool Positive(double v) { return v > 0.0 && std::isfinite(v); }
}  // namespace

void EpisodeParams::Validate() const {
  Require(Positive(dt_s) && dt_s <= 1.0, "dt_s must be in (0, 1] seconds, got " + Num(dt_s));
  Require(Positive(duration_s), "duration must be positive (seconds), got " + Num(duration_s));
  Require(stop_coverage > 0.0 && stop_coverage <= 1.0, "stop_coverage must be in (0, 1]");
  Require(Positive(sample_period_s), "sample_period_s must be positive (seconds)");
  Require(Positive(map_share_period_s), "map_share_period_s must be positive (seconds)");
  Require(Positive(start_area_m), "start_area_m must be positive (metres)");
  Require(iterations_per_s >= 0, "iterations_per_s must be >= 0");
  Require(Positive(stuck_timeout_s), "stuck_timeout_s must be positive (seconds)");
  Require(Positive(trajectory_period_s), "trajectory_period_s must be positive (seconds)");
  Require(idle_retry_s >= 0.0, "idle_retry_s must be >= 0 (seconds)");
  Require(std::isfinite(planning_resolution_m) && planning_resolution_m >= 0.0 &&
              (planning_resolution_m == 0.0 || (planning_resolution_m >= 0.01 && planning_resolution_m <= 5.0)),
          "episode.planning_resolution_m must be 0 (automatic) or in [0.01, 5] metres, got " +
              Num(planning_resolution_m));
  Require(Positive(radio.range_m), "radio range_m must be positive (metres)");
  Require(Positive(robot.speed_mps), "robot speed_mps must be positive (m/s)");
  Require(Positive(robot.diameter_m), "robot diameter_m must be positive (metres)");
  Require(robot.inflation_factor >= 0.0, "robot inflation_factor must be >= 0");
  Require(robot.lidar.beams >= 1 && robot.lidar.beams <= 100000, "lidar beams must be in [1, 100000]");
  Require(Positive(robot.lidar.range_m), "lidar range_m must be positive (metres)");
}

Episode::Episode(OccupancyGrid truth, std::vector<Eigen::Vector2d> starts, const EpisodeParams& params,
                 const PlannerFactory& make_planner, std::unique_ptr<CommsLayer> comms, uint64_t seed)
    : truth_(std::move(truth)),
      params_(params),
      comms_(std::move(comms)),
      lidar_((params.Validate(), params.robot.lidar), truth_.geometry()),
      coverage_(
          [&] {
            Require(!starts.empty(), "an episode needs at least one robot");
            Require(starts.size() <= static_cast<size_t>(CoverageTracker::kMaxRobots),
                    "at most 64 robots are supported, got " + std::to_string(starts.size()));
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
  const GridGeometry& tg = truth_.geometry();
  belief_geometry_ = BeliefGeometry(tg, PlanningResolution(params_, tg.resolution));
  fine_truth_ = !(belief_geometry_ == tg);
  if (fine_truth_) lidar_scratch_ = OccupancyGrid(tg);
  // Coverage is exact on truth cells; a robot knows a truth cell when it knows
  // the belief cell containing that cell's centre.
  knowledge_weights_.assign(static_cast<size_t>(belief_geometry_.size()), 0);
  const std::vector<uint8_t>& explorable = coverage_.explorable();
  for (int i = 0; i < tg.size(); ++i) {
    if (!explorable[static_cast<size_t>(i)]) continue;
    const Eigen::Vector2i c = belief_geometry_.WorldToCell(tg.CellCenter(i));
    ++knowledge_weights_[static_cast<size_t>(belief_geometry_.Index(c.x(), c.y()))];
  }
  // Belief cells the truth does not reach (its extent rounded up to whole
  // planning cells) are walls: nobody may plan or drive into them.
  OccupancyGrid blank(belief_geometry_);
  if (fine_truth_) {
    const Eigen::Vector2d hi = tg.origin + tg.resolution * Eigen::Vector2d(tg.width, tg.height);
    for (int i = 0; i < belief_geometry_.size(); ++i) {
      const Eigen::Vector2d c = belief_geometry_.CellCenter(i);
      if (c.x() > hi.x() || c.y() > hi.y()) blank.Set(i, Cell::kOccupied);
    }
  }
  beliefs_.assign(n, blank);
  inflated_.assign(n, {});
  inflated_dirty_.assign(n, true);
  neighbors_.assign(n, {});
  neighbor_positions_.assign(n, {});
  knowledge_series_.assign(n, {});
  for (int i = 0; i < n; ++i) {
    RobotState r;
    r.id = i;
    r.position = r.start = starts[i];
    r.trajectory.push_back(r.position);
    robots_.push_back(std::move(r));
    rngs_.push_back(Rng::Derive(seed, static_cast<uint64_t>(i)));
    planners_.push_back(make_planner(i));
    Require(planners_.back() != nullptr, "the planner factory returned no planner");
  }
  next_trajectory_s_ = params_.trajectory_period_s;
  SenseAll();
  prev_coverage_ = coverage_.coverage();
  Sample();
}

Episode::~Episode() = default;

void Episode::SenseAll() {
  for (RobotState& r : robots_) {
    observed_.clear();
    if (!fine_truth_) {
      if (lidar_.Scan(truth_, r.position, &beliefs_[r.id], &observed_) > 0) inflated_dirty_[r.id] = true;
    } else {
      // The beam is cast on the fine truth (exact coverage); the belief gets
      // the scan as ranges, like a real robot's map does.
      lidar_.Scan(truth_, r.position, &lidar_scratch_, &observed_);
      lidar_.Ranges(truth_, r.position, &ranges_);
      ranges_f_.assign(ranges_.begin(), ranges_.end());
      const GridGeometry& tg = truth_.geometry();
      const Eigen::Vector2i c = tg.WorldToCell(r.position);
      if (!tg.InBounds(c.x(), c.y())) continue;  // outside the truth the lidar sees nothing
      RangeScan scan;
      scan.origin = tg.CellCenter(c.x(), c.y());
      scan.angle_increment = 2.0 * M_PI / params_.robot.lidar.beams;
      scan.range_max = params_.robot.lidar.range_m;
      scan.ranges = ranges_f_.data();
      scan.num_ranges = ranges_f_.size();
      if (InsertScan(scan, &beliefs_[r.id]).changed > 0) inflated_dirty_[r.id] = true;
    }
    for (int32_t c : observed_) coverage_.Mark(c, r.id);
  }
}

double Episode::KnowledgeOf(int robot) const {
  const int64_t total = coverage_.explorable_count();
  if (total <= 0) return 0.0;
  const OccupancyGrid& b = beliefs_[static_cast<size_t>(robot)];
  int64_t known = 0;
  for (int i = 0; i < belief_geometry_.size(); ++i)
    if (b.IsKnown(i)) known += knowledge_weights_[static_cast<size_t>(i)];
  return static_cast<double>(known) / static_cast<double>(total);
}

void Episode::UpdateNeighbors() {
  const int n = num_robots();
  for (auto& list : neighbors_) list.clear();
  for (auto& list : neighbor_positions_) list.clear();
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (CanTalk(truth_, robots_[i].position, robots_[j].position, params_.radio)) {
        neighbors_[i].push_back(j);
        neighbors_[j].push_back(i);
      }
    }
  }
  for (int i = 0; i < n; ++i)
    for (int j : neighbors_[i]) neighbor_positions_[i].push_back(robots_[j].position);
}

void Episode::ShareMaps() {
  if (params_.share_maps_globally) {
    // Everyone talks to everyone: each robot ends with the union of all maps.
    OccupancyGrid team = TeamMap();
    for (int i = 0; i < num_robots(); ++i)
      if (beliefs_[i].MergeFrom(team) > 0) inflated_dirty_[i] = true;
    return;
  }
  // Pairwise in a fixed order; both robots of a pair end with the union.
  for (int i = 0; i < num_robots(); ++i) {
    for (int j : neighbors_[i]) {
      if (j <= i) continue;
      if (beliefs_[i].MergeFrom(beliefs_[j]) > 0) inflated_dirty_[i] = true;
      if (beliefs_[j].MergeFrom(beliefs_[i]) > 0) inflated_dirty_[j] = true;
    }
  }
}

PlannerContext Episode::ContextFor(int id) {
  PlannerContext ctx;
  ctx.robot_id = id;
  ctx.num_robots = num_robots();
  ctx.time_s = time_s_;
  ctx.position = robots_[id].position;
  ctx.heading_rad = robots_[id].heading_rad;
  ctx.belief = &beliefs_[id];
  ctx.robot = &params_.robot;
  ctx.neighbor_positions = &neighbor_positions_[id];
  ctx.peer_plans = comms_ ? &comms_->PlansFor(id, time_s_) : &kNoPlans;
  ctx.rng = &rngs_[id];
  return ctx;
}

const std::vector<PeerPlan>& Episode::PeerPlans(int robot) {
  if (robot < 0 || robot >= num_robots()) throw std::out_of_range("no robot " + std::to_string(robot));
  return comms_ ? comms_->PlansFor(robot, time_s_) : kNoPlans;
}

void Episode::DecideIfNeeded(int id) {
  RobotState& r = robots_[id];
  Planner& planner = *planners_[id];
  const double period = planner.replan_period_s();
  const bool due = !r.has_goal || (period > 0.0 && time_s_ - r.last_decision_s >= period - 1e-9) ||
                   time_s_ - r.last_progress_s >= params_.stuck_timeout_s || planner.GoalExhausted(ContextFor(id));
  if (!due || time_s_ < r.next_decision_allowed_s) return;
  if (inflated_dirty_[id]) {
    inflated_[id] = InflateObstacles(beliefs_[id], params_.robot.inflation_radius_m());
    inflated_dirty_[id] = false;
  }
  PlannerContext ctx = ContextFor(id);
  ctx.inflated = &inflated_[id];
  const Decision decision = planner.Decide(ctx);
  r.last_decision_s = time_s_;
  r.last_progress_s = time_s_;
  ++r.decisions;
  if (!decision.plan.empty()) r.last_plan = decision.plan;
  if (!decision.has_goal) {
    r.has_goal = false;
    r.path.clear();
    r.next_decision_allowed_s = time_s_ + params_.idle_retry_s;
    return;
  }
  PathOptions options;
  options.unknown_passable = true;
  std::vector<Eigen::Vector2d> path;
  if (!paths_.Plan(beliefs_[id], inflated_[id], r.position, decision.goal, options, &path)) {
    planner.OnGoalUnreachable(decision.goal);
    r.has_goal = false;
    r.path.clear();
    r.next_decision_allowed_s = time_s_ + params_.idle_retry_s;
    return;
  }
  r.has_goal = true;
  r.goal = decision.goal;
  r.path = std::move(path);
  r.path_next = 0;
  r.best_remaining_m = RemainingLength(r.position, r.path, 0);
}

void Episode::Move(int id) {
  RobotState& r = robots_[id];
  if (!r.has_goal) {
    r.idle_s += params_.dt_s;
    return;
  }
  const GridGeometry& g = belief_geometry_;
  double budget = params_.robot.speed_mps * params_.dt_s;
  bool replanned = false;
  while (budget > 1e-12) {
    if (r.path_next >= r.path.size()) {
      r.has_goal = false;  // goal reached: decide again next step
      break;
    }
    const Eigen::Vector2d target = r.path[r.path_next];
    const Eigen::Vector2i c = g.WorldToCell(target);
    const int index = g.Index(c.x(), c.y());
    if (beliefs_[id].at(index) != Cell::kFree) {
      // The next cell is not known free (seen occupied since planning): replan once.
      if (inflated_dirty_[id]) {
        inflated_[id] = InflateObstacles(beliefs_[id], params_.robot.inflation_radius_m());
        inflated_dirty_[id] = false;
      }
      std::vector<Eigen::Vector2d> path;
      PathOptions options;
      if (replanned || !paths_.Plan(beliefs_[id], inflated_[id], r.position, r.goal, options, &path)) {
        if (!replanned) planners_[id]->OnGoalUnreachable(r.goal);
        r.has_goal = false;
        r.path.clear();
        break;
      }
      replanned = true;
      r.path = std::move(path);
      r.path_next = 0;
      continue;
    }
    const Eigen::Vector2d delta = target - r.position;
    const double dist = delta.norm();
    if (dist <= budget) {
      r.position = target;
      budget -= dist;
      r.distance_m += dist;
      ++r.path_next;
    } else {
      r.position += delta * (budget / dist);
      r.distance_m += budget;
      budget = 0.0;
    }
    if (dist > 1e-9) r.heading_rad = std::atan2(delta.y(), delta.x());
  }
  // Progress means getting closer to the goal than ever before: a robot that
  // keeps moving on ever longer detours (its path replanned around newly seen
  // walls) is stuck just the same and asks for a new decision.
  if (r.has_goal) {
    const double remaining = RemainingLength(r.position, r.path, r.path_next);
    if (remaining < r.best_remaining_m - 1e-6) {
      r.best_remaining_m = remaining;
      r.last_progress_s = time_s_;
    }
  }
}

void Episode::Sample() {
  sample_times_.push_back(time_s_);
  coverage_series_.push_back(coverage_.coverage());
  for (int i = 0; i < num_robots(); ++i)
    knowledge_series_[i].push_back(KnowledgeOf(i));
  next_sample_s_ = time_s_ + params_.sample_period_s;
}

void Episode::Step() {
  if (done()) return;
  UpdateNeighbors();
  if (time_s_ + 1e-9 >= next_share_s_) {
    ShareMaps();
    next_share_s_ = time_s_ + params_.map_share_period_s;
  }
  if (comms_) {
    std::vector<std::vector<Eigen::Vector2d>> plans;
    plans.reserve(planners_.size());
    for (const auto& p : planners_) plans.push_back(p->CurrentPlan());
    comms_->Exchange(time_s_, neighbors_, plans);
  }
  iteration_carry_ += params_.iterations_per_s * params_.dt_s;
  const int iterations = static_cast<int>(std::floor(iteration_carry_ + 1e-9));
  iteration_carry_ -= iterations;
  for (int i = 0; i < num_robots(); ++i) {
    if (iterations > 0) planners_[i]->Think(ContextFor(i), iterations);
    DecideIfNeeded(i);
    Move(i);
  }
  ++step_;
  time_s_ = static_cast<double>(step_) * params_.dt_s;  // no accumulated rounding
  SenseAll();

  const double cov = coverage_.coverage();
  const auto crossing = [&](double threshold, double* t) {
    if (*t < 0.0 && cov >= threshold) {
      const double f = cov > prev_coverage_ ? (threshold - prev_coverage_) / (cov - prev_coverage_) : 1.0;
      *t = time_s_ - params_.dt_s + std::clamp(f, 0.0, 1.0) * params_.dt_s;
      return true;
    }
    return false;
  };
  crossing(0.90, &t90_s_);
  if (crossing(0.95, &t95_s_)) {
    overlap_t95_ = coverage_.overlap();
    knowledge_at_t95_.clear();
    for (int i = 0; i < num_robots(); ++i)
      knowledge_at_t95_.push_back(KnowledgeOf(i));
  }
  prev_coverage_ = cov;
  if (time_s_ + 1e-9 >= next_trajectory_s_) {
    for (RobotState& r : robots_) r.trajectory.push_back(r.position);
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

OccupancyGrid Episode::TeamMap() const {
  OccupancyGrid team(belief_geometry_);
  for (const OccupancyGrid& b : beliefs_) team.MergeFrom(b);
  return team;
}

std::map<std::string, double> Episode::Metrics() const {
  std::map<std::string, double> m;
  m["sim_s"] = time_s_;
  m["t90_s"] = t90_s_;
  m["t95_s"] = t95_s_;
  m["coverage_final"] = coverage_.coverage();
  m["overlap"] = coverage_.overlap();
  // Overlap among the cells observed by T95, and the time from T95 to the end
  // (both negative if T95 was not reached): lifetime overlap keeps growing in
  // the tail, while robots look for the last few cells.
  m["overlap_t95"] = overlap_t95_;
  m["tail_s"] = t95_s_ >= 0.0 ? time_s_ - t95_s_ : -1.0;
  m["explorable_cells"] = static_cast<double>(coverage_.explorable_count());
  std::vector<double> knowledge = knowledge_at_t95_;
  if (knowledge.empty())
    for (int i = 0; i < num_robots(); ++i)
      knowledge.push_back(KnowledgeOf(i));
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
  int64_t decisions = 0;
  for (const RobotState& r : robots_) {
    distance += r.distance_m;
    idle += r.idle_s;
    decisions += r.decisions;
  }
  m["distance_mean_m"] = distance / num_robots();
  // Share of robot-time spent waiting for a goal (the rest is travel): how much deciding costs.
  m["idle_fraction"] = time_s_ > 0 ? idle / (time_s_ * num_robots()) : 0.0;
  m["decisions"] = static_cast<double>(decisions);
  const CommsStats stats = comms_ ? comms_->stats() : CommsStats{};
  m["plan_messages"] = static_cast<double>(stats.messages_sent);
  m["plan_bytes"] = static_cast<double>(stats.bytes_sent);
  m["payload_kBps"] = time_s_ > 0 ? static_cast<double>(stats.bytes_sent) / 1000.0 / time_s_ : 0.0;
  m["plans_accepted"] = static_cast<double>(stats.accepted_new);
  m["plans_relayed"] = static_cast<double>(stats.accepted_relayed);
  m["plans_rejected"] = static_cast<double>(stats.rejected);
  m["relay_fraction"] =
      stats.accepted_new > 0 ? double(stats.accepted_relayed) / double(stats.accepted_new) : 0.0;
  for (const auto& p : planners_)
    for (const auto& [key, value] : p->Diagnostics()) m["diag_" + key] += value;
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
                              std::to_string(starts.size()) + " robots but " + std::to_string(count) +
                              " were asked for; use fewer robots, a larger episode.start_area_m, or a start elsewhere (--start X,Y)");
}

}  // namespace dexplore
