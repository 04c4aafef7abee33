// The world (cpp/world): the simulator. Its parameters, the ports through
// which it reaches agents in other processes (dexplore swarm --lockstep), the
// Episode and its functions, generated worlds, and what the other areas
// (intent, gossip, planners) read from or change in a live episode.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/trampoline_self_life_support.h>

#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "bind_arrays.h"
#include "bind_fields.h"
#include "bind_table.h"
#include "bindings.h"
#include "dexplore/agent/robot_agent.h"
#include "dexplore/common/method_traits.h"
#include "dexplore/common/rng.h"
#include "dexplore/gossip/gossip_endpoint.h"
#include "dexplore/gossip/plan_codec.h"
#include "dexplore/gossip/relay_policy.h"
#include "dexplore/intent/ppi_field.h"
#include "dexplore/planners/marvel_planner.h"
#include "dexplore/planners/mcts_planner.h"
#include "dexplore/sensing/radio.h"
#include "dexplore/world/agent_port.h"
#include "dexplore/world/episode.h"
#include "dexplore/world/episode_builder.h"
#include "dexplore/world/motion.h"
#include "dexplore/world/tick_pool.h"
#include "dexplore/world/world_generators.h"

namespace dexplore::bindings {

namespace {

void AddEpisodeParamsBindings(py::module_& m) {
  py::class_<BaseParams> base(m, "BaseParams", "the simulated base: an ideal point or a differential drive");
  BindFields(base.def(py::init<>()));
  py::class_<LocalizationParams> localization(m, "LocalizationParams", "wheel odometry drift and SLAM-like correction");
  BindFields(localization.def(py::init<>()));
  py::class_<EpisodeParams> episode(m, "EpisodeParams", "episode loop parameters");
  episode.def(py::init<>());
  BindFields(episode)
      .def_readwrite("radio", &EpisodeParams::radio, "radio model")
      .def_readwrite("robot", &EpisodeParams::robot, "robot model")
      .def_readwrite("agent", &EpisodeParams::agent, "every robot's decision loop and exchange (AgentParams)")
      .def_readwrite("base", &EpisodeParams::base, "the simulated base (BaseParams; default an ideal point)")
      .def_readwrite("localization", &EpisodeParams::localization,
                     "odometry drift and correction (LocalizationParams; default the true pose)")
      .def("realistic", &EpisodeParams::realistic,
           "True iff the robot is a real one in any respect (differential base, drift, imperfect lidar)")
      .def("validate", &EpisodeParams::Validate, "raise ValueError naming the first out-of-range field");
}

// Everything an episode is configured with, as the one parameter table Python's config reads and writes.
void AddRunParamsBindings(py::module_& m) {
  py::class_<RunParams> run(m, "RunParams",
                            "everything an episode is configured with, as one table: EpisodeParams and MethodParams");
  run.def(py::init<>())
      .def_readwrite("episode", &RunParams::episode, "episode loop, robot, lidar, radio and agent (EpisodeParams)")
      .def_readwrite("method", &RunParams::method, "every method's parameters (MethodParams)");
  BindTable(run);
}

// Agent ports: how a Python world process (dexplore swarm --lockstep) runs the
// C++ Episode with its agents in other processes.
class PyAgentPort : public AgentPort, public py::trampoline_self_life_support {
 public:
  void Send(const TickInput& input) override {
    py::gil_scoped_acquire gil;
    py::function f = py::get_override(static_cast<const AgentPort*>(this), "send");
    if (!f) throw std::runtime_error("agent port: an AgentPort subclass must implement send(input)");
    f(py::cast(&input, py::return_value_policy::reference));
  }
  TickOutput Collect() override {
    py::gil_scoped_acquire gil;
    py::function f = py::get_override(static_cast<const AgentPort*>(this), "collect");
    if (!f) throw std::runtime_error("agent port: an AgentPort subclass must implement collect()");
    return f().cast<TickOutput>();
  }
  const OccupancyGrid& belief() const override {
    py::gil_scoped_acquire gil;
    py::function f = py::get_override(static_cast<const AgentPort*>(this), "belief");
    if (!f) throw std::runtime_error("agent port: an AgentPort subclass must implement belief()");
    // The port keeps the grid alive (it is its attribute); this refers into it.
    return f().cast<const OccupancyGrid&>();
  }
  AgentReport Report() const override {
    py::gil_scoped_acquire gil;
    py::function f = py::get_override(static_cast<const AgentPort*>(this), "report");
    if (!f) throw std::runtime_error("agent port: an AgentPort subclass must implement report()");
    return f().cast<AgentReport>();
  }
};

py::bytes Bytes(const std::vector<uint8_t>& v) { return py::bytes(reinterpret_cast<const char*>(v.data()), v.size()); }
std::vector<uint8_t> Vec(const py::bytes& b) {
  const std::string s = b;
  return std::vector<uint8_t>(s.begin(), s.end());
}

void AddAgentPortBindings(py::module_& m) {
  py::class_<Delivery>(m, "Delivery", "a peer's broadcast as the radio delivered it")
      .def_readonly("transmitter", &Delivery::transmitter, "robot that sent it")
      .def_readonly("kind", &Delivery::kind, "RadioKind")
      .def_property_readonly(
          "data", [](const Delivery& d) { return py::bytes(reinterpret_cast<const char*>(d.data), d.size); },
          "the LCM-encoded bytes");
  py::class_<TickInput>(m, "TickInput", "what one robot gets in one tick")
      .def_readonly("utime", &TickInput::utime, "microseconds")
      .def_readonly("position", &TickInput::position, "metres")
      .def_readonly("heading_rad", &TickInput::heading_rad, "radians")
      .def_readonly("scan_origin", &TickInput::scan_origin, "lidar origin, metres")
      .def_readonly("scan_yaw", &TickInput::scan_yaw, "radians: beam i at scan_yaw + i x angle_increment")
      .def_readonly("angle_increment", &TickInput::angle_increment, "radians between beams")
      .def_readonly("range_min", &TickInput::range_min, "metres: shorter readings are no reading")
      .def_readonly("range_max", &TickInput::range_max, "metres")
      .def_readonly("ranges", &TickInput::ranges, "metres per beam (empty: no scan)")
      .def_readonly("inbox", &TickInput::inbox, "list of Delivery, in delivery order");
  py::class_<TickOutput>(m, "TickOutput", "what one robot produced in one tick")
      .def(py::init<>())
      .def("add_message", [](TickOutput& o, RadioKind kind, const py::bytes& data) {
             o.outbox.push_back({kind, Vec(data)});
           }, py::arg("kind"), py::arg("data"), "append a broadcast (RadioKind, bytes)")
      .def_property_readonly("messages", [](const TickOutput& o) {
             py::list out;
             for (const RadioMessage& msg : o.outbox) out.append(py::make_tuple(msg.kind, Bytes(msg.bytes)));
             return out;
           }, "[(RadioKind, bytes)]")
      .def_readwrite("goal", &TickOutput::goal, "AgentGoal");
  py::class_<AgentReport>(m, "AgentReport", "a robot's totals for the episode's metrics")
      .def(py::init<>())
      .def_readwrite("decisions", &AgentReport::decisions)
      .def_readwrite("plans_accepted", &AgentReport::plans_accepted)
      .def_readwrite("plans_accepted_relayed", &AgentReport::plans_accepted_relayed)
      .def_readwrite("plans_rejected", &AgentReport::plans_rejected)
      .def_readwrite("auth_unauthenticated", &AgentReport::auth_unauthenticated)
      .def_readwrite("auth_wrong_key", &AgentReport::auth_wrong_key)
      .def_readwrite("auth_replayed", &AgentReport::auth_replayed)
      .def_readwrite("diagnostics", &AgentReport::diagnostics, "planner diagnostics, name -> value");
  py::class_<AgentPort, PyAgentPort, py::smart_holder>(
      m, "AgentPort", "how the world reaches one robot: subclass it and implement send(input) (hand the tick "
                      "to the robot), collect() -> TickOutput (wait for what it produced), belief() -> "
                      "OccupancyGrid and report() -> AgentReport; every robot gets send() before any collect()")
      .def(py::init<>());
}

// The Episode, by what it shows: the loop, the maps, each robot, each robot's
// planner, and the results.
void AddEpisodeLoopBindings(py::class_<Episode>& episode) {
  episode
      .def("step", &Episode::Step, "advance one time step")
      .def("run_until", &Episode::RunUntil, py::arg("t_s"), py::call_guard<py::gil_scoped_release>(),
           "step until sim time >= t_s (s) or done")
      .def_property_readonly("done", &Episode::done, "time limit or coverage saturation reached")
      .def_property_readonly("time_s", &Episode::time_s, "sim time, seconds")
      .def_property_readonly("num_robots", &Episode::num_robots, "team size")
      .def_property_readonly("params", &Episode::params, "the episode's parameters (copy)")
      .def_property_readonly("method", &Episode::method, "the exploration method");
}

void AddEpisodeMapBindings(py::class_<Episode>& episode) {
  episode
      .def_property_readonly("belief_geometry", &Episode::belief_geometry,
                             "geometry of every robot's belief map (the planning resolution)")
      .def_property_readonly("truth", &Episode::truth, py::return_value_policy::reference_internal,
                             "ground-truth grid")
      .def("belief", &Episode::belief, py::arg("robot"), py::return_value_policy::reference_internal,
           "robot's belief map")
      .def_property_readonly("initial_belief", &Episode::initial_belief, py::return_value_policy::reference_internal,
                             "the belief every robot starts with (cells beyond the truth's extent are walls)")
      .def("team_map", &Episode::TeamMap, "union of all beliefs")
      .def("explorable", [](const Episode& e) {
             const auto& mask = e.coverage().explorable();
             py::array_t<uint8_t> out({e.truth().height(), e.truth().width()});
             std::copy(mask.begin(), mask.end(), out.mutable_data());
             return out;
           }, "explorable set as a (height, width) uint8 array, row 0 = lowest y")
      .def("observers", [](const Episode& e) {
             const auto& masks = e.coverage().masks();
             const int words = e.coverage().words_per_cell();
             py::array_t<uint64_t> out = words == 1
                 ? py::array_t<uint64_t>({e.truth().height(), e.truth().width()})
                 : py::array_t<uint64_t>({e.truth().height(), e.truth().width(), words});
             std::copy(masks.begin(), masks.end(), out.mutable_data());
             return out;
           }, "bitmask of robots whose own sensor observed each cell: (height, width) uint64 up to 64 robots, "
              "(height, width, 2) above (bit r % 64 of word r // 64 = robot r)");
}

void AddEpisodeRobotBindings(py::class_<Episode>& episode) {
  episode
      .def("position", [](const Episode& e, int id) { return e.robot(id).position; }, py::arg("robot"),
           "current position, metres")
      .def("heading", [](const Episode& e, int id) { return e.robot(id).heading_rad; }, py::arg("robot"),
           "current heading, radians (counter-clockwise from +x)")
      .def("estimated_position", [](const Episode& e, int id) { return e.EstimatedPose(id).position; }, py::arg("robot"), "the robot's own estimate of its position, metres (the truth unless it drifts)")
      .def("estimated_heading", [](const Episode& e, int id) { return e.EstimatedPose(id).heading_rad; }, py::arg("robot"), "the robot's own estimate of its heading, radians")
      .def("radio_links", [](const Episode& e) {
             // The pairs the episode's radio connects now (its Route, e.g. range and line of sight).
             const int n = e.num_robots();
             std::vector<Eigen::Vector2d> positions;
             for (int i = 0; i < n; ++i) positions.push_back(e.robot(i).position);
             std::vector<uint8_t> row(static_cast<size_t>(n));
             std::vector<std::pair<int, int>> links;
             for (int i = 0; i < n; ++i) {
               e.radio().Route(e.truth(), positions, i, row.data());
               for (int j = i + 1; j < n; ++j)
                 if (row[static_cast<size_t>(j)]) links.emplace_back(i, j);
             }
             return links;
           }, "robot pairs (i, j), i < j, the radio connects now (within range and line of sight)")
      .def("stop_agent", &Episode::StopAgent, py::arg("robot"),
           "the robot's agent is gone (a killed daemon): its port is no longer called, its body stands still, "
           "and the radio neither reaches it nor carries anything from it")
      .def("agent_stopped", &Episode::agent_stopped, py::arg("robot"), "stop_agent(robot) was called")
      .def("inbox", &Episode::Inbox, py::arg("robot"), py::return_value_policy::reference_internal,
           "what the radio delivered for the robot's next tick (list of Delivery)")
      .def("radio_counters", [](const Episode& e) {
             const RadioCounters c = e.radio_counters();
             const auto by_kind = [](const std::array<int64_t, kNumRadioKinds>& v) {
               py::dict d;
               for (int k = 0; k < kNumRadioKinds; ++k) d[RadioKindName(static_cast<RadioKind>(k))] = v[k];
               return d;
             };
             py::dict out;
             out["transmissions"] = by_kind(c.transmissions);
             out["copies"] = by_kind(c.copies);
             out["copy_bytes"] = by_kind(c.copy_bytes);
             out["lost"] = c.lost;
             out["delivered"] = c.delivered;
             return out;
           }, "what the radio carried: {'transmissions'|'copies'|'copy_bytes': {'PLAN'|'MAP'|'BEACON': n}, "
              "'lost': n, 'delivered': n} (copies: one per broadcast and receiver reached, lost ones included)")
      .def("robot_counters", [](const Episode& e, int id) {
             e.CheckedRobot(id);
             py::dict d;
             if (!e.is_local(id)) return d;  // its agent counts in its own process
             const AgentCounters& c = e.agent(id).counters();
             d["decisions"] = c.decisions;
             d["replans"] = c.replans;
             d["iterations"] = c.iterations;
             d["patches_sent"] = c.patches_sent;
             d["patches_merged"] = c.patches_merged;
             d["cells_from_peers"] = c.cells_from_peers;
             d["radio_received"] = c.radio_received;
             if (const GossipCounters* g = e.agent(id).gossip_counters()) {
               d["plans_sent"] = g->own_sent;
               d["plans_relayed"] = g->relayed_sent;
               d["plans_accepted"] = g->accepted_new;
               d["plans_accepted_relayed"] = g->accepted_relayed;
             }
             return d;
           }, py::arg("robot"), "the robot's agent counters (decisions, map patches, plans sent / relayed / "
           "accepted), cumulative; empty for a robot in another process")
      .def("start", [](const Episode& e, int id) { return e.robot(id).start; }, py::arg("robot"),
           "start position, metres")
      .def("trajectory", [](const Episode& e, int id) { return PointsArray(e.robot(id).trajectory); },
           py::arg("robot"), "sampled positions (n, 2), metres")
      .def("estimated_trajectory", [](const Episode& e, int id) {
             return PointsArray(e.robot(id).estimated_trajectory);
           }, py::arg("robot"), "the robot's estimates at the trajectory's times (n, 2), metres; empty for the ideal robot")
      .def("last_plan", [](const Episode& e, int id) { return PointsArray(e.robot(id).last_plan); },
           py::arg("robot"), "latest shared plan (n, 2), metres; empty if the method shares none")
      .def("current_plan", [](const Episode& e, int id) {
             e.CheckedRobot(id);
             // A robot in another process: the plan it last broadcast.
             return PointsArray(e.is_local(id) ? e.planner(id).CurrentPlan() : e.robot(id).last_plan);
           },
           py::arg("robot"), "plan the robot would publish now (n, 2), metres")
      .def("goal", [](const Episode& e, int id) -> py::object {
             const RobotState& r = e.robot(id);
             if (!r.goal.active) return py::none();
             return py::cast(r.goal.goal);
           }, py::arg("robot"), "current goal (m) or None");
}

void AddEpisodePlannerBindings(py::class_<Episode>& episode) {
  episode
      .def("decision_log", [](const Episode& e, int id) {
             // Robots in other processes (dexplore swarm --lockstep) keep their log there.
             static const std::vector<DecisionRecord> kNone;
             e.CheckedRobot(id);
             return e.is_local(id) ? e.planner(id).DecisionLog() : kNone;
           },
           py::arg("robot"), "every decision of the robot's planner with its reasons (DecisionRecord); "
           "empty for methods that keep none")
      .def("rollout_log", [](const Episode& e, int id) {
             static const std::vector<RolloutRecord> kNone;
             e.CheckedRobot(id);
             return e.is_local(id) ? e.planner(id).RolloutLog() : kNone;
           },
           py::arg("robot"), "the robot's logged MCTS rollouts (RolloutRecord; mcts.rollout_log_limit > 0)")
      .def("mcts_root_branches", [](const Episode& e, int id) -> py::object {
             e.CheckedRobot(id);
             if (!e.is_local(id)) return py::none();
             const auto* mcts = dynamic_cast<const MctsPlanner*>(&e.planner(id));
             if (mcts == nullptr || mcts->root() == nullptr) return py::none();
             const MctsNode& root = *mcts->root();
             const double area = mcts->value_area_m2();
             py::list children;
             for (const auto& c : root.children) {
               py::dict d;
               d["position"] = c->position;
               d["frontier"] = c->frontier;
               d["visits"] = c->visits;
               d["gain_m2"] = c->MeanGain() * area;
               d["penalty_m2"] = c->MeanPenalty() * area;
               d["value_m2"] = c->Mean() * area;
               py::list branch;
               for (const MctsNode* n : GreedyBranch(*c)) branch.append(n->position);
               d["branch"] = branch;
               children.append(d);
             }
             py::dict out;
             out["root"] = root.position;
             out["visits"] = root.visits;
             out["children"] = children;
             return out;
           },
           py::arg("robot"), "the robot's MCTS tree now: root position and, per root child (a candidate action), "
           "its end, mean gain, mean PPI penalty and mean value (m^2), visits and greedy branch; None without a tree")
      .def("peer_plans", &Episode::PeerPlans, py::arg("robot"),
           "the peer plans (PeerPlan) robot holds now, after its storage rule; empty if none are shared");
}

void AddEpisodeResultBindings(py::class_<Episode>& episode) {
  episode
      .def_property_readonly("sample_times", &Episode::sample_times, "time-series sample times, seconds")
      .def_property_readonly("coverage_series", &Episode::coverage_series, "coverage at each sample")
      .def_property_readonly("coverage_tracker", &Episode::coverage, py::return_value_policy::reference_internal,
                             "the live CoverageTracker (coverage, overlap, per-robot first/late counts)")
      .def_property_readonly("knowledge_series", &Episode::knowledge_series,
                             "per robot, knowledge at each sample")
      .def("metrics", &Episode::Metrics, "scalar metrics (t90_s/t95_s < 0 when not reached)");
}

void AddEpisodeBindings(py::module_& m) {
  py::class_<Episode> episode(m, "Episode", "one deterministic multi-robot exploration episode");
  AddEpisodeLoopBindings(episode);
  AddEpisodeMapBindings(episode);
  AddEpisodeRobotBindings(episode);
  AddEpisodePlannerBindings(episode);
  AddEpisodeResultBindings(episode);

  m.def("make_episode",
        [](OccupancyGrid truth, std::vector<Eigen::Vector2d> starts, const EpisodeParams& params,
           const std::string& method, const MethodParams& method_params, uint64_t seed,
           std::vector<std::shared_ptr<AgentPort>> ports) {
          return std::make_unique<Episode>(std::move(truth), std::move(starts), params, method, method_params, seed,
                                           std::move(ports));
        },
        py::arg("truth"), py::arg("starts"), py::arg("params"), py::arg("method"), py::arg("method_params"),
        py::arg("seed"), py::arg("ports") = std::vector<std::shared_ptr<AgentPort>>{},
        "an Episode for a method by name; ports (one per robot, AgentPort) run the agents elsewhere "
        "(default: in this process)");
  m.def("belief_geometry", [](const EpisodeParams& params, const GridGeometry& truth) {
          return BeliefGeometry(truth, PlanningResolution(params, truth.resolution));
        }, py::arg("params"), py::arg("truth"), "the geometry of every robot's belief for a truth geometry");
  m.def("follow_path", [](const OccupancyGrid& truth, const std::vector<Eigen::Vector2d>& path, size_t next,
                          const Eigen::Vector2d& position, double heading, double budget_m) {
          Eigen::Vector2d p = position;
          const double moved = FollowPath(truth, path, &next, &p, &heading, budget_m);
          return py::make_tuple(p, heading, next, moved);
        }, py::arg("truth"), py::arg("path"), py::arg("next"), py::arg("position"), py::arg("heading"),
        py::arg("budget_m"), "the simulated robots' motion: (position, heading, next, moved_m) after driving "
        "path[next..] for at most budget_m metres");
  m.def("episode_threads", &EpisodeThreads,
        "threads episodes tick their robots on (DEXPLORE_THREADS, else the cores this process may run on, at most 8); the episode is the "
        "same for any count");
  m.def("set_episode_threads", &SetEpisodeThreads, py::arg("threads"),
        "set the threads episodes tick their robots on (0 = automatic); sweep workers use 1");
  m.def("sample_starts", [](const OccupancyGrid& truth, const Eigen::Vector2d& centre, double area_m, int count,
                            double diameter_m, uint64_t seed) {
          Rng rng(seed);
          return SampleStarts(truth, centre, area_m, count, diameter_m, rng);
        }, py::arg("truth"), py::arg("centre"), py::arg("area_m"), py::arg("count"), py::arg("diameter_m"),
        py::arg("seed"), "seeded start positions (m) in a square start area around centre (m)");
}

void AddGeneratedWorldBindings(py::module_& m) {
  py::class_<GeneratedWorld>(m, "GeneratedWorld", "A generated ground truth with the defaults that suit it")
      .def_readonly("kind", &GeneratedWorld::kind, "'open', 'forest', 'urban', 'tunnel' or 'indoor'")
      .def_readonly("truth", &GeneratedWorld::truth, "ground-truth OccupancyGrid (free/occupied only, border occupied)")
      .def_readonly("default_start", &GeneratedWorld::default_start, "centre of the default start area, metres")
      .def_readonly("suggested_speed_mps", &GeneratedWorld::suggested_speed_mps, "robot speed, m/s")
      .def_readonly("suggested_diameter_m", &GeneratedWorld::suggested_diameter_m, "robot diameter, metres")
      .def_readonly("suggested_duration_s", &GeneratedWorld::suggested_duration_s,
                    "episode length that suits the world, seconds (suggested_duration_s(kind, size_m))")
      .def_readonly("stats", &GeneratedWorld::stats, "what the generator built, by name (tunnel: junctions, "
                    "tunnels, loops, caverns; indoor: free_area_m2, rooms, doors, door_width_min_m, "
                    "door_width_max_m, loops, corridors, corridor_length_m, dead_ends, furniture), counts and metres")
      .def("__repr__", [](const GeneratedWorld& w) {
        std::ostringstream os;
        os << "<GeneratedWorld " << w.kind << " " << w.truth.width() << "x" << w.truth.height() << " cells at "
           << w.truth.resolution() << " m>";
        return os.str();
      });

  m.def("generate_world", &GenerateWorld, py::arg("kind"), py::arg("seed"), py::arg("resolution_m") = 0.0,
        py::arg("size_m") = Eigen::Vector2d(0.0, 0.0),
        "deterministic procedural world; resolution_m in metres (<= 0: default_resolution(kind)); size_m "
        "(width, height) in metres, indoor only ((0, 0): default_world_size(kind))");
  m.def("default_world_size", &DefaultWorldSize, py::arg("kind"), "a kind's (width, height), metres");
  m.def("check_world_size", &CheckWorldSize, py::arg("kind"), py::arg("size_m"),
        "raise ValueError unless size_m (width, height, metres; (0, 0): the default) suits the kind");
  m.def("suggested_duration_s", &SuggestedDurationS, py::arg("kind"), py::arg("size_m") = Eigen::Vector2d(0.0, 0.0),
        "episode length that suits a generated world, seconds (450; indoor: from its size)");
  m.def("world_kinds", &WorldKinds, "names accepted by generate_world");
  m.def("default_resolution", &DefaultResolution, py::arg("kind"),
        "default planning resolution for a kind, metres (0.25 urban, 0.05 indoor, else 0.5)");
}

void AddEpisodePpiBindings(py::module_& m) {
  m.def("ppi_field", [](const Episode& episode, int robot) {
          const auto* planner = dynamic_cast<const MctsPlanner*>(&episode.planner(robot));
          const GridGeometry& g = episode.belief(robot).geometry();
          if (planner == nullptr || !planner->ppi_params().enabled) return FieldArray(g, {});
          const PpiField& f = planner->ppi_field();
          return FieldArray(g, f.geometry() == g ? f.values() : std::vector<float>{});
        }, py::arg("episode"), py::arg("robot"),
        "the PPI field robot last planned with, (height, width) float32 (zeros unless the method uses PPI)");
  m.def("goal_intent", [](const Episode& episode, int robot) {
          return episode.planner(robot).SharesIntent() ? episode.planner(robot).CurrentIntent() : GoalIntent{};
        }, py::arg("episode"), py::arg("robot"),
        "the goal intent robot sends with its plan now (GoalIntent; empty unless the method shares intent)");
  m.def("claimed_cells", [](const Episode& episode, int robot) {
          const auto* planner = dynamic_cast<const MctsPlanner*>(&episode.planner(robot));
          return planner != nullptr ? planner->ClaimedCells() : std::vector<int>{};
        }, py::arg("episode"), py::arg("robot"),
        "grid indices of the belief cells robot last counted as claimed by peers (goal-intent methods, region disc)");
  m.def("claimed_frontier_cells", [](const Episode& episode, int robot) {
          const auto* planner = dynamic_cast<const MctsPlanner*>(&episode.planner(robot));
          return planner != nullptr ? planner->ClaimedFrontierCells() : std::vector<int>{};
        }, py::arg("episode"), py::arg("robot"),
        "grid indices of the frontier cells robot's peers' claims strike from its actions (goal-intent methods, "
        "region frontier)");
}

void AddEpisodeGossipBindings(py::module_& m) {
  m.def("set_relay_policy", [](Episode& episode, std::shared_ptr<RelayPolicy> relay) {
          episode.SetRelayPolicy(std::move(relay));
        }, py::arg("episode"), py::arg("relay"),
        "install a relay policy (C++ built-in or Python RelayPolicy subclass) in every robot of a DMCE episode");
  m.def("comms_stats", [](Episode& episode) -> py::object {
          if (!TraitsOf(episode.method()).shares_plans) return py::none();
          py::dict d;
          int64_t accepted = 0, relayed = 0, rejected = 0;
          RejectCounts reasons_sum;
          for (int i = 0; i < episode.num_robots(); ++i) {
            const GossipCounters& c = *episode.agent(i).gossip_counters();
            accepted += c.accepted_new;
            relayed += c.accepted_relayed;
            rejected += c.rejects.total();
            for (size_t r = 0; r < reasons_sum.by_reason.size(); ++r) reasons_sum.by_reason[r] += c.rejects.by_reason[r];
          }
          d["messages_sent"] = episode.plan_copies();
          d["bytes_sent"] = episode.plan_copy_bytes();
          d["accepted_new"] = accepted;
          d["accepted_relayed"] = relayed;
          d["rejected"] = rejected;
          py::dict reasons;
          for (int r = 1; r < kNumPlanRejects; ++r)
            reasons[PlanRejectName(static_cast<PlanReject>(r))] = reasons_sum.by_reason[static_cast<size_t>(r)];
          d["rejected_by_reason"] = reasons;
          d["relay_policy"] = episode.agent(0).gossip()->relay_policy().name();
          return d;
        }, py::arg("episode"), "plan-exchange totals of an episode (None if its method shares no plans)");
}

MarvelPlanner& MarvelPlannerOf(Episode& episode, int robot) {
  if (robot < 0 || robot >= episode.num_robots())
    throw std::out_of_range("robot " + std::to_string(robot) + " is not in [0, " + std::to_string(episode.num_robots()) + ")");
  auto* planner = dynamic_cast<MarvelPlanner*>(&episode.agent(robot).mutable_planner());
  if (planner == nullptr)
    throw std::invalid_argument("robot " + std::to_string(robot) + " runs '" + episode.method() +
                                "', not marvel: build the episode with method 'marvel'");
  return *planner;
}

// The RL environment's (dexplore.rl) external control of a marvel episode's planners.
void AddEpisodeMarvelBindings(py::module_& m) {
  // The RL environment's inner loop in C++ (a Python loop over ticks was a tenth of its time).
  m.def("marvel_step_until_waiting", [](Episode& episode) {
          std::vector<MarvelPlanner*> planners;
          for (int i = 0; i < episode.num_robots(); ++i) planners.push_back(&MarvelPlannerOf(episode, i));
          std::vector<int> waiting;
          {
            py::gil_scoped_release release;
            while (!episode.done() && waiting.empty()) {
              episode.Step();
              for (int i = 0; i < episode.num_robots(); ++i)
                if (planners[static_cast<size_t>(i)]->awaiting()) waiting.push_back(i);
            }
          }
          return waiting;
        }, py::arg("episode"),
        "step a marvel episode until some robot's planner waits for an action (or the episode is done); "
        "returns the waiting robots");
  m.def("marvel_planner", &MarvelPlannerOf, py::arg("episode"), py::arg("robot"), py::return_value_policy::reference,
        py::keep_alive<0, 1>(), "the MarvelPlanner of robot `robot` of a marvel episode");
}

}  // namespace

void AddWorldBindings(py::module_& m) {
  AddEpisodeParamsBindings(m);
  AddRunParamsBindings(m);
  AddAgentPortBindings(m);
  AddEpisodeBindings(m);
  AddGeneratedWorldBindings(m);
  AddEpisodePpiBindings(m);
  AddEpisodeGossipBindings(m);
  AddEpisodeMarvelBindings(m);
}

}  // namespace dexplore::bindings
