# Explorable set, coverage and overlap.
dexplore_add_library(metrics
  SOURCES coverage_tracker.cc
  DEPS dexplore::map)
