"""topomatch.sharded on a local Dask cluster of two worker processes: the sharded library answers
exactly what one Index over every entry answers (Debian's python3-distributed, installed by
scripts/setup.sh --tests)."""

import importlib.util
import json
import os
import signal
import subprocess
import sys
import time

import pytest

import topomatch as tm
from topomatch import _capi

HAVE_DASK = importlib.util.find_spec("distributed") is not None
needs_dask = pytest.mark.skipif(not HAVE_DASK, reason="distributed (Debian's python3-distributed) is not importable")
# Debian's tornado and distributed 2022.12 warn about their own event-loop use.
pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")

if HAVE_DASK:
    from topomatch.sharded import ROUTING, ShardedLibrary, ShardLost, shard_of

COPIES = (901, 902, 903, 904, 905, 906)  # one quadruped's signature again under these ids: exact ties


def hits(answer):
    return [(h.id, h.distance) for h in answer]


@pytest.fixture(scope="module")
def client():
    from distributed import Client, LocalCluster

    # The worker processes import this source tree's package and find the library through
    # TOPOMATCH_LIBRARY, both inherited from this process's environment.
    package_root = os.path.dirname(os.path.dirname(os.path.abspath(tm.__file__)))
    old = os.environ.get("PYTHONPATH")
    os.environ["PYTHONPATH"] = os.pathsep.join(p for p in (package_root, old) if p)
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=40)
    c = Client(cluster, direct_to_workers=True)
    yield c
    c.close()
    cluster.close()
    if old is None:
        del os.environ["PYTHONPATH"]
    else:
        os.environ["PYTHONPATH"] = old


@pytest.fixture(scope="module")
def ctx():
    with tm.Context() as c:
        yield c


@pytest.fixture(scope="module")
def entries(ctx):
    """id -> Signature: three poses of each creature (ids 10..62) and six copies of the quadruped
    pose 21 (ids 901..906, spread over both shards), so some distances tie exactly."""
    sigs = {}
    for i, kind in enumerate(tm.CREATURES):
        for pose in (0, 1, 2):
            with ctx.creature(kind, seed=1 + pose, resolution=40) as m:
                sigs[10 * (i + 1) + pose] = m.describe()
    blob = sigs[21].serialize()
    for i in COPIES:
        sigs[i] = ctx.signature_from_bytes(blob)
    return sigs


@pytest.fixture(scope="module")
def queries(ctx, entries):
    """Entries of the library and new poses (seed 7) of three creatures."""
    out = [entries[10], entries[21], entries[52]]
    for kind in ("biped", "quadruped", "table"):
        with ctx.creature(kind, seed=7, resolution=40) as m:
            out.append(m.describe())
    return out


def one_index(ctx, sigs):
    index = ctx.index()
    index.add_batch(list(sigs), list(sigs.values()))
    return index


@pytest.fixture(scope="module")
def single(ctx, entries):
    with one_index(ctx, entries) as index:
        yield index


@pytest.fixture(scope="module")
def library(client, entries):
    ids = sorted(entries)
    with ShardedLibrary.create(client, shards=2) as lib:
        lib.add(ids, [entries[i] for i in ids], ["asset-%d" % i for i in ids])
        yield lib


def test_importing_the_module_needs_no_dask():
    package_root = os.path.dirname(os.path.dirname(os.path.abspath(tm.__file__)))
    code = ("import sys; sys.modules['distributed'] = sys.modules['dask'] = None; import topomatch.sharded as s; "
            "print(s.shard_of(12345, 4))")
    out = subprocess.run([sys.executable, "-c", code], cwd=package_root, capture_output=True, text=True, check=True)
    assert out.stdout.strip() in ("0", "1", "2", "3")


def test_routing_is_a_fixed_rule_of_the_id_that_spreads_any_id_pattern():
    from topomatch import sharded

    # Saved manifests rely on the rule: the reference values of its two parts (splitmix64's first
    # output from seed 0; the paper's jump hash) and of the whole, which may change only with ROUTING.
    assert sharded._splitmix64(0) == 0xE220A8397B1DCDAF
    assert [sharded._jump_hash(k, n) for k, n in ((1, 1), (42, 57), (0xDEAD10CC, 1), (0xDEAD10CC, 666),
                                                  (256, 1024))] == [0, 43, 0, 361, 520]
    route = sharded.shard_of
    assert [route(i, 2) for i in range(16)] == [1, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 1, 1]
    assert [route(i, 5) for i in range(16)] == [3, 3, 0, 4, 3, 3, 0, 1, 0, 2, 2, 0, 1, 2, 3, 1]
    assert route(2 ** 64 - 1, 7) == 3 and all(route(i, 1) == 0 for i in range(100))
    for shards in (2, 3, 4, 7):  # sequential ids, multiples of the shard count, large ids
        for ids in (range(20000), range(0, 20000 * shards, shards), range(2 ** 40, 2 ** 40 + 20000)):
            counts = [0] * shards
            for i in ids:
                counts[route(i, shards)] += 1
            mean = len(ids) / shards
            assert all(abs(c - mean) < 5 * mean ** 0.5 for c in counts), (shards, ids, counts)
    # going from N to N + 1 shards moves about 1 / (N + 1) of the ids, every one to the new shard
    moved = [i for i in range(20000) if route(i, 4) != route(i, 5)]
    assert all(route(i, 5) == 4 for i in moved) and abs(len(moved) / 20000 - 0.2) < 0.02
    with pytest.raises(ValueError):
        route(3, 0)
    with pytest.raises(ValueError):
        route(-1, 2)


@needs_dask
def test_the_shards_live_in_both_worker_processes(client, library, entries):
    workers = sorted(client.scheduler_info()["workers"])
    assert len(workers) == 2
    where = library.where()  # what each actor reports from inside its process
    assert [w["number"] for w in where] == [0, 1]
    assert sorted(w["worker"] for w in where) == workers
    assert [w["worker"] for w in where] == library.placement
    assert len({w["pid"] for w in where}) == 2 and os.getpid() not in {w["pid"] for w in where}
    sizes = library.sizes()
    assert all(s > 0 for s in sizes) and sum(sizes) == len(library) == len(entries)
    assert sizes == [sum(1 for i in entries if shard_of(i, 2) == n) for n in range(2)]
    assert {shard_of(i, 2) for i in COPIES} == {0, 1}  # the tied copies are in both shards
    assert library.ids() == sorted(entries)
    assert library.label(21) == "asset-21" and 21 in library and 99 not in library
    info = library.info()
    assert [i["kind"] for i in info] == ["heat", "heat"] and [i["entries"] for i in info] == sizes


@needs_dask
def test_the_shards_are_called_through_the_client_given_not_the_latest_one(client, ctx, entries, queries):
    from distributed import Client

    # A Dask actor's proxy binds to the process's latest Client unless told otherwise; bound to
    # another client its replies wait on that client's event loop (18 ms a query, not 4).
    other = Client(client.scheduler.address)  # now get_client()'s answer in this process
    try:
        with ShardedLibrary.create(client, shards=2) as lib:
            assert all(actor._client is client for actor in lib._actors)  # Dask's Actor attribute
            some = {i: entries[i] for i in (10, 21, 32, 903)}
            lib.add(list(some), list(some.values()))
            with one_index(ctx, some) as reference:
                assert hits(lib.knn(queries[3], 4)) == hits(reference.knn(queries[3], 4))
    finally:
        other.close()


@needs_dask
def test_knn_equals_one_index_over_every_entry(library, single, queries, entries):
    n = len(entries)
    for query in queries:
        for k in (1, 2, 5, 9, n - 1, n, n + 7):
            got, stats = library.knn(query, k, stats=True)
            assert hits(got) == hits(single.knn(query, k))  # same ids, bit-identical distances
            assert len(got) == min(k, n)
            assert stats.entries == n and 1 <= stats.exact_evaluations <= n
        assert library.knn(query, 0) == []
    assert library.knn(entries[30], 1)[0] == tm.Hit(30, 0.0)
    with pytest.raises(ValueError):
        library.knn(queries[0], -1)


@needs_dask
def test_ties_are_ordered_by_id_as_one_index_orders_them(library, single, queries, entries):
    # Every copy is at one distance from any query: one Index orders the tie by id and a k that cuts
    # through it keeps the smallest ids; the merge of the shards' lists must do the same.
    for query in queries:
        ranked = hits(single.knn(query, len(entries)))
        tied = [i for i, (hit_id, _) in enumerate(ranked) if hit_id in COPIES + (21,)]
        assert len(tied) == 7 and tied == list(range(tied[0], tied[0] + 7))  # together, ids ascending
        assert len({ranked[i][1] for i in tied}) == 1
        assert [ranked[i][0] for i in tied] == [21] + list(COPIES)
        for k in range(tied[0] + 1, tied[-1] + 1):  # each cut through the tie
            assert hits(library.knn(query, k)) == ranked[:k]


@needs_dask
def test_range_equals_one_index_over_every_entry(library, single, queries, entries):
    for query in queries:
        ranked = hits(single.knn(query, len(entries)))
        cuts = [j for j in range(len(ranked) - 1) if ranked[j][1] < ranked[j + 1][1]]  # not inside a tie
        for j in (cuts[0], cuts[3], cuts[len(cuts) // 2], cuts[-1]):
            radius = (ranked[j][1] + ranked[j + 1][1]) / 2
            got, stats = library.range(query, radius, stats=True)
            assert hits(got) == hits(single.range(query, radius)) == ranked[:j + 1]
            assert stats.entries == len(entries)
        assert hits(library.range(query, 1e9)) == ranked
        assert hits(library.range(query, ranked[4][1])) == hits(single.range(query, ranked[4][1]))  # at the radius


@needs_dask
def test_knn_many_answers_each_query_as_knn(library, queries):
    answers = library.knn_many(queries, 4, stats=True)
    assert [hits(h) for h, _ in answers] == [hits(library.knn(q, 4)) for q in queries]
    assert all(s.entries == len(library) for _, s in answers)


@needs_dask
def test_adds_and_removes_after_creation_keep_the_answers_equal(ctx, client, entries, queries):
    ids = sorted(entries)
    first, second = ids[::2], ids[1::2]
    with ShardedLibrary.create(client, shards=3) as lib:  # three shards on two workers
        assert len(lib) == 0 and lib.knn(queries[0], 5) == []
        lib.add(first, [entries[i] for i in first], ["first-%d" % i for i in first])
        lib.add(second, [entries[i].serialize() for i in second])  # bytes work too
        assert len(lib) == len(entries) and lib.label(ids[0]) == "first-%d" % ids[0] and lib.label(ids[1]) == ""
        lib.set_label(ids[1], "second")
        assert lib.label(ids[1]) == "second"
        with one_index(ctx, entries) as reference:
            for q in queries:
                assert hits(lib.knn(q, 8)) == hits(reference.knn(q, 8))
        removed = [10, 21, 903, 62]
        lib.remove(removed)
        lib.remove(41)
        kept = {i: s for i, s in entries.items() if i not in removed + [41]}
        with one_index(ctx, kept) as reference:
            for q in queries:
                for k in (3, len(entries)):
                    assert hits(lib.knn(q, k)) == hits(reference.knn(q, k))
            ranked = hits(reference.knn(queries[4], len(kept)))
            radius = (ranked[5][1] + ranked[6][1]) / 2
            assert hits(lib.range(queries[4], radius)) == ranked[:6]
        assert lib.ids() == sorted(kept) and 21 not in lib
        with pytest.raises(tm.Error) as e:
            lib.remove(21)  # already gone: what Index.remove says
        assert e.value.status == _capi.TM_ERROR_OUT_OF_RANGE
        lib.add([21], [entries[21]], ["back"])  # a removed id may come back
        assert lib.knn(entries[21], 1)[0].id == 21 and lib.label(21) == "back"


@needs_dask
def test_a_duplicate_id_is_refused_and_nothing_is_added(client, library, entries, queries):
    before = library.sizes()
    other = next(i for i in range(1000, 2000) if shard_of(i, 2) != shard_of(30, 2))
    with pytest.raises(tm.Error) as e:
        library.add([other, 30], [entries[11], entries[12]])  # 30 is there; other would go to the other shard
    assert e.value.status == _capi.TM_ERROR_INVALID_ARGUMENT
    assert "id 30 is already in the library" in e.value.message and e.value.shard == shard_of(30, 2)
    assert library.sizes() == before and other not in library  # all or nothing across the shards
    with pytest.raises(tm.Error) as e:
        library.add([other, other], [entries[11], entries[12]])
    assert e.value.status == _capi.TM_ERROR_INVALID_ARGUMENT and "given twice" in e.value.message
    # a signature of another kind is refused by its shard's index; the other shard gives its batch back
    with tm.Context() as c, c.creature("hand", resolution=40) as m, m.describe("d2") as d2:
        with pytest.raises(tm.Error) as e:
            library.add([other, 2000], [entries[11], d2])
    assert e.value.status == _capi.TM_ERROR_INVALID_ARGUMENT
    assert library.sizes() == before and other not in library and 2000 not in library
    with pytest.raises(ValueError):
        library.add([1, 2], [entries[11]])


@needs_dask
def test_worker_errors_come_back_as_the_bindings_exceptions(library, single, queries, entries):
    with tm.Context() as c, c.creature("biped", resolution=40) as m, m.describe("d2") as d2:
        with pytest.raises(tm.Error) as e:
            library.knn(d2, 3)  # refused by each shard's index, with the library's message
    assert e.value.status == _capi.TM_ERROR_INVALID_ARGUMENT and "heat" in e.value.message
    assert e.value.worker in library.placement and "Traceback" in e.value.remote_traceback
    blob = bytearray(entries[10].serialize())
    blob[len(blob) // 2] ^= 0x01
    with pytest.raises(tm.Error) as e:
        library.knn(bytes(blob), 3)
    assert e.value.status in (_capi.TM_ERROR_CORRUPT_DATA, _capi.TM_ERROR_TRUNCATED)
    with pytest.raises(tm.Error) as e:
        library.label(99)
    with pytest.raises(tm.Error) as one:
        single.label(99)
    assert (e.value.status, e.value.message) == (one.value.status, one.value.message)  # "id 99 is not present"
    assert hits(library.knn(queries[0], 2))[0][0] == 10  # still answering


@needs_dask
def test_save_and_load_give_the_same_answers(client, library, single, queries, entries, tmp_path):
    manifest = tmp_path / "library.json"
    assert library.save(manifest) == str(manifest)
    m = json.loads(manifest.read_text())
    assert m["kind"] == "heat" and m["routing"] == ROUTING and m["entries"] == len(entries)
    assert [s["entries"] for s in m["shards"]] == library.sizes()
    files = sorted(os.listdir(tmp_path))
    assert files == sorted(["library.json"] + [s["file"] for s in m["shards"]])  # no temporary left
    for files_on in ("workers", "client"):
        with ShardedLibrary.load(client, manifest, files_on=files_on) as back:
            assert back.sizes() == library.sizes() and back.ids() == library.ids()
            assert back.label(52) == "asset-52"
            for q in queries:
                for k in (1, 7, len(entries) + 1):
                    assert hits(back.knn(q, k)) == hits(single.knn(q, k))
    library.save(manifest, files_on="client")  # saved again: new shard files, the old ones deleted
    m2 = json.loads(manifest.read_text())
    assert sorted(os.listdir(tmp_path)) == sorted(["library.json"] + [s["file"] for s in m2["shards"]])
    assert not set(s["file"] for s in m["shards"]) & set(s["file"] for s in m2["shards"])
    # a manifest whose shards were swapped is refused: each shard checks its ids route to it
    m2["shards"].reverse()
    swapped = tmp_path / "swapped.json"
    swapped.write_text(json.dumps(m2))
    with pytest.raises(ValueError, match="routes to shard"):
        ShardedLibrary.load(client, swapped)
    with pytest.raises(ValueError, match="manifest"):
        ShardedLibrary.load(client, _not_a_manifest(tmp_path))


def _not_a_manifest(folder):
    path = folder / "other.json"
    path.write_text(json.dumps({"format": "something else"}))
    return path


@needs_dask
def test_add_files_describes_each_mesh_on_its_shards_worker(ctx, client, tmp_path):
    paths, sigs = [], {}
    for i, kind in enumerate(("biped", "hand", "octopus", "snake", "table")):
        path = str(tmp_path / ("%s.off" % kind))
        with ctx.creature(kind, seed=3, resolution=40) as m:
            m.save(path)
        with ctx.load_mesh(path) as m:
            sigs[100 + i] = m.describe()
        paths.append(path)
    with ShardedLibrary.create(client, shards=2) as lib:
        seconds = lib.add_files(sorted(sigs), paths, [os.path.basename(p) for p in paths])
        assert sorted(seconds) == sorted({shard_of(i, 2) for i in sigs}) and all(s > 0 for s in seconds.values())
        assert lib.label(101) == "hand.off"
        with one_index(ctx, sigs) as reference:
            with ctx.load_mesh(paths[0]) as m:
                assert hits(lib.query_mesh(m, 5)) == hits(reference.query_mesh(m, 5))
                assert lib.query_mesh(m, 1)[0] == tm.Hit(100, 0.0)  # described there as here
        with pytest.raises(tm.Error) as e:
            lib.add_files([7], [str(tmp_path / "missing.off")])
        assert e.value.status == _capi.TM_ERROR_IO and "missing.off" in e.value.message


@needs_dask
def test_the_example_builds_a_library_of_generated_creatures_and_queries_it(client, ctx, tmp_path, capsys):
    import argparse

    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "examples", "dask_library.py")
    spec = importlib.util.spec_from_file_location("dask_library", path)
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    args = argparse.Namespace(folder=None, shards=2, seeds=1)
    with example.build(client, args) as lib:
        assert len(lib) == 6 and lib.label(0) == "biped1" and lib.label(5) == "table1"
        mesh, name = example.query_mesh(ctx, argparse.Namespace(query=None, folder=None))
        with mesh:
            assert "biped" in name and lib.label(lib.query_mesh(mesh, 1)[0].id) == "biped1"
    assert "built 6 entries" in capsys.readouterr().out


@needs_dask
def test_a_dead_worker_gives_a_clear_error_not_a_hang(client, entries, queries):
    # Last: it kills one of the module's two workers (its nanny starts another, with no shard).
    ids = sorted(entries)
    with ShardedLibrary.create(client, shards=2) as lib:
        lib.add(ids, [entries[i] for i in ids])
        victim = lib.where()[1]
        os.kill(victim["pid"], signal.SIGKILL)
        start = time.monotonic()
        with pytest.raises(ShardLost) as e:
            lib.knn(queries[0], 3)
        assert time.monotonic() - start < 30
        assert "shard 1 of 2" in str(e.value) and victim["worker"] in str(e.value)
        with pytest.raises(ShardLost):
            lib.knn(queries[0], 3)  # and again, at once
