#!/usr/bin/env bash
# Held-out figures for the BDLA kind's describe settings (kinds/describe.h): the Modified LSD seed
# count and the final region's minimum share of the area, chosen by measurement on tosca5k and the
# 11 articulated SHREC 2007 classes (docs/KINDS.md), i.e. in-sample there. Here every setting of the
# joint grid (seeds 2, 3, 4, 6 x final region 0.1, 0.2, 0.3, 0.4) is scored on tosca5k and on the
# generated creatures of scripts/held_out.sh (NN + FT + ST + E + DCG, bench/tune_weights at the
# library's ground weights W = (0, 0.4, 0.1, 0.5)); the setting chosen on one set is reported on
# the other and on shrec07-watertight (all 20 classes, never used to choose), beside the library's
# (4 seeds, 0.3). Writes docs/HELD_OUT_BDLA.md and keeps the raw lines in build/held_out/bdla_describe.
# About 30 min on the 2-core VM.
#
# Usage: bash scripts/held_out_bdla_describe.sh [DATA_DIR] [TOPOMATCH_BINARY] [TUNE_WEIGHTS_BINARY]
#   defaults as scripts/held_out.sh's (build/data, build/release/tools/topomatch,
#   build/release/bench/tune_weights); the generated set is made as held_out.sh makes it.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
data="${1:-$root/build/data}"
tool="${2:-$root/build/release/tools/topomatch}"
tune_weights="${3:-$root/build/release/bench/tune_weights}"
out="$root/build/held_out/bdla_describe"
gen="$root/build/held_out/generated"
mkdir -p "$out"
log() { echo "held_out_bdla_describe: $*" >&2; }
if [ ! -f "$data/tosca5k/labels.csv" ] || [ ! -f "$data/shrec07-watertight/labels.csv" ]; then
  sh "$root/../shared/data/unpack.sh" "$data"
fi
for x in "$tool" "$tune_weights"; do [ -x "$x" ] || { log "$x not found (build it first)"; exit 2; }; done

# The generated creatures exactly as scripts/held_out.sh writes them (scripts/generated_set.sh).
source "$root/scripts/generated_set.sh"
generated_set "$tool" "$gen"

dir_of() { case $1 in generated) echo "$gen" ;; *) echo "$data/$1" ;; esac; }
# score SET SEEDS FINAL: the tune_weights line of one setting on one set, cached in $out.
score() {
  local f="$out/$1_s$2_f$3.txt"
  if [ ! -s "$f" ]; then
    log "$1: seeds $2, final region $3"
    "$tune_weights" --seeds "$2" --min-final "$3" --weights 0,0.4,0.1,0.5 "$(dir_of "$1")" 2>/dev/null \
      | grep '^W=' > "$f.tmp"
    mv "$f.tmp" "$f"
  fi
  cat "$f"
}
# five SET SEEDS FINAL: NN + FT + ST + E + DCG, then the five figures.
five() {
  score "$@" | awk '{for (i = 1; i <= NF; ++i) v[$i] = $(i + 1);
    printf "%.3f %s %s %s %s %s\n", v["NN"] + v["FT"] + v["ST"] + v["E"] + v["DCG"], v["NN"], v["FT"], v["ST"], v["E"], v["DCG"]}'
}

grid=()
for s in 2 3 4 6; do for f in 0.1 0.2 0.3 0.4; do grid+=("$s $f"); done; done
declare -A best
for set in tosca5k generated; do
  top=-1
  for g in "${grid[@]}"; do
    read -r sum _ < <(five $set $g)
    # ties go to the first setting of the grid
    if awk -v a="$sum" -v b="$top" 'BEGIN { exit !(a > b) }'; then top=$sum; best[$set]=$g; fi
  done
done

doc="$root/docs/HELD_OUT_BDLA.md"
{
  echo "# Held-out figures for BDLA's describe settings"
  echo
  echo "Written by \`bash scripts/held_out_bdla_describe.sh\` on $(date -u +%Y-%m-%d) at commit"
  echo "$(git -C "$root" rev-parse --short HEAD) (2-core VM shared with other builds). The library's settings, 4 Modified"
  echo "LSD seeds and a final region of at least 0.3 of the area, were chosen on tosca5k and the 11"
  echo "articulated SHREC 2007 classes (docs/KINDS.md), so their figures there are **in-sample**. Here"
  echo "each setting of the grid seeds {2, 3, 4, 6} x final region {0.1, 0.2, 0.3, 0.4} is chosen on"
  echo "one set (the largest NN + FT + ST + E + DCG, ties to the first of the grid) and reported on the"
  echo "others; shrec07-watertight (all 20 classes) is never used to choose. Ground weights are the"
  echo "library's, W = (0, 0.4, 0.1, 0.5); figures by bench/tune_weights (tools/eval's definitions)."
  echo
  echo "## The grid on the two choosing sets (five-figure sum)"
  echo
  echo "| seeds \\ final region | tosca5k 0.1 | 0.2 | 0.3 | 0.4 | generated 0.1 | 0.2 | 0.3 | 0.4 |"
  echo "|---|---|---|---|---|---|---|---|---|"
  for s in 2 3 4 6; do
    row="| $s"
    for set in tosca5k generated; do
      for f in 0.1 0.2 0.3 0.4; do read -r sum _ < <(five $set $s $f); row="$row | $sum"; done
    done
    echo "$row |"
  done
  echo
  echo "## Chosen on one set, reported on the others"
  echo
  echo "| chosen on | setting (seeds, final) | reported on | NN | FT | ST | E | DCG | sum | library's (4, 0.3) sum |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  for from in tosca5k generated; do
    read -r s f <<< "${best[$from]}"
    for to in tosca5k generated shrec07-watertight; do
      [ "$to" = "$from" ] && continue
      read -r sum nn ft st e dcg < <(five $to $s $f)
      read -r lib _ < <(five $to 4 0.3)
      echo "| $from | ($s, $f) | $to | $nn | $ft | $st | $e | $dcg | $sum | $lib |"
    done
  done
  echo
  echo "The library's setting on each set, for comparison (in-sample on tosca5k):"
  echo
  echo "| set | NN | FT | ST | E | DCG | sum |"
  echo "|---|---|---|---|---|---|---|"
  for set in tosca5k generated shrec07-watertight; do
    read -r sum nn ft st e dcg < <(five $set 4 0.3)
    echo "| $set | $nn | $ft | $st | $e | $dcg | $sum |"
  done
} > "$doc.tmp"
mv "$doc.tmp" "$doc"
log "wrote $doc"
