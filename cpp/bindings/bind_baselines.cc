#include "bindings.h"

namespace dexplore::bindings {
void BindBaselines(py::module_& /*m*/) {}
}  // namespace dexplore::bindings
