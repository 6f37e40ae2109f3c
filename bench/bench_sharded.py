#!/usr/bin/env python3
"""Queries per second of a topomatch library sharded over Dask (topomatch.sharded) on one worker
against two, and against one Index in this process: the same entries, the same shards, the same
queries, measured in one run (issue 22). Not part of CI.

    TOPOMATCH_LIBRARY=build/lead /usr/bin/python3 bench/bench_sharded.py [--entries 3000] [--queries 200]
        [-k 10] [--shards 2] [--rounds 5] [--kind heat] [--proxy 500] [--cache FILE]

The entries are generated creatures (the six kinds in turn, seed i // 6 + 1, limb length scale
0.7 .. 1.3 by seed, resolution 40), described with --proxy proxy vertices (500 by default, to
build a few thousand quickly; 0 describes the whole mesh) on the two-worker cluster, and cached
in --cache (the signatures' bytes) for the next run; the queries are poses of seeds no entry has.
Two local clusters run side by side, one of one worker process and one of two (threads_per_worker
1, processes); both hold the library in --shards shards (both shards in the one worker, or one
in each), so the number of workers is the only difference. Rounds interleave the setups, and each
figure is the median of the rounds. Every sharded answer is checked against the Index's (ids and
distances).

Setups: "index" is Index.knn in this process; "knn" one ShardedLibrary.knn call per query, one
after another (a round trip to every shard each); "4 threads" the same calls from 4 client
threads at once; "knn_many" one call per shard for all the queries.
"""

import argparse
import os
import pickle
import statistics
import sys
import time
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
PACKAGE = os.path.join(HERE, "..", "bindings", "python")
try:
    import topomatch
except ImportError:  # run from the source tree
    sys.path.insert(0, PACKAGE)
    import topomatch
from topomatch.sharded import ShardedLibrary


def describe_creature(n, kind, proxy):
    """Entry or query n: (serialised signature bytes)."""
    creature = topomatch.CREATURES[n % len(topomatch.CREATURES)]
    seed = n // len(topomatch.CREATURES) + 1
    scale = 0.7 + 0.6 * ((seed * 7919) % 101) / 100
    with topomatch.Context() as ctx, ctx.creature(creature, seed=seed, limb_length_scale=scale, resolution=40) as m:
        with m.describe(kind, proxy_vertices=proxy) as s:
            return s.serialize()


def local_client(workers):
    from distributed import Client, LocalCluster

    root = os.path.dirname(os.path.dirname(os.path.abspath(topomatch.__file__)))
    paths = [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
    if root not in paths:
        os.environ["PYTHONPATH"] = os.pathsep.join([root] + paths)
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=40)
    return Client(cluster, direct_to_workers=True)


def signatures(client, args):
    """(entry blobs, query blobs), from the cache when it has them."""
    key = (args.kind, args.proxy, args.entries, args.queries)
    if args.cache and os.path.exists(args.cache):
        with open(args.cache, "rb") as f:
            cached = pickle.load(f)
        if cached.get("key") == key:
            return cached["entries"], cached["queries"]
    start = time.perf_counter()
    # queries: numbers past every entry's, so seeds no entry has
    numbers = list(range(args.entries)) + [6 * (args.entries // 6 + 1000) + q for q in range(args.queries)]
    futures = client.map(describe_creature, numbers, kind=args.kind, proxy=args.proxy, pure=False)
    blobs = client.gather(futures)
    print("described %d meshes on 2 workers in %.1f s" % (len(blobs), time.perf_counter() - start), flush=True)
    entries, queries = blobs[:args.entries], blobs[args.entries:]
    if args.cache:
        with open(args.cache, "wb") as f:
            pickle.dump({"key": key, "entries": entries, "queries": queries}, f)
    return entries, queries


def threaded(fn, items, threads=4):
    with ThreadPoolExecutor(threads) as pool:
        return list(pool.map(fn, items))


def timed(fn):
    start = time.perf_counter()
    out = fn()
    return time.perf_counter() - start, out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--entries", type=int, default=3000)
    ap.add_argument("--queries", type=int, default=200)
    ap.add_argument("-k", type=int, default=10)
    ap.add_argument("--shards", type=int, default=2)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--kind", default="heat", help="heat (default), bdla or d2")
    ap.add_argument("--proxy", type=int, default=500, help="describe's proxy_vertices (default 500; 0: none)")
    ap.add_argument("--cache", default=None, help="file of the described signatures (default: in /tmp)")
    args = ap.parse_args(argv)
    if args.cache is None:
        args.cache = "/tmp/bench_sharded_%s_p%d_%d_%d.pickle" % (args.kind, args.proxy, args.entries, args.queries)
    print("load average at the start: %.2f %.2f %.2f" % os.getloadavg(), flush=True)
    one, two = local_client(1), local_client(2)
    try:
        entry_blobs, query_blobs = signatures(two, args)
        ctx = topomatch.Context()
        entries = [ctx.signature_from_bytes(b) for b in entry_blobs]
        queries = [ctx.signature_from_bytes(b) for b in query_blobs]
        ids = list(range(len(entries)))
        single = ctx.index(args.kind)
        build = {}
        build["index"], _ = timed(lambda: single.add_batch(ids, entries))
        libraries = {}
        for name, client in (("1 worker", one), ("2 workers", two)):
            lib = ShardedLibrary.create(client, shards=args.shards, kind=args.kind)
            build[name], _ = timed(lambda: lib.add(ids, entry_blobs))
            libraries[name] = lib
            print("%s: shards of %s entries on %s" % (name, lib.sizes(), sorted({w["worker"] for w in lib.where()})))
        k = args.k
        want = [[(h.id, h.distance) for h in single.knn(q, k)] for q in queries]
        evaluations = statistics.mean(single.knn(q, k, stats=True)[1].exact_evaluations for q in queries)
        setups = [("index", "index", lambda: [single.knn(q, k) for q in queries])]
        for name, lib in libraries.items():
            setups.append((name, "knn", lambda lib=lib: [lib.knn(q, k) for q in queries]))
            setups.append((name, "4 threads", lambda lib=lib: threaded(lambda q: lib.knn(q, k), queries)))
            setups.append((name, "knn_many", lambda lib=lib: lib.knn_many(queries, k)))
        seconds = {(where, how): [] for where, how, _ in setups}
        for r in range(args.rounds):
            order = setups[r % len(setups):] + setups[:r % len(setups)]  # each setup leads a round in turn
            for where, how, run in order:
                elapsed, answers = timed(run)
                got = [[(h.id, h.distance) for h in a] for a in answers]
                if got != want:
                    raise SystemExit("%s %s: answers differ from the Index's" % (where, how))
                seconds[(where, how)].append(elapsed)
        print("load average at the end: %.2f %.2f %.2f" % os.getloadavg())
        print("\n%d %s entries in %d shards, %d queries, k=%d, %d rounds (median; min-max); every answer equal "
              "to the Index's; the Index evaluates %.1f exact distances a query (%.2f%% of the entries)" %
              (len(entries), args.kind, args.shards, len(queries), k, args.rounds, evaluations,
               100 * evaluations / len(entries)))
        print("build (add): index %.2f s, 1 worker %.2f s, 2 workers %.2f s" %
              (build["index"], build["1 worker"], build["2 workers"]))
        print("\n| setup | calls | queries/s | ms/query | queries/s range |")
        print("|---|---|---|---|---|")
        median = {}
        for (where, how), s in seconds.items():
            qps = [len(queries) / x for x in s]
            median[(where, how)] = statistics.median(qps)
            print("| %s | %s | %.1f | %.3f | %.1f-%.1f |" % (where, how, median[(where, how)],
                                                           1e3 / median[(where, how)], min(qps), max(qps)))
        print()
        for how in ("knn", "4 threads", "knn_many"):
            print("%s: 2 workers / 1 worker = %.2f; 1 worker / index = %.4f" %
                  (how, median[("2 workers", how)] / median[("1 worker", how)],
                   median[("1 worker", how)] / median[("index", "index")]))
        for lib in libraries.values():
            lib.close()
    finally:
        for client in (one, two):
            client.close()
            client.cluster.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
