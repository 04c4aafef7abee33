# One place for compile flags, applied to every dexplore target.
# The core's symbols stay inside what links it (hidden) and are not interposable: calls
# between its functions are direct (no PLT) and may be inlined within a file, which
# -fPIC alone forbids for any function another library could replace.
function(dexplore_set_flags target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wconversion -Wno-sign-conversion
                         $<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)
  target_compile_features(${target} PUBLIC cxx_std_17)
  set_target_properties(${target} PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
endfunction()

# dexplore_add_library(<area> [SOURCES <file>.cc...] [DEPS <target>...]):
# the library of the area in the calling directory cpp/<area>/, exposed as
# dexplore::<area>.
# - Public headers live in cpp/<area>/include/dexplore/<area>/ and are
#   included as "dexplore/<area>/x.h". Only this include directory is PUBLIC,
#   so another target sees the area's headers only if it links the area.
# - Private headers live next to the sources (cpp/<area>/x.h) and are
#   reachable from the area's own sources only.
# - DEPS are the area's declared dependencies (dexplore::<area> targets and
#   third-party targets), linked PUBLIC: an area may use its dependencies'
#   dependencies too. .ci/check-layering reads the same DEPS lists.
# - Without SOURCES the area is header-only (an INTERFACE library).
function(dexplore_add_library area)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "dexplore_add_library(${area}): unexpected arguments ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  set(_public "${CMAKE_CURRENT_SOURCE_DIR}/include")
  if(ARG_SOURCES)
    add_library(dexplore_${area} STATIC ${ARG_SOURCES})
    target_include_directories(dexplore_${area}
      PUBLIC $<BUILD_INTERFACE:${_public}>
      PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
    target_link_libraries(dexplore_${area} PUBLIC ${ARG_DEPS})
    dexplore_set_flags(dexplore_${area})
    target_precompile_headers(dexplore_${area} REUSE_FROM dexplore_core_pch)  # cpp/CMakeLists.txt
  else()
    add_library(dexplore_${area} INTERFACE)
    target_include_directories(dexplore_${area} INTERFACE $<BUILD_INTERFACE:${_public}>)
    target_link_libraries(dexplore_${area} INTERFACE ${ARG_DEPS})
    target_compile_features(dexplore_${area} INTERFACE cxx_std_17)
  endif()
  add_library(dexplore::${area} ALIAS dexplore_${area})
endfunction()
