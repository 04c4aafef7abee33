# Lidar ray tables, range-scan insertion, line-of-sight radio.
dexplore_add_library(sensing
  SOURCES lidar.cc radio.cc scan_insertion.cc
  DEPS dexplore::map)
