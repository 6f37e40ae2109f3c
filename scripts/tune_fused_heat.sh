#!/usr/bin/env bash
# How the fused kind's heat exponent (and the sum it was measured against) was chosen: writes the
# distance matrices of the fused kind without its heat factor (--heat-exponent 0) and of the heat
# kind (with its default spectrum term; add --spectrum-weight 0 to the heat evals for the sweep
# before it) on tosca5k and all of shrec07-watertight, then scores (fused x heat^b) and (fused + w x
# heat) by NN + FT + ST + E + DCG summed over tosca5k, shrec07-watertight and its 11 articulated
# classes, with ../shared/baselines/retrieval_metrics.py (the definitions every figure here uses).
# In-sample: the sets scored are the sets reported.
#
# Each row also names the figures below ShapeDNA's (../shared/baselines/README.md, at three decimals).
#
# Usage: bash scripts/tune_fused_heat.sh [DATA_DIR] [TOPOMATCH_BINARY]  (defaults as compare_methods.sh)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
data="${1:-$root/build/data}"
tool="${2:-$root/build/release/tools/topomatch}"
baselines="$root/../shared/baselines"
out="$root/build/tune_fused_heat"
mkdir -p "$out"
for set in tosca5k shrec07-watertight; do
  [ -f "$data/$set/labels.csv" ] || { echo "tune_fused_heat: $data/$set/labels.csv not found" >&2; exit 2; }
  # REUSE=1 scores the matrices of an earlier run again (for another list of exponents).
  if [ "${REUSE:-0}" = 1 ] && [ -f "$out/$set-fused.csv" ] && [ -f "$out/$set-heat.csv" ]; then continue; fi
  echo "tune_fused_heat: $set / fused without heat" >&2
  "$tool" eval "$data/$set" --method fused --heat-exponent 0 --matrix "$out/$set-fused.csv" --out "$out/$set-fused" >/dev/null
  echo "tune_fused_heat: $set / heat" >&2
  "$tool" eval "$data/$set" --method heat --matrix "$out/$set-heat.csv" --out "$out/$set-heat" >/dev/null
done
/usr/bin/python3 - "$data" "$out" "$baselines" "$root/scripts" <<'PY'
import os, sys
import numpy as np
data, out, baselines, scripts = sys.argv[1:5]
sys.path.insert(0, scripts)
from retrieval_sets import below_shapedna, figures, labelled_sets
sets = []
for name, rows, keep in labelled_sets(data):
    base = name.replace(" articulated", "")
    fused = np.loadtxt(os.path.join(out, base + "-fused.csv"), delimiter=",")
    heat = np.loadtxt(os.path.join(out, base + "-heat.csv"), delimiter=",")
    sets.append((name, [r["class"] for r in rows], fused, heat, keep))
def report(title, combine):
    rows = [figures(combine(f, h), labels, keep, baselines) for _, labels, f, h, keep in sets]
    total = sum(sum(r) for r in rows)
    below = [x for s, r in zip(sets, rows) for x in below_shapedna(s[0], r)]
    print(f"{title:24s} {total:.3f}   " + "   ".join("/".join(f"{x:.3f}" for x in r) for r in rows) +
          "   below ShapeDNA: " + (", ".join(below) if below else "none"))
print("combination              sum      " + "   ".join(s[0] + " NN/FT/ST/E/DCG" for s in sets))
report("fused (no heat)", lambda f, h: f)
report("heat", lambda f, h: h)
for b in (0.25, 0.5, 0.75, 1, 1.5, 2, 2.5, 3, 4, 5):
    report(f"fused x heat^{b:g}", lambda f, h, b=b: f * h ** b)
for w in (0.25, 0.5, 1, 2, 4):
    report(f"fused + {w:g} x heat", lambda f, h, w=w: f + w * h)
PY
