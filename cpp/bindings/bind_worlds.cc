#include "bindings.h"

namespace dexplore::bindings {
void BindWorlds(py::module_& /*m*/) {}
}  // namespace dexplore::bindings
