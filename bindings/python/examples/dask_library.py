#!/usr/bin/env python3
"""A topomatch library sharded over a Dask distributed cluster, queried with a mesh.

    dask_library.py FOLDER [--query MESH] [-k 5] [--shards N] [--save lib.json]  # a local cluster
    dask_library.py --load lib.json --query MESH --scheduler tcp://host:8786     # an existing cluster
    dask_library.py                                                               # generated creatures

Each shard is a topomatch Index held by one worker (topomatch.sharded.ShardedLibrary). With a
FOLDER, every mesh file is an entry (id = its rank in sorted order, label = its path under
FOLDER), described on the worker whose shard its id routes to; without one, generated creatures
(--seeds poses of each of the six kinds) are described as tasks on the cluster and their
signatures' bytes added. The query (--query MESH, else the first mesh or a new biped pose) is
described here and sent to every shard; the shards' exact top-k lists are merged.

On a real multi-host cluster (`dask scheduler` on one host, `dask worker tcp://host:8786` on each
of the others) every worker needs the topomatch Python package on its PYTHONPATH and
TOPOMATCH_LIBRARY pointing at libtopomatch.so; FOLDER and the --save/--load files must be visible
at the same path on every worker (a network file system).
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
from topomatch.batch import mesh_files
from topomatch.sharded import ShardedLibrary, shard_of


def describe_creature(kind, seed):
    """One task: a generated creature's signature bytes (heat, the default kind)."""
    with topomatch.Context() as ctx, ctx.creature(kind, seed=seed, resolution=40) as mesh, mesh.describe() as s:
        return s.serialize()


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
    # direct_to_workers: a query goes straight to each shard's worker, not relayed by the scheduler
    return Client(cluster, direct_to_workers=True)


def build(client, args):
    library = ShardedLibrary.create(client, shards=args.shards)
    start = time.perf_counter()
    if args.folder:
        paths = mesh_files(args.folder)
        if not paths:
            raise SystemExit("no .obj, .off, .ply or .stl files under %s" % args.folder)
        library.add_files(range(len(paths)), [os.path.abspath(p) for p in paths],
                          [os.path.relpath(p, args.folder) for p in paths])
    else:
        jobs = [(kind, seed) for kind in topomatch.CREATURES for seed in range(1, args.seeds + 1)]
        futures = client.map(describe_creature, [k for k, _ in jobs], [s for _, s in jobs], pure=False)
        library.add(range(len(jobs)), client.gather(futures), ["%s%d" % job for job in jobs])
    print("built %d entries in %.2f s" % (len(library), time.perf_counter() - start))
    return library


def query_mesh(ctx, args):
    if args.query:
        return ctx.load_mesh(args.query), args.query
    if args.folder:
        path = mesh_files(args.folder)[0]
        return ctx.load_mesh(path), path
    return ctx.creature("biped", seed=99, resolution=40), "a generated biped (seed 99)"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("folder", nargs="?", help="meshes to add (default: generated creatures)")
    ap.add_argument("--query", help="mesh file to query with")
    ap.add_argument("-k", type=int, default=5, help="hits to print (default 5)")
    ap.add_argument("--shards", type=int, help="shards when building (default: one per worker)")
    ap.add_argument("--seeds", type=int, default=3, help="generated poses of each creature (default 3)")
    ap.add_argument("--save", help="manifest to save the library to (shard files beside it)")
    ap.add_argument("--load", help="manifest of a saved library to serve instead of building one")
    group = ap.add_mutually_exclusive_group()
    group.add_argument("--workers", type=int, default=2, help="local worker processes (default 2)")
    group.add_argument("--scheduler", help="address of a running Dask scheduler")
    args = ap.parse_args(argv)
    if args.folder and not os.path.isdir(args.folder):
        ap.error("%s is not a folder" % args.folder)
    if args.folder and args.load:
        ap.error("give a FOLDER to build or --load, not both")

    from distributed import Client

    client = Client(args.scheduler, direct_to_workers=True) if args.scheduler else local_client(args.workers)
    try:
        library = ShardedLibrary.load(client, args.load) if args.load else build(client, args)
        with library, topomatch.Context() as ctx:
            where = library.where()
            for w, size in zip(where, library.sizes()):
                print("shard %d: %d entries on %s (pid %d)" % (w["number"], size, w["worker"], w["pid"]))
            if args.save:
                os.makedirs(os.path.dirname(os.path.abspath(args.save)), exist_ok=True)
                print("saved", library.save(args.save))
            mesh, name = query_mesh(ctx, args)
            with mesh:
                start = time.perf_counter()
                hits, stats = library.query_mesh(mesh, args.k, stats=True)
                elapsed = time.perf_counter() - start
            print("query: %s (described and searched in %.3f s, %d exact distances over %d shards)" %
                  (name, elapsed, stats.exact_evaluations, library.shards))
            for rank, hit in enumerate(hits, 1):
                print("%3d  %-40s  %.6f  id %d, shard %d" % (rank, library.label(hit.id), hit.distance, hit.id,
                                                             shard_of(hit.id, library.shards)))
    finally:
        client.close()
        if client.cluster is not None and not args.scheduler:
            client.cluster.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
