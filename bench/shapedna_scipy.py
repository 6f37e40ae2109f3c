#!/usr/bin/env python3
"""ShapeDNA as a user would write it with numpy and scipy: the reference bench_describe measures
describe against (issue 22). Reads an OFF or ASCII PLY triangle mesh, builds the cotangent
stiffness matrix and the lumped (barycentric) mass matrix, and solves L phi = lambda M phi for the
smallest K eigenpairs with eigsh in shift-invert mode (sigma slightly below 0, which='LM').

    /usr/bin/python3 bench/shapedna_scipy.py mesh.off [--k 30] [--sigma -1e-8]

Prints one JSON object on stdout: the vertex and face counts, the times in seconds of the file
parse ("parse_s"), of the matrix assembly ("assemble_s"), of eigsh ("solve_s") and of both
("total_s": the whole computation after the parse; Python's start-up and imports are "import_s"),
and the eigenvalues.
"""
import time

_t0 = time.perf_counter()
import argparse  # noqa: E402
import json  # noqa: E402
import sys  # noqa: E402

import numpy as np  # noqa: E402
import scipy.sparse as sp  # noqa: E402
import scipy.sparse.linalg as sla  # noqa: E402

_t_import = time.perf_counter() - _t0


def read_off(path):
    with open(path) as f:
        tokens = [t for line in f for t in line.split("#", 1)[0].split()]
    if not tokens or not tokens[0].endswith("OFF"):
        raise ValueError("not an OFF file")
    i = 1  # plain OFF: x y z per vertex line (a COFF or NOFF file, with more numbers per line, is not read)
    nv, nf = int(tokens[i]), int(tokens[i + 1])
    i += 3
    v = np.array(tokens[i:i + 3 * nv], dtype=np.float64).reshape(nv, 3)
    i += 3 * nv
    faces = []
    for _ in range(nf):
        n = int(tokens[i])
        idx = [int(t) for t in tokens[i + 1:i + 1 + n]]
        i += 1 + n
        faces.extend([idx[0], idx[j], idx[j + 1]] for j in range(1, n - 1))  # fan
    return v, np.array(faces, dtype=np.int64).reshape(-1, 3)


def read_ply(path):
    with open(path) as f:
        lines = f.read().split("\n")
    if lines[0].strip() != "ply" or not any(line.startswith("format ascii") for line in lines[:3]):
        raise ValueError("only ASCII PLY is read")
    nv = nf = 0
    h = 0
    while lines[h].strip() != "end_header":
        w = lines[h].split()
        if w[:2] == ["element", "vertex"]:
            nv = int(w[2])
        if w[:2] == ["element", "face"]:
            nf = int(w[2])
        h += 1
    body = lines[h + 1:]
    v = np.array([[float(x) for x in body[k].split()[:3]] for k in range(nv)])
    faces = []
    for k in range(nv, nv + nf):
        w = [int(x) for x in body[k].split()]
        idx = w[1:1 + w[0]]
        faces.extend([idx[0], idx[j], idx[j + 1]] for j in range(1, len(idx) - 1))
    return v, np.array(faces, dtype=np.int64).reshape(-1, 3)


def laplacian(v, f):
    """Cotangent stiffness L (positive semi-definite) and lumped mass M (a third of each face's area)."""
    n = len(v)
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    area2 = np.linalg.norm(np.cross(b - a, c - a), axis=1)  # twice the face areas
    rows, cols, vals = [], [], []
    # The cotangent at each corner weighs the opposite edge: cot = (u . w) / |u x w|.
    for i, j, k in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
        u, w = v[f[:, j]] - v[f[:, i]], v[f[:, k]] - v[f[:, i]]
        cot = np.einsum("ij,ij->i", u, w) / np.maximum(area2, 1e-300)
        rows += [f[:, j], f[:, k]]
        cols += [f[:, k], f[:, j]]
        vals += [-0.5 * cot, -0.5 * cot]
    r, c_, x = np.concatenate(rows), np.concatenate(cols), np.concatenate(vals)
    off = sp.coo_matrix((x, (r, c_)), shape=(n, n)).tocsr()
    stiffness = off - sp.diags(np.asarray(off.sum(axis=1)).ravel())
    mass = np.bincount(f.ravel(), weights=np.repeat(area2 / 6.0, 3), minlength=n)
    return stiffness.tocsc(), sp.diags(mass).tocsc()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("mesh")
    ap.add_argument("--k", type=int, default=30, help="eigenpairs (default 30)")
    ap.add_argument("--sigma", type=float, default=-1e-8, help="shift (default -1e-8)")
    args = ap.parse_args()

    t = time.perf_counter()
    v, f = read_ply(args.mesh) if args.mesh.lower().endswith(".ply") else read_off(args.mesh)
    parse_s = time.perf_counter() - t

    t = time.perf_counter()
    stiffness, mass = laplacian(v, f)
    assemble_s = time.perf_counter() - t
    t = time.perf_counter()
    evals = sla.eigsh(stiffness, k=args.k, M=mass, sigma=args.sigma, which="LM", return_eigenvectors=True)[0]
    solve_s = time.perf_counter() - t

    json.dump({"vertices": len(v), "faces": len(f), "k": args.k, "sigma": args.sigma,
               "import_s": _t_import, "parse_s": parse_s, "assemble_s": assemble_s, "solve_s": solve_s,
               "total_s": assemble_s + solve_s, "numpy": np.__version__,
               "scipy": __import__("scipy").__version__,
               "eigenvalues": [float(x) for x in np.sort(evals)]}, sys.stdout)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
