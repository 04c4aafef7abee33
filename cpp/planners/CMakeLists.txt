# The exploration methods: frontier, MCTS/DMCE, RRT, MMPF, the planner factory.
dexplore_add_library(planners
  SOURCES frontier_planner.cc mcts_planner.cc mcts_tree.cc mmpf_planner.cc mmpf_wavefront.cc planner_factory.cc
          predicted_map.cc rrt_planner.cc rrt_tree.cc
  DEPS dexplore::sensing dexplore::navigation dexplore::intent dexplore::map dexplore::common)
