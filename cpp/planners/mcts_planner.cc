#include "dexplore/planners/mcts_planner.h"

#include <algorithm>
#include <limits>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dexplore/common/angles.h"
#include "dexplore/navigation/frontiers.h"
#include "dexplore/planners/fallback_frontier.h"
#include "dexplore/sensing/radio.h"

namespace dexplore {

namespace {
void Require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}
bool Finite(double v) { return std::isfinite(v); }
constexpr double kDeg = M_PI / 180.0;
const std::vector<uint8_t> kNoInflation;
/// The fallback's first radius, metres (see NearestFallbackFrontier).
constexpr double kFallbackFirstRadiusM = 20.0;
/// A point this close to an unreachable one is blacklisted with it, metres;
/// a report this close to the current goal is about that goal (OnGoalUnreachable).
constexpr double kBlacklistRadiusM = 1.0;
}  // namespace

MctsPlanner::MctsPlanner(const MctsParams& params, const PpiParams& ppi, PeerPlanUse peers, const RobotParams& robot,
                         int robot_id, std::string name, const GoalIntentParams& gi)
    : params_(params), ppi_params_(ppi), peers_(peers), robot_(robot), robot_id_(robot_id), name_(std::move(name)),
      ppi_(ppi), gi_params_(gi) {
  params_.Validate();
  gi_params_.Validate();
  exposure_on_descent_ = ppi_params_.exposure_steps != "rollout";
  Require(robot.speed_mps > 0.0 && Finite(robot.speed_mps), "robot speed_mps must be positive (m/s)");
  Require(robot_id >= 0, "robot id must be >= 0");
}

void MctsPlanner::Sync(const PlannerContext& ctx) {
  Require(ctx.belief != nullptr && ctx.rng != nullptr, "MctsPlanner: the context needs a belief map and an Rng");
  belief_ = ctx.belief;
  rng_ = ctx.rng;
  const GridGeometry& g = belief_->geometry();
  const bool new_map = !predicted_ || !(predicted_->geometry() == g);
  if (new_map) {
    const double lidar_range = ctx.robot != nullptr ? ctx.robot->lidar.range_m : robot_.lidar.range_m;
    const double range = params_.rollout_range_m > 0.0 ? params_.rollout_range_m : lidar_range;
    predicted_ = std::make_unique<PredictedMap>(g, params_.rollout_beams, range);
    sensor_range_m_ = lidar_range;
    claims_.clear();  // their marks went with the old map
    claims_signature_.clear();
    action_length_ = params_.action_length_m > 0.0 ? params_.action_length_m : 12.0 * g.resolution;
    root_.reset();
    replays_.clear();
    peer_union_.Forget();
    ppi_built_ = false;
  }
  predicted_->Reset(*belief_);
  LogNewlyOccupied(new_map);
  frontier_cells_ready_ = clusters_ready_ = false;
  value_area_ = params_.value_area_m2 > 0.0 ? params_.value_area_m2
                                            : static_cast<double>(g.width) * g.height * g.resolution * g.resolution;
  cell_value_ = g.resolution * g.resolution / value_area_;
  time_s_ = ctx.time_s;

  for (auto& group : peer_groups_) group.clear();
  fresh_peers_ = fresh_relayed_ = 0;
  const std::vector<PeerPlan> none;
  const std::vector<PeerPlan>& plans = ctx.peer_plans != nullptr ? *ctx.peer_plans : none;
  std::vector<Replay> previous;
  previous.swap(replays_);
  const auto group_of = [&](int source) -> std::vector<int>& {
    if (peer_groups_.size() <= static_cast<size_t>(source)) peer_groups_.resize(static_cast<size_t>(source) + 1);
    return peer_groups_[static_cast<size_t>(source)];
  };
  // With one plan per peer (the freshest), every rollout replays the same plans: what they
  // see is kept marked for all rollouts (PeerScanUnion), changed only where the plans moved.
  peer_sensors_.clear();
  for (const PeerPlan* p : FreshestPeerPlans(plans, robot_id_, ctx.time_s, params_.peer_fresh_s)) {
    ++fresh_peers_;
    if (p->hop_count >= 1) ++fresh_relayed_;
    if (peers_ != PeerPlanUse::kFreshest) continue;
    for (const Eigen::Vector2d& w : p->waypoints) {
      const double fx = (w.x() - g.origin.x()) / g.resolution, fy = (w.y() - g.origin.y()) / g.resolution;
      if (!(fx >= 0.0 && fy >= 0.0 && fx < g.width && fy < g.height)) continue;  // Reach sees nothing from there
      peer_sensors_.push_back(static_cast<int32_t>(fy) * g.width + static_cast<int32_t>(fx));
    }
  }
  if (peers_ == PeerPlanUse::kFreshest) peer_union_.Update(predicted_.get(), peer_sensors_);
  if (peers_ == PeerPlanUse::kSampleBuffer) {
    for (const PeerPlan& p : plans) {
      if (p.source_id < 0 || p.source_id == robot_id_ || p.waypoints.empty()) continue;
      group_of(p.source_id).push_back(ReplayFor(p, &previous));
    }
  }
  // Invalidate cached replays that a newly seen obstacle could shadow.
  const std::vector<int32_t>& occupied = predicted_->newly_occupied();
  if (!occupied.empty()) {
    for (Replay& r : replays_) {
      if (!r.valid) continue;
      for (const int32_t c : occupied) {
        const Eigen::Vector2d q = g.CellCenter(c);
        if (q.x() >= r.lo.x() && q.y() >= r.lo.y() && q.x() <= r.hi.x() && q.y() <= r.hi.y()) {
          r.valid = false;
          break;
        }
      }
    }
  }

  if (ppi_params_.enabled) {
    const auto fresh = FreshestPeerPlans(plans, robot_id_, ctx.time_s, ppi_params_.fresh_s);
    std::vector<std::pair<int, int64_t>> signature;
    signature.reserve(fresh.size());
    for (const PeerPlan* p : fresh) signature.emplace_back(p->source_id, p->sequence);
    if (!ppi_built_ || signature != ppi_signature_) {
      ppi_.Build(g, plans, robot_id_, ctx.time_s);
      ppi_signature_ = std::move(signature);
      ppi_built_ = true;
    }
  }
  if (gi_params_.enabled) SyncClaims(plans, ctx);
}

// -- goal-level intent ------------------------------------------------------------------------

void MctsPlanner::UpdateOwnIntent() {
  own_intent_ = GoalIntent{};
  if (!gi_params_.enabled || current_plan_.empty() || belief_ == nullptr) return;
  const double radius = gi_params_.claim_radius_m > 0.0 ? gi_params_.claim_radius_m : sensor_range_m_;
  const double reach = gi_params_.reach_m > 0.0 ? gi_params_.reach_m : sensor_range_m_;
  const GridGeometry& g = belief_->geometry();
  const std::vector<int>& cells = FrontierCells();
  const std::vector<FrontierCluster>& clusters = Clusters();
  std::vector<int> cluster_of(cells.size(), -1);
  for (size_t k = 0; k < clusters.size(); ++k)
    for (int c : clusters[k].cells) {
      const auto at = std::lower_bound(cells.begin(), cells.end(), c);  // cells are in index order
      if (at != cells.end() && *at == c) cluster_of[static_cast<size_t>(at - cells.begin())] = static_cast<int>(k);
    }
  own_intent_ = MakeGoalIntent(g, cells, cluster_of, current_plan_, reach, radius,
                               std::max(0.5 * radius, 2.0 * g.resolution), gi_params_.max_points);
}

void MctsPlanner::DropClaims() {
  for (const Claim& c : claims_)
    if (c.probability >= 1.0 && !c.cells.empty()) predicted_->RemovePeerScan(c.cells);
  claims_.clear();
  claims_signature_.clear();
  claimed_area_m2_ = 0.0;
}

void MctsPlanner::SyncClaims(const std::vector<PeerPlan>& plans, const PlannerContext& ctx) {
  const std::vector<const PeerPlan*> fresh = FreshestPeerPlans(plans, robot_id_, ctx.time_s, gi_params_.fresh_s);
  std::vector<std::tuple<int, int64_t, int>> signature;
  for (const PeerPlan* p : fresh)
    if (p->has_intent && !p->intent.empty() && !p->waypoints.empty())
      signature.emplace_back(p->source_id, p->sequence, p->hop_count >= 1 ? 1 : 0);
  if (signature == claims_signature_) return;
  DropClaims();
  claims_signature_ = signature;
  const bool yield = gi_params_.yield_rule == "closer";
  const bool disc = gi_params_.region == "disc";
  const GridGeometry& g = belief_->geometry();
  for (const PeerPlan* p : fresh) {
    if (!p->has_intent || p->intent.empty() || p->waypoints.empty()) continue;
    Claim c;
    c.source = p->source_id;
    c.probability = ClaimProbability(gi_params_, p->hop_count);
    if (c.probability <= 0.0) continue;
    // The nearer robot keeps a contested point: the peer's plan passes nearer to it than this robot is.
    for (const Eigen::Vector2d& q : p->intent.points)
      if (!yield || DistanceToPlan(p->waypoints, q) < (ctx.position - q).norm()) c.points.push_back(q);
    if (c.points.empty()) continue;
    const double radius = p->intent.radius_m > 0.0 ? p->intent.radius_m : sensor_range_m_;
    if (!disc) {
      c.frontier_radius_m = 0.5 * radius;  // the sender's thinning: its cluster's cells lie this close to a point
    } else {
      GoalIntent kept;
      kept.points = c.points;
      kept.radius_m = radius;
      claim_cells_.clear();
      if (++claim_stamp_ == 0) {
        std::fill(claim_scratch_.begin(), claim_scratch_.end(), 0u);
        claim_stamp_ = 1;
      }
      ::dexplore::ClaimedCells(*belief_, kept, &claim_scratch_, claim_stamp_, &claim_cells_);
      c.cells.reserve(claim_cells_.size());
      for (const int32_t i : claim_cells_) c.cells.push_back(predicted_->IdOf(i));
      if (c.probability >= 1.0) predicted_->AddPeerScan(c.cells);  // in every rollout: marked once
      claimed_area_m2_ += static_cast<double>(c.cells.size()) * g.resolution * g.resolution;
    }
    claims_.push_back(std::move(c));
  }
}

void MctsPlanner::ApplyClaims(bool sample) {
  for (const Claim& c : claims_) {
    if (c.cells.empty() || c.probability >= 1.0) continue;  // probability 1: marked already (SyncClaims)
    // A decision without sampling (the fallback) counts a claim more likely than not.
    const bool holds = sample ? rng_->Uniform() < c.probability : c.probability >= 0.5;
    if (holds) predicted_->MarkKnown(c.cells);
  }
}

bool MctsPlanner::FrontierClaimed(const Eigen::Vector2d& p) const {
  for (const Claim& c : claims_) {
    if (c.frontier_radius_m <= 0.0) continue;
    const double r2 = c.frontier_radius_m * c.frontier_radius_m;
    for (const Eigen::Vector2d& q : c.points)
      if ((p - q).squaredNorm() <= r2) return true;
  }
  return false;
}

std::vector<int> MctsPlanner::ClaimedCells() const {
  std::vector<int> out;
  for (const Claim& c : claims_)
    for (const int32_t id : c.cells) out.push_back(predicted_->GridIndexOf(id));
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<int> MctsPlanner::ClaimedFrontierCells() const {
  std::vector<int> out;
  if (belief_ == nullptr) return out;
  const GridGeometry& g = belief_->geometry();
  for (const int c : FindFrontierCells(*belief_))
    if (FrontierClaimed(g.CellCenter(c))) out.push_back(c);
  return out;
}

int MctsPlanner::ReplayFor(const PeerPlan& plan, std::vector<Replay>* previous) {
  const auto same = [&](const Replay& r) {
    return r.source == plan.source_id && r.sequence == plan.sequence && r.source_utime == plan.source_utime &&
           r.waypoints == plan.waypoints;
  };
  for (size_t i = 0; i < replays_.size(); ++i)
    if (same(replays_[i])) return static_cast<int>(i);
  for (Replay& r : *previous) {
    if (r.source >= 0 && same(r)) {
      replays_.push_back(std::move(r));
      r.source = -1;
      return static_cast<int>(replays_.size()) - 1;
    }
  }
  Replay r;
  r.source = plan.source_id;
  r.sequence = plan.sequence;
  r.source_utime = plan.source_utime;
  r.waypoints = plan.waypoints;
  const double reach = predicted_->range_m() + 2.0 * predicted_->geometry().resolution;
  r.lo = r.hi = plan.waypoints.front();
  for (const Eigen::Vector2d& w : plan.waypoints) {
    r.lo = r.lo.cwiseMin(w);
    r.hi = r.hi.cwiseMax(w);
  }
  r.lo -= Eigen::Vector2d::Constant(reach);
  r.hi += Eigen::Vector2d::Constant(reach);
  replays_.push_back(std::move(r));
  return static_cast<int>(replays_.size()) - 1;
}

double MctsPlanner::Duration(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const {
  return params_.action_overhead_s + (to - from).norm() / robot_.speed_mps;
}

bool MctsPlanner::Feasible(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const {
  const GridGeometry& g = belief_->geometry();
  if (!g.Contains(to)) return false;
  // Every cell the segment's walk visits (a corner's side cells too) lies in the box of its
  // end cells, give or take a cell of rounding. With that box a cell wider on every side on
  // the grid and no cell occupied in its tiles of the predicted map's base (the belief as of
  // this Think or Decide's Sync), the walk cannot fail: the answer without it.
  if (predicted_ && from.allFinite() && g.Contains(from)) {
    const Eigen::Vector2i a = g.WorldToCell(from), b = g.WorldToCell(to);
    const int x0 = std::min(a.x(), b.x()) - 1, x1 = std::max(a.x(), b.x()) + 1;
    const int y0 = std::min(a.y(), b.y()) - 1, y1 = std::max(a.y(), b.y()) + 1;
    if (x0 >= 0 && y0 >= 0 && x1 < g.width && y1 < g.height && predicted_->BaseClearIn(x0, y0, x1, y1)) return true;
  }
  const OccupancyGrid& b = *belief_;
  return SegmentClear(g, from, to, [&b](int index) { return b.IsOccupied(index); });
}

bool MctsPlanner::Blacklisted(const Eigen::Vector2d& p) const {
  for (const Eigen::Vector2d& q : blacklist_)
    if ((p - q).squaredNorm() < kBlacklistRadiusM * kBlacklistRadiusM) return true;
  return false;
}

bool MctsPlanner::SampleDisplacement(const Eigen::Vector2d& from, double heading, bool unrestricted,
                                     Eigen::Vector2d* to, double* angle) {
  const double turn = params_.max_turn_deg * kDeg;
  for (int attempt = 0; attempt < params_.sample_attempts; ++attempt) {
    const double a = unrestricted ? rng_->Uniform(-M_PI, M_PI) : heading + rng_->Uniform(-turn, turn);
    const Eigen::Vector2d end = from + action_length_ * Eigen::Vector2d(std::cos(a), std::sin(a));
    if (Feasible(from, end)) {
      *to = end;
      *angle = a;
      return true;
    }
  }
  return false;
}

void MctsPlanner::RootDistances(const MctsNode* root, const std::vector<uint8_t>& inflated) {
  PathOptions options;
  options.unknown_passable = false;
  root_field_.Reset(*belief_, inflated, root->position, options);  // searched as far as it is asked
  root_dist_owner_ = root;
}

int MctsPlanner::RootCell(const Eigen::Vector2d& p) const {
  const GridGeometry& g = belief_->geometry();
  const Eigen::Vector2i c = g.WorldToCell(p);
  if (!g.InBounds(c.x(), c.y())) return -1;
  const int index = g.Index(c.x(), c.y());
  return belief_->at(index) == Cell::kFree ? index : -1;
}

float MctsPlanner::RootDistance(const Eigen::Vector2d& p) {
  const int cell = RootCell(p);
  return cell < 0 ? PathPlanner::kUnreachable : root_field_.Distance(cell);
}

bool MctsPlanner::RootReachable(const Eigen::Vector2d& p) const {
  const int cell = RootCell(p);
  return cell >= 0 && root_field_.Reachable(cell);
}

bool MctsPlanner::RootDisplacement(const Eigen::Vector2d& from, double angle, Eigen::Vector2d* end) {
  // Walk the straight segment while it stays on reachable known-free cells;
  // the action ends at the last such point.
  const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
  const double step = 0.25 * belief_->geometry().resolution;
  double good = 0.0;
  for (double s = step; s <= action_length_ + 1e-9; s += step) {
    if (!RootReachable(from + s * dir)) break;
    good = s;
  }
  if (good < params_.min_displacement_fraction * action_length_) return false;
  *end = from + good * dir;
  return true;
}

void MctsPlanner::EnsureCandidates(MctsNode* node) {
  if (node->candidates_ready) return;
  node->candidates_ready = true;
  const bool unrestricted = node->parent == nullptr;
  const bool reachable = unrestricted && params_.reachable_root_actions;
  if (reachable && root_dist_owner_ != node) RootDistances(node, kNoInflation);
  const double turn = params_.max_turn_deg * kDeg, sep = params_.sibling_min_sep_deg * kDeg;
  double angles[64];
  int accepted = 0;
  const int attempts = params_.actions_per_node * params_.sample_attempts;
  for (int i = 0; i < attempts && accepted < params_.actions_per_node; ++i) {
    const double a = unrestricted ? rng_->Uniform(-M_PI, M_PI) : node->heading_rad + rng_->Uniform(-turn, turn);
    bool apart = true;
    for (int j = 0; j < accepted && apart; ++j) apart = AngleDiff(a, angles[j]) >= sep;
    if (!apart) continue;
    Eigen::Vector2d end = node->position + action_length_ * Eigen::Vector2d(std::cos(a), std::sin(a));
    double duration = 0.0;
    if (reachable) {
      if (!RootDisplacement(node->position, a, &end)) continue;
      duration = params_.action_overhead_s + RootDistance(end) / robot_.speed_mps;
    } else if (!Feasible(node->position, end)) {
      continue;
    }
    angles[accepted++] = a;
    node->untried.push_back({end, false, duration});
  }
}

void MctsPlanner::AddFrontierActions(MctsNode* root) {
  root->frontier_ready = true;
  if (params_.frontier_actions <= 0) return;
  EnsureCandidates(root);  // frontier actions go last, so they are expanded first
  const GridGeometry& g = belief_->geometry();
  const bool reachable = params_.reachable_root_actions;
  if (reachable && root_dist_owner_ != root) RootDistances(root, kNoInflation);
  const std::vector<FrontierCluster>& clusters = Clusters();
  std::vector<std::pair<double, Eigen::Vector2d>> targets;
  if (reachable) {
    ReachableFrontierTargets(root, clusters, &targets);
  } else {
    for (const FrontierCluster& c : clusters) {
      // The centroid, unless it is blocked or far off its cluster (a ring of
      // frontier around the robot has its centroid at the robot): then the
      // member cell nearest to it.
      Eigen::Vector2d target = c.centroid;
      const Eigen::Vector2d member = g.CellCenter(c.nearest_cell_to_centroid);
      const Eigen::Vector2i cell = g.WorldToCell(target);
      if (!g.InBounds(cell.x(), cell.y()) || belief_->IsOccupied(g.Index(cell.x(), cell.y())) ||
          (target - member).norm() > 1.5)
        target = member;
      const double d = (target - root->position).norm();
      if (d < 0.5 * g.resolution + 1e-9 || Blacklisted(target)) continue;
      if (FrontierClaimed(target)) {
        ++gi_frontier_skips_;
        continue;
      }
      targets.emplace_back(d, target);
    }
  }
  std::stable_sort(targets.begin(), targets.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  const size_t count = std::min(targets.size(), static_cast<size_t>(params_.frontier_actions));
  for (size_t i = count; i-- > 0;) {
    const double duration = reachable ? params_.action_overhead_s + targets[i].first / robot_.speed_mps : 0.0;
    root->untried.push_back({targets[i].second, true, duration});
  }
}

void MctsPlanner::ReachableFrontierTargets(const MctsNode* root, const std::vector<FrontierCluster>& clusters,
                                           std::vector<std::pair<double, Eigen::Vector2d>>* targets) {
  // Each cluster's target needs only reachability: its centroid if reachable (and near a
  // member), else the reachable member nearest to the centroid (the first of equals).
  struct Candidate {
    int32_t cell;
    Eigen::Vector2d target;
  };
  const GridGeometry& g = belief_->geometry();
  std::vector<Candidate> candidates;
  for (const FrontierCluster& c : clusters) {
    Eigen::Vector2d target = c.centroid;
    int32_t cell = RootCell(target);
    const bool off_cluster = (target - g.CellCenter(c.nearest_cell_to_centroid)).norm() > 1.5;
    if (cell < 0 || !root_field_.Reachable(cell) || off_cluster) {
      cell = -1;
      double best_off = 0.0;
      for (int member : c.cells) {
        if (!root_field_.Reachable(member)) continue;
        const double off = (g.CellCenter(member) - c.centroid).squaredNorm();
        if (cell < 0 || off < best_off) {
          target = g.CellCenter(member);
          cell = member;
          best_off = off;
        }
      }
    }
    if (cell < 0 || (target - root->position).norm() < 0.5 * g.resolution + 1e-9 || Blacklisted(target)) continue;
    if (FrontierClaimed(target)) {
      ++gi_frontier_skips_;
      continue;
    }
    candidates.push_back({cell, target});
  }
  // The caller keeps the nearest frontier_actions by path length (ties in cluster order):
  // the field is searched only as far as those need.
  std::vector<int32_t> cells;
  cells.reserve(candidates.size());
  for (const Candidate& c : candidates) cells.push_back(c.cell);
  root_field_.SettleNearest(cells, static_cast<size_t>(params_.frontier_actions));
  for (const Candidate& c : candidates)
    if (root_field_.Settled(c.cell)) targets->emplace_back(root_field_.Distance(c.cell), c.target);
}

const std::vector<int>& MctsPlanner::FrontierCells() {
  if (!frontier_cells_ready_) frontier_cells_ = FindFrontierCells(*belief_);
  frontier_cells_ready_ = true;
  return frontier_cells_;
}

const std::vector<FrontierCluster>& MctsPlanner::Clusters() {
  if (!clusters_ready_) clusters_ = ClusterFrontiers(*belief_, FrontierCells());
  clusters_ready_ = true;
  return clusters_;
}

void MctsPlanner::RefreshRoot(const PlannerContext& ctx) {
  // The robot has reached the root: its children were planned optimistically
  // from afar. Keep those that are reachable now (with path durations) and
  // draw the root's candidates again from the current belief.
  const std::vector<uint8_t>& inflated = ctx.inflated != nullptr ? *ctx.inflated : kNoInflation;
  root_->position = ctx.position;
  RootDistances(root_.get(), inflated);
  auto& children = root_->children;
  children.erase(std::remove_if(children.begin(), children.end(),
                                [&](const std::unique_ptr<MctsNode>& c) {
                                  return !RootReachable(c->position) || Blacklisted(c->position);
                                }),
                 children.end());
  for (auto& c : children) c->duration_s = params_.action_overhead_s + RootDistance(c->position) / robot_.speed_mps;
  root_->untried.clear();
  root_->candidates_ready = false;
  root_->frontier_ready = false;
}

void MctsPlanner::NewRoot(const Eigen::Vector2d& position, double heading) {
  root_dist_owner_ = nullptr;
  root_ = std::make_unique<MctsNode>();
  root_->position = position;
  root_->heading_rad = heading;
  AddFrontierActions(root_.get());
}

void MctsPlanner::EnsurePeerScansAround(const Eigen::Vector2d& position) {
  if (peers_ != PeerPlanUse::kFreshest || peer_union_.active().empty()) return;
  // Every cell a scan from `position` can reach, with a cell of slack.
  const GridGeometry& g = predicted_->geometry();
  const double fx = (position.x() - g.origin.x()) / g.resolution, fy = (position.y() - g.origin.y()) / g.resolution;
  const double rc = predicted_->range_m() / g.resolution + 1.0;
  if (!(std::isfinite(fx) && std::isfinite(fy))) return;
  peer_union_.EnsureAround(predicted_.get(), static_cast<int>(std::floor(fx - rc)), static_cast<int>(std::floor(fy - rc)),
                           static_cast<int>(std::floor(fx + rc)), static_cast<int>(std::floor(fy + rc)));
}

void MctsPlanner::LogNewlyOccupied(bool new_map) {
  // Bounds the log (and the checks of NodeScanValid): past it, older caches are recomputed.
  constexpr size_t kOccupiedLogLimit = 1 << 14;
  const std::vector<int32_t>& turned = predicted_->newly_occupied();
  if (turned.empty() && !new_map) return;
  ++occupancy_generation_;
  if (new_map || occupied_log_.size() + turned.size() > kOccupiedLogLimit) {
    occupied_log_.clear();
    occupied_log_starts_.clear();
    occupied_log_base_ = occupancy_generation_;
    return;
  }
  occupied_log_starts_.push_back(occupied_log_.size());
  occupied_log_.insert(occupied_log_.end(), turned.begin(), turned.end());
}

bool MctsPlanner::NodeScanValid(const MctsNode& node) const {
  if (node.scan_generation == occupancy_generation_) return true;
  if (node.scan_generation < occupied_log_base_) return false;
  // A cell that turned occupied after the list was made shadows part of it only within reach.
  const GridGeometry& g = predicted_->geometry();
  const int cx = static_cast<int>(std::floor((node.position.x() - g.origin.x()) / g.resolution));
  const int cy = static_cast<int>(std::floor((node.position.y() - g.origin.y()) / g.resolution));
  const int reach = predicted_->reach_cells();
  const size_t from = occupied_log_starts_[static_cast<size_t>(node.scan_generation - occupied_log_base_)];
  for (size_t i = from; i < occupied_log_.size(); ++i) {
    const int c = occupied_log_[i];
    if (std::abs(c % g.width - cx) <= reach && std::abs(c / g.width - cy) <= reach) return false;
  }
  return true;
}

int MctsPlanner::SenseAtNode(MctsNode* node) {
  if (!NodeScanValid(*node)) {
    reach_scratch_.clear();
    predicted_->BeginReach();
    predicted_->Reach(node->position, &reach_scratch_);
    predicted_->ToRuns(&reach_scratch_, &node->scan_runs);
  }
  node->scan_generation = occupancy_generation_;
  return predicted_->MarkRuns(node->scan_runs);  // = Sense(node->position), see PredictedMap::Reach
}

void MctsPlanner::Accumulate(const Eigen::Vector2d& position, double duration_s, bool exposed, MctsNode* node) {
  t_s_ += duration_s;
  EnsurePeerScansAround(position);
  const int gained = node != nullptr ? SenseAtNode(node) : predicted_->Sense(position);
  if (gained > 0) ig_ += std::pow(params_.gain_discount, t_s_) * gained * cell_value_;
  if (ppi_params_.enabled && exposed) exposure_ += ppi_.At(position);
}

void MctsPlanner::ComputeReplay(Replay* replay) {
  reach_scratch_.clear();
  predicted_->BeginReach();
  for (const Eigen::Vector2d& w : replay->waypoints) predicted_->Reach(w, &reach_scratch_);
  predicted_->ToRuns(&reach_scratch_, &replay->runs);
  replay->valid = true;
}

void MctsPlanner::ReplayPeers(bool sample) {
  if (peers_ == PeerPlanUse::kFreshest) return;  // marked for every rollout already (Sync)
  for (const auto& group : peer_groups_) {
    if (group.empty()) continue;
    const int pick = sample && group.size() > 1 && peers_ == PeerPlanUse::kSampleBuffer
                         ? group[static_cast<size_t>(rng_->UniformInt(group.size()))]
                         : group.back();
    Replay& replay = replays_[static_cast<size_t>(pick)];
    if (!replay.valid) ComputeReplay(&replay);
    predicted_->MarkRuns(replay.runs);
  }
}

bool MctsPlanner::ClaimedByPeers(int cell) {
  // A frontier cell is claimed when every unknown neighbour of it will be seen
  // by a peer's plan (known in the prediction after the replays).
  const GridGeometry& g = belief_->geometry();
  const int x = cell % g.width, y = cell / g.width;
  if (peers_ == PeerPlanUse::kFreshest) peer_union_.EnsureAround(predicted_.get(), x - 1, y - 1, x + 1, y + 1);
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      if (!g.InBounds(x + dx, y + dy)) continue;
      const int n = g.Index(x + dx, y + dy);
      if (!belief_->IsKnown(n) && !predicted_->IsKnown(n)) return false;
    }
  return true;
}

void MctsPlanner::Iterate() {
  ++iterations_;
  predicted_->BeginRollout();
  ReplayPeers(true);
  if (!claims_.empty()) {
    ApplyClaims(true);
    gi_claims_sum_ += static_cast<double>(claims_.size());
    gi_claimed_area_sum_m2_ += claimed_area_m2_;
  }
  fresh_sum_ += fresh_peers_;
  fresh_relayed_sum_ += fresh_relayed_;

  t_s_ = ig_ = exposure_ = 0.0;
  MctsNode* node = root_.get();
  // The nodes the descent passes, scanned once it is known to end in an expansion: a
  // descent that dead-ends is backed up as -1 whatever it would have seen (candidates
  // depend on the belief alone, never on this rollout's scans).
  descent_.clear();
  while (true) {
    EnsureCandidates(node);
    if (!node->untried.empty()) {
      const MctsAction action = node->untried.back();
      node->untried.pop_back();
      const Eigen::Vector2d d = action.end - node->position;
      const double duration = action.duration_s > 0.0 ? action.duration_s : Duration(node->position, action.end);
      node = node->AddChild(action, std::atan2(d.y(), d.x()), duration);
      descent_.push_back(node);
      break;
    }
    if (node->children.empty()) {
      ++failed_;
      Backup(node, -1.0, 0.0, params_.gamma);
      return;
    }
    node = SelectUcb(*node, params_.exploration_c);
    descent_.push_back(node);
  }
  // A node visited this often is likely visited again: its scan is kept as runs (SenseAtNode),
  // which costs about three scans to make. Measured: 1 and 3 slower than 8; 20 and 50 alike, and
  // 7 % faster than 8 in the 5-robot episode.
  constexpr int64_t kCacheScanVisits = 20;
  for (MctsNode* n : descent_) Accumulate(n->position, n->duration_s, exposure_on_descent_, n->visits >= kCacheScanVisits ? n : nullptr);
  Eigen::Vector2d position = node->position, end;
  double heading = node->heading_rad, angle = 0.0;
  for (int step = 0; step < params_.rollout_depth; ++step) {
    if (!SampleDisplacement(position, heading, false, &end, &angle)) break;
    Accumulate(end, Duration(position, end), true);
    position = end;
    heading = angle;
  }
  double value = ig_, penalty = 0.0;  // penalty: lambda_PPI C
  if (ppi_params_.enabled) {
    penalty = ppi_params_.lambda_ppi * exposure_;
    value -= penalty;
    ++ppi_rollouts_;
    exposure_sum_ += exposure_;
    if (exposure_ > 0.0) ++ppi_nonzero_;
  }
  if (static_cast<int64_t>(rollout_log_.size()) < params_.rollout_log_limit)
    rollout_log_.push_back({time_s_, ig_ * value_area_, penalty * value_area_, exposure_});
  Backup(node, value, ig_, params_.gamma, penalty);
}

void MctsPlanner::UpdateCurrentPlan(const Eigen::Vector2d& position) {
  current_plan_.clear();
  if (!root_) return;
  current_plan_.push_back(position);
  if ((root_->position - position).norm() > 0.05) current_plan_.push_back(root_->position);
  const int room = params_.max_plan_waypoints - static_cast<int>(current_plan_.size());
  for (const MctsNode* n : GreedyBranch(*root_, room)) current_plan_.push_back(n->position);
}

void MctsPlanner::Think(const PlannerContext& ctx, int iterations) {
  if (iterations <= 0) return;
  Sync(ctx);
  root_dist_owner_ = nullptr;  // the root field lives for one call (it shares its thread's arrays)
  if (!root_) NewRoot(ctx.position, ctx.heading_rad);
  for (int i = 0; i < iterations; ++i) Iterate();
  UpdateCurrentPlan(ctx.position);
  UpdateOwnIntent();
}

Decision MctsPlanner::Decide(const PlannerContext& ctx) {
  Sync(ctx);
  ++decisions_;
  if (root_ && (root_->position - ctx.position).norm() > params_.reuse_tolerance_m) root_.reset();
  root_dist_owner_ = nullptr;
  const std::vector<uint8_t>& inflated = ctx.inflated != nullptr ? *ctx.inflated : kNoInflation;
  if (!root_) {
    root_ = std::make_unique<MctsNode>();
    root_->position = ctx.position;
    root_->heading_rad = ctx.heading_rad;
    if (params_.reachable_root_actions) RootDistances(root_.get(), inflated);
    AddFrontierActions(root_.get());
  } else if (params_.reachable_root_actions) {
    RefreshRoot(ctx);
  }
  if (!root_->frontier_ready) AddFrontierActions(root_.get());
  if (params_.reachable_root_actions) {
    // The root's candidates are new: give them the minimum number of visits.
    const int64_t start = root_->visits;
    while (root_->visits - start < params_.min_root_visits) Iterate();
  } else {
    while (root_->visits < params_.min_root_visits) Iterate();
  }

  std::vector<const MctsNode*> branch = GreedyBranch(*root_, params_.max_plan_waypoints - 1);
  pending_ = DecisionRecord{};
  if (branch.empty()) {
    ++fallback_no_branch_;
    return Logged(ctx, Fallback(ctx), "fallback", "no_branch", 0.0);
  }
  RecordRootBranches(branch.front());
  double gain_m2 = branch.front()->MeanGain() * value_area_;
  if (gain_m2 < params_.min_gain_m2 && params_.fallback_gain == "best" &&
      pending_.best_gain_m2 >= params_.min_gain_m2) {
    // The chosen branch has too little gain, another has enough: the best-valued of those.
    const MctsNode* pick = nullptr;
    for (const auto& c : root_->children)
      if (c->count > 0.0 && c->MeanGain() * value_area_ >= params_.min_gain_m2 && (!pick || c->Mean() > pick->Mean()))
        pick = c.get();
    branch = {pick};
    for (const MctsNode* n : GreedyBranch(*pick, params_.max_plan_waypoints - 2)) branch.push_back(n);
    gain_m2 = pick->MeanGain() * value_area_;
    pending_.penalty_m2 = pick->MeanPenalty() * value_area_;
  }
  if (gain_m2 < params_.min_gain_m2) {
    ++fallback_low_gain_;
    return Logged(ctx, Fallback(ctx), "fallback", "low_gain", gain_m2);
  }
  ++(branch.front()->frontier ? chose_frontier_ : chose_displacement_);
  chosen_gain_sum_m2_ += gain_m2;
  goal_distance_sum_ += (branch.front()->position - ctx.position).norm();
  Decision d;
  d.has_goal = true;
  d.goal = branch.front()->position;
  has_goal_ = true;
  goal_ = d.goal;
  d.plan.push_back(ctx.position);
  for (const MctsNode* n : branch) d.plan.push_back(n->position);
  current_plan_ = d.plan;
  const char* kind = branch.front()->frontier ? "frontier" : "displacement";
  root_ = Reroot(std::move(root_), branch.front());
  root_dist_owner_ = nullptr;
  return Logged(ctx, d, kind, "", gain_m2);
}

void MctsPlanner::RecordRootBranches(const MctsNode* chosen) {
  pending_.penalty_m2 = chosen->MeanPenalty() * value_area_;
  const MctsNode* best = nullptr;
  for (const auto& c : root_->children) {
    if (c->count <= 0.0) continue;
    if (!best || c->MeanGain() > best->MeanGain()) best = c.get();
    pending_.branches.push_back(
        {c->position, c->MeanGain() * value_area_, c->MeanPenalty() * value_area_, c->visits});
  }
  if (best == nullptr) return;
  pending_.best_gain_m2 = best->MeanGain() * value_area_;
  pending_.best_penalty_m2 = best->MeanPenalty() * value_area_;
  pending_.ppi_changed = ppi_params_.enabled && best != chosen;
  if (pending_.ppi_changed) ++ppi_changed_;
  penalty_chosen_sum_m2_ += pending_.penalty_m2;
}

Decision MctsPlanner::Logged(const PlannerContext& ctx, Decision d, const char* kind, const char* reason,
                             double gain_m2) {
  UpdateOwnIntent();  // every decision ends here: the intent follows the new plan
  DecisionRecord r = pending_;
  pending_ = DecisionRecord{};
  r.time_s = ctx.time_s;
  r.kind = d.has_goal ? kind : "none";
  r.reason = reason;
  r.gain_m2 = gain_m2;
  if (d.has_goal) {
    r.goal = d.goal;
    r.goal_distance_m = (d.goal - ctx.position).norm();
  }
  log_.push_back(std::move(r));
  return d;
}

Decision MctsPlanner::Fallback(const PlannerContext& ctx) {
  ++fallbacks_;
  has_goal_ = false;
  root_.reset();
  current_plan_.clear();
  Decision d;
  // Corner-only frontier cells (an obstacle's unobservable inside) and cells the
  // robot already stood on can never be resolved by going there again.
  const GridGeometry& geometry = belief_->geometry();
  if (stood_on_.size() != static_cast<size_t>(geometry.size())) stood_on_.assign(static_cast<size_t>(geometry.size()), 0);
  const Eigen::Vector2i here = geometry.WorldToCell(ctx.position);
  if (geometry.InBounds(here.x(), here.y())) stood_on_[static_cast<size_t>(geometry.Index(here.x(), here.y()))] = 1;
  std::vector<int> frontier = OpenFrontierCells(*belief_, FrontierCells());
  frontier.erase(std::remove_if(frontier.begin(), frontier.end(),
                                [&](int c) { return stood_on_[static_cast<size_t>(c)] != 0; }),
                 frontier.end());
  if (frontier.empty()) {
    ++no_goal_;
    return d;
  }
  const std::vector<uint8_t>& inflated = ctx.inflated != nullptr ? *ctx.inflated : kNoInflation;
  const GridGeometry& g = belief_->geometry();
  // The nearest frontier no peer's plan is about to cover (coordination also
  // when the tree finds nothing); the nearest of all if peers cover them all.
  predicted_->BeginRollout();
  ReplayPeers(false);
  ApplyClaims(false);
  FallbackFrontierQuery query;
  query.min_distance_m = params_.fallback_min_distance_m;
  query.first_radius_m = kFallbackFirstRadiusM;
  query.excluded = [&](int c) { return Blacklisted(g.CellCenter(c)); };
  query.claimed = [&](int c) { return ClaimedByPeers(c) || FrontierClaimed(g.CellCenter(c)); };
  const int best = NearestFallbackFrontier(&paths_, *belief_, inflated, ctx.position, PathOptions{}, frontier, query,
                                           &frontier_rank_);
  if (best < 0) {
    ++no_goal_;
    return d;
  }
  d.has_goal = true;
  d.goal = g.CellCenter(best);
  has_goal_ = true;
  goal_ = d.goal;
  d.plan = {ctx.position, d.goal};
  current_plan_ = d.plan;
  const Eigen::Vector2d dir = d.goal - ctx.position;
  NewRoot(d.goal, dir.squaredNorm() > 0.0 ? std::atan2(dir.y(), dir.x()) : ctx.heading_rad);
  return d;
}

bool MctsPlanner::GoalExhausted(const PlannerContext& ctx) {
  if (!params_.replan_exhausted_goals || !has_goal_ || predicted_ == nullptr || ctx.belief == nullptr ||
      !(ctx.belief->geometry() == predicted_->geometry()))
    return false;
  if ((goal_ - ctx.position).norm() < 1e-6) return false;
  // The predicted map's base is the belief of the last Think/Decide (at most a step old);
  // Reach answers for that belief alone (the peers' plans do not exhaust a goal).
  if (predicted_->ReachesUnknown(goal_)) return false;
  ++exhausted_;
  has_goal_ = false;
  return true;
}

void MctsPlanner::OnGoalUnreachable(const Eigen::Vector2d& goal) {
  // Any report blacklists its point: a late one about an earlier goal still
  // says that point cannot be reached.
  ++unreachable_;
  blacklist_.push_back(goal);
  if (blacklist_.size() > 32) blacklist_.erase(blacklist_.begin());
  // The goal and the tree (rooted at it since the decision) are given up only
  // if this report blacklists the last decision's goal too; a late one leaves
  // both to the goal the agent still drives to. Not gated on has_goal_: the
  // agent's own reports (no path to its goal) are exactly goal_, and must
  // always reset, as before late reports existed.
  if ((goal - goal_).squaredNorm() >= kBlacklistRadiusM * kBlacklistRadiusM) return;
  has_goal_ = false;
  root_.reset();
}

std::map<std::string, double> MctsPlanner::Diagnostics() const {
  std::map<std::string, double> out = {
      {"iterations", static_cast<double>(iterations_)},
      {"fresh_peer_plans_sum", fresh_sum_},
      {"fresh_relayed_plans_sum", fresh_relayed_sum_},
      {"ppi_changed_decisions", static_cast<double>(ppi_changed_)},
      {"chosen_penalty_sum_m2", penalty_chosen_sum_m2_},
      {"ppi_rollouts", static_cast<double>(ppi_rollouts_)},
      {"ppi_exposure_sum", exposure_sum_},
      {"ppi_nonzero_rollouts", static_cast<double>(ppi_nonzero_)},
      {"failed_iterations", static_cast<double>(failed_)},
      {"decisions", static_cast<double>(decisions_)},
      {"fallbacks", static_cast<double>(fallbacks_)},
      {"decisions_displacement", static_cast<double>(chose_displacement_)},
      {"decisions_frontier", static_cast<double>(chose_frontier_)},
      {"fallback_low_gain", static_cast<double>(fallback_low_gain_)},
      {"fallback_no_branch", static_cast<double>(fallback_no_branch_)},
      {"decisions_no_goal", static_cast<double>(no_goal_)},
      {"goals_unreachable", static_cast<double>(unreachable_)},
      {"goals_exhausted", static_cast<double>(exhausted_)},
      {"chosen_gain_sum_m2", chosen_gain_sum_m2_},
      {"goal_distance_sum_m", goal_distance_sum_},
  };
  if (gi_params_.enabled) {
    out["gi_claims_sum"] = gi_claims_sum_;
    out["gi_claimed_area_sum_m2"] = gi_claimed_area_sum_m2_;
    out["gi_frontier_skips"] = static_cast<double>(gi_frontier_skips_);
  }
  return out;
}

}  // namespace dexplore
