#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs every Google Benchmark suite in <build>/bin (*_bench) and prints each one's ratio table.
# Usage: scripts/run-benchmarks.sh [build-dir] [extra benchmark flags…]
set -euo pipefail
build=${1:-build}
shift || true
status=0
for b in "$build"/bin/*_bench; do
  [ -x "$b" ] || continue
  echo "=== $(basename "$b")"
  "$b" --benchmark_min_time=0.5 "$@" || status=$?
done
exit $status
