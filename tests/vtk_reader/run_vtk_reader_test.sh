#!/usr/bin/env bash
# Runs a very short dam break with the runner, then reads its .pvd, .vtu and CSV output back
# with VTK's own reader (read_output.py). Arguments: MPS_RUN PYTHON.
set -euo pipefail
mps_run=$1
python=$2
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$mps_run" --scene dam_break_2d --resolution 10 --end-time 0.05 --output-interval 0.01 \
  --output "$work/out" --threads 1 --quiet > "$work/summary.txt"
"$python" "$here/read_output.py" "$work/out" "$work/summary.txt"
