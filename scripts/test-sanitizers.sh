#!/usr/bin/env bash
# Builds polyvol in a second tree with AddressSanitizer + UndefinedBehaviorSanitizer on every
# target (cmake/Sanitizers.cmake) and runs the whole C++ test suite there.  Any ASan, LSan or
# UBSan report aborts the test process that triggered it, so ctest — and this script — fail.
#
#   scripts/test-sanitizers.sh [BUILD_DIR]        (default: build-asan)
#
# Environment:
#   JOBS                     build and ctest parallelism (default: nproc)
#   POLYVOL_SANITIZE_VULKAN  ON|OFF (default OFF): also build and run the Vulkan tests (lavapipe).
#                            Creating and destroying a lavapipe instance and device is clean under
#                            ASan + LSan (Mesa 22.3, checked); should the renderer's tests trip LSan
#                            inside Mesa, list the driver's libraries (never a polyvol frame) in
#                            scripts/sanitizers/lsan-mesa.supp, which is then used.
#   POLYVOL_SANITIZE_EXCLUDE an extra ctest -E regex.  Default: none — the whole suite runs.  The
#                            tests that bake 2048 x 512 tables dominate under ASan (docs/reliability.md
#                            has the numbers); a time-boxed CI job may exclude them here, since the
#                            same code runs under ASan in the small-table tests.
# Left out: the Python bindings (CPython is not an ASan build), the benchmarks, and the
# install_and_consume test (it checks packaging, not memory safety, and its consumer is built
# without sanitizer flags).  The plain `make test` tree runs those.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
BUILD=${1:-build-asan}
JOBS=${JOBS:-$(nproc)}
VULKAN=${POLYVOL_SANITIZE_VULKAN:-OFF}

GEN=()
if [ ! -f "$BUILD/CMakeCache.txt" ] && command -v ninja >/dev/null; then GEN=(-G Ninja); fi

t0=$(date +%s)
cmake -S . -B "$BUILD" "${GEN[@]}" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DPOLYVOL_SANITIZE=address,undefined \
  -DPOLYVOL_PYTHON=OFF -DPOLYVOL_BENCH=OFF -DPOLYVOL_VULKAN="$VULKAN" >/dev/null
cmake --build "$BUILD" -j "$JOBS"
t1=$(date +%s)

# abort_on_error: a report kills the process (ctest records a failure, never a pass).
# detect_leaks: LSan at exit.  UBSan: stack trace, stop at the first report (-fno-sanitize-recover
# already makes every check fatal).
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
SUPP=$ROOT/scripts/sanitizers/lsan-mesa.supp
if [ "$VULKAN" = ON ] && [ -f "$SUPP" ]; then
  export LSAN_OPTIONS=suppressions=$SUPP:print_suppressions=0
fi
status=0
# ctest orders by the costs of the previous run (Testing/Temporary/CTestCostData.txt), longest
# first, so -j keeps every core busy to the end.
EXCLUDE='^install_and_consume$'
[ -n "${POLYVOL_SANITIZE_EXCLUDE:-}" ] && EXCLUDE="$EXCLUDE|$POLYVOL_SANITIZE_EXCLUDE"
(cd "$BUILD" && ctest --output-on-failure -j "$JOBS" -E "$EXCLUDE") || status=$?
t2=$(date +%s)
echo "test-sanitizers: build $((t1 - t0)) s, tests $((t2 - t1)) s, total $((t2 - t0)) s ($BUILD)"
exit $status
