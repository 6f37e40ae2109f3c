#!/usr/bin/python3
"""Oracle for tests/test_retrieval_metrics.cpp: runs the reference evaluate() of
../shared/baselines/retrieval_metrics.py (relative to the repo root; $TOPOMATCH_BASELINES_DIR overrides)
on a distance matrix file and prints every figure with repr() so the C++ side can compare exactly.

Usage: retrieval_metrics_oracle.py MATRIX_FILE [--classes a,b]
MATRIX_FILE: line 1 = n; then n lines, one label each; then n lines of n distances.
Exit status 77 when numpy or the reference module is missing (the test then skips).

Output lines:  NN|FT|ST|E|DCG <value>;  LEVEL <j> <linspace value>;
               PR <j> <recall> <precision>   (evaluate() as is: rounded to 2 / 4 decimals)
               RAWPR <j> <recall> <precision> (the same function with rounding disabled, see below)
"""
import os
import sys

try:
    import numpy as np
except ImportError:
    print("numpy is not installed", file=sys.stderr)
    sys.exit(77)

here = os.path.dirname(os.path.abspath(__file__))
baselines = os.environ.get("TOPOMATCH_BASELINES_DIR") or os.path.join(here, "..", "..", "..", "shared", "baselines")
if not os.path.isfile(os.path.join(baselines, "retrieval_metrics.py")):
    print("reference module not found in " + baselines, file=sys.stderr)
    sys.exit(77)
sys.path.insert(0, baselines)
import retrieval_metrics  # noqa: E402


class _Unrounded(np.ndarray):
    """An ndarray whose .round() is the identity: evaluate() rounds its PR output for the JSON
    (recall to 2, precision to 4 decimals); to compare to 1e-12 we run the very same code with this
    subclass flowing from linspace through zeros_like and the division into the final .round()."""

    def round(self, decimals=0, out=None):
        return np.asarray(self)


class _NumpyWithUnroundedLinspace:
    def __getattr__(self, name):
        return getattr(np, name)

    @staticmethod
    def linspace(*args, **kwargs):
        return np.linspace(*args, **kwargs).view(_Unrounded)


def main():
    args = sys.argv[1:]
    if not args:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    classes = None
    if "--classes" in args:
        i = args.index("--classes")
        classes = set(args[i + 1].split(","))
        del args[i:i + 2]
    with open(args[0]) as f:
        lines = f.read().split("\n")
    n = int(lines[0])
    labels = lines[1:1 + n]
    dist = np.array([[float(t) for t in lines[1 + n + r].split()] for r in range(n)], dtype=float)
    assert dist.shape == (n, n)
    if classes is not None:  # as baselines.py --classes: drop the other models before ranking
        keep = [i for i in range(n) if labels[i] in classes]
        dist = dist[np.ix_(keep, keep)]
        labels = [labels[i] for i in keep]

    res = retrieval_metrics.evaluate(dist, labels)
    retrieval_metrics.np = _NumpyWithUnroundedLinspace()
    try:
        raw = retrieval_metrics.evaluate(dist, labels)
    finally:
        retrieval_metrics.np = np

    for key in ("NN", "FT", "ST", "E", "DCG"):
        print(key, repr(float(res[key])))
        assert raw[key] == res[key]
    for j, level in enumerate(np.linspace(0.05, 1.0, 20).tolist()):
        print("LEVEL", j, repr(level))
    for j, (r, p) in enumerate(res["PR"]):
        print("PR", j, repr(float(r)), repr(float(p)))
    for j, (r, p) in enumerate(raw["PR"]):
        print("RAWPR", j, repr(float(r)), repr(float(p)))


if __name__ == "__main__":
    main()
