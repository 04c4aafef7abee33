// Parameters of the baselines `rrt` and `mmpf` (the planners themselves are
// built through the episode by method name).
#include <string>

#include "bind_fields.h"
#include "bindings.h"
#include "dexplore/planners/method_params.h"

namespace dexplore::bindings {

void BindBaselines(py::module_& m) {
  py::class_<RrtParams> rrt(m, "RrtParams", "RRT frontier exploration (Umari & Mukhopadhyay 2017)");
  rrt.def(py::init<>());
  BindFields(rrt).def("validate", &RrtParams::Validate, "raises ValueError naming the first out-of-range field");

  py::class_<MmpfParams> mmpf(m, "MmpfParams",
                              "multi-robot multi-target potential field (SMMR-Explore), metric units");
  mmpf.def(py::init<>());
  BindFields(mmpf).def("validate", &MmpfParams::Validate, "raises ValueError naming the first out-of-range field");

  // The groups on MethodParams (bound in bind_planners.cc), unless bound there.
  auto method_params = py::reinterpret_borrow<py::class_<MethodParams>>(m.attr("MethodParams"));
  if (!py::hasattr(method_params, "rrt"))
    method_params.def_readwrite("rrt", &MethodParams::rrt, "rrt baseline (RrtParams)");
  if (!py::hasattr(method_params, "mmpf"))
    method_params.def_readwrite("mmpf", &MethodParams::mmpf, "mmpf baseline (MmpfParams)");
}

}  // namespace dexplore::bindings
