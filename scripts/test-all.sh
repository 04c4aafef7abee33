#!/usr/bin/env bash
# Every test: check the C++ layering (every #include against the areas' declared
# DEPS), set everything up (with the test and ros2 extras; the package's build compiles the C++
# GoogleTest suites too) and run ctest, the hostile-input tests under ASan + UBSan, then run pytest on the installed package.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 .ci/check-layering  # first: it needs no build and fails fast
# Each phase's wall time, printed at the end (where a fresh clone's minutes go).
phase_start=$(date +%s) phases=""
phase_done() { local now; now=$(date +%s); phases="$phases $1 $((now - phase_start)) s,"; phase_start=$now; }
trap 'echo "test-all: ${phases%,}"' EXIT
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
# The decoders and the daemon's hostile-input tests again under ASan + UBSan (build/asan): a plain
# CMake build without Python, as on a robot.
scripts/sanitize.sh
phase_done sanitize
# pytest runs against the installed package, from a neutral directory. The installed
# package ships dexplored: its swarm tests must run, not skip (they use unshare -n).
# Likewise lcm-spy on a virtual screen (setup installed Java, Xvfb and xdotool), and
# the ROS 2 bridge over real rclpy and DDS. One pytest-xdist worker per core, a test file per
# worker (a module's shared fixtures run once).
DEXPLORE_REQUIRE_DAEMON=1 DEXPLORE_REQUIRE_GUI=1 DEXPLORE_REQUIRE_ROS2=1 PYTHON="$PWD/.venv/bin/python" .venv/bin/python -m pytest \
  -n "$jobs" --dist loadfile --durations=15 -c "$PWD/pyproject.toml" --rootdir "$PWD" "$PWD/tests/python" "$@"
phase_done pytest
