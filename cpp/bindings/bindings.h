#pragma once
// One Add<Area>Bindings per C++ area (bind_<area>.cc): every type is bound
// once, in the file of the area whose header declares it (functions that take
// an Episode are world's). module.cc calls them bottom up (cpp/CMakeLists.txt's
// order), so a type is bound before any signature names it.
#include <pybind11/pybind11.h>

namespace dexplore::bindings {
namespace py = pybind11;
void AddCommonBindings(py::module_& m);
void AddMapBindings(py::module_& m);
void AddSensingBindings(py::module_& m);
void AddNavigationBindings(py::module_& m);
void AddMetricsBindings(py::module_& m);
void AddIntentBindings(py::module_& m);
void AddGossipBindings(py::module_& m);
void AddPlannersBindings(py::module_& m);
void AddAgentBindings(py::module_& m);
void AddWorldBindings(py::module_& m);
void AddBenchBindings(py::module_& m);
void AddDaemonBindings(py::module_& m);
}  // namespace dexplore::bindings
