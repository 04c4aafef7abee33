# Micro-benchmarks of the hot paths (bound as dexplore._core.bench_*).
dexplore_add_library(bench
  SOURCES bench_auth.cc bench_mcts.cc bench_scan.cc
  DEPS dexplore::world)
target_link_libraries(dexplore_bench PRIVATE OpenSSL::Crypto)  # Ed25519 next to the team key's HMAC
