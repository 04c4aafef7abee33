#pragma once
/// @file episode.h
/// One deterministic multi-robot exploration episode: N kinematic robots step
/// along their paths in fixed time steps, scan, merge maps with robots they
/// can talk to, exchange plans through the method's comms layer, and the
/// episode accumulates the metrics of docs/design.md section 4.

#include <Eigen/Core>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dexplore/gossip/comms.h"
#include "dexplore/metrics/coverage_tracker.h"
#include "dexplore/navigation/path_planner.h"
#include "dexplore/planners/method_params.h"
#include "dexplore/planners/planner.h"
#include "dexplore/sensing/lidar.h"
#include "dexplore/sensing/radio.h"

namespace dexplore {

struct EpisodeParams {
  double dt_s = 0.1;                 ///< fixed time step, seconds
  double duration_s = 450.0;         ///< time limit, seconds
  double stop_coverage = 0.99;       ///< coverage saturation: stop once coverage >= this (1 = only when complete)
  double sample_period_s = 1.0;      ///< time-series sampling period, seconds
  double map_share_period_s = 1.0;   ///< robots in radio range merge maps this often, seconds
  double start_area_m = 5.0;         ///< side of the square start area, metres
  int iterations_per_s = 100;        ///< planner budget: iterations per simulated second per robot
  double stuck_timeout_s = 10.0;     ///< no progress for this long: ask for a new decision
  double trajectory_period_s = 0.5;  ///< trajectory recording period, seconds
  double idle_retry_s = 1.0;         ///< a robot whose planner gave no goal asks again after this, seconds
  /// Unrestricted communication for maps: every robot's map merges with every
  /// other's at each share, in radio range or not (set by dmce-global).
  bool share_maps_globally = false;
  /// Resolution of the robots' belief maps (scan insertion, planning, paths),
  /// metres; independent of the ground truth's. 0 = automatic: half the robot
  /// diameter, at most 0.5 m (0.5 m for the default 1 m robot, 0.25 m for the
  /// 0.5 m urban robot), never finer than the ground truth.
  double planning_resolution_m = 0.0;
  RadioParams radio;
  RobotParams robot;
  /// @throws std::invalid_argument naming the first out-of-range field.
  void Validate() const;
};

/// The belief-map resolution an episode uses for a ground truth of
/// `truth_resolution_m` (see EpisodeParams::planning_resolution_m).
/// @throws std::invalid_argument if an explicit value is finer than the truth.
double PlanningResolution(const EpisodeParams& params, double truth_resolution_m);

/// The belief grid over the same extent as `truth` at `resolution_m`: same
/// origin, cells rounded up so the whole truth is covered.
GridGeometry BeliefGeometry(const GridGeometry& truth, double resolution_m);

/// One robot as the episode keeps it.
struct RobotState {
  int id = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< metres
  Eigen::Vector2d start = Eigen::Vector2d::Zero();     ///< metres
  double heading_rad = 0.0;
  bool has_goal = false;
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> path;   ///< remaining cell centres to the goal
  size_t path_next = 0;                ///< index of the next path point
  double last_decision_s = -1e9;
  double next_decision_allowed_s = 0.0;  ///< idle robots retry only from then
  double last_progress_s = 0.0;        ///< last time the remaining path to the goal got shorter than ever before
  double best_remaining_m = 0.0;       ///< shortest remaining path length to the current goal so far, metres
  double distance_m = 0.0;             ///< travelled so far
  double idle_s = 0.0;                 ///< time spent without a goal (waiting for a decision), seconds
  std::vector<Eigen::Vector2d> trajectory;  ///< sampled every trajectory_period_s
  std::vector<Eigen::Vector2d> last_plan;   ///< latest Decision::plan (for pictures)
  int64_t decisions = 0;
};

/// Builds the planner of one robot.
using PlannerFactory = std::function<std::unique_ptr<Planner>(int robot_id)>;

class Episode {
 public:
  /// `truth` holds only free/occupied cells; `starts` are the robots' start
  /// positions (metres, free cells). `comms` may be null (no plan exchange).
  /// @throws std::invalid_argument on invalid params, no robots, more than
  /// 64 robots, or a start outside the map or not on a free cell.
  Episode(OccupancyGrid truth, std::vector<Eigen::Vector2d> starts, const EpisodeParams& params,
          const PlannerFactory& make_planner, std::unique_ptr<CommsLayer> comms, uint64_t seed);
  ~Episode();

  /// Advances one time step.
  void Step();
  /// Steps until time >= t_s (or the episode is done).
  void RunUntil(double t_s);
  /// Time limit reached or coverage >= stop_coverage.
  bool done() const;

  double time_s() const { return time_s_; }
  int num_robots() const { return static_cast<int>(robots_.size()); }
  const EpisodeParams& params() const { return params_; }
  /// Ground truth, at its own resolution (coverage and the explorable set live on it).
  const OccupancyGrid& truth() const { return truth_; }
  /// Geometry of every robot's belief map (the planning resolution).
  const GridGeometry& belief_geometry() const { return belief_geometry_; }
  const OccupancyGrid& belief(int robot) const { return beliefs_.at(robot); }
  /// Union of all beliefs (the team's map).
  OccupancyGrid TeamMap() const;
  const RobotState& robot(int id) const { return robots_.at(id); }
  const CoverageTracker& coverage() const { return coverage_; }
  const Planner& planner(int id) const { return *planners_.at(id); }
  const CommsLayer* comms() const { return comms_.get(); }
  /// For installing a relay policy between steps; null if the method shares no plans.
  CommsLayer* mutable_comms() { return comms_.get(); }
  /// The peer plans robot `robot` holds now (empty if the method shares none).
  const std::vector<PeerPlan>& PeerPlans(int robot);

  /// Sampled time series: times (s), coverage, and knowledge per robot.
  const std::vector<double>& sample_times() const { return sample_times_; }
  const std::vector<double>& coverage_series() const { return coverage_series_; }
  const std::vector<std::vector<double>>& knowledge_series() const { return knowledge_series_; }

  /// Scalar metrics of docs/design.md section 4 (t90_s / t95_s negative if not
  /// reached), plus summed planner diagnostics.
  std::map<std::string, double> Metrics() const;

 private:
  void SenseAll();
  void ShareMaps();
  void UpdateNeighbors();
  void DecideIfNeeded(int id);
  void Move(int id);
  void Sample();
  PlannerContext ContextFor(int id);

  OccupancyGrid truth_;
  EpisodeParams params_;
  GridGeometry belief_geometry_;
  bool fine_truth_ = false;       // truth finer than the beliefs: lidar on the truth, scans inserted by range
  OccupancyGrid lidar_scratch_;   // truth-sized grid the fine lidar writes into (only its observed cells count)
  std::vector<double> ranges_;
  std::vector<float> ranges_f_;
  /// Per belief cell: explorable truth cells whose centre lies in it (knowledge weights).
  std::vector<uint32_t> knowledge_weights_;
  double KnowledgeOf(int robot) const;
  std::vector<OccupancyGrid> beliefs_;
  std::vector<std::vector<uint8_t>> inflated_;
  std::vector<bool> inflated_dirty_;
  std::vector<RobotState> robots_;
  std::vector<std::unique_ptr<Planner>> planners_;
  std::vector<Rng> rngs_;
  std::unique_ptr<CommsLayer> comms_;
  Lidar lidar_;
  CoverageTracker coverage_;
  PathPlanner paths_;
  std::vector<std::vector<int>> neighbors_;
  std::vector<std::vector<Eigen::Vector2d>> neighbor_positions_;
  std::vector<int32_t> observed_;
  double time_s_ = 0.0;
  int64_t step_ = 0;
  double next_sample_s_ = 0.0;
  double next_share_s_ = 0.0;
  double next_trajectory_s_ = 0.0;
  double iteration_carry_ = 0.0;
  std::vector<double> sample_times_, coverage_series_;
  std::vector<std::vector<double>> knowledge_series_;
  // exact threshold crossings, interpolated between steps
  double t90_s_ = -1.0, t95_s_ = -1.0;
  double overlap_t95_ = -1.0;  // lifetime overlap of the cells observed by T95
  double prev_coverage_ = 0.0;
  std::vector<double> knowledge_at_t95_;
  static const std::vector<PeerPlan> kNoPlans;
};

/// Start positions: `count` distinct free cell centres in the square start
/// area (side `area_m`) around `centre`, at least one robot diameter apart and
/// with no occupied cell within the robot radius, chosen with `rng`.
/// @throws std::invalid_argument if the area holds fewer than `count` robots
/// (the message says how many fit and how to fix it).
std::vector<Eigen::Vector2d> SampleStarts(const OccupancyGrid& truth, const Eigen::Vector2d& centre, double area_m,
                                          int count, double diameter_m, Rng& rng);

}  // namespace dexplore
