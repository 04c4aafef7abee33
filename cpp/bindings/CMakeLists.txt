# The private extension dexplore._core: thin type adaptation only.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(_core MODULE
  module.cc bind_agent.cc bind_baselines.cc bind_bench.cc bind_channels.cc bind_gossip.cc bind_intent.cc bind_map.cc bind_marvel.cc bind_navigation.cc
  bind_params.cc bind_planners.cc bind_sensing.cc bind_world.cc bind_worlds.cc)
target_link_libraries(_core PRIVATE dexplore::all)
target_compile_definitions(_core PRIVATE DEXPLORE_VERSION="${PROJECT_VERSION}")
install(TARGETS _core DESTINATION dexplore)
