#!/usr/bin/env bash
# Runs the benchmarks and prints their figures. Usage: scripts/bench.sh BUILD_BIN_DIR
set -euo pipefail
bin=${1:-build/bin}
"$bin/macsi" bench sim
for b in "$bin"/*_benchmark; do
  [ -x "$b" ] && "$b" --benchmark_min_time=0.2
done
