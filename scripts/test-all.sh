#!/usr/bin/env bash
# Every test: check the C++ layering (every #include against the areas' declared
# DEPS), set everything up (with the test and ros2 extras), build the C++ core with its GoogleTest suites
# (plain CMake, no Python) and run ctest, the hostile-input tests under ASan + UBSan, then run pytest on the installed package.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 .ci/check-layering  # first: it needs no build and fails fast
scripts/setup.sh test ros2
# The ROS 2 bridge's end-to-end tests run on the Jazzy wheels: generate the two
# interface packages PyPI lacks (tf2_msgs, nav2_msgs) once into the venv.
.venv/bin/python -m dexplore.ros2_bridge.build_interfaces
site=$(.venv/bin/python -c 'import site; print(site.getsitepackages()[0])')
jobs="${CMAKE_BUILD_PARALLEL_LEVEL:-$(nproc)}"
cmake -S . -B build/cpp -DCMAKE_BUILD_TYPE=Release -DDEXPLORE_BUILD_TESTS=ON -DDEXPLORE_BUILD_DAEMON=ON -DCMAKE_PREFIX_PATH="$site" >/dev/null
cmake --build build/cpp -j "$jobs"
ctest --test-dir build/cpp --output-on-failure -j "$jobs"
# The decoders and the daemon's hostile-input tests again under ASan + UBSan (build/asan).
scripts/sanitize.sh
# pytest runs against the installed package, from a neutral directory. The installed
# package ships dexplored: its swarm tests must run, not skip (they use unshare -n).
# Likewise lcm-spy on a virtual screen (setup installed Java, Xvfb and xdotool), and
# the ROS 2 bridge over real rclpy and DDS.
DEXPLORE_REQUIRE_DAEMON=1 DEXPLORE_REQUIRE_GUI=1 DEXPLORE_REQUIRE_ROS2=1 PYTHON="$PWD/.venv/bin/python" .venv/bin/python -m pytest -c "$PWD/pyproject.toml" --rootdir "$PWD" "$PWD/tests/python" "$@"
