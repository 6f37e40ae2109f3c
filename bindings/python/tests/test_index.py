"""The metric index through the Python binding: exact results against a brute-force scan."""

import threading

import pytest

import topomatch as tm
from topomatch import _arrays, _capi

CLASSES = ("biped", "quadruped", "hand", "octopus", "snake", "table")


@pytest.fixture(scope="module")
def ctx():
    with tm.Context() as c:
        yield c


@pytest.fixture(scope="module")
def library(ctx):
    """Two poses of each class (ids 10, 11, 20, 21, ...) and a query pose of a biped."""
    sigs = {}
    for i, kind in enumerate(CLASSES):
        for pose in (0, 1):
            with ctx.creature(kind, seed=1 + pose, resolution=40) as m:
                sigs[10 * (i + 1) + pose] = m.describe()
    query_mesh = ctx.creature("biped", seed=9, resolution=40)
    return sigs, query_mesh, query_mesh.describe()


def brute_force(sigs, query):
    return sorted(((query.distance(s), i) for i, s in sigs.items()), key=lambda t: (t[0], t[1]))


@pytest.fixture()
def index(ctx, library):
    sigs, _, _ = library
    idx = ctx.index()
    for i, s in sigs.items():
        idx.add(i, s, label="asset-%d" % i)
    yield idx
    idx.close()


def test_knn_is_exactly_the_brute_force_scan(index, library):
    sigs, _, query = library
    want = brute_force(sigs, query)
    hits, stats = index.knn(query, 5, stats=True)
    assert [(h.distance, h.id) for h in hits] == want[:5]  # same ids, bit-identical distances
    assert hits[0].id in (10, 11)  # the biped poses are nearest
    assert stats.entries == len(sigs) and 1 <= stats.exact_evaluations <= len(sigs)
    assert [(h.distance, h.id) for h in index.knn(query, 100)] == want
    assert index.knn(query, 0) == []


def test_range_is_exactly_the_brute_force_filter(index, library):
    sigs, _, query = library
    want = brute_force(sigs, query)
    radius = (want[3][0] + want[4][0]) / 2
    assert [(h.distance, h.id) for h in index.range(query, radius)] == want[:4]
    assert [(h.distance, h.id) for h in index.range(query, 1e9)] == want


def test_size_ids_labels_contains_and_remove(index, library):
    sigs, _, query = library
    assert len(index) == len(sigs)
    ids = index.ids()
    assert list(ids) == sorted(sigs)
    if _arrays.np is not None:
        assert ids.dtype == _arrays.np.uint64
    assert index.label(21) == "asset-21"
    index.set_label(21, "quadruped/2.obj")
    assert index.label(21) == "quadruped/2.obj"
    assert 10 in index and 99 not in index
    nearest = index.knn(query, 1)[0].id
    index.remove(nearest)
    assert nearest not in index and len(index) == len(sigs) - 1
    assert nearest not in [h.id for h in index.knn(query, 100)]
    with pytest.raises(tm.Error) as e:
        index.remove(nearest)
    assert e.value.status == _capi.TM_ERROR_OUT_OF_RANGE
    with pytest.raises(tm.Error) as e:
        index.add(30, sigs[10])  # 30 is present
    assert e.value.status == _capi.TM_ERROR_INVALID_ARGUMENT and "30" in e.value.message
    index.rebuild()
    assert [(h.distance, h.id) for h in index.knn(query, 100)] == [t for t in brute_force(sigs, query)
                                                                      if t[1] != nearest]
    with pytest.raises(ValueError):
        index.add(-1, sigs[10])
    with pytest.raises(TypeError):
        index.add(5, "not a signature")


def test_serialised_index_answers_the_same_and_corruption_is_caught(ctx, index, library, tmp_path):
    _, _, query = library
    data = index.serialize()
    with ctx.index_from_bytes(data) as back:
        assert back.knn(query, 12) == index.knn(query, 12)
        assert back.label(30) == "asset-30"
    path = tmp_path / "assets.tmi"
    index.save(path)
    with ctx.load_index(path) as back:
        assert back.knn(query, 12) == index.knn(query, 12)
    bad = bytearray(data)
    bad[len(bad) // 2] ^= 0x01
    with pytest.raises(tm.Error) as e:
        ctx.index_from_bytes(bytes(bad))
    assert e.value.status in (_capi.TM_ERROR_CORRUPT_DATA, _capi.TM_ERROR_TRUNCATED)
    with pytest.raises(tm.Error) as e:
        ctx.index_from_bytes(data[: len(data) // 3])
    assert e.value.status in (_capi.TM_ERROR_CORRUPT_DATA, _capi.TM_ERROR_TRUNCATED)


def test_add_batch_reports_progress_and_cancels_all_or_nothing(ctx, library):
    sigs, _, query = library
    seen = []
    with ctx.index(num_threads=2, progress=lambda f, stage: seen.append((f, stage)) and False) as idx:
        idx.add_batch(list(sigs), list(sigs.values()))
        assert len(idx) == len(sigs) and seen and all(0 <= f <= 1 for f, _ in seen)
        assert [(h.distance, h.id) for h in idx.knn(query, 3)] == brute_force(sigs, query)[:3]
    with ctx.index(progress=lambda f, stage: True) as idx:
        with pytest.raises(tm.Error) as e:
            idx.add_batch(list(sigs), list(sigs.values()))
        assert e.value.status == _capi.TM_ERROR_CANCELLED and len(idx) == 0

    def boom(f, stage):
        raise RuntimeError("from the progress callback")

    with ctx.index(progress=boom) as idx:
        with pytest.raises(RuntimeError, match="from the progress callback"):
            idx.add_batch(list(sigs), list(sigs.values()))
        assert len(idx) == 0
    with ctx.index() as idx:
        with pytest.raises(ValueError):
            idx.add_batch([1, 2], [sigs[10]])


def test_query_mesh_describes_then_searches(index, library):
    _, mesh, query = library
    assert index.query_mesh(mesh, 4) == index.knn(query, 4)


def test_query_mesh_takes_the_heat_options(index, library):
    _, mesh, query = library
    assert index.query_mesh(mesh, 4, heat_times=7, heat_quantiles=10) == index.knn(query, 4)
    with pytest.raises(tm.Error) as e:
        index.query_mesh(mesh, 4, heat_times=0)
    assert e.value.status == _capi.TM_ERROR_INVALID_ARGUMENT and "times must be in [1, 64]" in e.value.message


def test_queries_from_many_threads_agree(index, library):
    _, _, query = library
    want = index.knn(query, 6)
    got, errors = [], []

    def work():
        try:
            for _ in range(5):
                got.append(index.knn(query, 6))
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == [] and len(got) == 20 and all(g == want for g in got)


def test_index_outlives_a_closed_context(library):
    sigs, _, query = library
    c = tm.Context()
    idx = c.index()
    idx.add(1, sigs[10])
    c.close()
    assert idx.knn(query, 1)[0].id == 1
    idx.close()


def test_progress_callback_of_describe_can_cancel(ctx):
    stages = []
    with ctx.creature("hand", resolution=40) as m:
        s = m.describe("bdla", progress=lambda f, stage: stages.append(stage) and False)
        assert len(s) > 0 and stages
        with pytest.raises(tm.Error) as e:
            m.describe(progress=lambda f, stage: True)
        assert e.value.status == _capi.TM_ERROR_CANCELLED


def test_info_reports_entries_memory_and_weights(index, library):
    sigs, _, _ = library
    info = index.info()
    assert info["entries"] == len(sigs)
    assert info["tree_depth"] >= 1
    assert info["signature_bytes"] > 0 and info["index_bytes"] > 0
    assert abs(sum(info["weights"]) - 1.0) < 1e-12
    assert info["leaf_size"] == 16


def test_chosen_weights_come_back_and_a_built_index_verifies(ctx, library):
    sigs, _, query = library
    with ctx.index(weights=(0.25, 0.25, 0.25, 0.25), leaf_size=2) as idx:
        for i, s in sigs.items():
            idx.add(i, s)
        assert idx.info()["weights"] == (0.25, 0.25, 0.25, 0.25)
        idx.verify()  # a tree with internal nodes, every stored distance recomputed
        got = [(h.distance, h.id) for h in idx.knn(query, 3)]
        want = sorted(((query.distance(s, weights=(0.25, 0.25, 0.25, 0.25)), i) for i, s in sigs.items()))[:3]
        assert got == want
