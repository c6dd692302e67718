#!/usr/bin/env bash
# Builds the libFuzzer targets with clang in $BUILD (default build-fuzz) and runs each, one at a
# time, for FUZZ_SECONDS (default 60) seconds on a scratch copy of its seed corpus
# (fuzz/corpus/<target>/ plus fuzz/regressions/<target>/). Crashes land in
# $BUILD/findings/<target>/; a summary line per target (execs, corpus size, findings) is
# printed at the end and written to $BUILD/fuzz-summary.tsv.
# Usage: fuzz/run-fuzz.sh [target...]     env: FUZZ_SECONDS, BUILD, JOBS, NICE (default 10)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${BUILD:-build-fuzz}"
FUZZ_SECONDS="${FUZZ_SECONDS:-60}"
JOBS="${JOBS:-$(nproc 2>/dev/null || echo 2)}"
NICE="${NICE:-10}"
CXX_CLANG="${CXX_CLANG:-$(command -v clang++ || command -v clang++-14)}"
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$CXX_CLANG" \
  -DPUPPETRY_BUILD_FUZZERS=ON -DPUPPETRY_BUILD_TESTS=OFF -DPUPPETRY_BUILD_EXAMPLES=OFF \
  -DPUPPETRY_BUILD_BENCHMARKS=OFF -DPUPPETRY_INSTALL=OFF >/dev/null
targets=("$@")
if [ ${#targets[@]} -gt 0 ]; then  # only the named targets
  cmake --build "$BUILD" $(printf -- '--target fuzz_%s ' "${targets[@]}") -j "$JOBS"
else
  cmake --build "$BUILD" --target fuzzers -j "$JOBS"
fi
if [ ${#targets[@]} -eq 0 ]; then
  for exe in "$BUILD"/fuzz/fuzz_*; do targets+=("$(basename "$exe" | sed 's/^fuzz_//')"); done
fi
summary="$BUILD/fuzz-summary.tsv"
[ -f "$summary" ] || printf 'target\tseconds\texecs\tcorpus\tfindings\n' > "$summary"
status=0
for t in "${targets[@]}"; do
  exe="$BUILD/fuzz/fuzz_$t"
  work="$BUILD/corpus/$t"; findings="$BUILD/findings/$t"
  mkdir -p "$work" "$findings"
  cp -n fuzz/corpus/"$t"/* "$work"/ 2>/dev/null || true
  [ -d fuzz/regressions/"$t" ] && cp -n fuzz/regressions/"$t"/* "$work"/ 2>/dev/null || true
  log="$BUILD/fuzz-$t.log"
  set +e
  nice -n "$NICE" "$exe" -max_total_time="$FUZZ_SECONDS" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
    -print_final_stats=1 -artifact_prefix="$findings/" "$work" > "$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -Eo 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -Eo '[0-9]+$' || echo 0)
  nfind=$(find "$findings" -type f | wc -l)
  ncorp=$(find "$work" -type f | wc -l)
  printf '%s\t%s\t%s\t%s\t%s\n' "$t" "$FUZZ_SECONDS" "$execs" "$ncorp" "$nfind" | tee -a "$summary"
  if [ $rc -ne 0 ]; then echo "fuzz_$t: finding (exit $rc), see $log and $findings/"; status=1; fi
done
exit $status
