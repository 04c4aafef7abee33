// PPI: the field itself, and the field a robot of a live episode sees.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "dexplore/intent/ppi_field.h"
#include "dexplore/planners/mcts_planner.h"
#include "dexplore/world/episode.h"

namespace dexplore::bindings {

namespace {
// (height, width) float32 array, row 0 = lowest y (map frame), like OccupancyGrid.cells().
py::array_t<float> FieldArray(const GridGeometry& g, const std::vector<float>& values) {
  py::array_t<float> out({g.height, g.width});
  if (values.empty()) std::fill(out.mutable_data(), out.mutable_data() + out.size(), 0.0f);
  else std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}
}  // namespace

void BindIntent(py::module_& m) {
  py::class_<PpiField>(m, "PpiField", "PPI field P(x) in [0, 1] rasterised at cell centres")
      .def(py::init<const PpiParams&>(), py::arg("params") = PpiParams{})
      .def("build", &PpiField::Build, py::arg("geometry"), py::arg("plans"), py::arg("self_id"), py::arg("now_s"),
           "rasterise from the fresh peer plans at now_s (s); returns the number of plans used")
      .def("at", &PpiField::At, py::arg("p"), "P at the cell containing p (m); 0 outside")
      .def("values", [](const PpiField& f) { return FieldArray(f.geometry(), f.values()); },
           "the field as a (height, width) float32 array, row 0 = lowest y")
      .def_property_readonly("plans_used", &PpiField::plans_used, "fresh peer plans in the field");
  m.def("evaluate_ppi", &EvaluatePpi, py::arg("plans"), py::arg("self_id"), py::arg("now_s"), py::arg("params"),
        py::arg("x"), "exact P(x) at a point x (m) from the fresh peer plans at now_s (s)");
  m.def("ppi_field", [](const Episode& episode, int robot) {
          const auto* planner = dynamic_cast<const MctsPlanner*>(&episode.planner(robot));
          const GridGeometry& g = episode.belief(robot).geometry();
          if (planner == nullptr || !planner->ppi_params().enabled) return FieldArray(g, {});
          const PpiField& f = planner->ppi_field();
          return FieldArray(g, f.geometry() == g ? f.values() : std::vector<float>{});
        }, py::arg("episode"), py::arg("robot"),
        "the PPI field robot last planned with, (height, width) float32 (zeros unless the method uses PPI)");
}

}  // namespace dexplore::bindings
