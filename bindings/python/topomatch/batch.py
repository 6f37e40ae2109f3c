"""Describing many meshes as independent tasks (for a process pool or a Dask cluster).

The task function lives here, in the package every worker imports anyway, so a scheduler can
send it by reference; see examples/dask_describe.py.
"""

import os
import time

from ._core import Context

MESH_EXTENSIONS = (".obj", ".off", ".ply", ".stl")

_context = None  # one per worker process


def mesh_files(folder):
    """The folder's mesh files, recursively, in a fixed (sorted) order: their ids are their ranks."""
    out = []
    for root, _, names in os.walk(folder):
        out.extend(os.path.join(root, n) for n in names if n.lower().endswith(MESH_EXTENSIONS))
    return sorted(out)


def describe_file(path, describe_options=None):
    """One task: (serialised signature bytes, seconds spent, worker pid)."""
    global _context
    if _context is None:
        _context = Context()
    start = time.perf_counter()
    with _context.load_mesh(path) as mesh, mesh.describe(**(describe_options or {})) as signature:
        data = signature.serialize()
    return data, time.perf_counter() - start, os.getpid()


def index_bytes(paths, blobs, root):
    """The serialised index over gathered signature bytes: id = rank in paths, label = path
    relative to root."""
    with Context() as ctx:
        signatures = [ctx.signature_from_bytes(b) for b in blobs]
        try:
            with ctx.index() as index:
                index.add_batch(range(len(paths)), signatures)
                for i, p in enumerate(paths):
                    index.set_label(i, os.path.relpath(p, root))
                return index.serialize()
        finally:
            for s in signatures:
                s.close()
