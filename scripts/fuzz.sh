#!/usr/bin/env bash
# Builds the scene-file fuzzer (libFuzzer + AddressSanitizer + UndefinedBehaviorSanitizer, Debian
# clang) in its own build folder and runs it for a bounded time, seeded with samples/scenes/ and
# every earlier regression. A crashing input is saved into tests/fuzz/regressions/ (commit it
# with the fix: the unit suite replays it) and the script fails.
# usage: scripts/fuzz.sh [SECONDS (default 60)]   environment: MPS_FUZZ_BUILD_DIR, CXX
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
build=${MPS_FUZZ_BUILD_DIR:-$root/build-fuzz}
compiler=${CXX:-clang++}
case "$compiler" in *clang*) ;; *) compiler=clang++ ;; esac
mkdir -p "$build"
cmake -S "$root" -B "$build" -DCMAKE_CXX_COMPILER="$compiler" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DMPS_BUILD_FUZZERS=ON -DMPS_BUILD_TESTS=OFF -DMPS_BUILD_SAMPLES=OFF \
  -DMPS_BUILD_BENCHMARKS=OFF > "$build/configure.log"
cmake --build "$build" --target fuzz_scene_file -j2 > "$build/build.log"

# The working corpus grows while the fuzzer runs; it starts from the seeds every time.
corpus=$(mktemp -d)
trap 'rm -rf "$corpus"' EXIT
cp "$root"/samples/scenes/*.toml "$corpus"/
find "$root/tests/fuzz/regressions" -type f ! -name README.md -exec cp {} "$corpus"/ \;
regressions="$root/tests/fuzz/regressions"
status=0
"$build/tests/fuzz/fuzz_scene_file" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -dict="$root/tests/fuzz/scene_file.dict" -artifact_prefix="$regressions/" \
  -print_final_stats=1 "$corpus" 2> "$build/fuzz.log" || status=$?
tail -n 25 "$build/fuzz.log"
if [ "$status" -ne 0 ]; then
  echo "fuzz.sh: the fuzzer failed (status $status); the input is in $regressions/" >&2
fi
exit "$status"
