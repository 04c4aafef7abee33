#!/usr/bin/env bash
# ASan + UBSan over what hostile bytes reach: the message decoders and codecs
# (every GoogleTest of tests/cpp/gossip, their fuzz tests included), the
# daemon's hostile-message battery and floods, robot I/O forged on the radio, the
# sensor clock rule, restarts and key rotation (the replay guard), its contained planner exception,
# and scan insertion at any finite range_max. A separate build (build/asan) of
# only these test targets; any report fails (halt_on_error, no recovery).
# Called by scripts/test-all.sh; run it alone after a C++ change to a decoder.
set -euo pipefail
cd "$(dirname "$0")/.."
python="${PYTHON:-.venv/bin/python}"
site=$("$python" -c 'import site; print(site.getsitepackages()[0])')
jobs="${CMAKE_BUILD_PARALLEL_LEVEL:-$(nproc)}"
start=$(date +%s)
# Clang's ASan and UBSan (Debian's clang and its runtime, installed here if missing): at -O0 it
# compiles these targets in 78 s on 2 cores where GCC takes 131 s, and the checks are the same
# sanitizers (clang is where they come from). Installed here, not by setup.sh, so that
# scripts/test-all.sh's background job takes the time, not its critical path.
scripts/debian-packages.sh sanitize clang libclang-rt-14-dev
# -O0 -g1: the quickest to compile, stack traces with lines; no daemon executable or bindings.
# (Measured with GCC on 2 cores: -O0 builds in 108 s and tests in 12 s, -O1 in 149 s and 3 s.)
cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=None -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS="-O0 -g1" -DDEXPLORE_SANITIZE=ON -DDEXPLORE_BUILD_TESTS=ON -DCMAKE_PREFIX_PATH="$site" >/dev/null
cmake --build build/asan -j "$jobs" --target dexplore_gossip_test dexplore_sensing_test dexplore_daemon_test
built=$(date +%s)
export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
tests=build/asan/tests/cpp
# The three test programs run side by side (each to its own log, shown in order): on 2 cores they end
# when the daemon's battery does. Any failure fails the step.
run_test() {
  local name=$1
  shift
  "$tests/$name" --gtest_brief=1 "$@" > "build/asan/$name.log" 2>&1
}
declare -A pids
run_test dexplore_gossip_test & pids[dexplore_gossip_test]=$!
run_test dexplore_sensing_test --gtest_filter='ScanInsertion.AnyFiniteRangeMax*' & pids[dexplore_sensing_test]=$!
run_test dexplore_daemon_test --gtest_filter='RobotNode.HostileInputs*:RobotNode.RandomFlood*:RobotNode.AForgedSensorTime*:RobotNode.InvalidGoalResults*:RobotNode.APlannerException*:RobotNode.RobotIoArrivingThroughTheRadio*:RobotNode.ARestartedRobot*:RobotNode.TheTeamKeepsExchanging*:SensorClock.*' & pids[dexplore_daemon_test]=$!
failed=0
for name in dexplore_gossip_test dexplore_sensing_test dexplore_daemon_test; do
  status=0
  wait "${pids[$name]}" || status=$?
  cat "build/asan/$name.log"
  if [ "$status" -ne 0 ]; then echo "sanitize: $name failed (exit $status)"; failed=1; fi
done
if [ "$failed" -ne 0 ]; then exit 1; fi
echo "sanitize: ASan + UBSan clean; build $((built - start)) s, tests $(($(date +%s) - built)) s"
