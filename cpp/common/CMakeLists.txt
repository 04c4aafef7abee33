# Types shared by every area (no dexplore dependencies): the random number
# generator, peer plans, robot/lidar/gossip parameters, and the method traits.
dexplore_add_library(common
  SOURCES method_traits.cc param_table.cc
  DEPS Eigen3::Eigen)
