// The robot agent (cpp/agent): its parameters and its goal output. The ports
// through which a world reaches agents are bound with the world (bind_world.cc).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bind_fields.h"
#include "bindings.h"
#include "dexplore/agent/robot_agent.h"

namespace dexplore::bindings {

void AddAgentBindings(py::module_& m) {
  py::class_<AgentParams> agent(m, "AgentParams", "every robot's decision loop and exchange (the same in dexplored)");
  agent.def(py::init<>());
  BindFields(agent).def("validate", &AgentParams::Validate, "raise ValueError naming the first out-of-range field");

  py::class_<AgentGoal>(m, "AgentGoal", "the goal output of an agent")
      .def(py::init<>())
      .def_readwrite("sequence", &AgentGoal::sequence, "changes whenever the goal or its path changes")
      .def_readwrite("active", &AgentGoal::active, "False: stand still")
      .def_readwrite("goal", &AgentGoal::goal, "metres")
      .def_readwrite("path", &AgentGoal::path, "list of points, metres");
}

}  // namespace dexplore::bindings
