#!/usr/bin/env bash
# How the heat kind's spectrum term was chosen (HeatKernelOptions::spectrum = 20 eigenvalues,
# HeatDistanceOptions::spectrum_weight = 0.008): describes every model of tosca5k and
# shrec07-watertight once with the heat kind keeping 59 eigenvalues, reads the saved signatures
# (the format of src/signature/signature_io.h, kind 7 version 3), and scores
#   quantiles' mean |difference| + w x sqrt(sum_{i<=n} ((lambda_i(a) - lambda_i(b)) / i)^2)
# for n eigenvalues and weights w by NN, FT, ST, E, DCG on tosca5k, shrec07-watertight and its 11
# articulated classes with ../shared/baselines/retrieval_metrics.py, beside ShapeDNA's figures
# (../shared/baselines/README.md). Prints, per (n, w), the sum of the 15 figures and the figures
# (rounded to 3 places, as reported) below ShapeDNA's. In-sample: the sets scored are the sets
# reported.
#
# Usage: bash scripts/tune_heat_spectrum.sh [DATA_DIR] [TOPOMATCH_BINARY]  (defaults as compare_methods.sh)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
data="${1:-$root/build/data}"
tool="${2:-$root/build/release/tools/topomatch}"
baselines="$root/../shared/baselines"
out="$root/build/tune_heat_spectrum"
mkdir -p "$out"
for set in tosca5k shrec07-watertight; do
  [ -f "$data/$set/labels.csv" ] || { echo "tune_heat_spectrum: $data/$set/labels.csv not found" >&2; exit 2; }
  if [ ! -f "$out/$set/.done" ]; then
    echo "tune_heat_spectrum: describing $set (heat, 59 eigenvalues)" >&2
    rm -rf "$out/$set"
    mapfile -t meshes < <(/usr/bin/python3 -c 'import csv, os, sys
for r in csv.DictReader(open(sys.argv[1])): print(os.path.join(os.path.dirname(sys.argv[1]), r["file"] if "file" in r else r["path"]))' \
      "$data/$set/labels.csv")
    "$tool" describe "${meshes[@]}" -o "$out/$set" --method heat --spectrum 59 >/dev/null
    touch "$out/$set/.done"
  fi
done
/usr/bin/python3 - "$data" "$out" "$baselines" "$root/scripts" <<'PY'
import os, struct, sys
import numpy as np
data, out, baselines, scripts = sys.argv[1:5]
sys.path.insert(0, scripts)
from retrieval_sets import below_shapedna, figures, labelled_sets

def read_heat(path):  # kind 7, format version 3: header, n, T times, T x Q quantiles, n eigenvalues
    b = open(path, "rb").read()
    version, kind, q, t = struct.unpack_from("<H", b, 4)[0], *struct.unpack_from("<III", b, 8)
    assert b[:4] == b"TMSG" and version == 3 and kind == 7, path
    n = struct.unpack_from("<I", b, 24)[0]
    at = 28 + 8 * t
    quantiles = np.frombuffer(b, "<f4", t * q, at).astype(float)
    spectrum = np.frombuffer(b, "<f8", n, at + 4 * t * q)
    return quantiles, spectrum

sets = []
for name, rows, keep in labelled_sets(data):
    folder = os.path.join(out, name.replace(" articulated", ""))
    q, lam = zip(*(read_heat(os.path.join(folder, os.path.splitext(os.path.basename(r.get("file") or r["path"]))[0] + ".tms"))
                   for r in rows))
    q, lam = np.array(q), np.array(lam)
    sets.append((name, [r["class"] for r in rows], np.abs(q[:, None, :] - q[None, :, :]).mean(2), lam, keep))

def shapedna_l2(lam, n):
    x = lam[:, :n] / np.arange(1, n + 1)
    return np.sqrt(((x[:, None, :] - x[None, :, :]) ** 2).sum(2))

print("n   w       sum     " + "   ".join(s[0] + " NN/FT/ST/E/DCG" for s in sets) + "   below ShapeDNA")
for n in (0, 10, 15, 18, 20, 22, 25, 30, 40, 59):
    for w in ((0,) if n == 0 else (0.004, 0.006, 0.008, 0.010, 0.012, 0.016)):
        rows, below = [], []
        for name, labels, l1, lam, keep in sets:
            r = figures(l1 if n == 0 else l1 + w * shapedna_l2(lam, n), labels, keep, baselines)
            rows.append(r)
            below += below_shapedna(name, r)
        total = sum(sum(r) for r in rows)
        print(f"{n:<3d} {w:<7g} {total:.3f}  " + "   ".join("/".join(f"{x:.3f}" for x in r) for r in rows) +
              "   " + (", ".join(below) if below else "none"), flush=True)
PY
