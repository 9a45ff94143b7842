#!/usr/bin/env bash
# Starts the viewer under Xvfb with Mesa's software renderer, lets it render a few frames of a
# coarse dam break and checks its screenshot (check_screenshot.py). Arguments: MPS_VIEWER PYTHON.
set -euo pipefail
viewer=$1
python=$2
here=$(cd "$(dirname "$0")" && pwd)
command -v xvfb-run > /dev/null || { echo "FAIL: xvfb-run not found (Debian package xvfb)"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
LIBGL_ALWAYS_SOFTWARE=1 xvfb-run -a -s "-screen 0 1024x768x24" \
  "$viewer" --scene dam_break_2d --resolution 10 --frames 5 --steps-per-frame 2 --threads 1 \
  --size 800x600 --screenshot "$work/frame.png"
"$python" "$here/check_screenshot.py" "$work/frame.png" 800 600
