# Explorable set, coverage and overlap, threshold crossing times.
dexplore_add_library(metrics
  SOURCES coverage_tracker.cc threshold_crossing.cc
  DEPS dexplore::map)
