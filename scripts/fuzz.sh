#!/usr/bin/env bash
# scripts/fuzz.sh [--no-build] [SECONDS] [TARGET...]: builds the libFuzzer targets of fuzz/ with
# clang-14 (ASan + UBSan + coverage) into $FUZZ_DIR (default build/fuzz) and runs each for SECONDS
# (default 60), one after the other at nice 19, on the corpus kept in git (fuzz/corpus/<target>)
# plus the seeds make_corpus generates. New inputs go to the scratch corpus $FUZZ_DIR/new/<target>,
# which later runs read too; every run is appended to fuzz/executions.tsv (date, target, seconds,
# executions, cov, ft, corpus, result, commit). Crashes are written to $FUZZ_DIR/crashes/<target>-*;
# keep each as tests/fuzz_regressions/<target>/<name> once fixed. --no-build runs the binaries
# already in $FUZZ_DIR (its commit file says what they were built from).
# Exits non-zero if any target failed.
#
# scripts/fuzz.sh --merge [--no-build] [TARGET...]: merges fuzz/corpus/<target> and the scratch
# corpus into a fresh directory with libFuzzer's -merge=1, keeping only inputs that add coverage
# beyond the seeds, replaces fuzz/corpus/<target> with it and empties the scratch corpus. Run it
# after a run whose finds should be kept, then commit fuzz/corpus/<target> and fuzz/executions.tsv.
#
# scripts/fuzz.sh --totals: runs and executions per target summed over fuzz/executions.tsv.
# Targets: obj off ply stl signature pipeline index.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
source fuzz/targets.sh
dir=${FUZZ_DIR:-build/fuzz}
record=fuzz/executions.tsv
mode=run
build=1
while [ $# -gt 0 ]; do
  case $1 in
    --merge) mode=merge ;;
    --totals) mode=totals ;;
    --no-build) build=0 ;;
    *) break ;;
  esac
  shift
done

if [ $mode = totals ]; then
  awk -F'\t' 'NR > 1 {
      if (!($2 in runs)) order[++n] = $2
      runs[$2]++; execs[$2] += $4; secs[$2] += $3
      if ($8 != "ok" && $8 !~ /^earlier/) bad[$2]++
    } END {
      printf "%-10s %5s %9s %14s %s\n", "target", "runs", "seconds", "executions", "failed runs"
      for (i = 1; i <= n; ++i) { t = order[i]
        printf "%-10s %5d %9d %14d %d\n", t, runs[t], secs[t], execs[t], bad[t] }
    }' "$record"
  exit 0
fi

if [ $mode = run ]; then
  seconds=60
  if [ $# -gt 0 ] && [[ $1 =~ ^[0-9]+$ ]]; then
    seconds=$1
    shift
  fi
fi
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then targets=("${fuzz_targets[@]}"); fi
if [ $build = 1 ]; then bash scripts/fuzz_build.sh "$dir"; fi
commit=$(cat "$dir/commit" 2>/dev/null || echo unknown)

if [ $mode = merge ]; then
  for t in "${targets[@]}"; do
    mapfile -t flags < <(fuzz_flags "$t")
    mkdir -p "fuzz/corpus/$t" "$dir/new/$t"
    fresh=$(mktemp -d "$dir/merge-$t.XXXXXX")
    before=$(find "fuzz/corpus/$t" -type f | wc -l)
    # The seeds start the merged directory, so only inputs adding coverage beyond them are kept;
    # they are generated on every build and taken out again. Coverage is edges, not libFuzzer's
    # hit-count features (-use_counters=0): the feature-complete set of one 20-minute OBJ run
    # was 1,400 inputs and 5 MB, and keeps growing; an edge set is bounded by the code.
    cp "$dir/seeds/$t"/* "$fresh/"
    if ! nice -n 19 "$dir/fuzz_$t" -merge=1 -use_counters=0 "${flags[@]}" "$fresh" "fuzz/corpus/$t" "$dir/new/$t" \
           >"$dir/merge-$t.log" 2>&1; then
      echo "merge $t: FAILED (log $dir/merge-$t.log)"
      rm -rf "$fresh"
      exit 1
    fi
    for f in "$dir/seeds/$t"/*; do rm -f "$fresh/$(basename "$f")"; done
    rm -rf "fuzz/corpus/$t"
    mv "$fresh" "fuzz/corpus/$t"
    chmod 755 "fuzz/corpus/$t"
    rm -rf "$dir/new/$t"
    after=$(find "fuzz/corpus/$t" -type f | wc -l)
    echo "merge $t: $before -> $after inputs, $(du -sk "fuzz/corpus/$t" | cut -f1) KB;" \
      "$(grep -oE 'MERGE-OUTER: [0-9]+ new files with [0-9]+ new features added; [0-9]+ new coverage edges' \
        "$dir/merge-$t.log" | tail -1)"
  done
  exit 0
fi

mkdir -p "$dir/crashes" "$dir/logs"
if [ ! -f "$record" ]; then
  printf 'date\ttarget\tseconds\texecutions\tcov\tft\tcorpus\tresult\tcommit\n' >"$record"
fi
failed=0
for t in "${targets[@]}"; do
  mapfile -t flags < <(fuzz_flags "$t")
  mkdir -p "$dir/new/$t" "fuzz/corpus/$t"
  log="$dir/logs/$t-$(date -u +%Y%m%dT%H%M%S).log"
  date=$(date -u +%Y-%m-%dT%H:%M:%SZ)
  start=$SECONDS
  rc=0
  nice -n 19 "$dir/fuzz_$t" -max_total_time="$seconds" -print_final_stats=1 "${flags[@]}" \
    -artifact_prefix="$dir/crashes/$t-" "$dir/new/$t" "fuzz/corpus/$t" "$dir/seeds/$t" >"$log" 2>&1 || rc=$?
  elapsed=$((SECONDS - start))
  execs=$(awk '/stat::number_of_executed_units/ {print $2}' "$log")
  last=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
  if [ -z "$execs" ]; then execs=$(echo "$last" | grep -oE '^#[0-9]+' | tr -d '#'); fi
  cov=$(echo "$last" | grep -oE 'cov: [0-9]+' | grep -oE '[0-9]+' || true)
  ft=$(echo "$last" | grep -oE 'ft: [0-9]+' | grep -oE '[0-9]+' || true)
  corp=$(echo "$last" | grep -oE 'corp: [0-9]+/[0-9a-zA-Z]+' | cut -d' ' -f2 || true)
  result=ok
  if [ $rc -ne 0 ]; then
    failed=1
    if grep -q 'ERROR: libFuzzer: timeout' "$log"; then result=timeout
    elif grep -q 'out-of-memory' "$log"; then result=out-of-memory
    elif grep -q 'LeakSanitizer' "$log"; then result=leak
    elif grep -q 'fuzz property violated' "$log"; then result=property-violation
    else result=crash; fi
    artifact=$(grep -oE 'Test unit written to [^ ]+' "$log" | tail -1 | cut -d' ' -f5 || true)
    result="$result ${artifact:-(no artifact)}"
    echo "fuzz $t: FAILED: $result (log $log)"
    grep -E "ERROR|violated|Test unit written" "$log" | head -5 || true
  fi
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$date" "$t" "$elapsed" "${execs:-0}" "${cov:-?}" "${ft:-?}" \
    "${corp:-?}" "$result" "$commit" >>"$record"
  echo "fuzz $t: ${elapsed}s, ${execs:-?} executions ($((${execs:-0} / (elapsed > 0 ? elapsed : 1)))/s)," \
    "cov ${cov:-?} ft ${ft:-?} corpus ${corp:-?}, $result (log $log)"
done
exit $failed
