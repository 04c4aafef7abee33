#!/usr/bin/env bash
# The main job on its default: set everything up, then one exploration episode
# (forest, 5 robots, seed 1, 450 s) -> runs/default/{metrics.json,timeseries.csv,episode.png}.
# Extra arguments go to `dexplore run` (e.g. --method frontier --env tunnel).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
.venv/bin/dexplore run --out runs/default "$@"
