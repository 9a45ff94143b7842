#!/usr/bin/env bash
# A scene file with an unknown key: the runner exits non-zero (no crash: exit code 2, an input
# error) and its message names the key's dotted path and its line. Arguments: MPS_RUN.
set -euo pipefail
mps_run=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

cat > "$work/bad.toml" <<'TOML'
dimension = 2
l0 = 0.01
tank = { lo = [0.0, 0.0], hi = [1.0, 1.0] }
[material]
viscosityy = 1.0e-6
TOML
set +e
"$mps_run" "$work/bad.toml" --end-time 0.01 --output "$work/out" --quiet \
  > "$work/stdout.txt" 2> "$work/stderr.txt"
code=$?
set -e
cat "$work/stderr.txt"
((code == 2)) || fail "exit code $code, expected 2 (input error)"
grep -q "material.viscosityy" "$work/stderr.txt" || fail "stderr does not name the key"
grep -q "line 5" "$work/stderr.txt" || fail "stderr does not name line 5"
[[ ! -e "$work/out" ]] || fail "a bad file still created its output folder"
echo "ok"
