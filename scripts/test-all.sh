#!/usr/bin/env bash
# Every test: check the C++ layering (every #include against the areas' declared
# DEPS), set everything up (with the test and ros2 extras; the package's build compiles the C++
# GoogleTest suites too) and run ctest, the hostile-input tests under ASan + UBSan (built alongside the
# package at the lowest CPU priority), then pytest on the installed package.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 .ci/check-layering  # first: it needs no build and fails fast
# Each phase's wall time, printed at the end (where a fresh clone's minutes go).
phase_start=$(date +%s) phases=""
phase_done() { local now; now=$(date +%s); phases="$phases $1 $((now - phase_start)) s,"; phase_start=$now; }
sanitize_pid=""
# On an early exit, stop the background sanitizer build too (its own process group, see below).
trap 'if [ -n "$sanitize_pid" ]; then kill -- -"$sanitize_pid" 2>/dev/null || true; fi; echo "test-all: ${phases%,}"' EXIT
# Debian's packages, .venv and the build requirements first: all that the sanitizer build needs.
DEXPLORE_CPP_TESTS=1 scripts/setup.sh --prepare test ros2
phase_done prepare
# The decoders and the daemon's hostile-input tests again under ASan + UBSan (build/asan): a plain
# CMake build without Python, as on a robot. It builds at nice 19 alongside the package's build, ROS 2
# interfaces and ctest below, so it takes the CPU they leave (pip's downloads and installs, the
# extension's link); pytest starts once it is done, on a quiet machine (its free-running swarm tests
# measure timing). Its output goes to build/sanitize.log, shown when it ends.
mkdir -p build
set -m  # job control: the background job gets its own process group, which the EXIT trap can stop
nice -n 19 scripts/sanitize.sh > build/sanitize.log 2>&1 &
sanitize_pid=$!
set +m
# The package's build (build/python) compiles the GoogleTest suites too: the core compiles once.
DEXPLORE_CPP_TESTS=1 scripts/setup.sh test ros2
phase_done setup
# The ROS 2 bridge's end-to-end tests run on the Jazzy wheels: generate the two
# interface packages PyPI lacks (tf2_msgs, nav2_msgs) once into the venv.
.venv/bin/python -m dexplore.ros2_bridge.build_interfaces
phase_done ros2-interfaces
jobs="${CMAKE_BUILD_PARALLEL_LEVEL:-$(nproc)}"
ctest --test-dir build/python --output-on-failure -j "$jobs"
phase_done ctest
sanitize_status=0
wait "$sanitize_pid" || sanitize_status=$?
sanitize_pid=""
phase_done sanitize-wait
if [ "$sanitize_status" -ne 0 ]; then
  tail -n 80 build/sanitize.log
  echo "test-all: scripts/sanitize.sh failed (exit $sanitize_status); whole log: build/sanitize.log"
  exit "$sanitize_status"
fi
tail -n 1 build/sanitize.log
# pytest runs against the installed package, from a neutral directory. The installed
# package ships dexplored: its swarm tests must run, not skip (they use unshare -n).
# Likewise lcm-spy on a virtual screen (setup installed Java, Xvfb and xdotool), and
# the ROS 2 bridge over real rclpy and DDS. One pytest-xdist worker per core, a test file per
# worker (a module's shared fixtures run once).
DEXPLORE_REQUIRE_DAEMON=1 DEXPLORE_REQUIRE_GUI=1 DEXPLORE_REQUIRE_ROS2=1 PYTHON="$PWD/.venv/bin/python" .venv/bin/python -m pytest \
  -n "$jobs" --dist loadfile --durations=15 -c "$PWD/pyproject.toml" --rootdir "$PWD" "$PWD/tests/python" "$@"
phase_done pytest
