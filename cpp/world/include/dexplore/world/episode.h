#pragma once
/// @file episode.h
/// One deterministic multi-robot exploration episode: a world of N kinematic
/// robots, each driven by its robot agent (agent/robot_agent.h), stepping in
/// fixed time steps; the episode accumulates the metrics of docs/design.md
/// section 4.

#include <Eigen/Core>
#include <array>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dexplore/agent/robot_agent.h"
#include "dexplore/common/cache_aligned.h"
#include "dexplore/common/param_table.h"
#include "dexplore/metrics/coverage_tracker.h"
#include "dexplore/metrics/threshold_crossing.h"
#include "dexplore/metrics/transit.h"
#include "dexplore/planners/method_params.h"
#include "dexplore/sensing/lidar.h"
#include "dexplore/sensing/radio.h"
#include "dexplore/world/agent_port.h"
#include "dexplore/world/body_model.h"
#include "dexplore/world/radio_model.h"
#include "dexplore/world/tick_pool.h"

namespace dexplore {

struct EpisodeParams {
  double dt_s = 0.1;                 ///< fixed time step, seconds
  double duration_s = 450.0;         ///< time limit, seconds
  double stop_coverage = 0.99;       ///< coverage saturation: stop once coverage >= this (1 = only when complete)
  double sample_period_s = 1.0;      ///< time-series sampling period, seconds
  double start_area_m = 5.0;         ///< side of the square start area, metres
  double trajectory_period_s = 0.5;  ///< trajectory recording period, seconds
  /// Resolution of the robots' belief maps (scan insertion, planning, paths),
  /// metres; independent of the ground truth's. 0 = automatic: half the robot
  /// diameter, at most 0.5 m (0.5 m for the default 1 m robot, 0.25 m for the
  /// 0.5 m urban robot), never finer than the ground truth.
  double planning_resolution_m = 0.0;
  /// Metrics: passages narrower than this are transit (metrics/transit.h), metres.
  double transit_width_m = kTransitPassageWidthM;
  RadioParams radio;
  RobotParams robot;
  AgentParams agent;                 ///< every robot's decision loop and exchange
  BaseParams base;                   ///< the simulated base (default: an ideal point)
  LocalizationParams localization;   ///< odometry drift and correction (default: the true pose)

  /// True iff the simulated robot is a real one in any respect: a differential base, drifting
  /// odometry or an imperfect lidar. Off, the episode runs the ideal point (motion.h) on the
  /// true pose with the ideal lidar, exactly as before these existed.
  bool realistic() const { return base.differential() || localization.drifts() || robot.lidar.imperfect(); }

  /// The member list (common/param_list.h); config group "episode". The
  /// nested radio, robot (with lidar) and agent are groups of their own.
  template <class V>
  static void Fields(V&& v) {
    v("dt_s", &EpisodeParams::dt_s, "seconds", "fixed time step", InRange(0, 1, "(]"));
    v("duration_s", &EpisodeParams::duration_s, "seconds", "time limit", Positive());
    v("stop_coverage", &EpisodeParams::stop_coverage, "fraction", "stop once coverage >= this",
      InRange(0, 1, "(]"));
    v("sample_period_s", &EpisodeParams::sample_period_s, "seconds", "time-series sampling period", Positive());
    v("start_area_m", &EpisodeParams::start_area_m, "metres", "side of the square start area", Positive());
    v("trajectory_period_s", &EpisodeParams::trajectory_period_s, "seconds", "trajectory recording period",
      Positive());
    v("planning_resolution_m", &EpisodeParams::planning_resolution_m, "metres",
      "belief-map resolution (planning, scan insertion); 0 = automatic (half the robot diameter, at most 0.5 m, "
      "never finer than the map)",
      Custom([](double r) { return r == 0.0 || (r >= 0.01 && r <= 5.0); }, "0 (automatic) or in [0.01, 5]"));
    v("transit_width_m", &EpisodeParams::transit_width_m, "metres",
      "metrics: free space in no free disc of this diameter is transit (overlap_transit_share)", InRange(0.1, 100));
  }
  /// Every group, as a config addresses it (common/param_table.h): v(name, params).
  template <class V>
  void Groups(V&& v) {
    v("episode", *this);
    v("agent", agent);
    v("robot", robot);
    v("lidar", robot.lidar);
    v("radio", radio);
    v("base", base);
    v("localization", localization);
  }
  /// Every group: episode, agent, radio, robot, lidar, base, localization.
  /// @throws std::invalid_argument naming the first out-of-range field.
  void Validate() const;
};

/// Everything an episode is configured with: what `dexplore run` configs,
/// --set flags and sweeps set, through Table() (common/param_table.h).
struct RunParams {
  EpisodeParams episode;
  MethodParams method;

  template <class V>
  void Groups(V&& v) {
    episode.Groups(v);
    method.Groups(v);
  }
  /// The table over this object (valid while it lives where it is).
  ParamTable Table() { return TableOf(*this); }
};

/// The belief-map resolution an episode uses for a ground truth of
/// `truth_resolution_m` (see EpisodeParams::planning_resolution_m).
/// @throws std::invalid_argument if an explicit value is finer than the truth.
double PlanningResolution(const EpisodeParams& params, double truth_resolution_m);

/// The belief grid over the same extent as `truth` at `resolution_m`: same
/// origin, cells rounded up so the whole truth is covered.
GridGeometry BeliefGeometry(const GridGeometry& truth, double resolution_m);

/// One robot's body as the world keeps it (its mind is the agent).
struct RobotState {
  int id = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< metres (the truth)
  Eigen::Vector2d start = Eigen::Vector2d::Zero();     ///< metres
  double heading_rad = 0.0;
  /// The robot's own estimate of its pose (what it maps and plans with) and its speeds;
  /// equal to the truth unless the localisation drifts.
  BodyMotion motion;
  AgentGoal goal;                      ///< the agent's latest goal output (what the body drives)
  size_t path_next = 0;                ///< index of the next point of goal.path
  double distance_m = 0.0;             ///< travelled so far
  double idle_s = 0.0;                 ///< time spent without a goal (waiting for a decision), seconds
  std::vector<Eigen::Vector2d> trajectory;  ///< sampled every trajectory_period_s (the truth)
  std::vector<Eigen::Vector2d> estimated_trajectory;  ///< the estimate, at the same times (realistic robots only)
  std::vector<Eigen::Vector2d> last_plan;   ///< latest own plan broadcast (for pictures)
};

/// What the radio carried over an episode; arrays by RadioKind (index = int(kind)).
struct RadioCounters {
  std::array<int64_t, kNumRadioKinds> transmissions{};  ///< broadcasts put on the air
  std::array<int64_t, kNumRadioKinds> copies{};         ///< one per broadcast and robot it reached, lost ones included
  std::array<int64_t, kNumRadioKinds> copy_bytes{};
  int64_t lost = 0;       ///< copies the radio lost
  int64_t delivered = 0;  ///< copies handed to a receiver's tick (a delayed one once due)
};

/// The world: ground truth, the robots' bodies (motion, lidar), the radio
/// that carries their broadcasts, and the metrics; it drives one agent per
/// robot through an AgentPort, tick by tick:
///   1. each agent gets what the radio delivered since the last tick, its
///      pose and its scan, and ticks (robots in id order);
///   2. the radio (a Radio, the one radio.model names) carries each broadcast
///      to every robot in range now (or to all, for the method's global
///      kinds), for delivery at the next tick or, delayed, a later one;
///   3. bodies drive along their agents' paths for dt; time advances; the
///      lidar scans for the next tick and coverage is counted.
class Episode {
 public:
  /// `truth` holds only free/occupied cells; `starts` are the robots' start
  /// positions (metres, free cells). Robots are in-process agents of
  /// `method` unless `ports` (one per robot) are given.
  /// @throws std::invalid_argument on invalid params, no robots, more than
  /// CoverageTracker::kMaxRobots (128) robots, an unknown method, or a start outside the map or not on a free cell.
  Episode(OccupancyGrid truth, std::vector<Eigen::Vector2d> starts, const EpisodeParams& params,
          const std::string& method, const MethodParams& method_params, uint64_t seed,
          std::vector<std::shared_ptr<AgentPort>> ports = {});
  ~Episode();

  /// Advances one time step.
  void Step();
  /// Steps until time >= t_s (or the episode is done).
  void RunUntil(double t_s);
  /// Time limit reached or coverage >= stop_coverage.
  bool done() const;

  double time_s() const { return time_s_; }
  int num_robots() const { return static_cast<int>(bodies_.size()); }
  const EpisodeParams& params() const { return params_; }
  const std::string& method() const { return method_; }
  /// Ground truth, at its own resolution (coverage and the explorable set live on it).
  const OccupancyGrid& truth() const { return truth_; }
  /// Geometry of every robot's belief map (the planning resolution).
  const GridGeometry& belief_geometry() const { return belief_geometry_; }
  /// The belief every agent starts with (cells beyond the truth's extent are walls).
  const OccupancyGrid& initial_belief() const { return initial_belief_; }
  const OccupancyGrid& belief(int robot) const { return Port(robot).belief(); }
  /// Union of all beliefs (the team's map).
  OccupancyGrid TeamMap() const;
  /// @throws std::out_of_range naming the team's ids if `id` is not one of them.
  const RobotState& robot(int id) const { return bodies_[CheckedRobot(id)]; }
  /// The robot's own estimate of its pose, what it maps and plans with: the truth
  /// unless the episode's robots are realistic (then their odometry's estimate).
  Pose2 EstimatedPose(int id) const;
  /// `id` as an index into the robots, or std::out_of_range ("no robot 7: the team is robots 0-2").
  size_t CheckedRobot(int id) const;
  const CoverageTracker& coverage() const { return coverage_; }
  /// The in-process agent of robot `id`. @throws std::logic_error if it runs elsewhere.
  RobotAgent& agent(int id) const;
  bool is_local(int id) const { return Port(id).local() != nullptr; }
  const Planner& planner(int id) const { return agent(id).planner(); }
  /// The peer plans robot `robot` holds now (empty if the method shares none).
  const std::vector<PeerPlan>& PeerPlans(int robot) const { return agent(robot).PeerPlans(); }
  /// Installs a relay policy in every in-process agent. @throws std::invalid_argument
  /// if the method shares no plans.
  void SetRelayPolicy(std::shared_ptr<RelayPolicy> relay);
  /// Replaces the radio (default: MakeRadio(params.radio) over the
  /// method's global kinds). @throws std::invalid_argument if null.
  void SetRadio(std::shared_ptr<const Radio> radio);
  const Radio& radio() const { return *radio_; }
  /// Robot `id`'s agent is gone (e.g. its process was killed): from now on
  /// its port is not called, its body stands still and the radio neither
  /// reaches it nor carries anything from it.
  void StopAgent(int id);
  bool agent_stopped(int id) const { return stopped_[CheckedRobot(id)] != 0; }
  /// What the radio delivered for robot `id`'s next tick (handed over with it).
  const std::vector<Delivery>& Inbox(int id) const { return inputs_[CheckedRobot(id)].value.inbox; }
  RadioCounters radio_counters() const;
  /// Plan messages the radio carried (copies, one per receiver) and their bytes.
  int64_t plan_copies() const { return plan_copies_; }
  int64_t plan_copy_bytes() const { return plan_copy_bytes_; }

  /// Sampled time series: times (s), coverage, and knowledge per robot.
  const std::vector<double>& sample_times() const { return sample_times_; }
  const std::vector<double>& coverage_series() const { return coverage_series_; }
  const std::vector<std::vector<double>>& knowledge_series() const { return knowledge_series_; }

  /// Scalar metrics of docs/design.md section 4 (t90_s / t95_s negative if not
  /// reached), plus summed planner diagnostics.
  std::map<std::string, double> Metrics() const;

 private:
  AgentPort& Port(int robot) const { return *ports_[CheckedRobot(robot)]; }
  /// fn(0) .. fn(n - 1) on the episode threads (in order on one); an `fn`
  /// that calls into agents runs on one thread unless parallel_ok_.
  void ForEachRobot(const std::function<void(int)>& fn, bool calls_agents);
  /// Fills tick_order_: the robots in the order their ticks are handed to the threads.
  void OrderTicks();
  void SenseAll();
  void Broadcast(int sender, std::vector<RadioMessage>* outbox);  // its on_air, by can_talk_'s row
  void Deliver(int receiver);  // every sender's on_air it hears (and its due delayed copies), into its inbox
  void OwnPlanOf(int robot, const std::vector<RadioMessage>& outbox);  // its hop-0 plan into last_plan
  void Move(int id);
  void MoveRealistic(int id);
  /// Robot `i`'s scan for its next tick from its true pose, as a real lidar delivers it
  /// (noise, dropouts, minimum range, motion distortion), placed at its estimated pose.
  void SenseRealistic(int i, TickInput* in);
  void Sample();
  /// Of the cells robot `robot`'s belief knows, the fraction whose state is wrong (MapError).
  double MapErrorOf(int robot) const;
  double KnowledgeOf(int robot) const;

  OccupancyGrid truth_;
  EpisodeParams params_;
  std::string method_;
  std::shared_ptr<const Radio> radio_;
  GridGeometry belief_geometry_;
  OccupancyGrid initial_belief_;
  Lidar lidar_;
  CoverageTracker coverage_;
  std::vector<RobotState> bodies_;
  std::vector<std::shared_ptr<AgentPort>> ports_;
  std::unique_ptr<TickPool> pool_;   // robots' ticks in parallel (EpisodeThreads())
  bool parallel_ok_ = true;          // every agent in-process, no shared relay policy with state
  std::vector<CacheAligned<TickInput>> inputs_;  // per robot: the next tick's input (sensors and inbox)
  /// Per belief cell: explorable truth cells whose centre lies in it (knowledge weights).
  std::vector<uint32_t> knowledge_weights_;
  // The same weights in bytes, for KnowledgeOf's sum (empty if a weight exceeds 255).
  std::vector<uint8_t> knowledge_weight_bytes_;
  /// Per belief cell, the truth it is judged by (map_error): bit 0 = the truth cell at its
  /// centre is occupied, bit 1 = an occupied truth cell lies within one belief cell of it.
  std::vector<uint8_t> truth_at_belief_;
  bool realistic_ = false;               // params_.realistic()
  struct alignas(kCacheLineBytes) BodyNoise {  // one robot's draws (written by its thread)
    Rng odometry;
    Rng lidar;
    double next_scan_s = 0.0;
    double next_correction_s = 0.0;
    double turn_true_rps = 0.0, turn_measured_rps = 0.0;  // the last step's (motion distortion)
    std::vector<float> scratch;
  };
  std::vector<BodyNoise> noise_;
  std::vector<CacheAligned<std::vector<int32_t>>> observed_;  // per robot: the truth cells its last scan observed first
  std::vector<int> tick_order_;          // robots by expected tick cost within each thread's block (OrderTicks)
  std::vector<int> tick_work_;           // per robot: RobotAgent::ExpectedTickWork of its next tick
  std::vector<int32_t> scan_cell_;       // truth cell each robot's current scan (inputs_[i].ranges) is from; -1: none
  std::vector<uint8_t> rescanned_;       // per robot: scanned anew this step (its observed_ counts for coverage)
  // The seed's overlap: per belief cell, which robots mapped it themselves (a bit per robot,
  // coverage_.words_per_cell() words): their lidar observed it while their belief did not know it.
  std::vector<uint64_t> mapped_;
  std::vector<CacheAligned<std::vector<int32_t>>> newly_mapped_;  // per robot: belief cells its scan maps
  std::vector<uint8_t> can_talk_;        // n x n, row = sender: in radio range now (rows of this step's senders)
  std::vector<Eigen::Vector2d> positions_;  // the bodies' positions, as the radio routes
  std::vector<uint8_t> stopped_;         // per robot: its agent is gone (StopAgent)
  int stopped_count_ = 0;
  struct OnAir {
    RadioKind kind;
    bool global;  // heard by every robot (the method's global kinds)
    std::shared_ptr<const std::vector<uint8_t>> bytes;  // its own buffer, for agents elsewhere
    size_t offset;  // else: where in the sender's arena
    const uint8_t* data;
    size_t size;
  };
  struct alignas(kCacheLineBytes) SenderLog {  // what one sender broadcast this step (written by its thread)
    std::vector<OnAir> on_air;
    // With every agent in-process, a sender's messages lie back to back: every receiver reads
    // them all in order, which the memory system streams (a hundred robots' relays are
    // megabytes, read by each robot).
    std::vector<uint8_t> arena;
    std::array<int64_t, kNumRadioKinds> transmissions{}, copies{}, copy_bytes{};
  };
  struct PendingCopy {  // a delayed copy: it owns its bytes
    double due_s;
    int64_t order;
    Delivery delivery;
  };
  struct alignas(kCacheLineBytes) ReceiverLog {  // one receiver's side of the radio (written by its thread)
    Rng loss_rng;  // the receiver's own stream: draws do not depend on threads
    std::vector<LinkState> links;  // per sender: the link to this receiver (Radio::Fate)
    std::vector<PendingCopy> pending;
    int64_t next_order = 0, lost = 0, delivered = 0;
  };
  bool all_local_ = true;  // every agent in this process (deliveries need no owner)
  std::vector<SenderLog> senders_;
  std::vector<ReceiverLog> receivers_;
  RadioCounters sent_;  // transmissions and copies so far (lost and delivered live in receivers_)
  double time_s_ = 0.0;
  int64_t step_ = 0;
  double next_sample_s_ = 0.0;
  double next_trajectory_s_ = 0.0;
  int64_t plan_copies_ = 0, plan_copy_bytes_ = 0;
  std::vector<double> sample_times_, coverage_series_;
  std::vector<std::vector<double>> knowledge_series_;
  // exact threshold crossings, interpolated between steps
  ThresholdCrossing t90_{0.90}, t95_{0.95};
  double overlap_t95_ = -1.0;  // lifetime overlap of the cells observed by T95
  double overlap_mapped_t95_ = -1.0;  // OverlapMapped() at T95
  /// Of the explorable area that robots mapped themselves (belief cells, weighted by
  /// their explorable truth cells; a robot maps a cell when its lidar observes it
  /// while its belief does not know it yet), the fraction two or more robots mapped.
  double OverlapMapped() const;
  /// Of the explorable cells, the transit share; of those two or more robots observed, the
  /// transit share (metrics/transit.h; the mask is computed at the first call).
  std::pair<double, double> TransitShares() const;
  mutable std::vector<uint8_t> transit_;
  double prev_coverage_ = 0.0;
  std::vector<double> knowledge_at_t95_;
};

/// Start positions: `count` distinct free cell centres in the square start
/// area (side `area_m`) around `centre`, at least one robot diameter apart and
/// with no occupied cell within the robot radius, chosen with `rng`.
/// @throws std::invalid_argument if the area holds fewer than `count` robots
/// (the message says how many fit and how to fix it).
std::vector<Eigen::Vector2d> SampleStarts(const OccupancyGrid& truth, const Eigen::Vector2d& centre, double area_m,
                                          int count, double diameter_m, Rng& rng);

}  // namespace dexplore
