#include <pybind11/stl.h>

#include "bindings.h"
#include "dexplore/common/method_traits.h"
#include "dexplore/planners/method_params.h"
#include "dexplore/planners/planner_factory.h"

namespace dexplore::bindings {
void BindPlanners(py::module_& m) {
  py::class_<FrontierParams>(m, "FrontierParams", "greedy nearest-frontier baseline")
      .def(py::init<>())
      .def_readwrite("min_cluster_cells", &FrontierParams::min_cluster_cells,
                     "ignore frontier clusters smaller than this (cells)")
      .def_readwrite("replan_period_s", &FrontierParams::replan_period_s, "re-choose the goal this often, seconds");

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
      .value("MCTS", PlannerKind::kMcts);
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
  py::class_<MctsParams>(m, "MctsParams", "MCTS / DMCE planner (docs/design.md Appendix A)")
      .def(py::init<>())
      .def_readwrite("gamma", &MctsParams::gamma, "discount of the UCT statistics per visit, unitless (0, 1]")
      .def_readwrite("exploration_c", &MctsParams::exploration_c, "UCB exploration constant c, unitless")
      .def_readwrite("actions_per_node", &MctsParams::actions_per_node, "displacement actions sampled per node, count")
      .def_readwrite("action_length_m", &MctsParams::action_length_m,
                     "displacement length, metres; 0 = 12 belief cells (6 m at 0.5 m, 3 m at 0.25 m)")
      .def_readwrite("sibling_min_sep_deg", &MctsParams::sibling_min_sep_deg,
                     "minimum angle between sibling actions, degrees")
      .def_readwrite("max_turn_deg", &MctsParams::max_turn_deg,
                     "below the root, actions within +- this of the node's heading, degrees")
      .def_readwrite("frontier_actions", &MctsParams::frontier_actions,
                     "root actions to the nearest frontier-cluster centroids, count")
      .def_readwrite("rollout_depth", &MctsParams::rollout_depth, "random displacements after the new node, count")
      .def_readwrite("rollout_beams", &MctsParams::rollout_beams, "beams of the simulated rollout sensor, count")
      .def_readwrite("rollout_range_m", &MctsParams::rollout_range_m,
                     "simulated sensor range, metres; 0 = the robot's lidar range")
      .def_readwrite("gain_discount", &MctsParams::gain_discount, "gain discounted by this^t (t in seconds), unitless")
      .def_readwrite("action_overhead_s", &MctsParams::action_overhead_s,
                     "action duration = this + distance / speed, seconds")
      .def_readwrite("min_root_visits", &MctsParams::min_root_visits,
                     "a decision tops up iterations to this many root visits, count")
      .def_readwrite("value_area_m2", &MctsParams::value_area_m2,
                     "newly known area worth a value of 1 (values do not depend on map size or resolution), m^2")
      .def_readwrite("min_gain_m2", &MctsParams::min_gain_m2,
                     "best plan's expected new area below this falls back to the nearest frontier, m^2")
      .def_readwrite("max_plan_waypoints", &MctsParams::max_plan_waypoints, "longest shared plan incl. start, count")
      .def_readwrite("reuse_tolerance_m", &MctsParams::reuse_tolerance_m,
                     "the tree is reused if the robot is this close to its root, metres")
      .def_readwrite("peer_fresh_s", &MctsParams::peer_fresh_s,
                     "peer plans this young count as fresh (freshest-plan replay, diagnostics), seconds")
      .def_readwrite("sample_attempts", &MctsParams::sample_attempts, "tries per random displacement, count")
      .def_readwrite("fallback_min_distance_m", &MctsParams::fallback_min_distance_m,
                     "the fallback frontier is at least this far (path length), metres")
      .def_readwrite("reachable_root_actions", &MctsParams::reachable_root_actions,
                     "root actions end on reachable known-free cells, durations by path length (false: DMCE's "
                     "straight lines through unknown space), bool")
      .def_readwrite("replan_exhausted_goals", &MctsParams::replan_exhausted_goals,
                     "decide again once nothing unknown is left in sensor range of the goal (false: DMCE, drive "
                     "on to the goal), bool")
      .def_readwrite("min_displacement_fraction", &MctsParams::min_displacement_fraction,
                     "a cut-short root displacement keeps at least this fraction of the action length, unitless")
      .def("validate", &MctsParams::Validate, "raises ValueError naming the first out-of-range field");
  py::class_<PpiParams>(m, "PpiParams", "Probabilistic Peer Intent field and penalty (docs/design.md section 2)")
      .def(py::init<>())
      .def_readwrite("enabled", &PpiParams::enabled, "apply the penalty (set by the +ppi methods), bool")
      .def_readwrite("lambda_ppi", &PpiParams::lambda_ppi, "R = IG - lambda_ppi * C, known fraction per unit exposure")
      .def_readwrite("sigma_m", &PpiParams::sigma_m, "Gaussian width sigma, metres")
      .def_readwrite("lambda_s", &PpiParams::lambda_s, "future-step decay exp(-lambda_s k), per segment")
      .def_readwrite("spacing_m", &PpiParams::spacing_m, "interpolation spacing dp along plans, metres")
      .def_readwrite("fresh_s", &PpiParams::fresh_s, "plans older than this (T_c) are ignored, seconds")
      .def_readwrite("truncate_sigmas", &PpiParams::truncate_sigmas, "rasterisation cut-off radius, sigmas")
      .def("validate", &PpiParams::Validate, "raises ValueError naming the first out-of-range field");
  py::class_<GossipParams>(m, "GossipParams", "plan exchange of the DMCE methods")
      .def(py::init<>())
      .def_readwrite("publish_period_s", &GossipParams::publish_period_s, "plan publish period, seconds")
      .def_readwrite("buffer_per_peer", &GossipParams::buffer_per_peer, "dmce: plans kept per peer, count")
      .def_readwrite("fresh_s", &GossipParams::fresh_s, "ppi/mh stores drop plans older than this (T_c), seconds")
      .def_readwrite("relay_policy", &GossipParams::relay_policy,
                     "\"\" (method default), one-hop, flood-latest, hop-limited or byte-budget")
      .def_readwrite("hop_limit", &GossipParams::hop_limit, "hop-limited: at most this many relays, count")
      .def_readwrite("bytes_per_s", &GossipParams::bytes_per_s, "byte-budget: broadcast budget per robot, bytes/s")
      .def_readwrite("max_waypoints", &GossipParams::max_waypoints, "decoder rejects longer plans, count")
      .def_readwrite("max_hop_count", &GossipParams::max_hop_count, "decoder rejects larger hop counts, count")
      .def_readwrite("future_tolerance_s", &GossipParams::future_tolerance_s,
                     "decoder rejects generation times beyond now + this, seconds")
      .def("validate", &GossipParams::Validate, "raises ValueError naming the first out-of-range field");
  auto method_params = py::reinterpret_borrow<py::class_<MethodParams>>(m.attr("MethodParams"));
  if (!py::hasattr(method_params, "mcts"))
    method_params.def_readwrite("mcts", &MethodParams::mcts, "MCTS / DMCE planner (MctsParams)");
  if (!py::hasattr(method_params, "ppi"))
    method_params.def_readwrite("ppi", &MethodParams::ppi, "PPI penalty (PpiParams; enabled by the method)");
  if (!py::hasattr(method_params, "gossip"))
    method_params.def_readwrite("gossip", &MethodParams::gossip, "plan exchange (GossipParams)");
}
}  // namespace dexplore::bindings
