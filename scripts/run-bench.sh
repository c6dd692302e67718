#!/usr/bin/env bash
# Runs the Google Benchmark suite of build dir $1 (default: build) and turns its JSON into the
# Fig. 8 picture and table: BUILD/bench/{bench.json,fig8.svg,fig8.md}.
# Extra arguments go to puppetry-bench, e.g.
#   scripts/run-bench.sh build --benchmark_filter='BM_MaskSearch/16384$'
# Environment: BENCH_REPETITIONS (default 5), BENCH_MIN_TIME (seconds per repetition, default 0.2),
# PUPPETRY_DATA (folder holding cmu/; default ../shared/data beside the checkout).
set -euo pipefail
BUILD="${1:-build}"
shift || true
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
exe="$BUILD/benchmarks/puppetry-bench/puppetry-bench"
if [ ! -x "$exe" ]; then
  echo "run-bench: $exe not built (Google Benchmark missing? install libbenchmark-dev)" >&2
  exit 1
fi
out="$BUILD/bench"
mkdir -p "$out"
model="$( (lscpu 2>/dev/null | sed -n 's/^Model name:[[:space:]]*//p' | head -n1) || true)"
[ -n "$model" ] || model="$(sed -n 's/^model name[[:space:]]*:[[:space:]]*//p' /proc/cpuinfo 2>/dev/null | head -n1)"
cores="$(nproc 2>/dev/null || echo '?')"
printf '%s (%s cores visible)\n' "${model:-unknown CPU}" "$cores" > "$out/machine.txt"
echo "run-bench: $(cat "$out/machine.txt"), load $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo '?')"
"$exe" \
  --benchmark_out="$out/bench.json" --benchmark_out_format=json \
  --benchmark_repetitions="${BENCH_REPETITIONS:-5}" --benchmark_report_aggregates_only=true \
  --benchmark_min_time="${BENCH_MIN_TIME:-0.2}" "$@"
python3 "$here/benchmarks/plot_fig8.py" "$out/bench.json" --svg "$out/fig8.svg" --md "$out/fig8.md" \
  --machine "$(cat "$out/machine.txt")"
