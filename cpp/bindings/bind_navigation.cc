#include "bindings.h"

namespace dexplore::bindings {
void BindNavigation(py::module_& /*m*/) {}
}  // namespace dexplore::bindings
