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

# Test code compiles at -O1 (not Release's -O3): the suites run in about 5 s either way, and -O3's
# inlining of GoogleTest's macros was most of their compile time. The libraries under test keep
# their own flags. Debug builds keep -O0.
function(dexplore_set_test_flags target)
  dexplore_set_flags(${target})
  target_compile_options(${target} PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O1>)
endfunction()

# GoogleTest's and Eigen's headers are about half of a test file's compile: every test executable
# reuses one precompiled header, built by this (empty) executable so that its flags are a test
# executable's (-fPIE, not a library's -fPIC, or GCC rejects the header).
add_executable(dexplore_test_pch "${PROJECT_SOURCE_DIR}/cmake/pch.cc")
target_link_libraries(dexplore_test_pch PRIVATE GTest::gtest_main Eigen3::Eigen)
target_precompile_headers(dexplore_test_pch PRIVATE
  <gtest/gtest.h> <Eigen/Core> <algorithm> <cmath> <limits> <stdexcept> <string> <vector>)
dexplore_set_test_flags(dexplore_test_pch)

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
  dexplore_set_test_flags(dexplore_${area}_test)
  target_precompile_headers(dexplore_${area}_test REUSE_FROM dexplore_test_pch)
  gtest_discover_tests(dexplore_${area}_test DISCOVERY_TIMEOUT 60)
endforeach()

# The planners' tests build PlannerContexts, and write hostile .npz files with libzip directly.
if(TARGET dexplore_planners_test)
  target_link_libraries(dexplore_planners_test PRIVATE dexplore_planner_fixtures dexplore_deps::libzip)
endif()
