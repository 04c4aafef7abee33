# Third-party dependencies, wrapped once as imported targets.
# Eigen, OctoMap, GoogleTest: Debian packages. LCM: the PyPI wheel (lcm==1.5.3),
# found through CMAKE_PREFIX_PATH (scikit-build-core adds site-packages; for a
# plain build pass -DCMAKE_PREFIX_PATH=$(python3 -c 'import site; print(site.getsitepackages()[0])')).

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

find_package(octomap REQUIRED)
if(NOT TARGET dexplore_deps::octomap)
  add_library(dexplore_deps::octomap INTERFACE IMPORTED)
  set_target_properties(dexplore_deps::octomap PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${OCTOMAP_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${OCTOMAP_LIBRARIES}")
endif()

find_package(lcm 1.5 REQUIRED CONFIG)
if(NOT TARGET lcm-gen OR NOT TARGET lcm-coretypes)
  message(FATAL_ERROR "lcm's CMake config did not define lcm-gen / lcm-coretypes; "
                      "install lcm==1.5.3 from PyPI and pass its site-packages on CMAKE_PREFIX_PATH")
endif()
