// dexplore._core: only assembles the areas' bindings, one file per area
// (bind_<area>.cc), bottom up.
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "dexplore_source_digest.h"  // generated: cmake/DexploreSourceDigest.cmake

PYBIND11_MODULE(_core, m) {
  m.doc() = "dexplore C++ core (private; use the dexplore package)";
  m.attr("__version__") = DEXPLORE_VERSION;
  // SHA-256 of the C++ core's sources (not of this binary): part of a sweep trial's identity.
  m.attr("SOURCE_DIGEST") = DEXPLORE_SOURCE_DIGEST;
  namespace b = dexplore::bindings;
  b::AddCommonBindings(m);
  b::AddMapBindings(m);
  b::AddSensingBindings(m);
  b::AddNavigationBindings(m);
  b::AddMetricsBindings(m);
  b::AddIntentBindings(m);
  b::AddGossipBindings(m);
  b::AddPlannersBindings(m);
  b::AddAgentBindings(m);
  b::AddWorldBindings(m);
  b::AddBenchBindings(m);
  b::AddDaemonBindings(m);
}
