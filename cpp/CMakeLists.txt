# The C++ core: one static library per concept (dexplore::<area>), sources are
# every .cc in cpp/<area>/. Dependencies run downwards in this list.
dexplore_add_library(map DEPS Eigen3::Eigen dexplore_deps::octomap)
function(dexplore_area area)
  file(GLOB _sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cc")
  if(NOT _sources)  # an area whose sources are not written yet still links
    set(_sources "${CMAKE_CURRENT_BINARY_DIR}/${area}_empty.cc")
    file(WRITE "${_sources}" "// ${area}: no sources yet\n")
  endif()
  target_sources(dexplore_${area} PRIVATE ${_sources})
endfunction()
dexplore_area(map)

set(_areas_and_deps
  "sensing|dexplore::map"
  "navigation|dexplore::map"
  "intent|dexplore::map"
  "gossip|dexplore::map,dexplore::msgs"
  "metrics|dexplore::map"
  "planners|dexplore::sensing,dexplore::navigation,dexplore::intent,dexplore::gossip"
  "agent|dexplore::planners,dexplore::gossip,dexplore::navigation,dexplore::sensing"
  "world|dexplore::agent,dexplore::metrics"
  "bench|dexplore::world"
)
foreach(entry IN LISTS _areas_and_deps)
  string(REPLACE "|" ";" parts "${entry}")  # deps are comma-separated inside one list entry
  string(REPLACE "," ";" parts "${parts}")
  list(GET parts 0 area)
  list(REMOVE_AT parts 0)
  dexplore_add_library(${area} DEPS ${parts})
  dexplore_area(${area})
endforeach()

# Everything, for tools and tests.
add_library(dexplore_all INTERFACE)
add_library(dexplore::all ALIAS dexplore_all)
target_link_libraries(dexplore_all INTERFACE dexplore::world dexplore::bench)

if(DEXPLORE_BUILD_PYTHON)
  add_subdirectory(bindings)
endif()
if(DEXPLORE_BUILD_DAEMON)
  add_subdirectory(daemon)
endif()
