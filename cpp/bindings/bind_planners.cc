#include <pybind11/stl.h>

#include "bind_fields.h"
#include "bindings.h"
#include "dexplore/common/method_traits.h"
#include "dexplore/planners/method_params.h"
#include "dexplore/planners/planner_factory.h"

namespace dexplore::bindings {
void BindPlanners(py::module_& m) {
  py::class_<FrontierParams> frontier(m, "FrontierParams", "greedy nearest-frontier baseline");
  frontier.def(py::init<>());
  BindFields(frontier);

  // MethodParams: one attribute per method group ("<group>.<field>" in configs).
  py::class_<MethodParams>(m, "MethodParams", "parameters of every method, by group")
      .def(py::init<>())
      .def_readwrite("frontier", &MethodParams::frontier, "frontier baseline");

  m.def("method_names", &MethodNames, "every method name accepted by make_episode");

  // The method table (common/method_traits.h): what each method is made of.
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
      .def("__repr__", [](const MethodTraits& t) { return "MethodTraits('" + std::string(t.name) + "')"; });
  m.def("method_traits", [](const std::string& method) { return TraitsOf(method); }, py::arg("method"),
        "the traits of a method; raises ValueError for an unknown one");

  // --- DMCE family: MctsParams, PpiParams, GossipParams (groups mcts, ppi, gossip) ---
  py::class_<MctsParams> mcts(m, "MctsParams", "MCTS / DMCE planner (docs/design.md Appendix A)");
  mcts.def(py::init<>());
  BindFields(mcts).def("validate", &MctsParams::Validate, "raises ValueError naming the first out-of-range field");
  py::class_<PpiParams> ppi(m, "PpiParams", "Probabilistic Peer Intent field and penalty (docs/design.md section 2)");
  ppi.def(py::init<>())
      .def_readwrite("enabled", &PpiParams::enabled, "apply the penalty (set by the +ppi methods), bool");
  BindFields(ppi).def("validate", &PpiParams::Validate, "raises ValueError naming the first out-of-range field");
  py::class_<GossipParams> gossip(m, "GossipParams", "plan exchange of the DMCE methods");
  gossip.def(py::init<>());
  BindFields(gossip).def("validate", &GossipParams::Validate, "raises ValueError naming the first out-of-range field");
  auto method_params = py::reinterpret_borrow<py::class_<MethodParams>>(m.attr("MethodParams"));
  if (!py::hasattr(method_params, "mcts"))
    method_params.def_readwrite("mcts", &MethodParams::mcts, "MCTS / DMCE planner (MctsParams)");
  if (!py::hasattr(method_params, "ppi"))
    method_params.def_readwrite("ppi", &MethodParams::ppi, "PPI penalty (PpiParams; enabled by the method)");
  if (!py::hasattr(method_params, "gossip"))
    method_params.def_readwrite("gossip", &MethodParams::gossip, "plan exchange (GossipParams)");
}
}  // namespace dexplore::bindings
