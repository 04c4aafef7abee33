# Micro-benchmarks of the hot paths (bound as dexplore._core.bench_*).
dexplore_add_library(bench
  SOURCES bench_mcts.cc bench_scan.cc
  DEPS dexplore::world)
