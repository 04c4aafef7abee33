#include "bindings.h"

namespace dexplore::bindings {
void BindSensing(py::module_& /*m*/) {}
}  // namespace dexplore::bindings
