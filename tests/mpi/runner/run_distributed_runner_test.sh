#!/usr/bin/env bash
# The runner under mpirun against the runner alone: the 2D and the 3D dam break on 2 ranks give
# the one-process probes and frames (compare_runs.py), and bad input is refused once, by rank 0,
# with the one-process message and exit code. Arguments: MPS_RUN MPIEXEC PYTHON.
set -euo pipefail
mps_run=$1
mpiexec=$2
python=$3
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run_both() {  # name, then the runner's flags
  local name=$1
  shift
  # Solves stopped at 1e-8: the preconditioner across the ranks is not one process's, and
  # compare_runs.py's bounds are for what that tolerance leaves.
  "$mps_run" "$@" --set solver.tolerance=1e-8 --output "$work/$name-1" --threads 1 --quiet \
    > "$work/$name-1.txt"
  "$mpiexec" -np 2 --oversubscribe "$mps_run" "$@" --set solver.tolerance=1e-8 \
    --output "$work/$name-2" --threads 1 --quiet > "$work/$name-2.txt"
  "$python" "$here/compare_runs.py" "$work/$name-1" "$work/$name-2" 2
}
run_both dam_break_2d --scene dam_break_2d --resolution 20 --end-time 0.2 --output-interval 0.05
run_both dam_break_3d --scene dam_break_3d --resolution 10 --end-time 0.1 --output-interval 0.05

# Bad input: every rank refuses it, rank 0 alone says so, with the one-process message.
set +e
"$mps_run" --scene no_such_scene > "$work/bad-1.txt" 2>&1
alone=$?
"$mpiexec" -np 2 --oversubscribe "$mps_run" --scene no_such_scene > "$work/bad-2.txt" 2>&1
split=$?
set -e
expected=$(grep "input error" "$work/bad-1.txt")
said=$(grep -c "input error" "$work/bad-2.txt" || true)
if [ "$alone" -ne 2 ] || [ "$split" -ne 2 ] || [ "$said" -ne 1 ] ||
  ! grep -qxF "$expected" "$work/bad-2.txt"; then
  echo "bad input: exit $alone alone, $split on 2 ranks; the message $said times" >&2
  cat "$work/bad-2.txt" >&2
  exit 1
fi
echo "bad input refused once on 2 ranks: $expected"
