# The exploration methods: frontier, MCTS/DMCE, RRT, MMPF, the learned
# viewpoint policy (marvel: its graph, Eigen inference, .npz weights), the factory.
dexplore_add_library(planners
  SOURCES decision_csv.cc fallback_frontier.cc frontier_planner.cc marvel_planner.cc marvel_policy.cc mcts_planner.cc mcts_tree.cc peer_scan_union.cc
          mmpf_planner.cc mmpf_wavefront.cc npz.cc planner_factory.cc predicted_map.cc rrt_planner.cc rrt_tree.cc
          viewpoint_graph.cc
  DEPS dexplore::sensing dexplore::navigation dexplore::intent dexplore::map dexplore::common)
target_link_libraries(dexplore_planners PRIVATE dexplore_deps::libzip)
