#include "bindings.h"

namespace dexplore::bindings {
void BindIntent(py::module_& /*m*/) {}
}  // namespace dexplore::bindings
