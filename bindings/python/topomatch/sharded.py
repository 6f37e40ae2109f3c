"""A library split into shards over a Dask distributed cluster (Debian's python3-distributed).

    from distributed import Client
    from topomatch.sharded import ShardedLibrary
    client = Client("tcp://host:8786", direct_to_workers=True)   # or Client(LocalCluster(...), ...)
    with ShardedLibrary.create(client, shards=4, kind="heat") as library:
        library.add(ids, signatures, labels)               # routed by id, one batch per shard
        hits = library.knn(query, 10)                      # the exact top 10 of all shards
        library.save("/shared/assets/library.json")        # each shard writes its own .tmi
    library = ShardedLibrary.load(client, "/shared/assets/library.json")

Each shard is one topomatch Index living in one worker process as a Dask actor (submitted with
actor=True and pinned to that worker), so its entries stay there between calls and a query
sends only the query's bytes (a heat signature is 528 bytes) and gets back k (id, distance)
pairs. A query goes to every shard at once and the shards' exact top-k lists, each ordered by
(distance, id) as a single Index orders them, are merged into the exact global top-k: the global
k smallest under that order are among the union of every shard's k smallest. Signatures cross the
wire as their serialised bytes (Signature.serialize()).

An id lives in the shard jump_hash(splitmix64(id), shards) names (shard_of): a rule of the id
alone, so any client routes without a table to keep or save, a duplicate can only be in its one
shard (whose index refuses it), and the entries spread evenly whatever pattern the ids follow
(id mod N would put every multiple of N in one shard). The jump consistent hash (Lamping & Veach,
2014) keeps a later change to N+1 shards to moving 1/(N+1) of the entries (this module does not
reshard).

Every worker needs this package importable and the shared library found (PYTHONPATH and
TOPOMATCH_LIBRARY, as for examples/dask_describe.py); files given to load, save and add_files are
opened by the workers, so they must see them at the same path (a network file system), unless
files_on="client". Dask is imported only when a library is made (create, load) or a shard asks
where it is.
"""

import asyncio
import heapq
import json
import os
import pickle
import time
import traceback
import uuid

from . import _capi as C
from ._core import Context, Error, Hit, QueryStats, Signature, _id

MANIFEST_FORMAT = "topomatch sharded library"
MANIFEST_VERSION = 1
ROUTING = "jump_hash(splitmix64(id), shards)"

_MASK = (1 << 64) - 1


def _splitmix64(x):
    """The splitmix64 finaliser (Steele, Lea & Flood 2014): every bit of x moves every bit of the result."""
    x = (x + 0x9E3779B97F4A7C15) & _MASK
    x = ((x ^ (x >> 30)) * 0xBF58476D1CE4E5B9) & _MASK
    x = ((x ^ (x >> 27)) * 0x94D049BB133111EB) & _MASK
    return x ^ (x >> 31)


def _jump_hash(key, buckets):
    """Jump consistent hash (Lamping & Veach 2014, Fig. 1): key's bucket in [0, buckets)."""
    b, j = -1, 0
    while j < buckets:
        b = j
        key = (key * 2862933555777941757 + 1) & _MASK
        j = int((b + 1) * (float(1 << 31) / float((key >> 33) + 1)))
    return b


def shard_of(id, shards):
    """The shard (0 .. shards-1) holding id: the jump consistent hash of splitmix64(id). The same in
    every process, Python version and host."""
    if shards < 1:
        raise ValueError("shards must be >= 1")
    return _jump_hash(_splitmix64(_id(id)), shards)


class ShardLost(RuntimeError):
    """A shard's worker died or left the cluster: the shard's entries are gone with it (load the
    library again from its saved files)."""


class _Failure(Exception):
    """An exception raised in a shard, carried back picklably: topomatch.Error's constructor takes
    (status, message), which pickle cannot rebuild from its args, so it travels as those two."""

    def __init__(self, status, message, pickled, text):
        super().__init__(status, message, pickled, text)

    def rebuild(self):
        status, message, pickled, text = self.args
        if status is not None:
            error = Error(status, message)
        else:
            try:
                error = pickle.loads(pickled)
            except Exception:
                error = RuntimeError(message)
        error.remote_traceback = text
        return error


def _remote(method):
    """Runs a shard method, turning whatever it raises into a _Failure the client unwraps."""

    def wrapper(*args, **kwargs):
        try:
            return method(*args, **kwargs)
        except Error as e:
            raise _Failure(e.status, e.message, None, traceback.format_exc()) from None
        except Exception as e:
            try:
                pickled = pickle.dumps(e)
                pickle.loads(pickled)
            except Exception:
                pickled = None
            raise _Failure(None, "%s: %s" % (type(e).__name__, e), pickled, traceback.format_exc()) from None

    wrapper.__name__ = method.__name__
    wrapper.__doc__ = method.__doc__
    return wrapper


def _write_atomically(path, write):
    """write(temporary path) then fsync and rename over path: a reader sees the old file or the
    whole new one, never a part."""
    folder = os.path.dirname(os.path.abspath(path))
    temporary = os.path.join(folder, ".%s.%s.part" % (os.path.basename(path), uuid.uuid4().hex[:8]))
    try:
        write(temporary)
        fd = os.open(temporary, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(temporary, path)
    except BaseException:
        if os.path.exists(temporary):
            os.remove(temporary)
        raise
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)  # the rename itself
    except OSError:
        pass
    finally:
        os.close(fd)


class Shard:
    """One shard: a topomatch Index in the worker process that holds it (a Dask actor). Its methods
    run on the worker's actor thread; the client calls them through ShardedLibrary."""

    @_remote
    def __init__(self, number, shards, index_options=None, path=None, data=None):
        self.number, self.shards = number, shards
        self._ctx = Context()
        if path is not None:
            self._index = self._ctx.load_index(path)
        elif data is not None:
            self._index = self._ctx.index_from_bytes(data)
        else:
            self._index = self._ctx.index(**(index_options or {}))
        for i in self._index.ids():
            if shard_of(int(i), shards) != number:
                raise ValueError("shard %d of %d holds id %d, which %s routes to shard %d" %
                                 (number, shards, i, ROUTING, shard_of(int(i), shards)))

    @_remote
    def where(self):
        """{"worker": the worker's address, "pid": its process id, "number": the shard's}."""
        from distributed import get_worker

        return {"worker": get_worker().address, "pid": os.getpid(), "number": self.number}

    def _check_new(self, ids):
        seen = set()
        for i in ids:
            if shard_of(i, self.shards) != self.number:
                raise ValueError("id %d routes to shard %d, not %d" % (i, shard_of(i, self.shards), self.number))
            if i in seen or i in self._index:
                raise Error(C.TM_ERROR_INVALID_ARGUMENT,
                            "id %d is already in the library (shard %d)" % (i, self.number))
            seen.add(i)

    def _add(self, ids, signatures, labels):
        try:
            self._index.add_batch(ids, signatures)  # all or nothing
        finally:
            for s in signatures:
                s.close()
        for i, label in zip(ids, labels or ()):
            if label is not None:
                self._index.set_label(i, label)
        return len(ids)

    @_remote
    def add(self, ids, blobs, labels=None):
        """Adds the signatures (serialised bytes) under their ids in one batch; refuses an id the
        shard holds (or that is given twice) before changing anything."""
        self._check_new(ids)
        signatures = []
        try:
            for b in blobs:
                signatures.append(self._ctx.signature_from_bytes(b))
        except BaseException:
            for s in signatures:
                s.close()
            raise
        return self._add(ids, signatures, labels)

    @_remote
    def add_files(self, ids, paths, labels=None, describe_options=None):
        """Loads and describes every mesh file here, on the shard's worker, with the shard's kind,
        then adds them as add does. Returns the seconds spent describing."""
        self._check_new(ids)
        kind = self._index.info()["kind"]
        signatures = []
        start = time.perf_counter()
        try:
            for p in paths:
                with self._ctx.load_mesh(p) as mesh:
                    signatures.append(mesh.describe(kind, **(describe_options or {})))
        except BaseException:
            for s in signatures:
                s.close()
            raise
        seconds = time.perf_counter() - start
        self._add(ids, signatures, labels)
        return seconds

    @_remote
    def remove(self, ids):
        """Removes every id (each must be here: Error TM_ERROR_OUT_OF_RANGE names the first that is not,
        after the ones before it are removed)."""
        for i in ids:
            self._index.remove(i)
        return len(ids)

    def _query(self, blob):
        return self._ctx.signature_from_bytes(blob)

    @staticmethod
    def _pairs(hits, stats):
        return [(h.id, h.distance) for h in hits], tuple(stats)

    @_remote
    def knn(self, blob, k):
        """The shard's k nearest as [(id, distance)], nearest first, ties by id, and the QueryStats tuple."""
        with self._query(blob) as query:
            return self._pairs(*self._index.knn(query, k, stats=True))

    @_remote
    def knn_many(self, blobs, k):
        """knn for each query of a list, in one call."""
        out = []
        for blob in blobs:
            with self._query(blob) as query:
                out.append(self._pairs(*self._index.knn(query, k, stats=True)))
        return out

    @_remote
    def range(self, blob, radius):
        with self._query(blob) as query:
            return self._pairs(*self._index.range(query, radius, stats=True))

    @_remote
    def size(self):
        return len(self._index)

    @_remote
    def ids(self):
        return [int(i) for i in self._index.ids()]

    @_remote
    def contains(self, id):
        return id in self._index

    @_remote
    def label(self, id):
        return self._index.label(id)

    @_remote
    def set_label(self, id, label):
        self._index.set_label(id, label)

    @_remote
    def info(self):
        return self._index.info()

    @_remote
    def save(self, path):
        """Writes the shard's index to path atomically (a temporary file renamed over it)."""
        _write_atomically(path, self._index.save)
        return len(self._index)

    @_remote
    def serialize(self):
        return self._index.serialize()


def _merge(lists, k=None):
    """The (id, distance) lists of the shards, each ordered by (distance, id), as one list in that order."""
    merged = heapq.merge(*lists, key=lambda h: (h[1], h[0]))
    if k is not None:
        merged = (h for _, h in zip(range(k), merged))
    return [Hit(i, d) for i, d in merged]


def _sum_stats(stats):
    return QueryStats(*(sum(column) for column in zip(*stats)))


def _blob(signature):
    if isinstance(signature, Signature):
        return signature.serialize()
    if isinstance(signature, (bytes, bytearray, memoryview)):
        return bytes(signature)
    raise TypeError("expected a Signature or its serialised bytes, not %s" % type(signature).__name__)


class ShardedLibrary:
    """Shards of one signature kind, each an Index held by a Dask worker; made by create() or load()
    over a synchronous distributed.Client (direct_to_workers=True spares each call a relay through
    the scheduler).

    Queries (knn, knn_many, range, len, ids, label) may come from many threads at once; add, remove
    and save should come from one (as with one Index, whose writers wait for its queries, each shard
    runs its calls one at a time on its worker's actor thread). An error raised on a worker comes
    back as the exception raised there (topomatch.Error with the library's status and message),
    with .shard, .worker and .remote_traceback; a shard whose worker is gone raises ShardLost.
    """

    def __init__(self, client, actors, futures, placement, kind, index_options, poll_seconds=2.0):
        self._client = client
        self._actors = actors
        self._futures = futures  # holding them keeps the actors alive
        self._placement = placement  # shard -> worker address
        self.kind = kind
        self.index_options = index_options
        self.poll_seconds = poll_seconds

    # -- making one
    @staticmethod
    def _workers(client, workers):
        if workers is None:
            workers = sorted(client.scheduler_info()["workers"])
        workers = list(workers)
        if not workers:
            raise ValueError("the cluster has no workers (Client.wait_for_workers waits for them)")
        return workers

    @classmethod
    def _start(cls, client, count, workers, kind, index_options, per_shard):
        workers = cls._workers(client, workers)
        token = uuid.uuid4().hex[:8]
        futures = []
        placement = []
        for n in range(count):
            address = workers[n % len(workers)]
            placement.append(address)
            futures.append(client.submit(Shard, n, count, actor=True, workers=[address], allow_other_workers=False,
                                         pure=False, key="topomatch-shard-%d-of-%d-%s" % (n, count, token),
                                         **per_shard(n)))
        from distributed import Actor

        actors = []
        try:
            for n, f in enumerate(futures):
                # An actor's proxy binds to get_client(), the process's latest Client unless told:
                # bound to another, its calls' replies are awaited on that client's event loop and
                # each one waits for that loop's next wake-up (18 ms a query instead of 4 measured).
                with client.as_current():
                    try:
                        f.result()  # the shard's constructor has run (its error raised here)
                    except _Failure as e:
                        raise cls._located(e.rebuild(), n, placement[n]) from None
                    actors.append(Actor(Shard, placement[n], f.key))
        except BaseException:
            for f in futures:
                f.release()
            raise
        return cls(client, actors, futures, placement, kind, index_options)

    @classmethod
    def create(cls, client, shards=None, kind="heat", workers=None, weights=None, leaf_size=None, seed=None,
               **distance_options):
        """An empty library of `shards` shards (default: one per worker), shard n on workers[n % len(workers)]
        (default: the cluster's workers, sorted by address). kind, weights, leaf_size, seed and the
        distance keywords (heat_spectrum_weight=...) are Context.index's, the same for every shard."""
        if shards is None:
            shards = len(cls._workers(client, workers))
        if shards < 1:
            raise ValueError("shards must be >= 1")
        options = {"kind": kind}
        for name, value in (("weights", weights), ("leaf_size", leaf_size), ("seed", seed)):
            if value is not None:
                options[name] = list(value) if name == "weights" and not isinstance(value, dict) else value
        options.update(distance_options)
        return cls._start(client, shards, workers, kind, options, lambda n: {"index_options": options})

    @classmethod
    def load(cls, client, manifest, workers=None, files_on="workers"):
        """The library a save() wrote: manifest is its JSON file, which names the shard files beside
        it. files_on="workers": each worker reads its shard's file (the same path must be visible
        there); "client": this process reads them and sends the bytes."""
        if files_on not in ("workers", "client"):
            raise ValueError('files_on is "workers" or "client"')
        with open(manifest, "r", encoding="utf-8") as f:
            m = json.load(f)
        if m.get("format") != MANIFEST_FORMAT or m.get("version") != MANIFEST_VERSION:
            raise ValueError("%s is not a version-%d %s manifest" % (manifest, MANIFEST_VERSION, MANIFEST_FORMAT))
        if m.get("routing") != ROUTING:
            raise ValueError("%s routes ids by %r; this version routes by %r" % (manifest, m.get("routing"), ROUTING))
        folder = os.path.dirname(os.path.abspath(manifest))
        paths = [os.path.join(folder, s["file"]) for s in m["shards"]]

        def per_shard(n):
            if files_on == "workers":
                return {"path": paths[n]}
            with open(paths[n], "rb") as f:
                return {"data": f.read()}

        library = cls._start(client, len(paths), workers, m["kind"], m.get("index_options", {}), per_shard)
        try:
            kinds = library._fan([(n, "info", ()) for n in range(len(paths))])
            for n, info in enumerate(kinds):
                if info["kind"] != m["kind"]:
                    raise ValueError("shard file %s holds %s signatures; the manifest says %s" %
                                     (paths[n], info["kind"], m["kind"]))
        except BaseException:
            library.close()
            raise
        return library

    # -- calling the shards
    @staticmethod
    def _located(error, shard, worker):
        error.shard, error.worker = shard, worker
        return error

    def _lost(self, shard, cause=None):
        return ShardLost("shard %d of %d (worker %s) is lost: its worker died or left the cluster%s; its entries "
                         "went with it (ShardedLibrary.load reads the saved library again)" %
                         (shard, len(self._actors), self._placement[shard], " (%s)" % cause if cause else ""))

    def _alive(self, shard):
        if self._futures[shard].status not in ("finished", "pending"):
            return False
        return self._placement[shard] in self._client.scheduler_info()["workers"]

    def _call(self, shard, method, args):
        if not self._actors:
            raise ValueError("ShardedLibrary is closed")
        try:
            return getattr(self._actors[shard], method)(*args)
        except ValueError as e:  # the actor's proxy: "Worker holding Actor was lost"
            raise self._lost(shard, e) from None

    def _outcomes(self, futures):
        """[(shard, ActorFuture)] -> per call its result or the exception to raise for it: a worker's
        exception as raised there, ShardLost if the worker went away. All are awaited in one wait on
        the client's event loop; every poll_seconds of waiting the shards' workers are checked, so a
        call to a dead worker cannot hang."""

        async def gather():
            return await asyncio.gather(*(f for _, f in futures), return_exceptions=True)

        while True:
            try:
                outcomes = self._client.sync(gather, callback_timeout=self.poll_seconds)
                break
            except (TimeoutError, asyncio.TimeoutError):  # the same class from Python 3.11
                for shard, _ in futures:
                    if not self._alive(shard):
                        raise self._lost(shard) from None
        out = []
        for (shard, _), outcome in zip(futures, outcomes):
            if isinstance(outcome, _Failure):
                outcome = self._located(outcome.rebuild(), shard, self._placement[shard])
            elif isinstance(outcome, OSError):  # "Unable to contact Actor's worker", a closed comm
                outcome = self._lost(shard, outcome)
            elif isinstance(outcome, ValueError) and "Actor was lost" in str(outcome):
                outcome = self._lost(shard, outcome)
            out.append(outcome)
        return out

    def _fan(self, calls):
        """[(shard, method, args)] sent at once; their results in order, or the first error once all
        have answered (so none is left running)."""
        outcomes = self._outcomes([(shard, self._call(shard, method, args)) for shard, method, args in calls])
        for outcome in outcomes:
            if isinstance(outcome, BaseException):
                raise outcome
        return outcomes

    def _all(self, method, *args):
        return self._fan([(n, method, args) for n in range(len(self._actors))])

    def _by_shard(self, ids):
        groups = {}
        for position, i in enumerate(ids):
            groups.setdefault(shard_of(i, len(self._actors)), []).append(position)
        return groups

    # -- contents
    @property
    def shards(self):
        return len(self._actors)

    @property
    def placement(self):
        """The worker address each shard was placed on."""
        return list(self._placement)

    def where(self):
        """Per shard, what its actor reports from inside its worker: {"worker", "pid", "number"}."""
        return self._all("where")

    def _add_grouped(self, method, ids, items, labels, extra=()):
        ids = [_id(i) for i in ids]
        items = list(items)
        if len(ids) != len(items):
            raise ValueError("%d ids for %d %s" % (len(ids), len(items), "signatures" if method == "add" else "paths"))
        if labels is not None:
            labels = list(labels)
            if len(labels) != len(ids):
                raise ValueError("%d ids for %d labels" % (len(ids), len(labels)))
        if len(set(ids)) != len(ids):
            seen = set()
            twice = next(i for i in ids if i in seen or seen.add(i))
            raise Error(C.TM_ERROR_INVALID_ARGUMENT, "id %d is given twice" % twice)
        groups = sorted(self._by_shard(ids).items())
        calls = []
        for shard, positions in groups:
            args = ([ids[p] for p in positions], [items[p] for p in positions],
                    [labels[p] for p in positions] if labels is not None else None) + tuple(extra)
            calls.append((shard, method, args))
        outcomes = self._outcomes([(shard, self._call(shard, method, args)) for shard, method, args in calls])
        failed = [o for o in outcomes if isinstance(o, BaseException)]
        if failed:
            # all or nothing: the shards that took their batch give it back
            self._fan([(shard, "remove", (args[0],)) for (shard, _, args), o in zip(calls, outcomes)
                       if not isinstance(o, BaseException)])
            raise failed[0]
        return outcomes

    def add(self, ids, signatures, labels=None):
        """Adds every (id, signature[, label]): signatures are Signatures of the library's kind or their
        serialised bytes; each shard gets its ids in one batch (one tree build). All or nothing: an id
        already in the library, or given twice, raises Error (TM_ERROR_INVALID_ARGUMENT) and adds none."""
        signatures = [_blob(s) for s in signatures]
        self._add_grouped("add", ids, signatures, labels)

    def add_files(self, ids, paths, labels=None, **describe_options):
        """Like add, for mesh files each described on the worker of its id's shard (describe
        options as for Mesh.describe; the kind is the library's). The workers open the paths, so
        they must see them. Returns the seconds each shard's worker spent describing, by shard."""
        paths = [os.fspath(p) for p in paths]
        ids = [_id(i) for i in ids]
        seconds = self._add_grouped("add_files", ids, paths, labels, (describe_options or None,))
        return dict(zip(sorted(self._by_shard(ids)), seconds))

    def remove(self, ids):
        """Removes an id or a list of ids (Error TM_ERROR_OUT_OF_RANGE for an id not in the library)."""
        ids = [_id(i) for i in ids] if hasattr(ids, "__iter__") else [_id(ids)]
        self._fan([(shard, "remove", ([ids[p] for p in positions],))
                   for shard, positions in sorted(self._by_shard(ids).items())])

    def __len__(self):
        return sum(self._all("size"))

    def sizes(self):
        """The entries of each shard."""
        return self._all("size")

    def __contains__(self, id):
        return self._fan([(shard_of(id, self.shards), "contains", (_id(id),))])[0]

    def ids(self):
        """Every id, ascending."""
        return list(heapq.merge(*self._all("ids")))

    def label(self, id):
        return self._fan([(shard_of(id, self.shards), "label", (_id(id),))])[0]

    def set_label(self, id, label):
        self._fan([(shard_of(id, self.shards), "set_label", (_id(id), label))])

    def info(self):
        """Each shard's Index.info(), with its number and the worker holding it."""
        out = self._all("info")
        for info, where in zip(out, self.where()):
            info.update(where)
        return out

    # -- queries
    def knn(self, query, k, stats=False):
        """The k nearest entries of the whole library as Hit(id, distance), nearest first, ties by id:
        exactly one Index over every entry's answer. query: a Signature or its bytes; stats=True
        also gives the QueryStats summed over the shards."""
        if k < 0:
            raise ValueError("k must be >= 0")
        answers = self._all("knn", _blob(query), int(k))
        hits = _merge([hits for hits, _ in answers], k)
        return (hits, _sum_stats(s for _, s in answers)) if stats else hits

    def knn_many(self, queries, k, stats=False):
        """knn for each of a list of queries, with one call per shard for them all (the round trips
        of one call per query are what a small library's queries mostly cost)."""
        if k < 0:
            raise ValueError("k must be >= 0")
        blobs = [_blob(q) for q in queries]
        answers = self._all("knn_many", blobs, int(k))  # per shard, per query
        out = []
        for q in range(len(blobs)):
            per_shard = [a[q] for a in answers]
            hits = _merge([h for h, _ in per_shard], k)
            out.append((hits, _sum_stats(s for _, s in per_shard)) if stats else hits)
        return out

    def range(self, query, radius, stats=False):
        """Every entry within radius, nearest first (ties by id)."""
        answers = self._all("range", _blob(query), float(radius))
        hits = _merge([hits for hits, _ in answers])
        return (hits, _sum_stats(s for _, s in answers)) if stats else hits

    def query_mesh(self, mesh, k, stats=False, **describe):
        """Describes the mesh here with the library's kind (describe options as for Mesh.describe), then knn."""
        with mesh.describe(describe.pop("kind", self.kind), **describe) as query:
            return self.knn(query, k, stats=stats)

    # -- saving
    def save(self, manifest, files_on="workers"):
        """Saves every shard to its own .tmi file beside the manifest (a JSON file naming them, the
        kind and the routing). Each file is written under a fresh name and renamed into place, then
        the manifest is, so a reader (or a crash) finds the old library or the new one, whole; the
        shard files the old manifest named are deleted afterwards. files_on as for load."""
        if files_on not in ("workers", "client"):
            raise ValueError('files_on is "workers" or "client"')
        manifest = os.path.abspath(manifest)
        folder = os.path.dirname(manifest)
        stem = os.path.splitext(os.path.basename(manifest))[0]
        token = uuid.uuid4().hex[:8]
        names = ["%s.%d-of-%d.%s.tmi" % (stem, n, self.shards, token) for n in range(self.shards)]
        try:
            with open(manifest, "r", encoding="utf-8") as f:
                old = [s["file"] for s in json.load(f).get("shards", [])]
        except (OSError, ValueError, KeyError, TypeError, AttributeError):
            old = []
        try:
            if files_on == "workers":
                sizes = self._fan([(n, "save", (os.path.join(folder, names[n]),)) for n in range(self.shards)])
            else:
                sizes = []
                for n, data in enumerate(self._all("serialize")):
                    def write(path, data=data):
                        with open(path, "wb") as f:
                            f.write(data)
                    _write_atomically(os.path.join(folder, names[n]), write)
                sizes = self.sizes()
        except BaseException:
            for name in names:
                if os.path.exists(os.path.join(folder, name)):
                    os.remove(os.path.join(folder, name))
            raise
        m = {"format": MANIFEST_FORMAT, "version": MANIFEST_VERSION, "kind": self.kind, "routing": ROUTING,
             "entries": sum(sizes), "index_options": self.index_options,
             "shards": [{"file": name, "entries": size} for name, size in zip(names, sizes)]}

        def write_manifest(path):
            with open(path, "w", encoding="utf-8") as f:
                json.dump(m, f, indent=1)
                f.write("\n")

        _write_atomically(manifest, write_manifest)
        for name in old:
            path = os.path.join(folder, os.path.basename(name))
            if name not in names and os.path.exists(path):
                os.remove(path)
        return manifest

    # -- lifetime
    def close(self):
        """Releases the shards (their workers drop them)."""
        for f in self._futures:
            f.release()
        self._futures, self._actors = [], []

    @property
    def closed(self):
        return not self._actors

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __repr__(self):
        return "<ShardedLibrary %s, %d shard(s)%s>" % (self.kind, len(self._actors), "" if self._actors else ", closed")
