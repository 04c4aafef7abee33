// Planners (cpp/planners): what a decision records, every method's parameters
// and MethodParams, and the learned baseline (its policy, and the external
// control of its planner that the RL environment dexplore.rl uses). A live
// episode's planners are reached through the episode (bind_world.cc).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bind_fields.h"
#include "bindings.h"
#include "dexplore/planners/decision_csv.h"
#include "dexplore/planners/marvel_planner.h"
#include "dexplore/planners/method_params.h"
#include "dexplore/planners/planner.h"
#include "dexplore/planners/planner_factory.h"

namespace dexplore::bindings {

namespace {

void AddDecisionRecordBindings(py::module_& m) {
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
  m.attr("DECISIONS_CSV_HEADER") = DecisionCsvHeader();  // dexplored's decisions_csv files start with it too
}

// The method groups of MethodParams; PpiParams and GoalIntentParams (intent) and GossipParams
// (common) are bound with their areas.
void AddMethodGroupBindings(py::module_& m) {
  py::class_<FrontierParams> frontier(m, "FrontierParams", "greedy nearest-frontier baseline");
  frontier.def(py::init<>());
  BindFields(frontier);

  py::class_<MctsParams> mcts(m, "MctsParams", "MCTS / DMCE planner (docs/design.md Appendix A)");
  mcts.def(py::init<>());
  BindFields(mcts).def("validate", &MctsParams::Validate, "raises ValueError naming the first out-of-range field");

  py::class_<RrtParams> rrt(m, "RrtParams", "RRT frontier exploration (Umari & Mukhopadhyay 2017)");
  rrt.def(py::init<>());
  BindFields(rrt).def("validate", &RrtParams::Validate, "raises ValueError naming the first out-of-range field");

  py::class_<MmpfParams> mmpf(m, "MmpfParams",
                              "multi-robot multi-target potential field (SMMR-Explore), metric units");
  mmpf.def(py::init<>());
  BindFields(mmpf).def("validate", &MmpfParams::Validate, "raises ValueError naming the first out-of-range field");

  py::class_<MarvelParams> marvel(m, "MarvelParams", "learned baseline: policy file and candidate-viewpoint graph");
  marvel.def(py::init<>());
  BindFields(marvel).def("validate", &MarvelParams::Validate, "raises ValueError naming the first out-of-range field");
}

// MethodParams: one attribute per method group ("<group>.<field>" in configs).
void AddMethodParamsBindings(py::module_& m) {
  py::class_<MethodParams>(m, "MethodParams", "parameters of every method, by group")
      .def(py::init<>())
      .def_readwrite("frontier", &MethodParams::frontier, "frontier baseline")
      .def_readwrite("mcts", &MethodParams::mcts, "MCTS / DMCE planner (MctsParams)")
      .def_readwrite("ppi", &MethodParams::ppi, "PPI penalty (PpiParams; enabled by the method)")
      .def_readwrite("gi", &MethodParams::gi, "goal-level intent (GoalIntentParams; enabled by the method)")
      .def_readwrite("gossip", &MethodParams::gossip, "plan exchange (GossipParams)")
      .def_readwrite("rrt", &MethodParams::rrt, "rrt baseline (RrtParams)")
      .def_readwrite("mmpf", &MethodParams::mmpf, "mmpf baseline (MmpfParams)")
      .def_readwrite("marvel", &MethodParams::marvel, "learned baseline (MarvelParams)");

  m.def("method_names", &MethodNames, "every method name accepted by make_episode");
  m.def(
      "method_param_groups",
      [] {
        std::vector<std::string> out;
        MethodParams().Groups([&out](const char* group, auto&) { out.emplace_back(group); });
        return out;
      },
      "the groups of MethodParams, in table order");
}

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;
using MaskArray = py::array_t<uint8_t, py::array::c_style | py::array::forcecast>;

// The observation arrays of a graph: features (K, F) float32, mask (K,) uint8,
// positions (N, 2), gain_m2 (N,), path_m (N,).
py::dict GraphDict(const ViewpointGraph& g) {
  py::dict d;
  FloatArray features({g.max_nodes, kViewpointFeatures});
  std::copy(g.features.begin(), g.features.end(), features.mutable_data());
  MaskArray mask(g.max_nodes);
  std::copy(g.mask.begin(), g.mask.end(), mask.mutable_data());
  py::array_t<double> positions({g.num_nodes, 2});
  for (int k = 0; k < g.num_nodes; ++k) {
    positions.mutable_at(k, 0) = g.positions[static_cast<size_t>(k)].x();
    positions.mutable_at(k, 1) = g.positions[static_cast<size_t>(k)].y();
  }
  d["features"] = features;
  d["mask"] = mask;
  d["positions"] = positions;
  d["gain_m2"] = py::array_t<double>(g.num_nodes, g.gain_m2.data());
  d["path_m"] = py::array_t<double>(g.num_nodes, g.path_m.data());
  d["num_nodes"] = g.num_nodes;
  return d;
}

void AddMarvelBindings(py::module_& m) {
  std::vector<std::string> names(kViewpointFeatureNames.begin(), kViewpointFeatureNames.end());
  m.attr("viewpoint_feature_names") = names;

  py::class_<MarvelPolicy>(m, "MarvelPolicy", "the MARVEL-style attention policy, Eigen inference of a .npz")
      .def_static("load", &MarvelPolicy::Load, py::arg("path"),
                  "load a policy file; raises ValueError naming the problem and the fix")
      .def("logits", [](const MarvelPolicy& p, const FloatArray& features, const MaskArray& mask) {
             if (features.ndim() != 2 || features.shape(1) != kViewpointFeatures)
               throw std::invalid_argument("features must be (K, " + std::to_string(kViewpointFeatures) + ")");
             if (mask.ndim() != 1 || mask.shape(0) != features.shape(0))
               throw std::invalid_argument("mask must be (K,) for features of shape (K, F)");
             const int k = static_cast<int>(features.shape(0));
             const std::vector<float> logits = p.Logits(features.data(), mask.data(), k);
             return py::array_t<float>(k, logits.data());
           }, py::arg("features"), py::arg("mask"), "node logits (-inf where mask is 0)")
      .def_property_readonly("hidden", &MarvelPolicy::hidden, "hidden width of the network")
      .def_property_readonly("path", &MarvelPolicy::path, "the file it was loaded from");

  py::class_<MarvelPlanner>(m, "MarvelPlanner", "a robot's marvel planner inside an Episode (external control)")
      .def_property("external", &MarvelPlanner::external, &MarvelPlanner::SetExternal,
                    "True: every decision waits for set_action (the RL environment)")
      .def_property_readonly("awaiting", &MarvelPlanner::awaiting, "a graph waits for an action")
      .def("graph", [](const MarvelPlanner& p) { return GraphDict(p.graph()); },
           "the latest candidate graph: features (K, F), mask (K,), positions, gain_m2, path_m, num_nodes")
      .def("set_action", &MarvelPlanner::SetAction, py::arg("node"),
           "choose node `node` of the awaiting graph; raises if nothing awaits or the node is out of range");
}

}  // namespace

void AddPlannersBindings(py::module_& m) {
  AddDecisionRecordBindings(m);
  AddMethodGroupBindings(m);
  AddMethodParamsBindings(m);
  AddMarvelBindings(m);
}

}  // namespace dexplore::bindings
