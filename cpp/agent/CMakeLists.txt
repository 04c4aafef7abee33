# One robot: belief, planner and decision loop, path follower, gossip
# endpoint. The simulator (world) and dexplored (daemon) both drive it.
dexplore_add_library(agent
  SOURCES robot_agent.cc
  DEPS dexplore::planners dexplore::gossip dexplore::navigation dexplore::sensing)
