# Peer intent: the PPI field of peers' plans and goal-level intent (claimed regions).
dexplore_add_library(intent
  SOURCES ppi_field.cc goal_intent.cc
  DEPS dexplore::map dexplore::common)
