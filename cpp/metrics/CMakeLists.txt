# Explorable set, coverage and overlap, transit cells, threshold crossing times.
dexplore_add_library(metrics
  SOURCES coverage_tracker.cc threshold_crossing.cc transit.cc
  DEPS dexplore::map)
