# One place for compile flags, applied to every dexplore target.
function(dexplore_set_flags target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wconversion -Wno-sign-conversion)
  target_compile_features(${target} PUBLIC cxx_std_17)
endfunction()

# dexplore_add_library(<area> SOURCES ... DEPS ...): a library per concept,
# exposed as dexplore::<area>.
function(dexplore_add_library area)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(dexplore_${area} STATIC ${ARG_SOURCES})
  add_library(dexplore::${area} ALIAS dexplore_${area})
  target_include_directories(dexplore_${area} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/cpp/include>)
  target_link_libraries(dexplore_${area} PUBLIC ${ARG_DEPS})
  dexplore_set_flags(dexplore_${area})
endfunction()
