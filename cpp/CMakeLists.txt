# The C++ core: one library per area, dexplore::<area>, declared in
# cpp/<area>/CMakeLists.txt with its sources and DEPS (its declared
# dependencies). Each area's public headers are cpp/<area>/include/dexplore/<area>/;
# an area sees another's headers only through DEPS (dexplore_add_library in
# cmake/DexploreFlags.cmake), and .ci/check-layering checks every #include
# against the same DEPS. Bottom up; adding an area is its directory plus its
# name here.
set(DEXPLORE_AREAS
  common
  map
  sensing
  navigation
  metrics
  intent
  gossip
  planners
  agent
  world
  bench
  daemon
)
# Eigen's and the standard library's headers are a third to most of a source file's compile: the
# area libraries reuse one precompiled header (dexplore_add_library), built by this object
# library with a library's flags (-fPIC; GCC rejects a header built with other flags).
add_library(dexplore_core_pch OBJECT "${PROJECT_SOURCE_DIR}/cmake/pch.cc")
target_link_libraries(dexplore_core_pch PRIVATE Eigen3::Eigen)
target_precompile_headers(dexplore_core_pch PRIVATE
  <Eigen/Core> <algorithm> <cmath> <cstdint> <functional> <limits> <map> <memory> <sstream> <stdexcept>
  <string> <utility> <vector>)
dexplore_set_flags(dexplore_core_pch)

foreach(area IN LISTS DEXPLORE_AREAS)
  add_subdirectory(${area})
endforeach()

# Everything, for tools and tests.
add_library(dexplore_all INTERFACE)
add_library(dexplore::all ALIAS dexplore_all)
target_link_libraries(dexplore_all INTERFACE dexplore::world dexplore::bench dexplore::daemon)

if(DEXPLORE_BUILD_PYTHON)
  add_subdirectory(bindings)
endif()
