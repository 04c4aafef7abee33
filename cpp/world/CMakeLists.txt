# The in-process episode (the simulator loop) and the world generators.
dexplore_add_library(world
  SOURCES episode.cc episode_builder.cc world_generators.cc
  DEPS dexplore::planners dexplore::gossip dexplore::metrics dexplore::sensing)
