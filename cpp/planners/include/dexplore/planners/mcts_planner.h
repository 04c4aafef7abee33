#pragma once
/// @file mcts_planner.h
/// The MCTS / DMCE exploration planner (docs/design.md section 2 and Appendix A),
/// with DMCE peer-plan replay and the PPI exposure penalty.

#include <Eigen/Core>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <unordered_map>
#include <vector>

#include "dexplore/common/param_list.h"
#include "dexplore/common/method_traits.h"
#include "dexplore/intent/goal_intent.h"
#include "dexplore/intent/ppi_field.h"
#include "dexplore/navigation/frontiers.h"
#include "dexplore/navigation/lazy_distance_field.h"
#include "dexplore/navigation/path_planner.h"
#include "dexplore/planners/mcts_tree.h"
#include "dexplore/planners/planner.h"
#include "dexplore/planners/peer_scan_union.h"
#include "dexplore/planners/predicted_map.h"

namespace dexplore {

/// Parameters of the MCTS/DMCE planner (defaults of docs/design.md Appendix A).
struct MctsParams {
  double gamma = 0.8;               ///< discount of the UCT statistics per visit
  double exploration_c = 0.2;       ///< UCB exploration constant c
  int actions_per_node = 6;         ///< displacement actions sampled per node
  /// Displacement length, metres; 0 = 12 belief cells (6 m at 0.5 m, 3 m at
  /// the 0.25 m urban resolution).
  double action_length_m = 0.0;
  double sibling_min_sep_deg = 15.0;  ///< siblings at least this far apart, degrees
  double max_turn_deg = 90.0;       ///< below the root: within +-this of the node's heading, degrees
  int frontier_actions = 3;         ///< root actions to the centroids of the nearest frontier clusters
  int rollout_depth = 5;            ///< random displacements after the expanded node
  int rollout_beams = 90;           ///< beams of the simulated (optimistic) sensor
  double rollout_range_m = 0.0;     ///< simulated sensor range, metres; 0 = the robot's lidar range
  double gain_discount = 0.9;       ///< information gain discounted by this^t (t = seconds from now)
  double action_overhead_s = 1.0;   ///< action duration = this + distance / speed, seconds
  int min_root_visits = 48;         ///< Decide() tops up iterations until the root has this many visits
  /// Think in batches this often, seconds (0 = every step). Each Think() first
  /// syncs with the belief and the peers' plans, so fewer, larger batches cost less.
  double think_period_s = 0.5;
  /// Newly known area worth a value of 1, m^2; 0 = the area of the robot's
  /// belief map, i.e. the value is the known fraction of the robot's own map,
  /// V(M) = 1 - H_rel(M), as in the seed and DMCE's code (whose robot map
  /// spans the whole world). A fixed area (e.g. 10000) makes values
  /// independent of the map's size instead.
  double value_area_m2 = 0.0;
  double min_gain_m2 = 10.0;        ///< best plan's expected new area below this, m^2: nearest-frontier fallback
  int max_plan_waypoints = 12;      ///< longest plan shared with peers (start included)
  double reuse_tolerance_m = 1.0;   ///< the tree is reused if the robot is this close to its root, metres
  double peer_fresh_s = 5.0;        ///< a peer plan this young (seconds) counts as fresh (freshest-plan replay, diagnostics)
  int sample_attempts = 12;         ///< tries per random rollout displacement
  double fallback_min_distance_m = 1.0;  ///< the fallback frontier is at least this far (path length), metres
  /// true: the root's actions (the ones the robot executes) end on known-free
  /// cells reachable through known free space, a displacement is cut short
  /// where known free space ends, and their durations use the path length.
  /// false: DMCE's reference rule, straight segments through unknown space
  /// with straight-line durations (see docs/planner-investigation.md).
  bool reachable_root_actions = true;
  /// A cut-short root displacement must keep at least this fraction of the action length.
  double min_displacement_fraction = 0.5;
  /// Decide again, before arriving, once nothing unknown is left in sensor
  /// range of the goal (false: DMCE's rule, drive on until the goal is reached).
  bool replan_exhausted_goals = true;
  /// Peer replay: "" = the method's own (dmce, dmce+ppi: DMCE's buffer; +mh: the
  /// freshest plan per source), "buffer" = one of the last gossip.buffer_per_peer
  /// plans per peer, drawn each iteration, any age (DMCE's DMCTSPlanner),
  /// "freshest" = each source's newest plan while it is at most T_c old. The
  /// plan store follows (common/method_traits.h StoresLatestPerSource).
  std::string peer_replay;
  /// What the fallback rule compares with min_gain_m2: "chosen" = the gain of
  /// the branch chosen by value (DMCE: the plan it would execute), "best" = the
  /// highest gain of any root branch; with "best", a chosen branch below the
  /// threshold is replaced by the best-valued root branch that reaches it.
  std::string fallback_gain = "chosen";
  /// Keep (time, IG, exposure) of up to this many rollouts (RolloutLog(); 0 = none).
  int rollout_log_limit = 0;

  /// The member list (common/param_list.h); config group "mcts".
  template <class V>
  static void Fields(V&& v) {
    using P = MctsParams;
    v("gamma", &P::gamma, "unitless", "discount of the UCT statistics per visit", InRange(0, 1, "(]"));
    v("exploration_c", &P::exploration_c, "unitless", "UCB exploration constant c", AtLeast(0));
    v("actions_per_node", &P::actions_per_node, "count", "displacement actions sampled per node", InRange(1, 64));
    v("action_length_m", &P::action_length_m, "metres",
      "displacement length; 0 = 12 belief cells (6 m at 0.5 m, 3 m at 0.25 m)", AtLeast(0).Because("0 = auto"));
    v("sibling_min_sep_deg", &P::sibling_min_sep_deg, "degrees", "minimum angle between sibling actions",
      InRange(0, 180, "[)"));
    v("max_turn_deg", &P::max_turn_deg, "degrees", "below the root, actions within +- this of the node's heading",
      InRange(0, 180, "(]"));
    v("frontier_actions", &P::frontier_actions, "count", "root actions to the nearest frontier-cluster centroids",
      InRange(0, 64));
    v("rollout_depth", &P::rollout_depth, "count", "random displacements after the new node", InRange(0, 100));
    v("rollout_beams", &P::rollout_beams, "count", "beams of the simulated rollout sensor", InRange(1, 100000));
    v("rollout_range_m", &P::rollout_range_m, "metres", "simulated sensor range; 0 = the robot's lidar range",
      AtLeast(0).Because("0 = lidar range"));
    v("gain_discount", &P::gain_discount, "unitless", "gain discounted by this^t (t in seconds)",
      InRange(0, 1, "(]"));
    v("action_overhead_s", &P::action_overhead_s, "seconds", "action duration = this + distance / speed",
      AtLeast(0));
    v("think_period_s", &P::think_period_s, "seconds",
      "think in batches this often, with the iterations granted since (0 = every step)", InRange(0, 10));
    v("min_root_visits", &P::min_root_visits, "count", "a decision tops up iterations to this many root visits",
      InRange(1, 1000000));
    v("value_area_m2", &P::value_area_m2, "m^2",
      "newly known area worth a value of 1; 0 = the belief map's area (value = known fraction of the own map, "
      "as the seed and DMCE)",
      AtLeast(0).Because("0 = the map's area"));
    v("min_gain_m2", &P::min_gain_m2, "m^2",
      "best plan's expected new area below this falls back to the nearest frontier", Finite());
    v("max_plan_waypoints", &P::max_plan_waypoints, "count", "longest shared plan incl. start", InRange(2, 64));
    v("reuse_tolerance_m", &P::reuse_tolerance_m, "metres",
      "the tree is reused if the robot is this close to its root", AtLeast(0));
    v("peer_fresh_s", &P::peer_fresh_s, "seconds",
      "peer plans this young count as fresh (freshest-plan replay, diagnostics)", AtLeast(0));
    v("sample_attempts", &P::sample_attempts, "count", "tries per random displacement", InRange(1, 1000));
    v("fallback_min_distance_m", &P::fallback_min_distance_m, "metres",
      "the fallback frontier is at least this far (path length)", AtLeast(0));
    v("reachable_root_actions", &P::reachable_root_actions, "bool",
      "root actions end on reachable known-free cells, durations by path length (false: DMCE's straight lines "
      "through unknown space)",
      Any());
    v("min_displacement_fraction", &P::min_displacement_fraction, "unitless",
      "a cut-short root displacement keeps at least this fraction of the action length", InRange(0, 1, "(]"));
    v("replan_exhausted_goals", &P::replan_exhausted_goals, "bool",
      "decide again once nothing unknown is left in sensor range of the goal (false: DMCE, drive on to the goal)",
      Any());
    v("peer_replay", &P::peer_replay, "",
      "\"\" (the method's own), buffer (DMCE: one of the last plans per peer, any age) or freshest (newest per "
      "source within T_c)",
      OneOf({"", "buffer", "freshest"}, "\"\" (the method's own), buffer or freshest"));
    v("fallback_gain", &P::fallback_gain, "",
      "fallback when this gain is below min_gain_m2: chosen (the chosen branch's, DMCE) or best (any root branch's)",
      OneOf({"chosen", "best"}, "chosen or best"));
    v("rollout_log_limit", &P::rollout_log_limit, "count", "keep IG and exposure of up to this many rollouts",
      InRange(0, 100000000));
  }
  /// @throws std::invalid_argument naming the first out-of-range field.
  void Validate() const { ValidateFields(*this, "mcts"); }
};

/// Anytime MCTS over displacement actions. Each iteration: clear the
/// predicted map, replay one plan per peer into it (simulated sensing at
/// every waypoint), descend the tree by discounted UCT, expand one untried
/// action, roll out `rollout_depth` random feasible displacements with
/// optimistic sensing at each action end, and back up R = IG - lambda_PPI C
/// (IG: discounted known-fraction gain; C: PPI exposure at the action ends;
/// -1 if the iteration found no feasible action). The budget is counted in
/// iterations only, so given the same contexts and Rng stream the planner is
/// deterministic.
///
/// Diagnostics() keys (sums, so the episode can add them over robots):
/// "iterations", "fresh_peer_plans_sum" (fresh peer plans available, summed
/// over iterations), "ppi_rollouts", "ppi_exposure_sum", "ppi_nonzero_rollouts",
/// "failed_iterations", "decisions", "fallbacks".
class MctsPlanner final : public Planner {
 public:
  /// @throws std::invalid_argument on invalid parameters.
  MctsPlanner(const MctsParams& params, const PpiParams& ppi, PeerPlanUse peers, const RobotParams& robot,
              int robot_id, std::string name = "mcts", const GoalIntentParams& gi = {});

  std::string name() const override { return name_; }
  void Think(const PlannerContext& ctx, int iterations) override;
  double think_period_s() const override { return params_.think_period_s; }
  Decision Decide(const PlannerContext& ctx) override;
  std::vector<Eigen::Vector2d> CurrentPlan() const override { return current_plan_; }
  bool SharesIntent() const override { return gi_params_.enabled; }
  /// gi.enabled: the frontier clusters the current plan heads into (goal_intent.h MakeGoalIntent).
  GoalIntent CurrentIntent() const override { return own_intent_; }
  /// Blacklists `goal` (1 m around it; the last 32 reports are kept). Gives up
  /// the last decision's goal and the tree only if that goal is within the 1 m:
  /// a late report about an earlier goal changes nothing else.
  void OnGoalUnreachable(const Eigen::Vector2d& goal) override;
  /// With mcts.replan_exhausted_goals: true once an optimistic scan from the
  /// goal would see no unknown cell (the goal's surroundings became known on the way).
  bool GoalExhausted(const PlannerContext& ctx) override;
  std::map<std::string, double> Diagnostics() const override;
  const std::vector<DecisionRecord>& DecisionLog() const override { return log_; }
  const std::vector<RolloutRecord>& RolloutLog() const override { return rollout_log_; }
  /// Newly known area worth a value of 1 in use, m^2 (after the 0 = map area rule).
  double value_area_m2() const { return value_area_; }

  const MctsParams& params() const { return params_; }
  const PpiParams& ppi_params() const { return ppi_params_; }
  const GoalIntentParams& gi_params() const { return gi_params_; }
  /// The grid cells of the peers' claims in force since the last Think/Decide (gi.enabled).
  std::vector<int> ClaimedCells() const;
  /// The frontier cells of its belief that the peers' frontier claims in force strike
  /// (gi.region "frontier"; grid indices, ascending; empty before the first Think/Decide).
  std::vector<int> ClaimedFrontierCells() const;
  PeerPlanUse peer_plan_use() const { return peers_; }
  /// The tree (null before the first Think/Decide or after a reset).
  const MctsNode* root() const { return root_.get(); }
  /// The PPI field of the last Think/Decide (empty unless PPI is enabled).
  const PpiField& ppi_field() const { return ppi_; }
  int64_t iterations() const { return iterations_; }
  /// Displacement length in use, metres (after the 0 = auto rule).
  double action_length_m() const { return action_length_; }

 private:
  void Sync(const PlannerContext& ctx);
  void RootDistances(const MctsNode* root, const std::vector<uint8_t>& inflated);
  /// p's cell if it lies on the grid and is known free now, else -1.
  int RootCell(const Eigen::Vector2d& p) const;
  /// The path length from the root to p's cell through known free space (the root field's
  /// entry), kUnreachable off the grid or on a cell that is not known free now.
  float RootDistance(const Eigen::Vector2d& p);
  /// Whether RootDistance(p) is finite (needs no search).
  bool RootReachable(const Eigen::Vector2d& p) const;
  bool RootDisplacement(const Eigen::Vector2d& from, double angle, Eigen::Vector2d* end);
  void RefreshRoot(const PlannerContext& ctx);
  void NewRoot(const Eigen::Vector2d& position, double heading);
  void AddFrontierActions(MctsNode* root);
  /// AddFrontierActions' targets with the root field: every cluster's target (reachable,
  /// not at the root, not blacklisted, not claimed), each with its path length, as far as
  /// the frontier_actions nearest of them need (the rest are left out).
  void ReachableFrontierTargets(const MctsNode* root, const std::vector<FrontierCluster>& clusters,
                                std::vector<std::pair<double, Eigen::Vector2d>>* targets);
  void EnsureCandidates(MctsNode* node);
  bool Feasible(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const;
  bool SampleDisplacement(const Eigen::Vector2d& from, double heading, bool unrestricted, Eigen::Vector2d* to,
                          double* angle);
  double Duration(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const;
  bool Blacklisted(const Eigen::Vector2d& p) const;
  void Iterate();
  /// Replays one plan per peer into the predicted map (sampled from its buffer, or its newest).
  void ReplayPeers(bool sample);
  bool ClaimedByPeers(int cell);
  // One step of a rollout's trajectory: its discounted gain (a scan from `position`, or a tree
  // node's cached scan list when `node` is given) and its PPI exposure.
  void Accumulate(const Eigen::Vector2d& position, double duration_s, bool exposed, MctsNode* node = nullptr);
  // A descent's scan from a tree node, through its cached Reach() list (see MctsNode::scan_cells).
  int SenseAtNode(MctsNode* node);
  bool NodeScanValid(const MctsNode& node) const;
  void LogNewlyOccupied(bool new_map);  // after each Reset of the predicted map
  /// The root branches' gains and penalties for the decision record (and "best" fallback rule).
  void RecordRootBranches(const MctsNode* chosen);
  void UpdateCurrentPlan(const Eigen::Vector2d& position);
  // Goal intent: this robot's, from its current plan; and the fresh peers' claims, rebuilt
  // when their plans change, marked in the predicted map (ApplyClaims: those below 1 per rollout).
  void UpdateOwnIntent();
  void SyncClaims(const std::vector<PeerPlan>& plans, const PlannerContext& ctx);
  void DropClaims();
  void ApplyClaims(bool sample);
  bool FrontierClaimed(const Eigen::Vector2d& p) const;
  Decision Fallback(const PlannerContext& ctx);
  Decision Logged(const PlannerContext& ctx, Decision d, const char* kind, const char* reason, double gain_m2);
  std::vector<DecisionRecord> log_;
  std::vector<RolloutRecord> rollout_log_;
  DecisionRecord pending_;  // the root-branch fields of the decision being made
  double time_s_ = 0.0;     // sim time of the last Think/Decide

  MctsParams params_;
  PpiParams ppi_params_;
  PeerPlanUse peers_;
  RobotParams robot_;
  int robot_id_;
  std::string name_;
  double action_length_ = 6.0;

  // valid during one Think/Decide call
  const OccupancyGrid* belief_ = nullptr;
  Rng* rng_ = nullptr;
  /// A peer plan's replay as the runs of cells it makes known (exact while no
  /// cell within its scans' reach turns occupied; see PredictedMap::Reach).
  struct Replay {
    int source = -1;
    int64_t sequence = 0;
    int64_t source_utime = 0;  // with source and sequence: the plan's identity
    std::vector<Eigen::Vector2d> waypoints;
    Eigen::Vector2d lo, hi;  // bounding box of the scans, metres
    bool valid = false;
    std::vector<PredictedMap::IdRun> runs;  // PredictedMap::Reach of the waypoints, as runs (ToRuns)
  };
  int ReplayFor(const PeerPlan& plan, std::vector<Replay>* previous);
  void ComputeReplay(Replay* replay);
  // kFreshest: the sensor cells of the peers' freshest plans, and their scans marked for every rollout.
  std::vector<int32_t> peer_sensors_;
  PeerScanUnion peer_union_;
  void EnsurePeerScansAround(const Eigen::Vector2d& position);  // before reading the map there
  std::vector<Replay> replays_;
  std::vector<std::vector<int>> peer_groups_;  // per source: indices into replays_ to sample from
  int fresh_peers_ = 0;
  int fresh_relayed_ = 0;  // of those, received through a relay (hop count >= 1)
  double value_area_ = 10000.0;  // m^2 worth a value of 1 (params_.value_area_m2, or the map's area)
  bool exposure_on_descent_ = true;  // ppi.exposure_steps == "trajectory"

  std::unique_ptr<PredictedMap> predicted_;
  PpiField ppi_;
  std::vector<std::pair<int, int64_t>> ppi_signature_;
  bool ppi_built_ = false;
  std::unique_ptr<MctsNode> root_;
  std::vector<Eigen::Vector2d> current_plan_;
  bool has_goal_ = false;
  Eigen::Vector2d goal_ = Eigen::Vector2d::Zero();  // goal of the last decision
  std::vector<Eigen::Vector2d> blacklist_;
  std::vector<uint8_t> stood_on_;  // per cell: the robot fell back while standing there
  PathPlanner paths_;
  std::vector<int32_t> frontier_rank_;  // NearestFallbackFrontier's scratch
  LazyDistanceField root_field_;              // path length from the root through known free space, metres
  const MctsNode* root_dist_owner_ = nullptr;  // the root root_field_ was started for, in this Think/Decide
  // The belief's frontier cells and clusters, computed at most once between two Syncs (a
  // fallback decision asks for them three times, and the belief cannot change in between).
  const std::vector<int>& FrontierCells();
  const std::vector<FrontierCluster>& Clusters();
  std::vector<int> frontier_cells_;
  std::vector<FrontierCluster> clusters_;
  bool frontier_cells_ready_ = false, clusters_ready_ = false;

  // per-iteration accumulators
  double t_s_ = 0.0, ig_ = 0.0, exposure_ = 0.0;
  std::vector<MctsNode*> descent_;  // scratch: the nodes one iteration's descent passes
  std::vector<int32_t> reach_scratch_;  // scratch: a Reach() list (a node's, a replay's) before ToRuns
  // Tree nodes' cached scans stay exact until a cell within a scan's reach turns occupied (a
  // known cell never becomes unknown, an occupied one never free): the cells that turned
  // occupied, per Sync that had any (a generation), since generation occupied_log_base_.
  int64_t occupancy_generation_ = 0, occupied_log_base_ = 0;
  std::vector<int32_t> occupied_log_;         // grid indices, generation after generation
  std::vector<size_t> occupied_log_starts_;   // [k]: where generation occupied_log_base_ + 1 + k starts
  double cell_value_ = 0.0;  // value of one newly known cell (res^2 / value_area_m2)

  int64_t iterations_ = 0, failed_ = 0, decisions_ = 0, fallbacks_ = 0;
  // why decisions went the way they did (the "decisions_*" / "fallback_*" diagnostics)
  int64_t chose_displacement_ = 0, chose_frontier_ = 0, fallback_low_gain_ = 0, fallback_no_branch_ = 0,
          no_goal_ = 0, unreachable_ = 0, exhausted_ = 0;
  double chosen_gain_sum_m2_ = 0.0, goal_distance_sum_ = 0.0;
  double fresh_sum_ = 0.0, fresh_relayed_sum_ = 0.0, exposure_sum_ = 0.0, penalty_chosen_sum_m2_ = 0.0;
  int64_t ppi_changed_ = 0;
  int64_t ppi_rollouts_ = 0, ppi_nonzero_ = 0;

  GoalIntentParams gi_params_;
  double sensor_range_m_ = 8.0;  // the lidar's range (gi's 0 = lidar range rules)
  GoalIntent own_intent_;
  struct Claim {
    int source = -1;
    double probability = 1.0;        // share of rollouts it holds in (ClaimProbability)
    std::vector<int32_t> cells;      // region disc: predicted-map ids of its unknown cells
    std::vector<Eigen::Vector2d> points;  // the points that count (after the yield rule)
    double frontier_radius_m = 0.0;  // region frontier: frontier cells this close to a point are claimed
  };
  std::vector<Claim> claims_;
  std::vector<std::tuple<int, int64_t, int>> claims_signature_;  // (source, sequence, hop_count >= 1)
  std::vector<uint32_t> claim_scratch_;
  uint32_t claim_stamp_ = 0;
  std::vector<int32_t> claim_cells_;  // scratch (grid indices)
  double claimed_area_m2_ = 0.0;  // of the claims in force (region disc)
  double gi_claims_sum_ = 0.0, gi_claimed_area_sum_m2_ = 0.0;
  int64_t gi_frontier_skips_ = 0;
};

}  // namespace dexplore
