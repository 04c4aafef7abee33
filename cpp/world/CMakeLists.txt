# The simulator: a world (truth, motion, lidar, radio, metrics) driving one
# robot agent per robot through AgentPorts, and the world generators.
dexplore_add_library(world
  SOURCES agent_port.cc body_model.cc episode.cc episode_builder.cc motion.cc radio_model.cc tick_pool.cc world_generators.cc
  DEPS dexplore::agent dexplore::metrics dexplore::sensing)
