#!/usr/bin/env bash
# Held-out figures for unsupervised re-ranking (`topomatch eval --rerank`, tools/eval/rerank.h) of the
# default kind's ranking: each method's parameters are chosen on one set (the largest NN + FT + ST +
# E + DCG there, ties to the first setting of the grid) and reported on the others. Chosen on
# tosca5k: reported on shrec07-watertight and the generated creatures; chosen on shrec07-watertight:
# reported on tosca5k and the generated creatures. Beside them: the in-sample rows (chosen on the set
# reported, also on the generated set), the exact ranking (no re-ranking) and ShapeDNA. Writes
# docs/RERANK.md.
#
# Every set is described once (`topomatch eval DIR --matrix`, the library's default kind and
# parameters); the sweep re-ranks that matrix (`topomatch eval DIR --from-matrix M --rerank ...`),
# one eval per setting, and the exact ranking is re-read the same way, so every row of a set ranks
# the same distances. Cached in build/held_out_rerank (delete it to describe again); the generated
# set is scripts/generated_set.sh's, in build/held_out/generated.
#
# Usage: bash scripts/held_out_rerank.sh [DATA_DIR] [TOPOMATCH_BINARY]
#   defaults build/data (unpacked from ../shared/data when missing) and
#   build/rerank/tools/topomatch. REV names the commit the binary was built from (default: HEAD).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
data="${1:-$root/build/data}"
tool="${2:-$root/build/rerank/tools/topomatch}"
rev="${REV:-$(git -C "$root" rev-parse --short HEAD)}"
baselines="$root/../shared/baselines"
out="$root/build/held_out_rerank"
gen="$root/build/held_out/generated"
mkdir -p "$out/eval"
log() { echo "held_out_rerank: $*" >&2; }
# times.tsv: a line per step when it is computed: name, wall seconds, load average at its start
# (1, 5, 15 min), the commit the binary was built from.
started() { t0=$(date +%s%N) load=$(cut -d' ' -f1-3 /proc/loadavg); }
finished() {
  printf '%s\t%s\t%s\t%s\n' "$1" "$(awk -v ns=$(($(date +%s%N) - t0)) 'BEGIN { printf "%.1f", ns / 1e9 }')" \
    "$load" "$rev" >>"$out/times.tsv"
}
timed() { # NAME COMMAND...: runs it and adds a line to times.tsv
  local name=$1
  shift
  started
  "$@"
  finished "$name"
}
if [ ! -f "$data/tosca5k/labels.csv" ] || [ ! -f "$data/shrec07-watertight/labels.csv" ]; then
  sh "$root/../shared/data/unpack.sh" "$data"
fi
[ -x "$tool" ] || {
  log "$tool not found (build it first)"
  exit 2
}
source "$root/scripts/generated_set.sh"
generated_set "$tool" "$gen"
set_dir() { if [ "$1" = generated ]; then echo "$gen"; else echo "$data/$1"; fi; }

# The distances: one eval of each set with the library's defaults.
for set in tosca5k shrec07-watertight generated; do
  if [ ! -f "$out/$set-heat.csv" ]; then
    log "$set: describing (eval --matrix)"
    timed "$set describe" "$tool" eval "$(set_dir $set)" --json --matrix "$out/$set-heat.tmp" \
      --out "$out/eval/$set-exact" >"$out/$set-exact.json"
    mv "$out/$set-heat.tmp" "$out/$set-heat.csv"
  fi
done
if [ ! -f "$out/base_generated.json" ]; then
  log "generated: ShapeDNA (../shared/baselines/baselines.py)"
  timed "generated ShapeDNA" /usr/bin/python3 "$baselines/baselines.py" "$gen" --out "$out/base_generated.tmp" >&2
  mv "$out/base_generated.tmp" "$out/base_generated.json"
fi

# The grids, in the order that decides ties.
grid() {
  local k t k2 l a
  case $1 in
  none) echo "" ;;
  defaults) printf '%s\n' "--rerank rl-sim" "--rerank k-reciprocal" "--rerank diffusion" ;;
  rl-sim)
    for k in 3 4 5 6 7 8 10 12 15 20 25 30; do
      for t in 1 2 3 4 5; do echo "--rerank rl-sim --rerank-k $k --rerank-iterations $t"; done
    done
    ;;
  k-reciprocal)
    for k in 3 4 5 6 8 10 12 15 20 25 30; do
      for k2 in 1 2 3 4 6; do
        for l in 0 0.1 0.2 0.3 0.5 0.7 0.9; do
          echo "--rerank k-reciprocal --rerank-k $k --rerank-k2 $k2 --rerank-lambda $l"
        done
      done
    done
    ;;
  diffusion)
    for k in 3 4 5 6 8 10 12 15 20 30; do
      for a in 0.5 0.7 0.8 0.9 0.95 0.99; do echo "--rerank diffusion --rerank-k $k --rerank-alpha $a"; done
    done
    ;;
  esac
}
methods="none defaults rl-sim k-reciprocal diffusion"
for set in tosca5k shrec07-watertight generated; do
  for m in $methods; do
    [ -f "$out/$set-$m.tsv" ] && continue
    log "$set: $m sweep ($(grid "$m" | wc -l) settings)"
    started
    : >"$out/$set-$m.tmp"
    while IFS= read -r flags; do
      # shellcheck disable=SC2086 # the flags are words
      json=$("$tool" eval "$(set_dir $set)" --from-matrix "$out/$set-heat.csv" $flags --json --out "$out/eval/scratch")
      printf '%s\t%s\n' "$flags" "$json" >>"$out/$set-$m.tmp"
    done < <(grid "$m")
    mv "$out/$set-$m.tmp" "$out/$set-$m.tsv"
    finished "$set $m sweep"
  done
done

/usr/bin/python3 - "$out" "$baselines" "$root/docs/RERANK.md" "$(nproc)" <<'EOF'
import json, os, statistics, sys, time

out, baselines, doc, cores = sys.argv[1:]
sets = ["tosca5k", "shrec07-watertight", "generated"]
tune_sets = ["tosca5k", "shrec07-watertight"]  # chosen on these; generated is reported only
methods = ["rl-sim", "k-reciprocal", "diffusion"]
keys = ["nn", "ft", "st", "e", "dcg"]


def read_tsv(path):
    rows = []
    for line in open(path):
        flags, text = line.rstrip("\n").split("\t", 1)
        d = json.loads(text)
        rows.append({"flags": flags, "fig": [d[k] for k in keys], "rerank": d["rerank"], "ms": d["rerank"].get("ms", 0.0)})
    return rows


sweep = {(s, m): read_tsv(f"{out}/{s}-{m}.tsv") for s in sets for m in methods + ["none", "defaults"]}
direct = {s: json.load(open(f"{out}/{s}-exact.json")) for s in sets}
base_file = {"tosca5k": f"{baselines}/base_tosca.json", "shrec07-watertight": f"{baselines}/base_shrec07-watertight.json",
             "generated": f"{out}/base_generated.json"}
shapedna = {s: [json.load(open(base_file[s]))["ShapeDNA"][k.upper()] for k in keys] for s in sets}


def total(fig):
    return sum(round(x, 3) for x in fig)  # the sum of the printed figures


def choose(s, m):
    rows = sweep[(s, m)]
    best = max(total(r["fig"]) for r in rows)
    tied = [r for r in rows if abs(total(r["fig"]) - best) < 1e-9]
    return tied[0], len(tied)


def params(r):  # the settings eval used, from its JSON
    r = r["rerank"]
    if r["method"] == "rl-sim":
        return f"k={r['k']}, T={r['iterations']}" + (f", L={r['list_length']}" if r["list_length"] else "")
    if r["method"] == "k-reciprocal":
        return f"k1={r['k1']}, k2={r['k2']}, lambda={r['lambda']:g}"
    return f"k={r['k']}, alpha={r['alpha']:g}"


def below(fig, ref):  # the figures under the reference's, at the printed decimals
    return ", ".join(k.upper() for k, x, y in zip(keys, fig, ref) if round(x, 3) < round(y, 3)) or "none"


def f3(x):
    return f"{x:.3f}"


def fig_cells(fig, ref):
    return " | ".join(f3(x) for x in fig) + f" | {total(fig):.3f} | {total(fig) - total(ref):+.3f} | {round(fig[1], 3) - round(ref[1], 3):+.3f}"


chosen = {(a, m): choose(a, m) for a in sets for m in methods}
exact = {s: sweep[(s, "none")][0]["fig"] for s in sets}
lines = []
w = lines.append
w("# Re-ranking the library against itself, held out")
w("")
w("Written by `bash scripts/held_out_rerank.sh` (do not edit by hand; the script says exactly what is")
w("done). `topomatch eval --rerank METHOD` re-ranks the default kind's (heat's) ranking with the")
w("library's own neighbourhood structure before the figures are computed (tools/eval/rerank.h): `rl-sim`")
w("(ranked-list similarity, Pedronette & Torres 2013), `k-reciprocal` (k-reciprocal encoding, Zhong et")
w("al. 2017) and `diffusion` (manifold ranking on the k-NN graph, Iscen et al. 2017). Each method's")
w("parameters are chosen on one set and reported on the others; rows marked **in-sample** were chosen")
w("on the set they are reported on.")
w("")
w("## Protocol")
w("")
w("- Distances: one `topomatch eval SET --matrix SET-heat.csv` per set, the library's default kind and")
w("  parameters at the binary's commit (heat: HKS quantiles + 0.008 x ShapeDNA L2 of 20 eigenvalues;")
w("  meshes above 5000 vertices through their proxy). Every row of a set ranks")
w("  that matrix: the exact row is `eval SET --from-matrix SET-heat.csv`, a re-ranked row adds the")
w("  flags in its last column. The heat kind's own parameters were chosen on tosca5k + shrec07")
w("  ([HELD_OUT.md](HELD_OUT.md), defaults rows), so on those two sets the exact row and the rows")
w("  re-ranking it are in-sample for heat; only the re-ranking's parameters are held out there. On the")
w("  generated set nothing was chosen.")
w("- Sets: tosca5k (81 meshes, 9 classes of 3 to 20), shrec07-watertight (400, 20 classes of 20), the")
w("  generated creatures (60, 6 classes of 10; scripts/generated_set.sh).")
w("- Chosen on tosca5k, reported on shrec07-watertight and generated; chosen on shrec07-watertight,")
w("  reported on tosca5k and generated. The choice is the largest NN + FT + ST + E + DCG (each at its")
w("  3 printed decimals) over the method's grid; ties go to the first setting in the grid's order")
w("  (the `ties` column counts them). The in-sample rows (also on generated, never chosen on for a")
w("  held-out row) show what the method can reach with its parameters fitted to the set.")
for m in methods:
    g = sweep[("tosca5k", m)]
    w(f"- {m} grid ({len(g)} settings, in this order): " + {
        "rl-sim": "k in 3, 4, 5, 6, 7, 8, 10, 12, 15, 20, 25, 30 x iterations T in 1 .. 5; whole lists (L = n).",
        "k-reciprocal": "k1 in 3, 4, 5, 6, 8, 10, 12, 15, 20, 25, 30 x k2 in 1, 2, 3, 4, 6 x lambda in 0, 0.1, 0.2, 0.3, 0.5, 0.7, 0.9.",
        "diffusion": "k in 3, 4, 5, 6, 8, 10, 12, 15, 20, 30 x alpha in 0.5, 0.7, 0.8, 0.9, 0.95, 0.99.",
    }[m])
w("- ShapeDNA: ../shared/baselines (30 eigenvalues); on the generated set computed by its `baselines.py`.")
w("- `sum - exact` and `FT - exact` compare with the exact row of the same set (printed decimals).")
w("")
for s in sets:
    w(f"## Reported on {s}")
    w("")
    w("| method | parameters | chosen on | ties | NN | FT | ST | E | DCG | sum | sum - exact | FT - exact | flags |")
    w("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    ref = exact[s]
    w(f"| exact (heat, no re-ranking) | | | | {fig_cells(ref, ref)} | |")
    for m in methods:
        for a in tune_sets + (["generated"] if s == "generated" else []):
            row, ties = chosen[(a, m)]
            fig = next(r["fig"] for r in sweep[(s, m)] if r["flags"] == row["flags"])
            on = f"**in-sample** ({a})" if a == s else a
            w(f"| {m} | {params(row)} | {on} | {ties} | {fig_cells(fig, ref)} | `{row['flags']}` |")
        dr = next(r for r in sweep[(s, "defaults")] if r["rerank"]["method"] == m)
        w(f"| {m} | {params(dr)} | option defaults (set before any measurement) | | {fig_cells(dr['fig'], ref)} | `{dr['flags']}` |")
    w(f"| ShapeDNA | 30 eigenvalues | (no tuned parameter) | | {fig_cells(shapedna[s], ref)} | |")
    d = direct[s]
    same = all(f3(d[k]) == f3(x) for k, x in zip(keys, ref))
    w("")
    w("Exact row re-read from the matrix file; the eval that wrote it (describing the models) gave "
      + " / ".join(f3(d[k]) for k in keys) + (" (the same at 3 decimals)." if same else
      " (**not** the same at 3 decimals: the matrix file holds 6 significant digits).")
      + f" Median describe {d['median_ms']['describe']:.0f} ms per mesh.")
    w("")

# The held-out rows: chosen on a tune set, reported on another set.
w("## Summary of the held-out rows")
w("")
w("Every row chosen on one set and reported on another, and the option defaults (chosen on none).")
w("")
w("| method | reported on | chosen on | sum - exact | FT - exact | beats exact (sum) | figures below exact | beats ShapeDNA (sum) |")
w("|---|---|---|---|---|---|---|---|")
wins = {m: {} for m in methods}
strict = {m: True for m in methods}
held = {m: [] for m in methods}  # (sum - exact, FT - exact) of the held-out rows
losses = {m: [] for m in methods}
default_wins = {m: {} for m in methods}
for m in methods:
    for s in sets:
        cases = []
        for a in tune_sets:
            if a != s:
                row, _ = chosen[(a, m)]
                cases.append((a, next(r["fig"] for r in sweep[(s, m)] if r["flags"] == row["flags"])))
        cases.append(("option defaults", next(r["fig"] for r in sweep[(s, "defaults")] if r["rerank"]["method"] == m)))
        for a, fig in cases:
            ds, dft = total(fig) - total(exact[s]), round(fig[1], 3) - round(exact[s][1], 3)
            if a != "option defaults":
                wins[m].setdefault(s, []).append(ds > 1e-9)
                strict[m] = strict[m] and below(fig, exact[s]) == "none"
                held[m].append((ds, dft))
                if below(fig, exact[s]) != "none":
                    losses[m].append((s, below(fig, exact[s]) + f" (chosen on {a})"))
            else:
                default_wins[m][s] = ds > 1e-9
            w(f"| {m} | {s} | {a} | {ds:+.3f} | {dft:+.3f} | {'yes' if ds > 1e-9 else 'no'} | {below(fig, exact[s])} | "
              f"{'yes' if total(fig) > total(shapedna[s]) + 1e-9 else 'no'} |")
w("")
w("## Conclusion")
w("")
for m in methods:
    won = [s for s in sets if all(wins[m][s])]
    gains = held[m]
    w(f"- {m}: its held-out rows beat the exact ranking's sum on {len(won)} of 3 sets"
      + (f" ({', '.join(won)})" if won else "")
      + f"; mean over its {len(gains)} held-out rows: sum {statistics.mean(g[0] for g in gains):+.3f},"
      f" FT {statistics.mean(g[1] for g in gains):+.3f}"
      + (f"; figures below exact: {'; '.join(f'{b} on {s}' for s, b in losses[m])}." if losses[m] else
         "; no held-out figure below exact.")
      + " With its option defaults (chosen on no set) it beats the exact sum on "
      + (", ".join(s for s in sets if default_wins[m][s]) or "no set") + ".")
w("")
winners = [m for m in methods if all(all(v) for v in wins[m].values())]
if winners:
    w("**" + " and ".join(winners) + (" wins" if len(winners) == 1 else " win")
      + " held out on all three sets**: every row chosen on one set and reported on another has a larger"
      " NN + FT + ST + E + DCG than the exact ranking of the same distances"
      + ("" if not [m for m in winners if strict[m]] else
         "; " + " and ".join(m for m in winners if strict[m]) + " without any held-out figure below it")
      + ". The default stays no re-ranking; the index and the C ABI are unchanged (a later step).")
else:
    w("**No re-ranking method wins held out on all three sets**: for every method at least one set has a"
      " held-out row at or below the exact ranking's sum. The default stays no re-ranking.")
w("")
w("## The whole grids")
w("")
w("How many of each grid's settings beat the exact ranking's sum on each set, and the median and worst")
w("`sum - exact` over the grid (in-sample by construction: this is how much the choice matters).")
w("")
w("| set | " + " | ".join(methods) + " |")
w("|---|" + "---|" * len(methods))
for s in sets:
    cells = []
    for m in methods:
        d = [total(r["fig"]) - total(exact[s]) for r in sweep[(s, m)]]
        cells.append(f"{sum(x > 1e-9 for x in d)} of {len(d)}; median {statistics.median(d):+.3f}, worst {min(d):+.3f}")
    w(f"| {s} | " + " | ".join(cells) + " |")
w("")
w("## What these figures do not say")
w("")
w("- eval re-ranks the library against itself: every query is a member of the library, and its")
w("  classmates' own ranked lists take part in its re-ranking. A query from outside the library (`topomatch")
w("  query` against an index) would have its list re-ranked against the library's lists; that setting is")
w("  not measured here.")
w("- On tosca5k and shrec07-watertight the distances are in-sample for the heat kind (its defaults were")
w("  chosen there); the re-ranking's parameters are held out, the base they re-rank is not. On the")
w("  generated creatures neither is.")
w("- The neighbourhood sizes that work are tied to class sizes (tosca5k 3 to 20 a class, shrec07 20,")
w("  generated 10); a library whose classes are much larger or smaller than these may want other k.")
w("- The sets are small (81, 400, 60 models) and the generated set is near its ceiling: many settings")
w("  tie there (the `ties` column), so its in-sample rows say little.")
w("- Small changes to the distances move these rows. The same sweep on 24658f4, before meshes above 5000")
w("  vertices were described through a proxy by default (shrec07-watertight's exact ST .699 instead of")
w("  .698), had diffusion chosen on tosca5k at +0.019 on shrec07-watertight (a win there, so on all three")
w("  sets) and k-reciprocal chosen on tosca5k with shrec07's NN unchanged at .892.")
w("- The re-ranked result is a rank matrix, not a metric: an index cannot prune with it, so re-ranking")
w("  would come after the exact k-NN search, on the library's precomputed lists.")
w("")
w("## Cost")
w("")
w("Median wall time of the re-ranking alone over each method's sweep (`\"rerank\":{\"ms\"}` of eval's JSON):")
w("")
w("| set | " + " | ".join(methods) + " |")
w("|---|" + "---|" * len(methods))
for s in sets:
    w(f"| {s} ({direct[s]['models']}) | " + " | ".join(f"{statistics.median(r['ms'] for r in sweep[(s, m)]):.1f} ms" for m in methods) + " |")
w("")
w("## Commands and conditions")
w("")
w("- Distances: `topomatch eval SET_DIR --json --matrix build/held_out_rerank/SET-heat.csv` (SET_DIR:")
w("  build/data/tosca5k, build/data/shrec07-watertight, build/held_out/generated).")
w("- Each row: `topomatch eval SET_DIR --from-matrix build/held_out_rerank/SET-heat.csv FLAGS --json`, FLAGS")
w("  the row's last column (none for the exact row).")
w("- ShapeDNA: ../shared/baselines/README.md for tosca5k and shrec07-watertight; on generated")
w("  `/usr/bin/python3 ../shared/baselines/baselines.py build/held_out/generated --out build/held_out_rerank/base_generated.json`.")
times = [l.rstrip("\n").split("\t") for l in open(f"{out}/times.tsv")]
revs = sorted(set(t[3] for t in times))
w(f"- Run on a {cores}-core VM shared with other engineers' builds; tables written on {time.strftime('%Y-%m-%d')};"
  f" the binary was built from {' and '.join(revs)}. Each step when it was computed"
  " (build/held_out_rerank/times.tsv: wall time, load average over 1 / 5 / 15 min at its start): "
  + "; ".join(f"{t[0]} {t[1]} s (load {t[2]})" for t in times) + ".")
open(doc, "w").write("\n".join(lines) + "\n")
print("wrote " + doc)
EOF
