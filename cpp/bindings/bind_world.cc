#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "dexplore/world/episode.h"
#include "dexplore/world/episode_builder.h"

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
      .def_readonly("goal_distance_m", &DecisionRecord::goal_distance_m, "straight line from the robot, metres");
  // RadioParams and LidarParams are bound with their areas (bind_sensing.cc).
  py::class_<RobotParams>(m, "RobotParams", "physical robot parameters shared by every method")
      .def(py::init<>())
      .def_readwrite("speed_mps", &RobotParams::speed_mps, "cruise speed, m/s")
      .def_readwrite("diameter_m", &RobotParams::diameter_m, "robot diameter, metres")
      .def_readwrite("inflation_factor", &RobotParams::inflation_factor,
                     "obstacle inflation radius as a multiple of the diameter")
      .def_readwrite("lidar", &RobotParams::lidar, "onboard lidar");
  py::class_<EpisodeParams>(m, "EpisodeParams", "episode loop parameters")
      .def(py::init<>())
      .def_readwrite("dt_s", &EpisodeParams::dt_s, "fixed time step, seconds")
      .def_readwrite("duration_s", &EpisodeParams::duration_s, "time limit, seconds")
      .def_readwrite("stop_coverage", &EpisodeParams::stop_coverage, "stop once coverage >= this (fraction)")
      .def_readwrite("sample_period_s", &EpisodeParams::sample_period_s, "time-series sampling period, seconds")
      .def_readwrite("map_share_period_s", &EpisodeParams::map_share_period_s,
                     "robots in radio range merge maps this often, seconds")
      .def_readwrite("start_area_m", &EpisodeParams::start_area_m, "side of the square start area, metres")
      .def_readwrite("iterations_per_s", &EpisodeParams::iterations_per_s,
                     "planner iterations per simulated second per robot")
      .def_readwrite("stuck_timeout_s", &EpisodeParams::stuck_timeout_s,
                     "no progress for this long forces a new decision, seconds")
      .def_readwrite("trajectory_period_s", &EpisodeParams::trajectory_period_s,
                     "trajectory recording period, seconds")
      .def_readwrite("idle_retry_s", &EpisodeParams::idle_retry_s,
                     "a robot with no goal asks its planner again after this, seconds")
      .def_readwrite("planning_resolution_m", &EpisodeParams::planning_resolution_m,
                     "belief-map resolution (planning, scan insertion), metres; 0 = automatic (half the robot "
                     "diameter, at most 0.5 m, never finer than the map)")
      .def_readwrite("share_maps_globally", &EpisodeParams::share_maps_globally,
                     "every robot's map merges with every other's, in range or not (dmce-global sets it), bool")
      .def_readwrite("radio", &EpisodeParams::radio, "radio model")
      .def_readwrite("robot", &EpisodeParams::robot, "robot model")
      .def("validate", &EpisodeParams::Validate, "raise ValueError naming the first out-of-range field");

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
      .def("team_map", &Episode::TeamMap, "union of all beliefs")
      .def("explorable", [](const Episode& e) {
             const auto& mask = e.coverage().explorable();
             py::array_t<uint8_t> out({e.truth().height(), e.truth().width()});
             std::copy(mask.begin(), mask.end(), out.mutable_data());
             return out;
           }, "explorable set as a (height, width) uint8 array, row 0 = lowest y")
      .def("observers", [](const Episode& e) {
             const auto& masks = e.coverage().masks();
             py::array_t<uint64_t> out({e.truth().height(), e.truth().width()});
             std::copy(masks.begin(), masks.end(), out.mutable_data());
             return out;
           }, "bitmask of robots whose own sensor observed each cell, (height, width) uint64")
      .def("position", [](const Episode& e, int id) { return e.robot(id).position; }, py::arg("robot"),
           "current position, metres")
      .def("start", [](const Episode& e, int id) { return e.robot(id).start; }, py::arg("robot"),
           "start position, metres")
      .def("trajectory", [](const Episode& e, int id) { return PointsArray(e.robot(id).trajectory); },
           py::arg("robot"), "sampled positions (n, 2), metres")
      .def("last_plan", [](const Episode& e, int id) { return PointsArray(e.robot(id).last_plan); },
           py::arg("robot"), "latest shared plan (n, 2), metres; empty if the method shares none")
      .def("current_plan", [](const Episode& e, int id) { return PointsArray(e.planner(id).CurrentPlan()); },
           py::arg("robot"), "plan the robot would publish now (n, 2), metres")
      .def("goal", [](const Episode& e, int id) -> py::object {
             const RobotState& r = e.robot(id);
             if (!r.has_goal) return py::none();
             return py::cast(r.goal);
           }, py::arg("robot"), "current goal (m) or None")
      .def("decision_log", [](const Episode& e, int id) { return e.planner(id).DecisionLog(); },
           py::arg("robot"), "every decision of the robot's planner with its reasons (DecisionRecord); "
           "empty for methods that keep none")
      .def("peer_plans", &Episode::PeerPlans, py::arg("robot"),
           "the peer plans (PeerPlan) robot holds now, after its storage rule; empty if none are shared")
      .def_property_readonly("sample_times", &Episode::sample_times, "time-series sample times, seconds")
      .def_property_readonly("coverage_series", &Episode::coverage_series, "coverage at each sample")
      .def_property_readonly("knowledge_series", &Episode::knowledge_series,
                             "per robot, knowledge at each sample")
      .def("metrics", &Episode::Metrics, "scalar metrics (t90_s/t95_s < 0 when not reached)");

  m.def("make_episode", &MakeEpisode, py::arg("truth"), py::arg("starts"), py::arg("params"), py::arg("method"),
        py::arg("method_params"), py::arg("seed"), "an Episode for a method by name");
  m.def("sample_starts", [](const OccupancyGrid& truth, const Eigen::Vector2d& centre, double area_m, int count,
                            double diameter_m, uint64_t seed) {
          Rng rng(seed);
          return SampleStarts(truth, centre, area_m, count, diameter_m, rng);
        }, py::arg("truth"), py::arg("centre"), py::arg("area_m"), py::arg("count"), py::arg("diameter_m"),
        py::arg("seed"), "seeded start positions (m) in a square start area around centre (m)");
}

}  // namespace dexplore::bindings
