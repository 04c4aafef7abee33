// dexplore._core: the module file only calls one Bind<Area> per area.
#include <pybind11/pybind11.h>

#include "bindings.h"

PYBIND11_MODULE(_core, m) {
  m.doc() = "dexplore C++ core (private; use the dexplore package)";
  m.attr("__version__") = DEXPLORE_VERSION;
  dexplore::bindings::BindMap(m);
  dexplore::bindings::BindSensing(m);
  dexplore::bindings::BindNavigation(m);
  dexplore::bindings::BindWorld(m);
  dexplore::bindings::BindPlanners(m);
  dexplore::bindings::BindGossip(m);
  dexplore::bindings::BindIntent(m);
  dexplore::bindings::BindBench(m);
  dexplore::bindings::BindWorlds(m);
  dexplore::bindings::BindBaselines(m);
  dexplore::bindings::BindMarvel(m);
  dexplore::bindings::BindParams(m);
  dexplore::bindings::BindChannels(m);
}
