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
