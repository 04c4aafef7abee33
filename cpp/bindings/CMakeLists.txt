# The private extension dexplore._core: thin type adaptation only, one
# bind_<area>.cc per C++ area, assembled by module.cc.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
# OPT_SIZE (-Os): pybind11's advice for binding code, which only converts types; the C++ core it
# calls keeps -O3. It compiles and links the extension in about half the time.
pybind11_add_module(_core MODULE OPT_SIZE
  module.cc bind_common.cc bind_map.cc bind_sensing.cc bind_navigation.cc bind_metrics.cc bind_intent.cc
  bind_gossip.cc bind_planners.cc bind_agent.cc bind_world.cc bind_bench.cc bind_daemon.cc)
target_link_libraries(_core PRIVATE dexplore::all)
# pybind11's and Eigen's headers are half of every binding file's compile: parse them once.
target_precompile_headers(_core PRIVATE <pybind11/pybind11.h> <pybind11/stl.h> <pybind11/numpy.h> <pybind11/eigen.h>)
target_compile_definitions(_core PRIVATE DEXPLORE_VERSION="${PROJECT_VERSION}")
install(TARGETS _core DESTINATION dexplore)

# _core.SOURCE_DIGEST: a hash of the C++ core's sources (not of the binary), part of a sweep trial's
# identity (dexplore.code_id). The list is globbed here (CONFIGURE_DEPENDS: an added or removed file
# re-runs the glob); the hash is recomputed at build time whenever a listed file changes, since the build
# directory is kept between builds and a configure-time hash would miss an edit.
file(GLOB_RECURSE _dexplore_digest_files CONFIGURE_DEPENDS RELATIVE "${PROJECT_SOURCE_DIR}"
  "${PROJECT_SOURCE_DIR}/cpp/*.h" "${PROJECT_SOURCE_DIR}/cpp/*.cc" "${PROJECT_SOURCE_DIR}/cpp/*CMakeLists.txt"
  "${PROJECT_SOURCE_DIR}/lcm_types/*.lcm" "${PROJECT_SOURCE_DIR}/lcm_types/CMakeLists.txt"
  "${PROJECT_SOURCE_DIR}/cmake/*.cmake")
list(APPEND _dexplore_digest_files CMakeLists.txt)
list(SORT _dexplore_digest_files)
list(JOIN _dexplore_digest_files "\n" _dexplore_digest_text)
set(_dexplore_digest_list "${CMAKE_CURRENT_BINARY_DIR}/source_digest_files.txt")
file(CONFIGURE OUTPUT "${_dexplore_digest_list}" CONTENT "${_dexplore_digest_text}\n" @ONLY)
set(_dexplore_digest_header "${CMAKE_CURRENT_BINARY_DIR}/generated/dexplore_source_digest.h")
list(TRANSFORM _dexplore_digest_files PREPEND "${PROJECT_SOURCE_DIR}/" OUTPUT_VARIABLE _dexplore_digest_deps)
add_custom_command(
  OUTPUT "${_dexplore_digest_header}"
  COMMAND "${CMAKE_COMMAND}" "-DROOT=${PROJECT_SOURCE_DIR}" "-DLIST=${_dexplore_digest_list}"
          "-DOUT=${_dexplore_digest_header}" -P "${PROJECT_SOURCE_DIR}/cmake/DexploreSourceDigest.cmake"
  DEPENDS ${_dexplore_digest_deps} "${_dexplore_digest_list}"
  COMMENT "dexplore: source digest of the C++ core")
target_sources(_core PRIVATE "${_dexplore_digest_header}")
target_include_directories(_core PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
