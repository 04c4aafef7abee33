// The parameter tables: RunParams (an episode's) and DaemonConfig (a robot's dexplored).
#include "bind_table.h"
#include "bindings.h"
#include "dexplore/daemon/daemon_config.h"
#include "dexplore/world/episode.h"

namespace dexplore::bindings {

void BindParams(py::module_& m) {
  py::class_<RunParams> run(m, "RunParams",
                            "everything an episode is configured with, as one table: EpisodeParams and MethodParams");
  run.def(py::init<>())
      .def_readwrite("episode", &RunParams::episode, "episode loop, robot, lidar, radio and agent (EpisodeParams)")
      .def_readwrite("method", &RunParams::method, "every method's parameters (MethodParams)");
  BindTable(run);

  py::class_<DaemonConfig> daemon(m, "DaemonConfig",
                                  "one robot's dexplored config: its own keys, the map grid and the robot's groups");
  daemon.def(py::init<>()).def("validate", &DaemonConfig::Validate, "raise ValueError naming the first invalid key");
  BindTable(daemon);

  m.def(
      "method_param_groups",
      [] {
        std::vector<std::string> out;
        MethodParams().Groups([&out](const char* group, auto&) { out.emplace_back(group); });
        return out;
      },
      "the groups of MethodParams, in table order");
}

}  // namespace dexplore::bindings
