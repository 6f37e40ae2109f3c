#!/usr/bin/env bash
# scripts/fuzz_smoke.sh [SECONDS_PER_TARGET]: the bounded fuzz run of CI. Builds fuzz/, runs every
# target for SECONDS_PER_TARGET (default 5) on the corpus kept in git (fuzz/corpus/<target>) and
# the generated seeds, writing new inputs to a scratch directory only, then replays every
# reproducer under tests/fuzz_regressions/<target>/ through its target. The flags are fuzz.sh's
# (fuzz/targets.sh). Fails on any crash, leak, sanitizer report, timeout (10 s per input) or memory
# blow-up (2 GB). Runs are not recorded in fuzz/executions.tsv; scripts/fuzz.sh does that.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
source fuzz/targets.sh
seconds=${1:-5}
dir=${FUZZ_DIR:-build/fuzz}
bash scripts/fuzz_build.sh "$dir"
mkdir -p "$dir/crashes"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
start=$SECONDS
for t in "${fuzz_targets[@]}"; do
  mapfile -t flags < <(fuzz_flags "$t")
  mkdir -p "$scratch/$t" "fuzz/corpus/$t"
  if ! "$dir/fuzz_$t" -max_total_time="$seconds" -print_final_stats=1 "${flags[@]}" \
         -artifact_prefix="$dir/crashes/smoke-$t-" "$scratch/$t" "fuzz/corpus/$t" "$dir/seeds/$t" \
         >"$scratch/$t.log" 2>&1; then
    echo "fuzz smoke $t: FAILED"
    grep -E "ERROR|violated|Test unit written" -A3 "$scratch/$t.log" | head -20
    exit 1
  fi
  execs=$(awk '/stat::number_of_executed_units/ {print $2}' "$scratch/$t.log")
  echo "fuzz smoke $t: ${seconds}s, $execs executions, ok"
  if [ -d "tests/fuzz_regressions/$t" ]; then
    files=(tests/fuzz_regressions/"$t"/*)
    if [ -e "${files[0]}" ]; then
      if ! "$dir/fuzz_$t" -timeout=10 -rss_limit_mb=2048 "${files[@]}" >"$scratch/$t.replay.log" 2>&1; then
        echo "fuzz smoke $t: a kept reproducer fails again"
        grep -E "ERROR|violated|Running" "$scratch/$t.replay.log" | tail -5
        exit 1
      fi
      echo "fuzz smoke $t: ${#files[@]} kept reproducers replayed, ok"
    fi
  fi
done
echo "fuzz smoke: all targets clean in $((SECONDS - start)) s"
