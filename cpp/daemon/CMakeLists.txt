# The onboard daemon. dexplore::daemon is its transport-agnostic logic (no
# liblcm: tests drive it through an in-memory bus, the bindings use its
# config); only the dexplored executable links liblcm, and is built with
# DEXPLORE_BUILD_DAEMON.
dexplore_add_library(daemon
  SOURCES daemon_config.cc robot_node.cc sensor_clock.cc transport.cc
  DEPS dexplore::agent dexplore::msgs)

if(NOT DEXPLORE_BUILD_DAEMON)
  return()
endif()
add_executable(dexplored dexplored_main.cc)
target_link_libraries(dexplored PRIVATE dexplore::daemon lcm)
dexplore_set_flags(dexplored)
# Installed next to the Python package (dexplore/bin/dexplored); liblcm comes
# from the lcm wheel in the same site-packages (site-packages/lib).
set(DEXPLORE_DAEMON_INSTALL_DIR "dexplore/bin" CACHE STRING "install directory of dexplored")
set_target_properties(dexplored PROPERTIES INSTALL_RPATH "$ORIGIN/../../lib")
install(TARGETS dexplored RUNTIME DESTINATION "${DEXPLORE_DAEMON_INSTALL_DIR}")
# A plain CMake install (onboard, no Python) also installs the shipped marvel
# policy where dexplored looks for it (../share/dexplore/ beside bin/); the
# Python package carries it in dexplore/rl/ already.
if(NOT SKBUILD AND EXISTS "${PROJECT_SOURCE_DIR}/python/dexplore/rl/marvel_policy.npz")
  install(FILES "${PROJECT_SOURCE_DIR}/python/dexplore/rl/marvel_policy.npz" DESTINATION share/dexplore)
endif()
