"""What the tuning scripts (tune_fused_heat.sh, tune_heat_spectrum.sh) share: the three sets the
figures are reported on, the PSB figures of a distance matrix by ../shared/baselines/
retrieval_metrics.py, and ShapeDNA's figures (../shared/baselines/README.md) to compare with."""
import csv
import os
import sys

import numpy as np

# SHREC 2007's 11 articulated classes (the and the baselines' subset).
ARTICULATED = {"human", "glasses", "ant", "octopus", "teddy", "hand", "plier", "fish", "bird", "armadillo",
               "fourleg"}
NAMES = ("NN", "FT", "ST", "E", "DCG")
SHAPEDNA = {"tosca5k": [1.000, .892, .982, .470, .980], "shrec07-watertight": [.858, .490, .647, .454, .800],
            "shrec07-watertight articulated": [.950, .660, .809, .579, .898]}


def labelled_sets(data):
    """(name, rows of labels.csv, keep) for tosca5k, shrec07-watertight and its articulated
    classes; keep is None or the row indices of the subset."""
    out = []
    for name in ("tosca5k", "shrec07-watertight"):
        rows = list(csv.DictReader(open(os.path.join(data, name, "labels.csv"))))
        out.append((name, rows, None))
        if name == "shrec07-watertight":
            out.append((name + " articulated", rows, [i for i, r in enumerate(rows) if r["class"] in ARTICULATED]))
    return out


def figures(d, labels, keep, baselines):
    """NN, FT, ST, E, DCG of distance matrix d over labels (restricted to keep when given)."""
    sys.path.insert(0, baselines)
    from retrieval_metrics import evaluate
    if keep is not None:
        d, labels = d[np.ix_(keep, keep)], [labels[i] for i in keep]
    r = evaluate(d, labels)
    return [r[k] for k in NAMES]


def below_shapedna(name, row):
    """The figures of row below ShapeDNA's on set name, compared at three decimals as reported."""
    return [f"{name}.{k}" for k, x, b in zip(NAMES, row, SHAPEDNA[name]) if round(x, 3) < round(b, 3)]
