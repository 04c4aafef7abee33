# One GoogleTest executable per library: tests/cpp/<area>/*_test.cc.
find_package(GTest REQUIRED)
include(GoogleTest)

# Shared fixtures (tests/cpp/testing/*.h, header-only): every test executable
# links this and includes e.g. "testing/grids.h".
add_library(dexplore_test_fixtures INTERFACE)
target_include_directories(dexplore_test_fixtures INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(dexplore_test_fixtures INTERFACE dexplore::map)
# What a planner reads ("testing/planner_inputs.h"): only for executables that
# link dexplore::planners, so the lower areas' tests never wait for it.
add_library(dexplore_planner_fixtures INTERFACE)
target_link_libraries(dexplore_planner_fixtures INTERFACE dexplore_test_fixtures dexplore::planners)

file(GLOB _areas LIST_DIRECTORIES true RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(area IN LISTS _areas)
  if(NOT IS_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/${area}" OR area STREQUAL "testing")
    continue()
  endif()
  file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${area}/*_test.cc")
  if(NOT _tests)
    continue()
  endif()
  if(area STREQUAL "daemon" AND NOT TARGET dexplore::daemon)  # needs -DDEXPLORE_BUILD_DAEMON=ON
    continue()
  endif()
  add_executable(dexplore_${area}_test ${_tests})
  # Link only the library under test (and what it needs), so one area's
  # tests build while another area is being changed.
  if(TARGET dexplore::${area})
    target_link_libraries(dexplore_${area}_test PRIVATE dexplore::${area} GTest::gtest_main)
  else()
    target_link_libraries(dexplore_${area}_test PRIVATE dexplore::all GTest::gtest_main)
  endif()
  target_link_libraries(dexplore_${area}_test PRIVATE dexplore_test_fixtures)
  dexplore_set_flags(dexplore_${area}_test)
  gtest_discover_tests(dexplore_${area}_test DISCOVERY_TIMEOUT 60)
endforeach()

# The planners' tests build PlannerContexts, and write hostile .npz files with libzip directly.
if(TARGET dexplore_planners_test)
  target_link_libraries(dexplore_planners_test PRIVATE dexplore_planner_fixtures dexplore_deps::libzip)
endif()
