// The types several areas exchange (cpp/common): the robot's, lidar's and
// gossip's parameters, a peer plan and the method table.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bind_arrays.h"
#include "bind_fields.h"
#include "bindings.h"
#include "dexplore/common/gossip_params.h"
#include "dexplore/common/lidar_params.h"
#include "dexplore/common/method_traits.h"
#include "dexplore/common/peer_plan.h"
#include "dexplore/common/robot_params.h"

namespace dexplore::bindings {

namespace {

std::vector<Eigen::Vector2d> PointsFromArray(py::array_t<double, py::array::c_style | py::array::forcecast> a) {
  if (a.ndim() != 2 || (a.shape(1) != 2 && a.shape(0) != 0))
    throw std::invalid_argument("waypoints must be an (n, 2) array of metres");
  std::vector<Eigen::Vector2d> out;
  auto r = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) out.emplace_back(r(i, 0), r(i, 1));
  return out;
}

void AddParamsBindings(py::module_& m) {
  py::class_<LidarParams> lidar(m, "LidarParams", "Planar 360-degree lidar: beam count and range (m)");
  lidar.def(py::init([](int beams, double range_m) { return LidarParams{beams, range_m}; }), py::arg("beams") = 360,
            py::arg("range_m") = 8.0, "beams per revolution (beam 0 along +x) and maximum range, metres");
  BindFields(lidar).def("__repr__", [](const LidarParams& p) {
        return "LidarParams(beams=" + std::to_string(p.beams) + ", range_m=" + std::to_string(p.range_m) + ")";
      });

  py::class_<RobotParams> robot(m, "RobotParams", "physical robot parameters shared by every method");
  robot.def(py::init<>());
  BindFields(robot)
      .def_readwrite("lidar", &RobotParams::lidar, "onboard lidar")
      .def("validate", &RobotParams::Validate, "raise ValueError naming the first out-of-range field");

  py::class_<GossipParams> gossip(m, "GossipParams", "plan exchange of the DMCE methods");
  gossip.def(py::init<>());
  BindFields(gossip).def("validate", &GossipParams::Validate, "raises ValueError naming the first out-of-range field");
}

void AddPeerPlanBindings(py::module_& m) {
  py::class_<GoalIntent>(m, "GoalIntent", "a robot's goal-level intent: discs of radius_m around points")
      .def(py::init<>())
      .def_property(
          "points", [](const GoalIntent& g) { return PointsArray(g.points); },
          [](GoalIntent& g, py::array_t<double, py::array::c_style | py::array::forcecast> a) {
            g.points = PointsFromArray(a);
          },
          "(m, 2) array of claimed points, metres, map frame")
      .def_readwrite("radius_m", &GoalIntent::radius_m, "disc radius, metres (0: the points' frontier cells)")
      .def("empty", &GoalIntent::empty, "no claimed point")
      .def("__eq__", [](const GoalIntent& a, const GoalIntent& b) { return a == b; });

  py::class_<PeerPlan>(m, "PeerPlan", "a peer's plan as a receiver holds it (decoded from an LCM plan_t or plan_intent_t)")
      .def(py::init<>())
      .def_readwrite("source_id", &PeerPlan::source_id, "robot that generated the plan")
      .def_readwrite("sender_id", &PeerPlan::sender_id, "robot that transmitted this copy")
      .def_readwrite("hop_count", &PeerPlan::hop_count, "relays so far (0 = direct from the source)")
      .def_readwrite("sequence", &PeerPlan::sequence, "source's plan counter")
      .def_readwrite("generation_time_s", &PeerPlan::generation_time_s,
                     "generation time on the holder's clock, seconds (a peer's: reception time minus its age)")
      .def_readwrite("received_time_s", &PeerPlan::received_time_s, "the holder's clock at reception, seconds")
      .def_readwrite("source_utime", &PeerPlan::source_utime,
                     "generation time on the source's clock, microseconds (with source_id and sequence: its identity)")
      .def_property(
          "waypoints", [](const PeerPlan& p) { return PointsArray(p.waypoints); },
          [](PeerPlan& p, py::array_t<double, py::array::c_style | py::array::forcecast> a) {
            p.waypoints = PointsFromArray(a);
          },
          "(n, 2) array of waypoints, metres, map frame; row 0 = the source's position")
      .def_readwrite("has_intent", &PeerPlan::has_intent, "sent as a plan_intent_t (goal-intent methods), bool")
      .def_readwrite("intent", &PeerPlan::intent, "the source's goal intent (GoalIntent; if has_intent)")
      .def("__repr__", [](const PeerPlan& p) {
        return "PeerPlan(source_id=" + std::to_string(p.source_id) + ", sender_id=" + std::to_string(p.sender_id) +
               ", hop_count=" + std::to_string(p.hop_count) + ", sequence=" + std::to_string(p.sequence) +
               ", generation_time_s=" + std::to_string(p.generation_time_s) +
               ", waypoints=" + std::to_string(p.waypoints.size()) + ")";
      });
}

// The method table (common/method_traits.h): what each method is made of.
void AddMethodTableBindings(py::module_& m) {
  py::enum_<PlannerKind>(m, "PlannerKind", "the planner a method runs")
      .value("FRONTIER", PlannerKind::kFrontier)
      .value("RRT", PlannerKind::kRrt)
      .value("MMPF", PlannerKind::kMmpf)
      .value("MCTS", PlannerKind::kMcts)
      .value("MARVEL", PlannerKind::kMarvel);
  py::enum_<PeerPlanUse>(m, "PeerPlanUse", "how an MCTS planner replays peer plans")
      .value("NONE", PeerPlanUse::kNone)
      .value("SAMPLE_BUFFER", PeerPlanUse::kSampleBuffer)
      .value("FRESHEST", PeerPlanUse::kFreshest);
  py::class_<MethodTraits>(m, "MethodTraits", "what a method is made of (method_traits(name))")
      .def_property_readonly("name", [](const MethodTraits& t) { return std::string(t.name); }, "method name")
      .def_readonly("planner", &MethodTraits::planner, "the planner it runs")
      .def_readonly("peer_plans", &MethodTraits::peer_plans, "MCTS: how peer plans are replayed")
      .def_readonly("ppi", &MethodTraits::ppi, "MCTS: the PPI penalty is enabled")
      .def_readonly("shares_plans", &MethodTraits::shares_plans, "publishes and receives plans")
      .def_readonly("latest_per_source", &MethodTraits::latest_per_source,
                    "stores the freshest plan per source (else the last gossip.buffer_per_peer per peer)")
      .def_property_readonly("default_relay", [](const MethodTraits& t) { return std::string(t.default_relay); },
                             "relay policy when gossip.relay_policy is empty (\"\" if it shares no plans)")
      .def_readonly("global_plans", &MethodTraits::global_plans, "every publish reaches every robot")
      .def_readonly("global_maps", &MethodTraits::global_maps, "every map merges with every other's")
      .def_readonly("goal_intent", &MethodTraits::goal_intent, "plans go with a goal intent (plan_intent_t)")
      .def("__repr__", [](const MethodTraits& t) { return "MethodTraits('" + std::string(t.name) + "')"; });
  m.def("method_traits", [](const std::string& method) { return TraitsOf(method); }, py::arg("method"),
        "the traits of a method; raises ValueError for an unknown one");
}

}  // namespace

void AddCommonBindings(py::module_& m) {
  AddParamsBindings(m);
  AddPeerPlanBindings(m);
  AddMethodTableBindings(m);
}

}  // namespace dexplore::bindings
