#!/usr/bin/env bash
# Runs `topomatch eval` for every signature kind (bdla, d2, mlsd, strings, mrg, treesha, heat, fused) on tosca5k, all of
# shrec07-watertight and its 11 articulated classes, and writes docs/RESULTS.md (one table per
# set with NN, FT, ST, E, DCG, median describe time per mesh and median time per comparison,
# beside the reference D2 / ShapeDNA figures of ../shared/baselines) and docs/results_*.svg
# (the precision-recall curves of all methods and the baselines in one plot per set).
#
# Usage: bash scripts/compare_methods.sh [DATA_DIR] [TOPOMATCH_BINARY]
#   DATA_DIR defaults to build/data (scripts/test.sh unpacks the sets there); the binary to
#   build/release/tools/topomatch (built when missing).
#   COMPARE_ONLY=heat,fused re-runs only those methods and reuses the other methods' results from
#   an earlier run in build/compare (each must be there), for a change that touches only them.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
data="${1:-$root/build/data}"
tool="${2:-$root/build/release/tools/topomatch}"
baselines="$root/../shared/baselines"
if [ ! -x "$tool" ]; then
  cmake -S "$root" -B "$root/build/release" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$root/build/release" -j2 --target topomatch_cli >/dev/null
fi
for set in tosca5k shrec07-watertight; do
  [ -f "$data/$set/labels.csv" ] || { echo "compare_methods: $data/$set/labels.csv not found" >&2; exit 2; }
done
out="$root/build/compare"
mkdir -p "$out" "$root/docs"
articulated=human,glasses,ant,octopus,teddy,hand,plier,fish,bird,armadillo,fourleg
methods=(bdla d2 mlsd strings mrg treesha heat fused)
only=",${COMPARE_ONLY:-},"

run_set() {  # name dataset baseline.json [--classes list]
  local name=$1 dir=$2 base=$3
  shift 3
  local curves=()
  local last="${methods[${#methods[@]}-1]}"
  for m in "${methods[@]}"; do
    local extra=()
    # The last run plots everything: its own curve, the baselines and the earlier runs' CSVs
    # (which hold only their own curve).
    if [ "$m" = "$last" ]; then extra=(--baseline "$base" "${curves[@]}"); fi
    if [ "$only" != ",," ] && [[ "$only" != *",$m,"* ]]; then
      [ -f "$out/$name-$m.json" ] || { echo "compare_methods: COMPARE_ONLY: $out/$name-$m.json is missing" >&2; exit 2; }
      echo "compare_methods: $name / $m (kept from the earlier run)" >&2
      curves+=(--curves "$out/$name-$m/pr.csv")
      continue
    fi
    echo "compare_methods: $name / $m" >&2
    "$tool" eval "$dir" "$@" --method "$m" --json --out "$out/$name-$m" "${extra[@]}" > "$out/$name-$m.json"
    curves+=(--curves "$out/$name-$m/pr.csv")
  done
  cp "$out/$name-$last/pr.svg" "$root/docs/results_$name.svg"
}

run_set tosca5k "$data/tosca5k" "$baselines/base_tosca.json"
run_set shrec07 "$data/shrec07-watertight" "$baselines/base_shrec07-watertight.json"
run_set shrec07-artic "$data/shrec07-watertight" "$baselines/base_shrec07-artic.json" --classes "$articulated"

/usr/bin/python3 - "$out" "$baselines" "$root/docs/RESULTS.md" <<'PY'
import json, sys, os
out, baselines, target = sys.argv[1:4]
sets = [("tosca5k", "tosca5k", "base_tosca.json"),
        ("shrec07", "shrec07-watertight (all 20 classes)", "base_shrec07-watertight.json"),
        ("shrec07-artic", "shrec07-watertight, 11 articulated classes", "base_shrec07-artic.json")]
names = {"bdla": "topomatch BDLA (ch. 5, EMD)", "d2": "topomatch D2 (Osada 2001)", "mlsd": "topomatch MLSD (ch. 4, bipartite)",
         "strings": "topomatch strings (Hong & Kim, SDF + Hungarian)",
         "mrg": "topomatch MRG (Hilaga 2001, Reeb graph)",
         "treesha": "topomatch TreeSha (seed 004, heat-kernel maxima tree + graph kernel)",
         "heat": "topomatch heat (HKS quantiles, Sun 2009, + 0.008 x ShapeDNA L2 of 20 eigenvalues)",
         "fused": "topomatch fused ((BDLA EMD + 0.4 x strings) x heat^0.5)"}
lines = ["# Retrieval results: every method on the same sets", "",
         "Written by `scripts/compare_methods.sh` (do not edit by hand). Every model queries all the",
         "others; NN, FT, ST, E, DCG as in `../shared/baselines/retrieval_metrics.py`. Times are the",
         "medians measured by `topomatch eval` (describe: per mesh, after load and repair; compare: per",
         "signature pair), on whatever machine ran the script; the baselines' times are whole-Python",
         "means from their README.", "",
         "**Every figure here is in-sample**: the kinds' tuned parameters (heat's spectrum size and weight,",
         "fused's strings weight and heat exponent, BDLA's weights and region sizes) were chosen on these",
         "sets. Chosen on one set and reported on another: [HELD_OUT.md](HELD_OUT.md), which decides the",
         "default kind (heat).", ""]
for key, title, base in sets:
    b = json.load(open(os.path.join(baselines, base)))
    lines += ["## " + title, "", "| method | NN | FT | ST | E | DCG | describe ms / mesh | compare ms / pair |",
              "|---|---|---|---|---|---|---|---|"]
    n = None
    for m in ("bdla", "d2", "mlsd", "strings", "mrg", "treesha", "heat", "fused"):
        r = json.load(open(os.path.join(out, f"{key}-{m}.json")))
        n = r["models"]
        t = r["median_ms"]
        lines.append(f"| {names[m]} | {r['nn']:.3f} | {r['ft']:.3f} | {r['st']:.3f} | {r['e']:.3f} | {r['dcg']:.3f} | "
                     f"{t['describe']:.1f} | {t['compare']:.4f} |")
    for m in ("D2", "ShapeDNA"):
        r = b[m]
        lines.append(f"| reference {m} | {r['NN']:.3f} | {r['FT']:.3f} | {r['ST']:.3f} | {r['E']:.3f} | {r['DCG']:.3f} | "
                     f"{1000 * b['seconds_per_mesh'][m]:.0f} (Python) | |")
    lines += ["", f"{n} models. Precision-recall: [results_{key}.svg](results_{key}.svg)", ""]
open(target, "w").write("\n".join(lines))
PY
echo "compare_methods: wrote $root/docs/RESULTS.md"
