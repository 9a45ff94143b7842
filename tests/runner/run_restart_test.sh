#!/usr/bin/env bash
# The runner's checkpoints: a dam break run to 0.1 s with --checkpoint-interval 0.1 writes
# checkpoint.mpsckpt; a second run started from it with --restart to 0.2 s ends in the same state
# as one run straight to 0.2 s: the same last VTK frame, byte for byte, and the same last probe
# row. A checkpoint of another scene is refused naming the fingerprint. Arguments: MPS_RUN.
set -euo pipefail
mps_run=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
run() { "$mps_run" --resolution 10 --output-interval 0.1 --threads 1 --quiet "$@" > /dev/null; }

run --end-time 0.1 --checkpoint-interval 0.1 --output "$work/first"
[[ -f "$work/first/checkpoint.mpsckpt" ]] || fail "no checkpoint written"
run --end-time 0.2 --restart "$work/first/checkpoint.mpsckpt" --output "$work/second"
run --end-time 0.2 --output "$work/straight"

last_frame() { ls "$1"/particles_*.vtu | sort -t_ -k2 -n | tail -n 1; }
cmp "$(last_frame "$work/second")" "$(last_frame "$work/straight")" ||
  fail "the restarted run's last frame differs from the straight run's"
[[ "$(tail -n 1 "$work/second/probes.csv")" == "$(tail -n 1 "$work/straight/probes.csv")" ]] ||
  fail "the restarted run's last probe row differs from the straight run's"
# The restarted run's probe rows start at the checkpoint's time.
first_t=$(sed -n 2p "$work/second/probes.csv" | cut -d, -f1)
awk -v t="$first_t" 'BEGIN { exit !(t >= 0.1 && t < 0.11) }' ||
  fail "the restarted run starts at t = $first_t, not at the checkpoint's 0.1 s"

# Another scene's checkpoint: refused with exit 2, naming what does not match.
set +e
"$mps_run" --resolution 12 --end-time 0.2 --restart "$work/first/checkpoint.mpsckpt" \
  --output "$work/refused" --quiet > /dev/null 2> "$work/refused.txt"
code=$?
set -e
((code == 2)) || fail "a checkpoint of another scene: exit code $code, expected 2"
grep -q "checkpoint" "$work/refused.txt" || fail "the refusal does not name the checkpoint"
echo "ok"
