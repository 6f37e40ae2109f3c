#!/usr/bin/env bash
# scripts/fuzz.sh [SECONDS] [TARGET...]: builds the libFuzzer targets of fuzz/ with clang-14
# (ASan + UBSan + coverage) and runs each for SECONDS (default 60), one after the other, on a
# corpus kept in $FUZZ_DIR/corpus/<target> (default build/fuzz) that grows from run to run and
# starts from the seeds make_corpus generates. Targets: obj off ply stl signature pipeline
# index. Crashes are written to
# $FUZZ_DIR/crashes/<target>-*; keep each as tests/fuzz_regressions/<target>/<name> once fixed.
# Prints executions and coverage per target; exits non-zero if any target crashed.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
seconds=${1:-60}
shift || true
dir=${FUZZ_DIR:-build/fuzz}
bash scripts/fuzz_build.sh "$dir"
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(obj off ply stl signature pipeline index)
fi
mkdir -p "$dir/crashes" "$dir/logs"
failed=0
for t in "${targets[@]}"; do
  mkdir -p "$dir/corpus/$t"
  dict=()
  case $t in obj|off|ply|stl|pipeline) dict=(-dict=fuzz/mesh.dict) ;; esac
  log="$dir/logs/$t.log"
  # -rss_limit_mb and -timeout turn a memory blow-up or a hang into a reported failure.
  if ! "$dir/fuzz_$t" -max_total_time="$seconds" -print_final_stats=1 -timeout=10 -rss_limit_mb=2048 \
         -max_len=65536 -artifact_prefix="$dir/crashes/$t-" "${dict[@]}" "$dir/corpus/$t" "$dir/seeds/$t" \
         >"$log" 2>&1; then
    failed=1
    echo "fuzz $t: FAILED (log $log)"
    grep -E "ERROR|violated|Test unit written" "$log" | head -5 || true
  fi
  execs=$(awk '/stat::number_of_executed_units/ {print $2}' "$log")
  cov=$(grep -E '^#[0-9]+' "$log" | tail -1 | grep -oE 'cov: [0-9]+ ft: [0-9]+ corp: [0-9]+/[0-9a-zA-Z]+' || true)
  echo "fuzz $t: ${seconds}s, ${execs:-?} executions, $cov"
done
exit $failed
