# Types shared by every area (no dexplore dependencies): the random number
# generator, peer plans, robot/lidar/gossip parameters.
dexplore_add_library(common
  SOURCES gossip_params.cc
  DEPS Eigen3::Eigen)
