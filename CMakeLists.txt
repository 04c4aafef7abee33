cmake_minimum_required(VERSION 3.18)

# The version lives in pyproject.toml only.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/pyproject.toml" _dexplore_version_line
     REGEX "^version = \"[0-9.]+\"")
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" DEXPLORE_VERSION "${_dexplore_version_line}")
project(dexplore VERSION ${DEXPLORE_VERSION} LANGUAGES CXX)

option(DEXPLORE_BUILD_PYTHON "Build the pybind11 extension dexplore._core" OFF)
option(DEXPLORE_BUILD_TESTS "Build the GoogleTest unit tests" OFF)
option(DEXPLORE_BUILD_DAEMON "Build the onboard daemon dexplored (links liblcm)" OFF)
option(DEXPLORE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer, every report fatal (scripts/sanitize.sh)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

if(DEXPLORE_SANITIZE)
  # Every target, the generated message code included: a report anywhere fails the run.
  # (GCC's -Wmaybe-uninitialized misfires on std::regex and std::function under ASan.)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
                      $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(DexploreFlags)
include(DexploreDependencies)

add_subdirectory(lcm_types)
add_subdirectory(cpp)

if(DEXPLORE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()
