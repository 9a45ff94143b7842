#!/usr/bin/env bash
# The runner's list and preconditioner flags (short flags and --set KEY=VALUE of the option
# table): they take effect (skin 0 rebuilds the lists at
# every stage, the default skin far less often; both runs finish; multigrid takes fewer CG
# iterations than Jacobi) and a bad value exits 2 with a
# message that names the flag and the value. The summary counts the guard's retries: none at
# the defaults, some where a Courant number of 1 lets particles move more than 1 l0 in a step.
# Arguments: MPS_RUN.
set -euo pipefail
mps_run=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
run() { "$mps_run" --resolution 10 --end-time 0.05 --output-interval 0 --quiet "$@"; }

builds() { sed -n 's/.*neighbour lists built \([0-9]*\) times.*/\1/p' "$1"; }
run --output "$work/a" --neighbor-skin 0 --set solver.preconditioner_blocks=1 > "$work/skin0.txt"
run --output "$work/b" --set solver.preconditioner_blocks=3 > "$work/default.txt"
tight=$(builds "$work/skin0.txt")
loose=$(builds "$work/default.txt")
[[ -n $tight && -n $loose ]] || fail "the summary has no neighbour-build count"
echo "builds: skin 0 -> $tight, default skin -> $loose"
((tight > loose)) || fail "skin 0 did not rebuild more often ($tight against $loose)"

# The preconditioner flag: multigrid (the default) needs fewer CG iterations than Jacobi.
cg_mean() { sed -n 's/.*CG iterations  mean \([0-9.]*\).*/\1/p' "$1"; }
run --output "$work/c" --preconditioner jacobi > "$work/jacobi.txt"
run --output "$work/d" --preconditioner aggregation_multigrid > "$work/amg.txt"
jacobi=$(cg_mean "$work/jacobi.txt")
amg=$(cg_mean "$work/amg.txt")
[[ -n $jacobi && -n $amg ]] || fail "the summary has no CG mean"
echo "CG mean: jacobi $jacobi, amg $amg"
awk -v j="$jacobi" -v a="$amg" 'BEGIN { exit !(a < j) }' || fail "amg did not take fewer CG iterations"

# The guard's retries in the summary.
retries() { sed -n 's/.*guard retries  \([0-9]*\) .*/\1/p' "$1"; }
calm=$(retries "$work/default.txt")
[[ -n $calm ]] || fail "the summary has no guard-retry count"
((calm == 0)) || fail "the default run retried $calm steps"
run --output "$work/e" --end-time 0.3 --cfl 1 --dt-max 0.01 > "$work/cfl1.txt"
rough=$(retries "$work/cfl1.txt")
echo "guard retries: default $calm, cfl 1 with dt-max 0.01 $rough"
((rough > 0)) || fail "a Courant number of 1 retried no step"

expect_error() {  # flag value
  set +e
  run --output "$work/bad" "$1" "$2" > "$work/stdout.txt" 2> "$work/stderr.txt"
  local code=$?
  set -e
  ((code == 2)) || fail "$1 $2: exit code $code, expected 2"
  grep -q -- "$1" "$work/stderr.txt" || fail "$1 $2: the message does not name the flag"
  grep -q -- "$2" "$work/stderr.txt" || fail "$1 $2: the message does not name the value"
}
expect_error --neighbor-skin -0.5
expect_error --neighbor-skin abc
expect_error --set solver.preconditioner_blocks=-1
expect_error --set solver.preconditioner_blocks=2.5
expect_error --set solver.preconditioner_blocks=5000
expect_error --set solver.tolerence=1e-6
expect_error --preconditioner amgx
expect_error --cfl 1.5
echo "ok"
