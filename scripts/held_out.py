"""The choosing half of scripts/held_out.sh: reads what it saved under build/held_out, sweeps every
tuned parameter of the heat, fused and bdla kinds on each tuning set, reports the choice on the
other sets and writes docs/HELD_OUT.md. The figures are ../shared/baselines/retrieval_metrics.py's
(through retrieval_sets.figures); a choice maximises NN + FT + ST + E + DCG on the set it is made
on; ties go to the first setting of the grid (not to the library default, which was chosen on other sets)."""
import argparse
import csv
import datetime
import json
import os
import re
import struct
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from retrieval_sets import ARTICULATED, NAMES, SHAPEDNA, figures, labelled_sets  # noqa: E402

TOSCA, SHREC, GEN = "tosca5k", "shrec07-watertight", "generated"
ART = SHREC + " articulated"
TUNE = (TOSCA, SHREC, GEN)
# The sets bdla's W grid is swept on: tune_weights' 572 settings, one EMD per pair each, took 21 min on
# shrec07's 400 models on the loaded 2-core machine; ART (an in-sample row only) is left out for time.
BDLA_TUNE = (TOSCA, SHREC, GEN)
REPORT = (TOSCA, SHREC, ART, GEN)
SHORT = {TOSCA: "tosca5k", SHREC: "shrec07", ART: "shrec07 artic.", GEN: "generated"}
# scripts/tune_heat_spectrum.sh's grid (n eigenvalues, weight w); n = 0 is the quantiles alone.
HEAT_GRID = [(0, 0.0)] + [(n, w) for n in (10, 15, 18, 20, 22, 25, 30, 40, 59)
                          for w in (0.004, 0.006, 0.008, 0.010, 0.012, 0.016)]
# strings weight s (signature_distance.h measured 0 .. 1) x heat exponent b (tune_fused_heat.sh's list and 0).
FUSED_GRID = [(s, b) for s in (0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0)
              for b in (0, 0.25, 0.5, 0.75, 1, 1.5, 2, 2.5, 3, 4, 5)]
# The metric composite EMD + c x heat (a weighted sum of two metrics is a metric, so it could be
# indexed exactly; fused's product is not): c from 0 (BDLA alone) up, the heat part as for fused.
SUM_GRID = [0.0, 0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1, 1.5, 2, 3, 5, 8, 13, 20, 50, 100]
# The heat kind's describe parameters, one at a time around the library's (60 eigenpairs, 7 times
# log-spaced in [10^-2.2, 10^0.2], 10 quantiles): `topomatch describe --method heat` options per setting. Swept
# on HEAT_DESCRIBE_TUNE only (a shrec07 describe took 13 min on the loaded VM); the other sets are
# described at a setting only when a choice is reported there.
HEAT_DESCRIBE = {"default": [],
                 "eigenpairs 30": ["--eigenpairs", "30", "--spectrum", "29"],
                 "eigenpairs 100": ["--eigenpairs", "100"],
                 "times from 10^-2.6": ["--heat-min-time", "%.17g" % 10 ** -2.6],
                 "times from 10^-1.8": ["--heat-min-time", "%.17g" % 10 ** -1.8],
                 "times to 10^-0.2": ["--heat-max-time", "%.17g" % 10 ** -0.2],
                 "times to 10^0.6": ["--heat-max-time", "%.17g" % 10 ** 0.6],
                 "4 times": ["--heat-times", "4"],
                 "12 times": ["--heat-times", "12"],
                 "5 quantiles": ["--heat-quantiles", "5"],
                 "20 quantiles": ["--heat-quantiles", "20"]}
HEAT_DESCRIBE_TUNE = (TOSCA, GEN)
HEAT_DEFAULT, FUSED_DEFAULT, BDLA_DEFAULT = ("default", 20, 0.008), (0.4, 0.5), (0.0, 0.4, 0.1, 0.5, 0.0)
# Where the library's defaults were chosen (the comments at HeatDistanceOptions, FusedDistanceOptions
# and GroundDistanceOptions), and the report sets that share models with those sets.
IN = " (**in-sample**)"
DEFAULT_ORIGIN = {"heat": ("tosca5k + shrec07 + shrec07 artic.", {TOSCA: IN, SHREC: IN, ART: IN}),
                  "fused": ("tosca5k + shrec07 + shrec07 artic.", {TOSCA: IN, SHREC: IN, ART: IN}),
                  "bdla": ("tosca5k + shrec07 artic.",
                           {TOSCA: IN, ART: IN, SHREC: " (**partly in-sample**: 220 of the 400 models)"})}


def read_heat(path):
    """Quantiles and eigenvalues of a heat signature file (signature_io.h: kind 7, version 3)."""
    b = open(path, "rb").read()
    (version,), (kind, q, t) = struct.unpack_from("<H", b, 4), struct.unpack_from("<III", b, 8)
    if b[:4] != b"TMSG" or version != 3 or kind != 7:
        raise ValueError(path + ": not a heat signature of format version 3")
    n = struct.unpack_from("<I", b, 24)[0]
    start = 28 + 8 * t
    return np.frombuffer(b, "<f4", t * q, start).astype(float), np.frombuffer(b, "<f8", n, start + 4 * t * q)


class Set:
    def __init__(self, name, rows, keep, out, mesh_dir, topomatch):
        self.base = name.replace(" articulated", "")
        self.name, self.keep, self.labels = name, keep, [r["class"] for r in rows]
        self.out, self.topomatch = out, topomatch
        self.stems = [os.path.splitext(os.path.basename(r["file"]))[0] for r in rows]
        self.meshes = [os.path.join(mesh_dir, r["file"]) for r in rows]
        self.bdla = np.loadtxt(os.path.join(out, self.base + "-bdla.csv"), delimiter=",")
        self.strings = np.loadtxt(os.path.join(out, self.base + "-strings.csv"), delimiter=",")
        self._heat, self._l2, self._scores = {}, {}, {}

    def heat_files(self, d):
        """(quantiles, eigenvalues) of every model at describe setting d (described once, cached)."""
        if d not in self._heat:
            folder = os.path.join(self.out, self.base, "heat" if d == "default" else "heat-" + d.replace(" ", "_"))
            if not os.path.exists(os.path.join(folder, ".done")):
                print(f"held_out: describe --method heat ({d}) on {self.base}", file=sys.stderr, flush=True)
                t0 = time.time()
                subprocess.run([self.topomatch, "describe", *self.meshes, "-o", folder, "--method", "heat",
                                "--spectrum", "59", *HEAT_DESCRIBE[d]], check=True, stdout=subprocess.DEVNULL)
                open(os.path.join(folder, ".done"), "w").close()
                with open(os.path.join(self.out, "times.tsv"), "a") as f:
                    f.write(f"{self.base} heat {d}\t{time.time() - t0:.0f}\n")
            q, lam = map(np.array, zip(*(read_heat(os.path.join(folder, st + ".tms")) for st in self.stems)))
            self._heat[d] = (np.abs(q[:, None, :] - q[None, :, :]).mean(2), lam)
        return self._heat[d]

    def heat(self, d, n, w):  # the heat kind's distance: quantiles' mean |difference| + w x ShapeDNA's L2 of n
        l1, lam = self.heat_files(d)
        if n == 0:
            return l1
        if (d, n) not in self._l2:
            x = lam[:, :n] / np.arange(1, n + 1)
            self._l2[d, n] = np.sqrt(((x[:, None, :] - x[None, :, :]) ** 2).sum(2))
        return l1 + w * self._l2[d, n]

    def score(self, key, matrix, baselines):
        if key not in self._scores:
            self._scores[key] = figures(matrix(), self.labels, self.keep, baselines)
        return self._scores[key]


def heat_grid(a):
    """The heat settings (describe setting, n, w) swept on set a; n stays below the eigenpairs."""
    ds = HEAT_DESCRIBE if a in HEAT_DESCRIBE_TUNE else ["default"]
    return [(d, n, w) for d in ds for n, w in HEAT_GRID if n < (30 if d == "eigenpairs 30" else 60)]


def tune_weights_rows(text):
    """((W1, W2, W3, W4, kind penalty), [[NN, FT, ST, E, DCG] per set]) of tune_weights' output lines."""
    rows = []
    for line in text.splitlines():
        m = re.match(r"W=\(([\d.]+) ([\d.]+) ([\d.]+) ([\d.]+)\) kind ([\d.]+)", line)
        if m:
            per_set = [[float(x) for x in re.findall(r"(?:NN|FT|ST|E|DCG) ([\d.]+)", part)] for part in line.split("|")[1:]]
            rows.append((tuple(float(x) for x in m.groups()), per_set))
    return rows


class Bdla:
    """bench/tune_weights runs, cached in OUT/tune_weights-*.txt (their wall time in OUT/times.tsv)."""

    def __init__(self, binary, data, out, sets):
        self.binary, self.out, self.sets = binary, out, sets
        self.arg = {TOSCA: os.path.join(data, TOSCA), SHREC: os.path.join(data, SHREC),
                    ART: os.path.join(data, SHREC) + ":" + ",".join(sorted(ARTICULATED)), GEN: os.path.join(out, GEN)}

    def run(self, tag, options, names):
        path = os.path.join(self.out, f"tune_weights-{tag}.txt")
        if not os.path.exists(path):
            print(f"held_out: tune_weights {' '.join(options)} on {', '.join(names)}", file=sys.stderr, flush=True)
            t0 = time.time()
            text = subprocess.run([self.binary, *options, *(self.arg[n] for n in names)], check=True,
                                  capture_output=True, text=True).stdout
            open(path + ".tmp", "w").write(text)
            os.replace(path + ".tmp", path)
            with open(os.path.join(self.out, "times.tsv"), "a") as f:
                f.write(f"tune_weights {tag}\t{time.time() - t0:.0f}\n")
        return tune_weights_rows(open(path).read())

    def grid(self, name):  # its best 15 on the one set, by NN + FT + ST + DCG
        return [(w, r[0]) for w, r in self.run("grid-" + name.replace(" ", "-"), [], [name])]

    def at(self, w, name):
        tag = "W-" + "_".join(f"{x:g}" for x in w)
        rows = self.run(tag, ["--weights", ",".join(f"{x:g}" for x in w[:4]), "--kind-penalty", f"{w[4]:g}"], REPORT)
        return rows[0][1][REPORT.index(name)]


def choose(grid, score):
    """The setting of grid with the highest five-figure sum (ties: the first), and the number of settings tied."""
    sums = [sum(score(g)) for g in grid]
    ties = [g for g, s in zip(grid, sums) if s > max(sums) - 1e-9]
    return ties[0], len(ties)


def heat_params(p):  # p = (describe setting, n, w)
    spectrum = "quantiles only" if p[1] == 0 else f"n={p[1]}, w={p[2]:g}"
    return spectrum if p[0] == "default" else f"{p[0]}, {spectrum}"


def describe_params(kind, p):
    if kind == "heat":
        return heat_params(p)
    if kind == "sum":
        return f"c={p[3]:g}; heat " + heat_params(p[:3])
    if kind == "fused":
        return f"s={p[3]:g}, b={p[4]:g}; heat " + heat_params(p[:3])
    return "W=(" + " ".join(f"{x:g}" for x in p[:4]) + f"), kind {p[4]:g}"


def main():
    ap = argparse.ArgumentParser()
    for a in ("--data", "--out", "--baselines", "--tune-weights", "--topomatch", "--doc"):
        ap.add_argument(a, required=True)
    ap.add_argument("--started", type=float, default=time.time())
    args = ap.parse_args()
    out, bl = args.out, args.baselines
    all_sets = labelled_sets(args.data) + [(GEN, list(csv.DictReader(open(os.path.join(out, GEN, "labels.csv")))), None)]
    mesh_dir = {TOSCA: os.path.join(args.data, TOSCA), SHREC: os.path.join(args.data, SHREC),
                ART: os.path.join(args.data, SHREC), GEN: os.path.join(out, GEN)}
    sets = {name: Set(name, rows, keep, out, mesh_dir[name], args.topomatch) for name, rows, keep in all_sets}
    shapedna = dict(SHAPEDNA)
    shapedna[GEN] = [json.load(open(os.path.join(out, "base_generated.json")))["ShapeDNA"][k] for k in NAMES]
    bdla = Bdla(args.tune_weights, args.data, out, sets)

    def heat_score(name, p):
        s = sets[name]
        return s.score(("heat",) + p, lambda: s.heat(*p), bl)

    def fused_score(name, p):  # p = (d, n, w, s, b)
        s = sets[name]
        return s.score(("fused",) + p, lambda: (s.bdla + p[3] * s.strings) * s.heat(*p[:3]) ** p[4], bl)

    def sum_score(name, p):  # p = (d, n, w, c)
        s = sets[name]
        return s.score(("sum",) + p, lambda: s.bdla + p[3] * s.heat(*p[:3]), bl)

    def bdla_score(name, p):
        if p == BDLA_DEFAULT:  # the CLI's own eval matrix
            s = sets[name]
            return s.score(("bdla",), lambda: s.bdla, bl)
        return bdla.at(p, name)

    score = {"heat": heat_score, "fused": fused_score, "sum": sum_score, "bdla": bdla_score}
    default = {"heat": HEAT_DEFAULT, "fused": HEAT_DEFAULT + FUSED_DEFAULT, "bdla": BDLA_DEFAULT}
    chosen = {}  # (kind, set chosen on) -> (parameters, ties)
    for a in REPORT:
        chosen["heat", a] = choose(heat_grid(a), lambda p: heat_score(a, p))
        h = chosen["heat", a][0]
        chosen["fused", a] = choose([h + g for g in FUSED_GRID], lambda p: fused_score(a, p))
        chosen["sum", a] = choose([h + (c,) for c in SUM_GRID], lambda p: sum_score(a, p))
        if a in BDLA_TUNE:
            grid = bdla.grid(a)
            chosen["bdla", a] = choose([w for w, _ in grid], lambda p: dict(grid)[p])

    lines = ["# Held-out figures: parameters chosen on one set, reported on another", "",
             "Written by `bash scripts/held_out.sh` (do not edit by hand; the script and `scripts/held_out.py`",
             "say exactly what is done). Every figure in [RESULTS.md](RESULTS.md) is in-sample: the library's",
             "parameters were chosen on the sets reported there. Here every tuned parameter of the heat, fused",
             "and bdla kinds is chosen on one set, by the largest NN + FT + ST + E + DCG on it, and reported on",
             "another; rows marked **in-sample** were chosen on the set they are reported on.", "",
             "## Protocol", "",
             "- Sets: tosca5k (81 meshes, 9 classes), shrec07-watertight (400, 20 classes), its 11 articulated",
             "  classes (220; reported only, never chosen on apart from its in-sample rows), and `generated`:",
             "  60 creatures written by `topomatch generate` (biped, quadruped, hand, octopus, snake, table x 10",
             "  poses; seed 7000 + 100 x class + pose, limb length 0.8 .. 1.2 by pose, noise 0.1, resolution 40).",
             "- Chosen on A, reported on B for every A != B among tosca5k, shrec07, generated; on the articulated",
             "  classes for A = tosca5k and A = generated (shrec07 contains them).",
             "- heat: n eigenvalues x weight w of scripts/tune_heat_spectrum.sh's grid (n in 0, 10 .. 59; w 0.004",
             "  .. 0.016), rescored from one `describe --method heat --spectrum 59` of each set, and on "
             + " and ".join(SHORT[a] for a in HEAT_DESCRIBE_TUNE) + " jointly",
             "  with the describe parameters, one at a time around the library's (60 eigenpairs, 7 times from",
             "  10^-2.2 to 10^0.2, 10 quantiles): " + "; ".join(d for d in HEAT_DESCRIBE if d != "default")
             + " (`describe --eigenpairs`, `--heat-min-time`, ...). On the other sets the describe parameters",
             "  stay at the library's.",
             "- fused: (BDLA EMD + s x strings) x heat^b, s = 0 .. 1 by 0.1, b in 0, 0.25 .. 5 (tune_fused_heat.sh's",
             "  list), from the `eval --method bdla` and `--method strings` matrices of each set; the heat part",
             "  uses the (n, w) the heat kind chose on the same set, so nothing of B enters a held-out row.",
             "- sum: BDLA EMD + c x heat, c in " + ", ".join(f"{c:g}" for c in SUM_GRID) + ", the heat part as for",
             "  fused. A weighted sum of two metrics is a metric, so this composite could be indexed exactly (the",
             "  product form of fused cannot); it is not a library kind: it is measured here to decide whether to",
             "  build it, so it has no defaults row.",
             "- bdla: the ground-distance weights W1..W4 (steps of 0.1) and the point/ring penalty (0, 0.25), by",
             "  `bench/tune_weights` on one set at a time. tune_weights prints its best 15 settings by NN + FT + ST",
             "  + DCG; the choice is the best of those 15 by the five-figure sum, at its 3 printed decimals. The",
             "  describe parameters (regions, 4 seeds) stay at the library's values (not held out). Swept on: "
             + ", ".join(SHORT[a] for a in BDLA_TUNE) + ".",
             "- Ties go to the first setting in the grid's order (n, then w; s, then b; tune_weights' order for bdla),",
             "  never to the library default (chosen on other sets); the table says how many settings tied. A set",
             "  on which most settings tie (the generated creatures are near the ceiling) says little about them.",
             "- `defaults` rows: the library's defaults, chosen where the column says; they are in-sample on every",
             "  set that shares models with those sets (for bdla: shrec07 holds the 11 articulated classes).",
             "- ShapeDNA: ../shared/baselines/README.md; on the generated set computed by its `baselines.py`",
             "  (30 eigenvalues, the same code). FT - ShapeDNA is this row's FT minus ShapeDNA's.", ""]

    held = {k: [] for k in score}  # kind -> [(A, B, figures)]
    for b in REPORT:
        lines += [f"## Reported on {b}", "",
                  "| kind | parameters | chosen on | NN | FT | ST | E | DCG | sum | FT - ShapeDNA |",
                  "|---|---|---|---|---|---|---|---|---|---|"]
        for kind in ("heat", "fused", "sum", "bdla"):
            rows = []
            for a in TUNE:
                if a == b or (b == ART and a == SHREC) or (kind, a) not in chosen:
                    continue
                p, ties = chosen[kind, a]
                rows.append((p, SHORT[a] + (f" ({ties} tie)" if ties > 1 else ""), score[kind](b, p)))
                held[kind].append((a, b, rows[-1][2]))
            if (kind, b) in chosen:
                p, ties = chosen[kind, b]
                rows.append((p, f"**in-sample** ({SHORT[b]}" + (f", {ties} tie)" if ties > 1 else ")"), score[kind](b, p)))
            else:
                lines.append(f"| {kind} | | **in-sample** ({SHORT[b]}): not swept (time) | | | | | | | |")
            if kind in DEFAULT_ORIGIN:
                origin, overlap = DEFAULT_ORIGIN[kind]
                rows.append((default[kind], "defaults: " + origin + overlap.get(b, ""),
                             score[kind](b, default[kind])))
            for p, where, r in rows:
                lines.append(f"| {kind} | {describe_params(kind, p)} | {where} | " + " | ".join(f"{x:.3f}" for x in r) +
                             f" | {sum(r):.3f} | {r[1] - shapedna[b][1]:+.3f} |")
        r = shapedna[b]
        lines += ["| ShapeDNA | 30 eigenvalues | (no tuned parameter) | " + " | ".join(f"{x:.3f}" for x in r) +
                  f" | {sum(r):.3f} | |", ""]

    common = [(a, b) for a, b, _ in held["bdla"]]  # the pairs every kind has (A in BDLA_TUNE)
    partial = len(common) < len(held["heat"])
    lines += ["## Summary of the held-out rows", "",
              f"Means over the held-out rows above (chosen on A, reported on B != A): the {len(common)} (A, B) pairs "
              + (f"with A in {', '.join(SHORT[a] for a in BDLA_TUNE)}, which every kind has, and for heat, fused and "
                 f"sum also all {len(held['heat'])} pairs" if partial else "of every kind")
              + ". FT > ShapeDNA and 'none below' compare at three decimals.", "",
              "| kind | pairs | mean sum | mean FT - ShapeDNA | rows with FT > ShapeDNA | rows with no figure below ShapeDNA |",
              "|---|---|---|---|---|---|"]
    mean_sum = {}
    for kind, rows in held.items():
        picks = [("common" if partial else "all", [x for x in rows if (x[0], x[1]) in common])]
        if partial and kind != "bdla":
            picks.append(("all", rows))
        for label, pick in picks:
            m = np.mean([sum(r) for _, _, r in pick])
            if label == picks[0][0]:
                mean_sum[kind] = m
            dft = np.mean([r[1] - shapedna[b][1] for _, b, r in pick])
            above = sum(round(r[1], 3) > round(shapedna[b][1], 3) for _, b, r in pick)
            none_below = sum(all(round(x, 3) >= round(y, 3) for x, y in zip(r, shapedna[b])) for _, b, r in pick)
            lines.append(f"| {kind} | {label} ({len(pick)}) | {m:.3f} | {dft:+.3f} | {above} of {len(pick)} | "
                         f"{none_below} of {len(pick)} |")
    best = max(mean_sum, key=mean_sum.get)
    lines += ["", "Best held-out sum per report set (over every kind's held-out rows there):", ""]
    for b in REPORT:
        cands = [(sum(r), kind, a) for kind, rows in held.items() for a, bb, r in rows if bb == b]
        s, kind, a = max(cands)
        lines.append(f"- {b}: {kind} chosen on {SHORT[a]} ({s:.3f}; ShapeDNA {sum(shapedna[b]):.3f})")
    lines += ["", "Mean held-out sum per report set (each kind's held-out rows there):", "", "| reported on | heat | fused | sum | bdla | ShapeDNA |", "|---|---|---|---|---|---|"]
    wins = []
    for b in REPORT:
        m = {k: np.mean([sum(r) for _, bb, r in held[k] if bb == b]) for k in ("heat", "fused", "sum", "bdla")}
        wins.append((b, max(m, key=m.get)))
        lines.append(f"| {b} | " + " | ".join(f"{x:.3f}" for x in m.values()) + f" | {sum(shapedna[b]):.3f} |")
    rows = held[best]
    worst = min(rows, key=lambda x: x[2][1] - shapedna[x[1]][1])
    lines += ["", "## Conclusion", "",
              f"Held out, **{best}** has the highest mean sum over the (A, B) pairs all kinds have: {mean_sum[best]:.3f} "
              "against " + ", ".join(f"{k} {v:.3f}" for k, v in mean_sum.items() if k != best) +
              f". It has the highest mean held-out sum on {sum(w == best for _, w in wins)} of the {len(REPORT)} report "
              "sets (" + ", ".join(f"{SHORT[b]}: {w}" for b, w in wins) + "). Its held-out FT is "
              f"{np.mean([r[1] - shapedna[b][1] for _, b, r in rows]):+.3f} from ShapeDNA's on average over its "
              f"{len(rows)} held-out rows, from {min(r[1] - shapedna[b][1] for _, b, r in rows):+.3f} to "
              f"{max(r[1] - shapedna[b][1] for _, b, r in rows):+.3f} (lowest: chosen on {SHORT[worst[0]]}, "
              f"reported on {SHORT[worst[1]]}).", ""]
    # What choosing the heat kind's describe parameters buys: the same held-out rows with only (n, w)
    # chosen and the describe parameters at the library's.
    fixed_rows = []
    for a, b, _ in held["heat"]:
        p, _ = choose([g for g in heat_grid(a) if g[0] == "default"], lambda q: heat_score(a, q))
        fixed_rows.append(heat_score(b, p))
    picked = ", ".join(f"{SHORT[a]}: {chosen['heat', a][0][0]}" for a in HEAT_DESCRIBE_TUNE)
    lines += [f"The heat kind's describe parameters, chosen with (n, w) ({picked}), give a held-out mean sum of "
              f"{np.mean([sum(r) for _, _, r in held['heat']]):.3f} over its {len(held['heat'])} held-out rows; with the "
              f"describe parameters left at the library's and only (n, w) chosen the same rows give "
              f"{np.mean([sum(r) for r in fixed_rows]):.3f}.", ""]

    # The defaults rows against RESULTS.md (compare_methods.sh's eval of the same kinds and sets).
    results = open(os.path.join(os.path.dirname(args.doc), "RESULTS.md")).read().split("\n## ")[1:]
    row_name = {"heat": "| topomatch heat", "fused": "| topomatch fused", "bdla": "| topomatch BDLA"}
    differ = []
    for b, section in zip((TOSCA, SHREC, ART), results):
        for kind, start in row_name.items():
            line = next(l for l in section.splitlines() if l.startswith(start))
            if [x.strip() for x in line.split("|")[2:7]] != [f"{x:.3f}" for x in score[kind](b, default[kind])]:
                differ.append(f"{kind} on {b}")
    lines += ["The defaults rows on tosca5k, shrec07 and its articulated classes "
              + ("reproduce RESULTS.md's rows for heat, fused and bdla at three decimals." if not differ else
                 "differ from RESULTS.md's rows for " + ", ".join(differ) + "."), ""]

    times = [l.split("\t") for l in open(os.path.join(out, "times.tsv"))] if os.path.exists(os.path.join(out, "times.tsv")) else []
    total = sum(float(t[1]) for t in times)
    commit = subprocess.run(["git", "-C", os.path.dirname(args.doc), "rev-parse", "--short", "HEAD"],
                            capture_output=True, text=True).stdout.strip()
    lines += ["## Conditions", "",
              f"Run on {datetime.date.today().isoformat()} on a {os.cpu_count()}-core VM shared with other engineers' "
              f"builds (load average {os.getloadavg()[0]:.1f} when the tables were written); the repository's HEAD was "
              f"{commit}. Wall time of each step when it was computed (build/held_out/times.tsv; some ran "
              f"concurrently, so their sum, {total / 60:.1f} min, is more than the elapsed time): "
              + ", ".join(f"{t[0]} {float(t[1]):.0f} s" for t in times) +
              f". This run of the script: {(time.time() - args.started) / 60:.1f} min (the rest cached).", ""]
    open(args.doc, "w").write("\n".join(lines))
    print("held_out: wrote " + args.doc, file=sys.stderr)


if __name__ == "__main__":
    main()
