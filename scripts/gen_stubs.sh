#!/usr/bin/env bash
# Regenerates python/dexplore/_core.pyi (type stubs of the compiled module)
# from the package installed in .venv. Run after changing a binding; a test
# checks that the stub names every public attribute of dexplore._core.
set -euo pipefail
cd "$(dirname "$0")/.."
.venv/bin/python -m pip install -q pybind11-stubgen
out=$(mktemp -d)
.venv/bin/pybind11-stubgen dexplore._core -o "$out" --ignore-all-errors >/dev/null
# SOURCE_DIGEST's value changes with every C++ edit; the stub keeps only its type, so it stays current.
sed -E "s/^SOURCE_DIGEST: str = '[0-9a-f]+'$/SOURCE_DIGEST: str/" "$out/dexplore/_core.pyi" > python/dexplore/_core.pyi
rm -rf "$out"
echo "wrote python/dexplore/_core.pyi"
