# LCM message types: one struct per file, generated for C++ (header-only,
# needs only lcm-coretypes) and Python (package dexplore.msgs) at build time.
set(DEXPLORE_LCM_PACKAGE dexplore_msgs)
set(DEXPLORE_LCM_TYPES
  goal_t
  goal_result_t
  map_patch_t
  plan_t
  plan_intent_t
  pose_t
  scan_t
  signed_t
  status_t
)

set(_cpp_out "${CMAKE_CURRENT_BINARY_DIR}/cpp")
set(_py_out "${CMAKE_CURRENT_BINARY_DIR}/python")
set(_lcm_files "")
set(_cpp_headers "")
set(_py_files "${_py_out}/dexplore/msgs/${DEXPLORE_LCM_PACKAGE}/__init__.py")
foreach(type IN LISTS DEXPLORE_LCM_TYPES)
  list(APPEND _lcm_files "${CMAKE_CURRENT_SOURCE_DIR}/${type}.lcm")
  list(APPEND _cpp_headers "${_cpp_out}/${DEXPLORE_LCM_PACKAGE}/${type}.hpp")
  list(APPEND _py_files "${_py_out}/dexplore/msgs/${DEXPLORE_LCM_PACKAGE}/${type}.py")
endforeach()

add_custom_command(
  OUTPUT ${_cpp_headers}
  COMMAND lcm-gen --cpp --cpp-std=c++11 --cpp-hpath "${_cpp_out}" ${_lcm_files}
  DEPENDS ${_lcm_files}
  COMMENT "lcm-gen: C++ message types")
add_custom_command(
  OUTPUT ${_py_files}
  COMMAND lcm-gen --python --ppath "${_py_out}" --package-prefix dexplore.msgs ${_lcm_files}
  DEPENDS ${_lcm_files}
  COMMENT "lcm-gen: Python message types")
add_custom_target(dexplore_msgs_generate ALL DEPENDS ${_cpp_headers} ${_py_files})

add_library(dexplore_msgs INTERFACE)
add_library(dexplore::msgs ALIAS dexplore_msgs)
add_dependencies(dexplore_msgs dexplore_msgs_generate)
# SYSTEM: generated code (e.g. string sizes) is not held to -Wconversion.
target_include_directories(dexplore_msgs SYSTEM INTERFACE $<BUILD_INTERFACE:${_cpp_out}>)
target_link_libraries(dexplore_msgs INTERFACE lcm-coretypes)

set(DEXPLORE_LCM_FILES ${_lcm_files} PARENT_SCOPE)
set(DEXPLORE_LCM_PY_DIR "${_py_out}/dexplore/msgs/${DEXPLORE_LCM_PACKAGE}" PARENT_SCOPE)
if(SKBUILD)
  install(DIRECTORY "${_py_out}/dexplore/msgs/${DEXPLORE_LCM_PACKAGE}"
          DESTINATION dexplore/msgs)
endif()

# Java classes of the types for lcm-spy / lcm-logplayer-gui (needs a JDK and
# the lcm wheel's share/java/lcm.jar): build/<dir>/lcm_types/dexplore_msgs.jar.
option(DEXPLORE_BUILD_JAVA "Build a jar of the LCM types for lcm-spy (needs javac)" OFF)
if(DEXPLORE_BUILD_JAVA)
  find_package(Java 1.8 COMPONENTS Development REQUIRED)
  find_file(DEXPLORE_LCM_JAR lcm.jar PATHS ${CMAKE_PREFIX_PATH} PATH_SUFFIXES share/java REQUIRED
            DOC "lcm.jar of the lcm wheel (site-packages/share/java/lcm.jar)")
  set(_java_out "${CMAKE_CURRENT_BINARY_DIR}/java")
  set(_jar "${CMAKE_CURRENT_BINARY_DIR}/dexplore_msgs.jar")
  set(_java_files "")
  foreach(type IN LISTS DEXPLORE_LCM_TYPES)
    list(APPEND _java_files "${_java_out}/src/${DEXPLORE_LCM_PACKAGE}/${type}.java")
  endforeach()
  add_custom_command(
    OUTPUT "${_jar}"
    COMMAND ${CMAKE_COMMAND} -E rm -rf "${_java_out}"
    COMMAND ${CMAKE_COMMAND} -E make_directory "${_java_out}/src" "${_java_out}/classes"
    COMMAND lcm-gen --java --jpath "${_java_out}/src" ${_lcm_files}
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -cp "${DEXPLORE_LCM_JAR}" -d "${_java_out}/classes"
            ${_java_files}
    COMMAND ${Java_JAR_EXECUTABLE} cf "${_jar}" -C "${_java_out}/classes" .
    DEPENDS ${_lcm_files}
    COMMENT "lcm-gen --java + javac: ${_jar}"
    VERBATIM)
  add_custom_target(dexplore_msgs_java ALL DEPENDS "${_jar}")
endif()
