#include "bindings.h"

namespace dexplore::bindings {
void BindGossip(py::module_& /*m*/) {}
}  // namespace dexplore::bindings
