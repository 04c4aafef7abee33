# A*/Dijkstra paths, frontiers and their clusters.
dexplore_add_library(navigation
  SOURCES frontiers.cc path_planner.cc
  DEPS dexplore::map)
