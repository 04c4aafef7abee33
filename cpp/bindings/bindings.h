#pragma once
#include <pybind11/pybind11.h>

namespace dexplore::bindings {
namespace py = pybind11;
void BindMap(py::module_& m);
void BindSensing(py::module_& m);
void BindNavigation(py::module_& m);
void BindWorld(py::module_& m);
void BindAgentPorts(py::module_& m);
void BindPlanners(py::module_& m);
void BindGossip(py::module_& m);
void BindIntent(py::module_& m);
void BindBench(py::module_& m);
void BindWorlds(py::module_& m);
void BindBaselines(py::module_& m);
void BindMarvel(py::module_& m);
void BindParams(py::module_& m);
void BindChannels(py::module_& m);
}  // namespace dexplore::bindings
