#include <pybind11/stl.h>

#include "bindings.h"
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
}
}  // namespace dexplore::bindings
