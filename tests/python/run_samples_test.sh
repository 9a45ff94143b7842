#!/usr/bin/env bash
# The Python samples run and write their figures: the dam-break front plot, the resolution
# sweep's chart, a few frames of the breaking-wave animation. Arguments: BUILD_DIR PYTHON.
set -euo pipefail
build_dir=$1
python=$2
samples=$(cd "$(dirname "$0")/../../samples/python" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
export MPS_BUILD_DIR=$build_dir MPLBACKEND=Agg
"$python" "$samples/dam_break_front.py" --resolution 10 --output "$work/front.png" > "$work/front.txt"
[[ -s "$work/front.png" ]] || fail "dam_break_front.py wrote no plot"
grep -q "front RMS error" "$work/front.txt" || fail "dam_break_front.py printed no error"
"$python" "$samples/resolution_sweep.py" --resolutions 8 10 --scheme default koshizuka_oka_1996 \
  --end-time 0.1 --output "$work/sweep.png" > "$work/sweep.txt"
[[ -s "$work/sweep.png" ]] || fail "resolution_sweep.py wrote no chart"
(( $(grep -c "^| default\|^| koshizuka" "$work/sweep.txt") == 4 )) || fail "resolution_sweep.py: not 4 rows"
"$python" "$samples/breaking_wave_animation.py" --l0 0.02 --frames 3 --frame-interval 0.02 \
  --save "$work/wave.gif" > "$work/wave.txt"
[[ -s "$work/wave.gif" ]] || fail "breaking_wave_animation.py wrote no animation"
cat "$work/front.txt" "$work/sweep.txt" "$work/wave.txt"
