# A*/Dijkstra paths, frontiers and their clusters.
dexplore_add_library(navigation
  SOURCES frontiers.cc lazy_distance_field.cc path_planner.cc
  DEPS dexplore::map)
