# Third-party dependencies, wrapped once as imported targets.
# Eigen, OctoMap, GoogleTest, libzip, OpenSSL: Debian packages. LCM: the PyPI wheel (lcm==1.5.3),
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

# OpenSSL's libcrypto (Debian libssl-dev): HMAC-SHA256 of authenticated gossip.
find_package(OpenSSL 1.1 REQUIRED COMPONENTS Crypto)

# libzip (Debian libzip-dev): reads and writes the .npz policy files of the
# learned baseline. Through pkg-config: Debian's libzip CMake config also
# demands the zipcmp/zipmerge tools, which libzip-dev does not install.
find_package(PkgConfig REQUIRED)
pkg_check_modules(DEXPLORE_LIBZIP REQUIRED IMPORTED_TARGET libzip>=1.5)
if(NOT TARGET dexplore_deps::libzip)
  add_library(dexplore_deps::libzip INTERFACE IMPORTED)
  set_target_properties(dexplore_deps::libzip PROPERTIES INTERFACE_LINK_LIBRARIES PkgConfig::DEXPLORE_LIBZIP)
endif()
