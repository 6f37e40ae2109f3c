#!/usr/bin/env python3
"""Describe a folder of meshes on a Dask distributed cluster and build one topomatch index.

    dask_describe.py FOLDER -o assets.tmi [--workers N]          # a local cluster of N processes
    dask_describe.py FOLDER -o assets.tmi --scheduler tcp://host:8786   # an existing cluster

Describing is the expensive step (about 0.1 s per 10k-vertex mesh); it is embarrassingly parallel,
so each mesh is one task: the worker loads and describes it and returns the signature's
serialised bytes (about 3 KB), and the client gathers them in file order, builds the index and
saves it. The index is byte-identical to the one a single process builds (--single).

On a real multi-host cluster (`dask scheduler` on one host, `dask worker tcp://host:8786` on each
of the others) every worker needs the topomatch Python package on its PYTHONPATH and
TOPOMATCH_LIBRARY pointing at libtopomatch.so, and FOLDER must be visible at the same path on
every worker (a network file system); nothing else changes.
"""

import argparse
import os
import sys
import time

try:
    import topomatch
except ImportError:  # run from the source tree: the package is beside this folder
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    import topomatch
from topomatch.batch import describe_file, index_bytes, mesh_files


def build_single(folder, describe_options=None):
    """The reference: every mesh described in this process. Returns (index bytes, stats)."""
    paths = mesh_files(folder)
    start = time.perf_counter()
    results = [describe_file(p, describe_options) for p in paths]
    elapsed = time.perf_counter() - start
    data = index_bytes(paths, [r[0] for r in results], folder)
    return data, {"meshes": len(paths), "seconds": elapsed, "workers": {os.getpid()}}


def build_distributed(folder, client, describe_options=None):
    """Every mesh described as a task on the cluster behind `client`. Returns (index bytes, stats)."""
    paths = mesh_files(folder)
    start = time.perf_counter()
    futures = client.map(describe_file, paths, describe_options=describe_options, pure=False)
    results = client.gather(futures)  # in the order of `paths`
    elapsed = time.perf_counter() - start
    data = index_bytes(paths, [r[0] for r in results], folder)
    return data, {"meshes": len(paths), "seconds": elapsed, "workers": {r[2] for r in results}}


def local_client(workers):
    """A cluster of `workers` single-threaded worker processes on this machine."""
    from distributed import Client, LocalCluster

    # The worker processes import the same topomatch package as this one (and find the library
    # the same way: TOPOMATCH_LIBRARY is inherited).
    package_root = os.path.dirname(os.path.dirname(os.path.abspath(topomatch.__file__)))
    paths = [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
    if package_root not in paths:
        os.environ["PYTHONPATH"] = os.pathsep.join([package_root] + paths)
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=40)
    return Client(cluster)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("folder")
    ap.add_argument("-o", "--output", help="index file to write")
    group = ap.add_mutually_exclusive_group()
    group.add_argument("--workers", type=int, default=2, help="local worker processes (default 2)")
    group.add_argument("--scheduler", help="address of a running Dask scheduler")
    group.add_argument("--single", action="store_true", help="no cluster: describe in this process")
    args = ap.parse_args(argv)
    if not os.path.isdir(args.folder):
        ap.error("%s is not a folder" % args.folder)
    if args.single:
        data, stats = build_single(args.folder)
    else:
        from distributed import Client

        client = Client(args.scheduler) if args.scheduler else local_client(args.workers)
        try:
            data, stats = build_distributed(args.folder, client)
        finally:
            client.close()
            if client.cluster is not None and not args.scheduler:
                client.cluster.close()
    if args.output:
        with open(args.output, "wb") as f:
            f.write(data)
    rate = stats["meshes"] / stats["seconds"] if stats["seconds"] > 0 else float("inf")
    print("described %d meshes in %.2f s (%.1f meshes/s) on %d worker process(es); index %d bytes%s" %
          (stats["meshes"], stats["seconds"], rate, len(stats["workers"]), len(data),
           " -> " + args.output if args.output else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
