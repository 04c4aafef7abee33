// PPI (cpp/intent): its parameters and the field. The field a robot of a live
// episode sees is bound with the episode (bind_world.cc).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bind_arrays.h"
#include "bind_fields.h"
#include "bindings.h"
#include "dexplore/intent/goal_intent.h"
#include "dexplore/intent/ppi_field.h"

namespace dexplore::bindings {

void AddIntentBindings(py::module_& m) {
  py::class_<PpiParams> ppi(m, "PpiParams", "Probabilistic Peer Intent field and penalty (docs/design.md section 2)");
  ppi.def(py::init<>())
      .def_readwrite("enabled", &PpiParams::enabled, "apply the penalty (set by the +ppi methods), bool");
  BindFields(ppi).def("validate", &PpiParams::Validate, "raises ValueError naming the first out-of-range field");

  py::class_<PpiField>(m, "PpiField", "PPI field P(x) in [0, 1] rasterised at cell centres")
      .def(py::init<const PpiParams&>(), py::arg("params") = PpiParams{})
      .def("build", &PpiField::Build, py::arg("geometry"), py::arg("plans"), py::arg("self_id"), py::arg("now_s"),
           "rasterise from the fresh peer plans at now_s (s); returns the number of plans used")
      .def("at", &PpiField::At, py::arg("p"), "P at the cell containing p (m); 0 outside")
      .def("values", [](const PpiField& f) { return FieldArray(f.geometry(), f.values()); },
           "the field as a (height, width) float32 array, row 0 = lowest y")
      .def_property_readonly("plans_used", &PpiField::plans_used, "fresh peer plans in the field");
  py::class_<GoalIntentParams> gi(m, "GoalIntentParams",
                                  "goal-level intent: what a robot claims and how it counts peers' claims "
                                  "(docs/design.md, \"Goal-level intent\")");
  gi.def(py::init<>())
      .def_readwrite("enabled", &GoalIntentParams::enabled, "share and count intents (set by the +gi methods), bool");
  BindFields(gi).def("validate", &GoalIntentParams::Validate, "raises ValueError naming the first out-of-range field");
  m.def("claim_probability", &ClaimProbability, py::arg("params"), py::arg("hop_count"),
        "share of rollouts a received intent holds in after hop_count relays");

  m.def("evaluate_ppi", &EvaluatePpi, py::arg("plans"), py::arg("self_id"), py::arg("now_s"), py::arg("params"),
        py::arg("x"), "exact P(x) at a point x (m) from the fresh peer plans at now_s (s)");
}

}  // namespace dexplore::bindings
