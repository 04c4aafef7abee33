// The learned baseline: its parameters, the policy (Eigen inference), and the
// external control of its planner that the RL environment (dexplore.rl) uses.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bind_fields.h"
#include "bindings.h"
#include "dexplore/planners/marvel_planner.h"
#include "dexplore/planners/method_params.h"
#include "dexplore/world/episode.h"

namespace dexplore::bindings {
namespace {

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

MarvelPlanner& PlannerOf(Episode& episode, int robot) {
  if (robot < 0 || robot >= episode.num_robots())
    throw std::out_of_range("robot " + std::to_string(robot) + " is not in [0, " + std::to_string(episode.num_robots()) + ")");
  auto* planner = dynamic_cast<MarvelPlanner*>(&episode.agent(robot).mutable_planner());
  if (planner == nullptr)
    throw std::invalid_argument("robot " + std::to_string(robot) + " runs '" + episode.method() +
                                "', not marvel: build the episode with method 'marvel'");
  return *planner;
}

}  // namespace

void BindMarvel(py::module_& m) {
  py::class_<MarvelParams> params(m, "MarvelParams", "learned baseline: policy file and candidate-viewpoint graph");
  params.def(py::init<>());
  BindFields(params).def("validate", &MarvelParams::Validate, "raises ValueError naming the first out-of-range field");
  auto method_params = py::reinterpret_borrow<py::class_<MethodParams>>(m.attr("MethodParams"));
  method_params.def_readwrite("marvel", &MethodParams::marvel, "learned baseline (MarvelParams)");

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
  // The RL environment's inner loop in C++ (a Python loop over ticks was a tenth of its time).
  m.def("marvel_step_until_waiting", [](Episode& episode) {
          std::vector<MarvelPlanner*> planners;
          for (int i = 0; i < episode.num_robots(); ++i) planners.push_back(&PlannerOf(episode, i));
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
  m.def("marvel_planner", &PlannerOf, py::arg("episode"), py::arg("robot"), py::return_value_policy::reference,
        py::keep_alive<0, 1>(), "the MarvelPlanner of robot `robot` of a marvel episode");
}

}  // namespace dexplore::bindings
