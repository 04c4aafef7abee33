#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bind_fields.h"
#include "bindings.h"
#include "dexplore/agent/robot_agent.h"
#include "dexplore/gossip/gossip_endpoint.h"
#include "dexplore/planners/mcts_planner.h"
#include "dexplore/sensing/radio.h"
#include "dexplore/world/episode.h"
#include "dexplore/world/episode_builder.h"
#include "dexplore/world/motion.h"

namespace dexplore::bindings {

namespace {
py::array_t<double> PointsArray(const std::vector<Eigen::Vector2d>& points) {
  py::array_t<double> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{2}});
  auto a = out.mutable_unchecked<2>();
  for (size_t i = 0; i < points.size(); ++i) {
    a(i, 0) = points[i].x();
    a(i, 1) = points[i].y();
  }
  return out;
}
}  // namespace

void BindWorld(py::module_& m) {
  py::class_<DecisionRecord>(m, "DecisionRecord", "one planner decision with its reasons")
      .def_readonly("time_s", &DecisionRecord::time_s, "sim time of the decision, seconds")
      .def_readonly("kind", &DecisionRecord::kind, "displacement, frontier, fallback or none (no goal)")
      .def_readonly("reason", &DecisionRecord::reason, "for fallbacks: low_gain or no_branch; else empty")
      .def_readonly("gain_m2", &DecisionRecord::gain_m2, "expected newly known area of the chosen plan, m^2")
      .def_readonly("goal", &DecisionRecord::goal, "goal, metres")
      .def_readonly("goal_distance_m", &DecisionRecord::goal_distance_m, "straight line from the robot, metres")
      .def_readonly("penalty_m2", &DecisionRecord::penalty_m2,
                    "MCTS: mean PPI penalty lambda*C of the chosen branch, m^2 (0 without PPI)")
      .def_readonly("best_gain_m2", &DecisionRecord::best_gain_m2, "MCTS: highest mean gain of any root branch, m^2")
      .def_readonly("best_penalty_m2", &DecisionRecord::best_penalty_m2, "MCTS: that branch's mean PPI penalty, m^2")
      .def_readonly("ppi_changed", &DecisionRecord::ppi_changed,
                    "MCTS with PPI: the branch chosen by value is not the best-gain one")
      .def_property_readonly("branches", [](const DecisionRecord& r) {
             py::list out;
             for (const auto& b : r.branches) {
               py::dict d;
               d["end"] = b.end;
               d["gain_m2"] = b.gain_m2;
               d["penalty_m2"] = b.penalty_m2;
               d["visits"] = b.visits;
               out.append(d);
             }
             return out;
           }, "MCTS: every visited root branch at the decision: end (m), mean gain_m2, mean penalty_m2, visits");
  py::class_<RolloutRecord>(m, "RolloutRecord", "one MCTS rollout's information gain and PPI exposure")
      .def_readonly("time_s", &RolloutRecord::time_s, "sim time, seconds")
      .def_readonly("gain_m2", &RolloutRecord::gain_m2, "IG, m^2")
      .def_readonly("penalty_m2", &RolloutRecord::penalty_m2, "lambda_PPI * C, m^2")
      .def_readonly("exposure", &RolloutRecord::exposure, "C: the sum of P over the rollout's steps");
  // RadioParams and LidarParams are bound with their areas (bind_sensing.cc).
  py::class_<RobotParams> robot(m, "RobotParams", "physical robot parameters shared by every method");
  robot.def(py::init<>());
  BindFields(robot)
      .def_readwrite("lidar", &RobotParams::lidar, "onboard lidar")
      .def("validate", &RobotParams::Validate, "raise ValueError naming the first out-of-range field");
  py::class_<AgentParams> agent(m, "AgentParams", "every robot's decision loop and exchange (the same in dexplored)");
  agent.def(py::init<>());
  BindFields(agent).def("validate", &AgentParams::Validate, "raise ValueError naming the first out-of-range field");
  py::class_<EpisodeParams> episode(m, "EpisodeParams", "episode loop parameters");
  episode.def(py::init<>());
  BindFields(episode)
      .def_readwrite("radio", &EpisodeParams::radio, "radio model")
      .def_readwrite("robot", &EpisodeParams::robot, "robot model")
      .def_readwrite("agent", &EpisodeParams::agent, "every robot's decision loop and exchange (AgentParams)")
      .def("validate", &EpisodeParams::Validate, "raise ValueError naming the first out-of-range field");

  BindAgentPorts(m);

  py::class_<CoverageTracker>(m, "CoverageTracker",
                              "exact team coverage and lifetime overlap on the truth's explorable cells")
      .def(py::init([](const py::array_t<uint8_t, py::array::c_style | py::array::forcecast>& explorable,
                       int num_robots) {
             return CoverageTracker(std::vector<uint8_t>(explorable.data(), explorable.data() + explorable.size()),
                                    num_robots);
           }), py::arg("explorable"), py::arg("num_robots"), "explorable: (height, width) mask, row 0 = lowest y")
      .def("mark", [](CoverageTracker& t, const py::array_t<int32_t, py::array::c_style | py::array::forcecast>& cells,
                      int robot) {
             if (robot < 0 || robot >= t.num_robots())
               throw std::out_of_range("robot id " + std::to_string(robot) + " outside the team [0, " +
                                       std::to_string(t.num_robots()) + ")");
             const auto n = static_cast<int64_t>(t.explorable().size());
             for (py::ssize_t k = 0; k < cells.size(); ++k) {
               const int32_t c = cells.data()[k];
               if (c < 0 || c >= n) throw std::out_of_range("cell index outside the map");
               t.Mark(c, robot);
             }
           }, py::arg("cells"), py::arg("robot"), "count cells (flat indices) robot's own sensor observed")
      .def_property_readonly("coverage", &CoverageTracker::coverage, "covered fraction of the explorable cells")
      .def_property_readonly("overlap", &CoverageTracker::overlap,
                             "fraction of covered cells observed by two or more robots")
      .def_property_readonly("covered_count", &CoverageTracker::covered_count, "cells covered")
      .def_property_readonly("explorable_count", &CoverageTracker::explorable_count, "explorable cells")
      .def("first_count", &CoverageTracker::first_count, py::arg("robot"),
           "explorable cells the robot observed before any other robot")
      .def("late_count", &CoverageTracker::late_count, py::arg("robot"),
           "explorable cells the robot observed after another robot had (its overlap)")
      .def("first_late_counts", [](const CoverageTracker& t, int num_robots) {
             py::array_t<int64_t> out({2, num_robots});
             for (int i = 0; i < num_robots; ++i) {
               out.mutable_at(0, i) = t.first_count(i);
               out.mutable_at(1, i) = t.late_count(i);
             }
             return out;
           }, py::arg("num_robots"), "(2, num_robots) array: first_count and late_count of robots 0..num_robots-1");

  py::class_<ThresholdCrossing>(m, "ThresholdCrossing",
                                "the first time a coverage series reaches a threshold, interpolated within the step")
      .def(py::init<double>(), py::arg("threshold"), "threshold: fraction in (0, 1]")
      .def("update", &ThresholdCrossing::Update, py::arg("before"), py::arg("after"), py::arg("time_s"),
           py::arg("dt_s"), "coverage went from before to after over the step ending at time_s (s) of length dt_s; "
           "True the first time the threshold is reached")
      .def_property_readonly("threshold", &ThresholdCrossing::threshold, "fraction")
      .def_property_readonly("reached", &ThresholdCrossing::reached, "reached yet")
      .def_property_readonly("time_s", [](const ThresholdCrossing& c) -> py::object {
             return c.reached() ? py::cast(c.time_s()) : py::none();
           }, "the crossing instant, seconds, or None");

  py::class_<Episode>(m, "Episode", "one deterministic multi-robot exploration episode")
      .def("step", &Episode::Step, "advance one time step")
      .def("run_until", &Episode::RunUntil, py::arg("t_s"), py::call_guard<py::gil_scoped_release>(),
           "step until sim time >= t_s (s) or done")
      .def_property_readonly("done", &Episode::done, "time limit or coverage saturation reached")
      .def_property_readonly("time_s", &Episode::time_s, "sim time, seconds")
      .def_property_readonly("num_robots", &Episode::num_robots, "team size")
      .def_property_readonly("params", &Episode::params, "the episode's parameters (copy)")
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
              "(height, width, 2) above (bit r % 64 of word r // 64 = robot r)")
      .def("position", [](const Episode& e, int id) { return e.robot(id).position; }, py::arg("robot"),
           "current position, metres")
      .def("heading", [](const Episode& e, int id) { return e.robot(id).heading_rad; }, py::arg("robot"),
           "current heading, radians (counter-clockwise from +x)")
      .def("radio_links", [](const Episode& e) {
             // The pairs the radio connects now: the same range and line-of-sight test Route uses.
             std::vector<std::pair<int, int>> links;
             for (int i = 0; i < e.num_robots(); ++i)
               for (int j = i + 1; j < e.num_robots(); ++j)
                 if (CanTalk(e.truth(), e.robot(i).position, e.robot(j).position, e.params().radio))
                   links.emplace_back(i, j);
             return links;
           }, "robot pairs (i, j), i < j, within radio range and line of sight now")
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
           }, py::arg("robot"), "current goal (m) or None")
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
           "the peer plans (PeerPlan) robot holds now, after its storage rule; empty if none are shared")
      .def_property_readonly("sample_times", &Episode::sample_times, "time-series sample times, seconds")
      .def_property_readonly("coverage_series", &Episode::coverage_series, "coverage at each sample")
      .def_property_readonly("coverage_tracker", &Episode::coverage, py::return_value_policy::reference_internal,
                             "the live CoverageTracker (coverage, overlap, per-robot first/late counts)")
      .def_property_readonly("method", &Episode::method, "the exploration method")
      .def_property_readonly("knowledge_series", &Episode::knowledge_series,
                             "per robot, knowledge at each sample")
      .def("metrics", &Episode::Metrics, "scalar metrics (t90_s/t95_s < 0 when not reached)");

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
        "threads episodes tick their robots on (DEXPLORE_THREADS, else the cores, at most 8); the episode is the "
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

}  // namespace dexplore::bindings
