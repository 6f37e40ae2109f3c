#!/usr/bin/env bash
# Held-out figures for the tuned parameters of the heat, fused and bdla kinds: each parameter
# is chosen on one set (the maximum of NN + FT + ST + E + DCG there) and reported on another, for
# every ordered pair of tosca5k, shrec07-watertight (all 20 classes) and a set of generated
# creatures (6 classes x 10 poses, fixed seeds, written here by `topomatch generate`), and on the
# 11 articulated SHREC 2007 classes when the set it was chosen on is not shrec07-watertight. Beside
# them: the in-sample figures (chosen on the set reported), the library's defaults and ShapeDNA's
# figures (../shared/baselines; on the generated set computed here with its baselines.py).
# Writes docs/HELD_OUT.md (scripts/held_out.py does the choosing and writes the tables).
#
# Every set is described once per kind and the sweeps rescore what was saved (build/held_out/):
#   heat    `topomatch describe --method heat --spectrum 59`: the signatures, rescored for the n
#           eigenvalues and weight w of scripts/tune_heat_spectrum.sh's grid; on tosca5k and the
#           generated creatures also at other describe parameters (eigenpairs, time range, times,
#           quantiles: `describe --eigenpairs`, `--heat-times`, ..., run by held_out.py when a
#           setting is first needed);
#   fused   the distance matrices of `topomatch eval --method bdla` and `--method strings` with the
#           heat distance above: (EMD + s x strings) x heat^b for s and b, the heat part at the
#           (n, w) the heat kind chose on the same set;
#   bdla    bench/tune_weights (its W1..W4 x kind-penalty grid, one set at a time: tosca5k, shrec07,
#           generated), then its --weights run of every chosen W on every set (tune_weights describes
#           its sets itself; the shrec07 grid is most of the time).
# From scratch about an hour on a 2-core VM loaded by other builds; a rerun with build/held_out
# in place rescores only (under a minute).
#
# Usage: bash scripts/held_out.sh [DATA_DIR] [TOPOMATCH_BINARY] [TUNE_WEIGHTS_BINARY]
#   defaults build/data (unpacked from ../shared/data when missing), build/release/tools/topomatch
#   and build/release/bench/tune_weights. Delete build/held_out to describe everything again.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
data="${1:-$root/build/data}"
tool="${2:-$root/build/release/tools/topomatch}"
tune_weights="${3:-$root/build/release/bench/tune_weights}"
baselines="$root/../shared/baselines"
out="$root/build/held_out"
mkdir -p "$out"
log() { echo "held_out: $*" >&2; }
timed() {  # NAME COMMAND...: runs it and adds its wall time to build/held_out/times.tsv
  local name=$1 t0
  shift
  t0=$(date +%s)
  "$@"
  printf '%s\t%s\n' "$name" $(($(date +%s) - t0)) >> "$out/times.tsv"
}
if [ ! -f "$data/tosca5k/labels.csv" ] || [ ! -f "$data/shrec07-watertight/labels.csv" ]; then
  sh "$root/../shared/data/unpack.sh" "$data"
fi
for x in "$tool" "$tune_weights"; do [ -x "$x" ] || { log "$x not found (build it first)"; exit 2; }; done
start=$(date +%s)

# The generated creatures (scripts/generated_set.sh).
gen="$out/generated"
source "$root/scripts/generated_set.sh"
generated_set "$tool" "$gen"

for set in tosca5k shrec07-watertight generated; do
  dir="$data/$set"
  [ "$set" = generated ] && dir="$gen"
  if [ ! -f "$out/$set/heat/.done" ]; then
    log "$set / heat (59 eigenvalues)"
    rm -rf "$out/$set/heat"
    mapfile -t meshes < <(tail -n +2 "$dir/labels.csv" | cut -d, -f1 | sed "s|^|$dir/|")
    timed "$set heat" "$tool" describe "${meshes[@]}" -o "$out/$set/heat" --method heat --spectrum 59 >/dev/null
    touch "$out/$set/heat/.done"
  fi
  for m in bdla strings; do
    if [ ! -f "$out/$set-$m.csv" ]; then
      log "$set / $m"
      timed "$set $m" "$tool" eval "$dir" --method "$m" --json --matrix "$out/$set-$m.tmp" --out "$out/$set-$m" > "$out/$set-$m.json"
      mv "$out/$set-$m.tmp" "$out/$set-$m.csv"
    fi
  done
done
if [ ! -f "$out/base_generated.json" ]; then
  log "generated / ShapeDNA and D2 (../shared/baselines/baselines.py)"
  timed "generated ShapeDNA+D2" /usr/bin/python3 "$baselines/baselines.py" "$gen" --out "$out/base_generated.tmp" >&2
  mv "$out/base_generated.tmp" "$out/base_generated.json"
fi

/usr/bin/python3 "$root/scripts/held_out.py" --data "$data" --out "$out" --baselines "$baselines" \
  --tune-weights "$tune_weights" --topomatch "$tool" --doc "$root/docs/HELD_OUT.md" --started "$start"
