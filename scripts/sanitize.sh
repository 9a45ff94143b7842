#!/usr/bin/env bash
# The unit suite under AddressSanitizer + UndefinedBehaviorSanitizer, in a build of its own
# (build-asan): any memory error, leak or undefined behaviour fails the run
# (-fno-sanitize-recover). With --tsan, also ThreadSanitizer (build-tsan) on the tests of the
# parallel stages: the determinism and thread-count tests and the parallel solver pieces.
#
#   bash scripts/sanitize.sh            # ASan + UBSan, unit label
#   bash scripts/sanitize.sh --tsan     # and then TSan on [parallel] and [determinism]
#   JOBS=4 bash scripts/sanitize.sh     # build parallelism (default 2)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
jobs="${JOBS:-2}"
run_tsan=0
[[ "${1:-}" == "--tsan" ]] && run_tsan=1

configure() {  # build folder, sanitizer flags
  # -O1 keeps the suite's simulations fast enough while stack traces stay readable. Samples and
  # benchmarks are not needed here.
  cmake -S "$root" -B "$1" -DCMAKE_BUILD_TYPE=None \
    -DCMAKE_CXX_FLAGS="-O1 -g1 $2 -fno-omit-frame-pointer" \
    -DCMAKE_EXE_LINKER_FLAGS="$2" -DCMAKE_SHARED_LINKER_FLAGS="$2" \
    -DMPS_BUILD_SAMPLES=OFF -DMPS_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build "$1" -j"$jobs" --target mps_tests
}

start=$SECONDS
# vptr stays recoverable only so that scripts/ubsan_suppressions.txt can name the one report
# inside oneTBB's headers; halt_on_error=1 still stops at any report not suppressed there.
configure "$root/build-asan" \
  "-fsanitize=address,undefined -fno-sanitize-recover=all -fsanitize-recover=vptr"
# The Catch2 unit suite (every test case not tagged [validation]), two at a time. Left out:
# the installed-package test (it builds an outside program against the instrumented library
# without the sanitizer runtime) and the README check (a text comparison); the tests that drive
# samples (runner, viewer) are not registered in this build (MPS_BUILD_SAMPLES=OFF).
ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1" \
UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$root/scripts/ubsan_suppressions.txt" \
  ctest --test-dir "$root/build-asan" -L unit -E "installed package|README" --output-on-failure \
    -j"$jobs"
echo "sanitize.sh: ASan+UBSan unit suite passed ($((SECONDS - start)) s)"

if [[ $run_tsan == 1 ]]; then
  start=$SECONDS
  configure "$root/build-tsan" "-fsanitize=thread"
  # oneTBB's scheduler lives in the uninstrumented libtbb: TSan cannot see its synchronisation
  # and may report races inside it that are not ours; no suppression is applied, so any report
  # fails the run and must be read.
  TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1" \
    "$root/build-tsan/tests/mps_tests" "[parallel],[determinism]"
  echo "sanitize.sh: TSan parallel tests passed ($((SECONDS - start)) s)"
fi
