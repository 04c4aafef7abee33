# The private extension dexplore._core: thin type adaptation only, one
# bind_<area>.cc per C++ area, assembled by module.cc.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(_core MODULE
  module.cc bind_common.cc bind_map.cc bind_sensing.cc bind_navigation.cc bind_metrics.cc bind_intent.cc
  bind_gossip.cc bind_planners.cc bind_agent.cc bind_world.cc bind_bench.cc bind_daemon.cc)
target_link_libraries(_core PRIVATE dexplore::all)
target_compile_definitions(_core PRIVATE DEXPLORE_VERSION="${PROJECT_VERSION}")
install(TARGETS _core DESTINATION dexplore)
