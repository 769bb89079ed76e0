#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Builds polyvol in a second tree with AddressSanitizer + UndefinedBehaviorSanitizer on every
# target (cmake/Sanitizers.cmake) and runs the whole C++ test suite there.  Any ASan, LSan or
# UBSan report aborts the test process that triggered it, so ctest — and this script — fail.
#
#   scripts/test-sanitizers.sh [BUILD_DIR]        (default: build-asan)
#
# Environment:
#   JOBS                     build and ctest parallelism (default: nproc)
#   CC, CXX                  compilers (default: clang, clang++ when installed — they build this tree
#                            ~40 % faster than g++ at -O1 with ASan + UBSan — else the default)
#   POLYVOL_SANITIZE_VULKAN  ON|OFF (default ON): also build and run the Vulkan tests (lavapipe), so
#                            the renderer, the validation-silence checks and the 100-context
#                            lifecycle test run under ASan + LSan + UBSan too.  Should LSan report
#                            inside Mesa, list the driver's libraries (never a polyvol frame) in
#                            scripts/sanitizers/lsan-mesa.supp, which is then used.
#   POLYVOL_TEST_TABLES_FROM the directory of default-size test tables (tests/support/test_tables.h)
#                            to use; `make test` passes the plain tree's build/test_tables, so this
#                            tree loads the tables the plain tree baked and checked instead of baking
#                            them again under ASan (~5x slower).  Default: BUILD_DIR/test_tables
#                            (baked here).
#   POLYVOL_TEST_SCALE       fraction of the statistical sweeps' random inputs
#                            (tests/support/test_util.h; default 0.1 here: the domain sweep's 1e7
#                            inputs per kernel become 1e6; same generators and assertions; the
#                            plain tree runs them all).
#   POLYVOL_SANITIZE_EXCLUDE an extra ctest -E regex.  Default: none — the whole suite runs.
# Left out: the Python bindings (CPython is not an ASan build), the benchmarks, and the tests
# labelled `install` (install_and_consume*, examples_build_and_run, python_pip_install: they check
# packaging, not memory safety, and what they build is built without sanitizer flags).  The plain
# `make test` tree runs those.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
BUILD=${1:-build-asan}
JOBS=${JOBS:-$(nproc)}
VULKAN=${POLYVOL_SANITIZE_VULKAN:-ON}
TABLES=${POLYVOL_TEST_TABLES_FROM:-$BUILD/test_tables}
case "$TABLES" in /*) ;; *) TABLES=$ROOT/$TABLES ;; esac
export POLYVOL_TEST_SCALE=${POLYVOL_TEST_SCALE:-0.1}
if [ -z "${CXX:-}" ] && command -v clang++ >/dev/null && command -v clang >/dev/null; then
  export CC=clang CXX=clang++
fi

GEN=()
if [ ! -f "$BUILD/CMakeCache.txt" ] && command -v ninja >/dev/null; then GEN=(-G Ninja); fi

t0=$(date +%s)
# -O1: ASan's recommended level (reports stay precise; ~2x faster to compile than -O2 under the
# sanitizers); line tables only, enough for symbolised reports.
DEBUG_FLAGS=-g1
case "${CXX:-c++}" in *clang*) DEBUG_FLAGS=-gline-tables-only ;; esac
cmake -S . -B "$BUILD" "${GEN[@]}" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 $DEBUG_FLAGS -DNDEBUG" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 $DEBUG_FLAGS -DNDEBUG" \
  -DPOLYVOL_SANITIZE=address,undefined \
  -DPOLYVOL_TEST_TABLES_DIR="$TABLES" \
  -DPOLYVOL_PYTHON=OFF -DPOLYVOL_BENCH=OFF -DPOLYVOL_VULKAN="$VULKAN" >/dev/null
cmake --build "$BUILD" -j "$JOBS"
t1=$(date +%s)

# abort_on_error: a report kills the process (ctest records a failure, never a pass).
# detect_leaks: LSan at exit.  UBSan: stack trace, stop at the first report (-fno-sanitize-recover
# already makes every check fatal).
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1
# Symbolised reports (function, file:line) need llvm-symbolizer.
for c in llvm-symbolizer llvm-symbolizer-14 /usr/lib/llvm-14/bin/llvm-symbolizer; do
  if command -v "$c" >/dev/null; then export ASAN_SYMBOLIZER_PATH=$(command -v "$c"); break; fi
done
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# The Vulkan driver's and layer's own leftovers (they stay resident: keep_vulkan_libraries_resident
# in src/vulkan/headless.h) are suppressed by library; the file says why that hides no polyvol leak.
SUPP=$ROOT/scripts/sanitizers/lsan-mesa.supp
if [ "$VULKAN" = ON ] && [ -f "$SUPP" ]; then
  export LSAN_OPTIONS=suppressions=$SUPP:print_suppressions=0
fi
status=0
# ctest orders by the costs of the previous run (Testing/Temporary/CTestCostData.txt), longest
# first, so -j keeps every core busy to the end.
EXCLUDE=()
[ -n "${POLYVOL_SANITIZE_EXCLUDE:-}" ] && EXCLUDE=(-E "$POLYVOL_SANITIZE_EXCLUDE")
(cd "$BUILD" && ctest --output-on-failure -j "$JOBS" -LE '^install$' "${EXCLUDE[@]}") || status=$?
t2=$(date +%s)
echo "test-sanitizers: build $((t1 - t0)) s, tests $((t2 - t1)) s, total $((t2 - t0)) s ($BUILD, ${CXX:-c++}, POLYVOL_TEST_SCALE=$POLYVOL_TEST_SCALE)"
exit $status
