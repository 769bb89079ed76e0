#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Builds the libFuzzer targets (tests/fuzz/) with clang + ASan + UBSan and runs each for SECONDS,
# starting from its seed corpus (tests/fuzz/corpus/<name>/).  Fails on any crash, hang (a unit
# slower than 10 s), out-of-memory (> 2 GiB RSS), leak or sanitizer report; the input that did it
# is left in BUILD_DIR/fuzz-artifacts/ and the command to replay it is printed.
#
#   scripts/fuzz.sh [BUILD_DIR [SECONDS]]      (defaults: build-fuzz 60)
#
# Environment: JOBS (default: nproc) — how many fuzzers run at once (each is single-threaded).
# New inputs found go to BUILD_DIR/fuzz-corpus/<name>/ (the checked-in seeds are never modified);
# `-merge=1` them into tests/fuzz/corpus/ by hand if worth keeping.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
BUILD=${1:-build-fuzz}
SECONDS_EACH=${2:-60}
JOBS=${JOBS:-$(nproc)}

GEN=()
if [ ! -f "$BUILD/CMakeCache.txt" ] && command -v ninja >/dev/null; then GEN=(-G Ninja); fi
CC=${CC:-clang} CXX=${CXX:-clang++} cmake -S . -B "$BUILD" "${GEN[@]}" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" \
  -DPOLYVOL_FUZZ=ON -DPOLYVOL_SANITIZE=address,undefined \
  -DPOLYVOL_TESTS=OFF -DPOLYVOL_TOOLS=OFF -DPOLYVOL_FIT=OFF -DPOLYVOL_VULKAN=OFF \
  -DPOLYVOL_PYTHON=OFF -DPOLYVOL_BENCH=OFF >/dev/null
cmake --build "$BUILD" -j "$JOBS" --target fuzzers

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:symbolize=1
# Symbolised reports (function, file:line) need llvm-symbolizer.
for c in llvm-symbolizer llvm-symbolizer-14 /usr/lib/llvm-14/bin/llvm-symbolizer; do
  if command -v "$c" >/dev/null; then export ASAN_SYMBOLIZER_PATH=$(command -v "$c"); break; fi
done
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ART="$ROOT/$BUILD/fuzz-artifacts"
mkdir -p "$ART"

run_one() {
  local name=$1
  local corpus="$ROOT/$BUILD/fuzz-corpus/$name"
  mkdir -p "$corpus"
  local log="$ROOT/$BUILD/fuzz-$name.log"
  if "$ROOT/$BUILD/bin/fuzz_$name" "$corpus" "$ROOT/tests/fuzz/corpus/$name" \
       -max_total_time="$SECONDS_EACH" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
       -artifact_prefix="$ART/$name-" -print_final_stats=1 >"$log" 2>&1; then
    local execs
    execs=$(grep -Eo 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -Eo '[0-9]+$' || echo '?')
    echo "fuzz: $name ok: $execs executions in ${SECONDS_EACH} s, corpus $(ls "$corpus" | wc -l) files"
  else
    echo "fuzz: $name FAILED (log $log):"
    grep -E 'ERROR|SUMMARY|Test unit written|deadly|leak|runtime error' "$log" | head -n 20
    echo "replay: $BUILD/bin/fuzz_$name <artifact from $ART>"
    return 1
  fi
}

names=(lut_file medium_json phase_curve_csv cli_values)
status=0
pids=()
for name in "${names[@]}"; do
  run_one "$name" &
  pids+=($!)
  if [ "${#pids[@]}" -ge "$JOBS" ]; then
    wait "${pids[0]}" || status=1
    pids=("${pids[@]:1}")
  fi
done
for p in "${pids[@]}"; do wait "$p" || status=1; done
[ "$status" = 0 ] && echo "fuzz: all ${#names[@]} fuzzers clean" || echo "fuzz: FAILED"
exit $status
