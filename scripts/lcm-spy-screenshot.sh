#!/usr/bin/env bash
# A screenshot of lcm-spy decoding a live swarm's plan_t (docs/robots.md): builds the
# type jar, then runs python -m dexplore.swarm.spy in a private network namespace.
# Needs Java (openjdk-17-jre + -jdk-headless), Xvfb and xdotool (Debian: xvfb, xdotool).
# usage: scripts/lcm-spy-screenshot.sh OUT.png
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
py=${PYTHON:-$here/../.venv/bin/python}
jar=$(PYTHON="$py" "$here/lcm-java.sh")
exec "$py" -m dexplore.swarm.spy --jar "$jar" "$@"
