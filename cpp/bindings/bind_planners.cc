#include "bindings.h"

namespace dexplore::bindings {
void BindPlanners(py::module_& /*m*/) {}
}  // namespace dexplore::bindings
