#!/usr/bin/env bash
# Installs what dexplore needs on a fresh Debian (bookworm) machine, then builds
# and installs the package into ./.venv. Idempotent; safe to re-run.
#   Debian: compilers, CMake, Eigen, OctoMap, GoogleTest, libzip, OpenSSL, GLib (liblcm needs it);
#   with the test extra also Java, Xvfb, xdotool, ffmpeg and faketime (tools the tests drive).
#   PyPI (into .venv): the package and its deps (lcm, numpy, matplotlib, ...);
#   pass extras as arguments, e.g. `scripts/setup.sh test`.
#   DEXPLORE_CPP_TESTS=1: build the C++ GoogleTest suites with the package, in build/python.
#   --prepare (first argument): stop before the package's build, once Debian's packages, .venv and
#   the build requirements (lcm's CMake config among them) are in place: enough for a plain CMake build.
set -euo pipefail
cd "$(dirname "$0")/.."
prepare_only=0
if [ "${1:-}" = "--prepare" ]; then prepare_only=1; shift; fi

packages="build-essential cmake pkg-config libeigen3-dev liboctomap-dev libgtest-dev libzip-dev libssl-dev libglib2.0-0 iproute2 util-linux"
python3 -c 'import ensurepip, venv' >/dev/null 2>&1 || packages="$packages python3-venv"  # Debian splits ensurepip out
case " $* " in
  # The tests drive real tools: lcm-spy (Java with AWT; javac for the type jar) on a virtual
  # screen (Xvfb, xdotool), mp4 animations (ffmpeg), and robots with skewed clocks (faketime).
  *" test "*) packages="$packages openjdk-17-jre openjdk-17-jdk-headless xvfb xdotool ffmpeg faketime" ;;
esac
python3 -c 'import os, sysconfig, sys; sys.exit(not os.path.exists(os.path.join(sysconfig.get_paths()["include"], "Python.h")))' \
  || packages="$packages python3-dev"
# shellcheck disable=SC2086
scripts/debian-packages.sh setup $packages

if [ ! -x .venv/bin/python ]; then python3 -m venv .venv; fi
extras=""
if [ $# -gt 0 ]; then extras="[$(IFS=,; echo "$*")]"; fi
export CMAKE_BUILD_PARALLEL_LEVEL="${CMAKE_BUILD_PARALLEL_LEVEL:-$(nproc)}"
.venv/bin/python -m pip install -q --upgrade pip
build_args=()
if [ "${DEXPLORE_CPP_TESTS:-0}" = 1 ] || [ "$prepare_only" = 1 ]; then
  # The GoogleTest suites build in the package's own build (build/python), so the C++ core compiles
  # once for both (scripts/test-all.sh runs ctest there). That build must outlive pip, so it runs
  # in .venv, not in an isolated environment: first the build requirements pyproject.toml names.
  # --no-build-isolation applies to the dependencies' sdists too (empy, under the ros2 extra), and
  # a venv's own setuptools may predate its built-in bdist_wheel (70.1): bring both up to date.
  # shellcheck disable=SC2046
  .venv/bin/python -m pip install -q --upgrade "setuptools>=70.1" wheel $(.venv/bin/python -c \
    'import tomllib; print(" ".join(tomllib.load(open("pyproject.toml", "rb"))["build-system"]["requires"]))')
  build_args=(--no-build-isolation -C build-dir=build/python -C cmake.define.DEXPLORE_BUILD_TESTS=ON)
fi
if [ "$prepare_only" = 1 ]; then
  echo "setup: prepared (Debian packages, .venv, build requirements); the package is not built yet"
  exit 0
fi
.venv/bin/python -m pip install -q "${build_args[@]}" ".${extras}"
version=$(.venv/bin/dexplore --version)
echo "setup: dexplore ${version} installed in .venv"
