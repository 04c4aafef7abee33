// The daemon (cpp/daemon): a robot's dexplored config, one parameter table, so
// the swarm launcher writes each robot's file with the daemon's own table.
#include "bind_table.h"
#include "bindings.h"
#include "dexplore/daemon/daemon_config.h"

namespace dexplore::bindings {

void AddDaemonBindings(py::module_& m) {
  py::class_<DaemonConfig> daemon(m, "DaemonConfig",
                                  "one robot's dexplored config: its own keys, the map grid and the robot's groups");
  daemon.def(py::init<>()).def("validate", &DaemonConfig::Validate, "raise ValueError naming the first invalid key");
  BindTable(daemon);
  // The robot side's host-local bus (robot_lcm_url's default), for the ROS 2 bridge and the swarm.
  m.attr("DEFAULT_ROBOT_LCM_URL") = DaemonConfig::kDefaultRobotLcmUrl;
}

}  // namespace dexplore::bindings
