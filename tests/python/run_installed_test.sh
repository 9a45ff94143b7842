#!/usr/bin/env bash
# `cmake --install` puts the package mps into PREFIX/SITE_DIR: imported from there (not from the
# build tree), it runs a few steps of a dam break. Arguments: BUILD_DIR SITE_DIR PYTHON.
set -euo pipefail
build_dir=$1
site_dir=$2
python=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
cd "$work"
PYTHONPATH="$work/prefix/$site_dir" "$python" - "$work/prefix" <<'PY'
import sys
import mps
prefix = sys.argv[1]
assert mps.__file__.startswith(prefix), f"mps imported from {mps.__file__}, not from {prefix}"
simulation = mps.Simulation("dam_break_2d", resolution=10, threads=1)
for _ in range(3):
    simulation.step()
assert simulation.step_count == 3 and simulation.time > 0
print(f"ok: {mps.__file__}, {simulation}")
PY
