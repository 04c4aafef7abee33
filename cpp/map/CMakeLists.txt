# Occupancy grids, inflation, OctoMap import/export.
dexplore_add_library(map
  SOURCES occupancy_grid.cc octomap_io.cc
  DEPS dexplore::common Eigen3::Eigen dexplore_deps::octomap)
