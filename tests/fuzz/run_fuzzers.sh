#!/usr/bin/env bash
# Runs every libFuzzer harness of BUILD/fuzz for SECONDS, one after the other (a single
# process each, so a shared machine keeps its other cores), and prints one summary line per
# harness: executions, coverage (edges), features, corpus size, findings. New corpus entries
# go to BUILD/corpus/<harness> (the seeds in tests/fuzz/corpus stay as they are), findings
# to BUILD/artifacts/<harness>-crash-*; the exit status is non-zero when there was one.
#   usage: run_fuzzers.sh BUILD SECONDS [HARNESS...]
set -u
build=${1:?build folder}
seconds=${2:?seconds per harness}
shift 2
here=$(cd "$(dirname "$0")" && pwd)
harnesses=("$@")
if ((${#harnesses[@]} == 0)); then
  for f in "$build"/fuzz/fuzz_*; do harnesses+=("$(basename "$f")"); done
fi
mkdir -p "$build/artifacts" "$build/logs"
findings=0
for name in "${harnesses[@]}"; do
  work="$build/corpus/$name"
  mkdir -p "$work"
  log="$build/logs/$name.log"
  before=$(find "$build/artifacts" -name "$name-*" | wc -l)
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 "$build/fuzz/$name" "$work" "$here/corpus/$name" \
    -max_total_time="$seconds" -timeout=20 -rss_limit_mb=3072 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="$build/artifacts/$name-" >"$log" 2>&1
  after=$(find "$build/artifacts" -name "$name-*" | wc -l)
  found=$((after - before))
  findings=$((findings + found))
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$')
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*$')
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*$')
  echo "$name: ${execs:-?} executions, cov ${cov:-?}, ft ${ft:-?}, corpus $(ls "$work" | wc -l) new + $(ls "$here/corpus/$name" | wc -l) seeds, $found findings (log $log)"
done
exit $((findings > 0))
