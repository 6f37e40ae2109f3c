"""Behaviour of the Python binding against the real library (TOPOMATCH_LIBRARY)."""

import ctypes
import gc
import math
import struct
import threading
import weakref

import pytest

import topomatch as tm
from topomatch import _arrays, _capi, _core

TETRA_OFF = b"OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"
# A unit cube as 12 outward triangles.
CUBE_POSITIONS = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
CUBE_TRIANGLES = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7), (0, 1, 5), (0, 5, 4), (1, 2, 6), (1, 6, 5),
                  (2, 3, 7), (2, 7, 6), (3, 0, 4), (3, 4, 7)]


@pytest.fixture(params=["numpy", "plain"])
def arrays(request, monkeypatch):
    """Runs a test once with numpy and once as if numpy were absent."""
    if request.param == "numpy":
        if _arrays.np is None:
            pytest.skip("numpy is not installed")
    else:
        monkeypatch.setattr(_arrays, "np", None)
    return request.param


@pytest.fixture(scope="module")
def ctx():
    with tm.Context() as c:
        yield c


@pytest.fixture(scope="module")
def creatures(ctx):
    """Two poses of a biped and one table, described once for the module."""
    meshes = [ctx.creature("biped", seed=1, resolution=48), ctx.creature("biped", seed=2, resolution=48),
              ctx.creature("table", seed=1, resolution=48)]
    return meshes, [m.describe("bdla") for m in meshes]  # the kind with features and a flow


def test_library_version_is_the_bindings_header_version():
    assert tm.version() == _capi.HEADER_VERSION
    assert tm.version_string() == "%d.%d.%d" % _capi.HEADER_VERSION
    assert tm.status_string(_capi.TM_ERROR_TRUNCATED) == "TM_ERROR_TRUNCATED"
    assert tm.status_string(9999) == "TM_UNKNOWN"


def test_options_init_is_told_the_bindings_sizeof_and_writes_nothing_past_it():
    import ctypes
    from topomatch import _core
    for cls, init in [(_capi.tm_mesh_options, "tm_mesh_options_init"),
                      (_capi.tm_describe_options, "tm_describe_options_init"),
                      (_capi.tm_index_options, "tm_index_options_init")]:
        o = _core._defaults(cls, init)
        assert o.struct_size == ctypes.sizeof(cls)
    assert _core._defaults(_capi.tm_describe_options, "tm_describe_options_init").seed_count == 4

    # An older binding's struct (the first release's describe options) followed by canary bytes.
    class V1(ctypes.Structure):
        _fields_ = [("struct_size", ctypes.c_uint32), ("kind", ctypes.c_int32), ("seed_count", ctypes.c_uint32),
                    ("normal_angle_threshold_deg", ctypes.c_double)]
    buf = ctypes.create_string_buffer(b"\xab" * 256, 256)
    lib = _core.lib()
    assert lib.tm_describe_options_init(ctypes.cast(buf, ctypes.POINTER(_capi.tm_describe_options)),
                                        ctypes.sizeof(V1)) == _capi.TM_OK
    assert buf.raw[ctypes.sizeof(V1):] == b"\xab" * (256 - ctypes.sizeof(V1))
    v1 = V1.from_buffer_copy(buf.raw[:ctypes.sizeof(V1)])
    assert (v1.struct_size, v1.kind, v1.seed_count) == (ctypes.sizeof(V1), _capi.TM_SIGNATURE_HEAT, 4)

    # Too small: refused, nothing written, the message is the context-free one.
    buf = ctypes.create_string_buffer(b"\xab" * 64, 64)
    status = lib.tm_mesh_options_init(ctypes.cast(buf, ctypes.POINTER(_capi.tm_mesh_options)), 8)
    assert status == _capi.TM_ERROR_INVALID_ARGUMENT
    assert buf.raw == b"\xab" * 64
    assert b"tm_mesh_options: struct_size 8" in lib.tm_context_last_error(None)


def test_mesh_from_bytes_reports_counts_genus_and_area(ctx, arrays):
    with ctx.mesh_from_bytes(TETRA_OFF, "off") as m:
        info = m.info
        assert (info.vertex_count, info.face_count, info.edge_count) == (4, 4, 6)
        assert info.genus == 0 and info.euler_characteristic == 2 and info.component_count == 1
        assert info.surface_area == pytest.approx(1.5 + math.sqrt(3) / 2)
        assert info.bbox_min == (0, 0, 0) and info.bbox_max == (1, 1, 1)
        positions, triangles = m.positions, m.indices
        if arrays == "numpy":
            assert positions.shape == (4, 3) and positions.dtype == _arrays.np.float64
            assert triangles.shape == (4, 3) and triangles.dtype == _arrays.np.uint32
            positions, triangles = positions.tolist(), triangles.tolist()
        assert sorted(tuple(p) for p in positions) == [(0, 0, 0), (0, 0, 1), (0, 1, 0), (1, 0, 0)]
        assert len(triangles) == 4 and all(0 <= i < 4 for t in triangles for i in t)


def test_create_mesh_from_sequences_gives_a_closed_cube(ctx, arrays):
    with ctx.create_mesh(CUBE_POSITIONS, CUBE_TRIANGLES) as m:
        info = m.info
        assert (info.vertex_count, info.face_count, info.genus, info.boundary_loop_count) == (8, 12, 0, 0)
        assert info.surface_area == pytest.approx(6.0)
        assert info.faces_flipped == 0


def test_create_mesh_reads_an_interleaved_float32_buffer_in_place(ctx):
    np = _arrays.np
    if np is None:
        pytest.skip("numpy is not installed")
    # position + normal per vertex, as an engine's vertex buffer holds them: stride 24 bytes
    vb = np.zeros((8, 6), dtype=np.float32)
    vb[:, :3] = CUBE_POSITIONS
    vb[:, 3:] = 7.0  # must be ignored
    ib = np.array(CUBE_TRIANGLES, dtype=np.uint32)
    view = vb[:, :3]
    assert view.strides == (24, 4)
    with ctx.create_mesh(view, ib) as a, ctx.create_mesh(CUBE_POSITIONS, CUBE_TRIANGLES) as b:
        assert np.array_equal(a.positions, b.positions)
        assert np.array_equal(a.indices, b.indices)
        assert a.info.surface_area == pytest.approx(6.0)


def test_errors_carry_status_and_the_librarys_message(ctx, tmp_path):
    with pytest.raises(tm.Error) as e:
        ctx.mesh_from_bytes(b"OFF\n", "off")
    assert e.value.status == _capi.TM_ERROR_TRUNCATED and e.value.status_name == "TM_ERROR_TRUNCATED"
    assert "line 1" in e.value.message and str(e.value).startswith("TM_ERROR_TRUNCATED: ")
    with pytest.raises(tm.Error) as e:
        ctx.create_mesh(CUBE_POSITIONS, [(0, 1, 8)])
    assert e.value.status == _capi.TM_ERROR_OUT_OF_RANGE and "8" in e.value.message
    with pytest.raises(tm.Error) as e:
        ctx.create_mesh([(0, 0, 0), (1, 0, float("nan")), (0, 1, 0)], [(0, 1, 2)])
    assert e.value.status == _capi.TM_ERROR_NON_FINITE
    with pytest.raises(tm.Error) as e:
        ctx.create_mesh(CUBE_POSITIONS, [0, 1, 2, 3])
    assert e.value.status == _capi.TM_ERROR_INVALID_ARGUMENT and "3" in e.value.message
    with pytest.raises(tm.Error) as e:
        ctx.load_mesh(tmp_path / "missing.off")
    assert e.value.status == _capi.TM_ERROR_IO and "missing.off" in e.value.message
    with pytest.raises(tm.Error) as e:
        ctx.creature("biped", resolution=5)
    assert e.value.status == _capi.TM_ERROR_INVALID_ARGUMENT and e.value.message


def test_bad_python_arguments_are_refused_before_the_call(ctx):
    with pytest.raises(ValueError):
        ctx.create_mesh(CUBE_POSITIONS, [(0, 1, -1)])
    with pytest.raises(ValueError):
        ctx.create_mesh(CUBE_POSITIONS, [(0, 1, 2 ** 32)])
    with pytest.raises(TypeError):
        ctx.create_mesh(CUBE_POSITIONS, [(0, 1, 2.5)])
    with pytest.raises(ValueError):
        ctx.create_mesh([(0, 0), (1, 0), (0, 1)], [(0, 1, 2)])
    with pytest.raises(ValueError):
        ctx.mesh_from_bytes(TETRA_OFF, "gltf")
    with pytest.raises(TypeError):
        ctx.mesh_from_bytes(TETRA_OFF, weld_vertices_typo=1)
    with ctx.mesh_from_bytes(TETRA_OFF) as m:
        with pytest.raises(TypeError):
            m.describe().distance(m)


def test_geodesics_agree_with_the_farthest_pair(ctx, arrays):
    with ctx.creature("snake", seed=3, resolution=48) as m:
        (v0, v1), d = m.farthest_pair()
        assert v0 != v1 and d > 0
        edge = m.geodesic_distance(v0, method="dijkstra")
        assert edge[v0] == 0 and edge[v1] == pytest.approx(d)
        assert max(edge) == pytest.approx(d)  # v1 is the farthest from v0
        fm = m.geodesic_distance([v0], method="fast_marching")
        assert 0.85 * d < fm[v1] <= d  # edge paths are longer than true geodesics
        assert len(fm) == m.vertex_count
        g = m.integral_geodesic([v0, v1])
        assert len(g) == 2 and all(x > 0 for x in g)
        c = m.surface_centre()
        assert 0 <= c.vertex < m.vertex_count and c.evaluations > 0
        assert c.integral_geodesic <= min(g) + 1e-12  # the centre minimises G


def test_same_class_is_nearer_and_distance_is_symmetric(creatures):
    _, (a, b, t) = creatures
    same, other = a.distance(b), a.distance(t)
    assert 0 < same < other
    assert b.distance(a) == pytest.approx(same, rel=1e-12)
    assert a.distance(a) == pytest.approx(0, abs=1e-12)
    weighted = a.distance(b, weights=(0.25, 0.25, 0.25, 0.25))
    assert weighted > 0 and weighted != pytest.approx(same)
    with pytest.raises(tm.Error) as e:
        a.distance(b, weights={"w_geodesic": 2.0})
    assert e.value.status == _capi.TM_ERROR_INVALID_ARGUMENT


def test_match_flow_moves_all_the_mass_at_the_distance(creatures):
    _, (a, b, _) = creatures
    m = a.match(b)
    assert m.distance == pytest.approx(a.distance(b), rel=1e-12)
    assert sum(f.mass for f in m.flow) == pytest.approx(1.0, abs=1e-9)
    assert sum(f.mass * f.cost for f in m.flow) == pytest.approx(m.distance, rel=1e-9)
    assert all(0 <= f.source < len(a) and 0 <= f.target < len(b) for f in m.flow)
    assert [f.mass for f in m.flow] == sorted((f.mass for f in m.flow), reverse=True)


def test_features_and_vertex_regions(creatures, arrays):
    meshes, (a, _, _) = creatures
    features = a.features
    assert len(features) == a.feature_count >= 5  # a biped has at least its five tips
    assert sum(f.weight for f in features) == pytest.approx(1.0, abs=1e-9)
    assert {f.kind for f in features} <= {"point", "ring"} and "point" in {f.kind for f in features}
    regions = a.vertex_regions()
    assert len(regions) == meshes[0].vertex_count
    for f in features:
        if f.kind == "point":
            assert regions[f.vertex] == f.region


def test_strings_kind_describes_matches_and_round_trips(ctx, creatures):
    meshes, _ = creatures
    a, b, t = (m.describe("strings") for m in meshes)
    assert a.kind == "strings"
    same, other = a.distance(b), a.distance(t)
    assert 0 < same < other
    assert b.distance(a) == same and a.distance(a) == 0
    assert a.distance(b, weights={"strings_alpha": 0.0}) != same
    tips = a.features
    assert len(tips) == a.feature_count >= 4 and all(f.kind == "point" for f in tips)
    assert sum(f.weight for f in tips) == pytest.approx(1.0, abs=1e-12)
    m = a.match(b)
    assert m.distance == same and 1 <= len(m.flow) <= len(tips)
    again = meshes[0].describe("strings", strings_sdf_rays=12, strings_cone_angle_deg=90.0)
    assert again.distance(a) > 0
    with pytest.raises(tm.Error) as e:
        meshes[0].describe("strings", strings_base_vertices=0)
    assert e.value.status == _capi.TM_ERROR_INVALID_ARGUMENT


def test_serialised_signature_round_trips_and_corruption_is_caught(ctx, creatures, tmp_path):
    _, (a, b, _) = creatures
    data = a.serialize()
    assert isinstance(data, bytes) and 100 < len(data) < 100000
    with ctx.signature_from_bytes(data) as c:
        assert c.distance(a) == pytest.approx(0, abs=1e-12)
        assert c.distance(b) == pytest.approx(a.distance(b), rel=1e-12)
        assert c.serialize() == data
        with pytest.raises(tm.Error) as e:
            c.vertex_regions()
        assert e.value.status == _capi.TM_ERROR_INVALID_ARGUMENT and "regions" in e.value.message
    bad = bytearray(data)
    bad[len(bad) // 2] ^= 0x40
    with pytest.raises(tm.Error) as e:
        ctx.signature_from_bytes(bytes(bad))
    assert e.value.status == _capi.TM_ERROR_CORRUPT_DATA
    with pytest.raises(tm.Error) as e:
        ctx.signature_from_bytes(data[:20])
    assert e.value.status in (_capi.TM_ERROR_TRUNCATED, _capi.TM_ERROR_CORRUPT_DATA)
    path = tmp_path / "a.tms"
    a.save(path)
    with ctx.load_signature(path) as c:
        assert c.serialize() == data


def test_mesh_save_and_load_round_trip(ctx, tmp_path):
    with ctx.create_mesh(CUBE_POSITIONS, CUBE_TRIANGLES) as m:
        for name, binary in (("c.ply", True), ("c.off", False), ("c.stl", True)):
            m.save(tmp_path / name, binary=binary)
            with ctx.load_mesh(tmp_path / name) as back:
                assert (back.info.vertex_count, back.info.face_count) == (8, 12)
                assert back.info.surface_area == pytest.approx(6.0)


def test_closed_objects_refuse_use_and_close_is_idempotent(ctx):
    m = ctx.mesh_from_bytes(TETRA_OFF)
    m.close()
    m.close()
    assert m.closed
    with pytest.raises(ValueError):
        m.info
    c = tm.Context()
    c.close()
    with pytest.raises(ValueError):
        c.mesh_from_bytes(TETRA_OFF)


def test_context_outlives_its_objects_whatever_the_order(tmp_path):
    c = tm.Context()
    handle = weakref.ref(c._handle)
    m = c.creature("hand", resolution=40)
    s = m.describe()
    c.close()  # the C context must stay until m and s are gone
    del c
    gc.collect()
    assert handle() is not None
    assert s.distance(s) == pytest.approx(0, abs=1e-12) and m.info.face_count > 0
    m.close()
    assert handle() is not None
    s.close()
    assert handle() is None  # freed deterministically, as soon as the last object closed


def test_garbage_collection_in_any_order_including_cycles():
    for order in range(3):
        c = tm.Context()
        handle = weakref.ref(c._handle)
        m = c.mesh_from_bytes(TETRA_OFF)
        s = c.creature("table", resolution=40).describe()
        m.partner, s.partner = s, m  # a reference cycle through both objects
        objs = [c, m, s]
        for i in (order, (order + 1) % 3, (order + 2) % 3):
            objs[i] = None
        del c, m, s, objs
        gc.collect()
        assert handle() is None


def test_last_error_is_per_thread_on_a_shared_context(ctx):
    failures = []

    def worker(data, fmt, status, needle):
        for _ in range(30):
            try:
                ctx.mesh_from_bytes(data, fmt).close()
                failures.append("no error")
            except tm.Error as e:
                if e.status != status or needle not in e.message:
                    failures.append("%s: %s" % (e.status_name, e.message))

    threads = [threading.Thread(target=worker, args=(b"OFF\n", "off", _capi.TM_ERROR_TRUNCATED, "line 1")),
               threading.Thread(target=worker, args=(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "off",
                                                     _capi.TM_ERROR_OUT_OF_RANGE, "7"))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert failures == []


def test_describing_from_threads_gives_the_single_thread_bytes(ctx):
    meshes = [ctx.creature(kind, seed=5, resolution=40) for kind in ("biped", "octopus", "quadruped")]
    expected = [m.describe().serialize() for m in meshes]
    got = [None] * len(meshes)

    def work(i):
        got[i] = meshes[i].describe().serialize()

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(meshes))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert got == expected


def test_log_callback_receives_errors():
    messages = []
    with tm.Context(log=lambda level, msg: messages.append((level, msg)), log_level="error") as c:
        with pytest.raises(tm.Error):
            c.mesh_from_bytes(b"OFF\n", "off")
    assert messages and messages[0][0] == _capi.TM_LOG_ERROR and "TM_ERROR_TRUNCATED" in messages[0][1]


def test_mrg_kind_describes_compares_and_lists_its_finest_nodes(ctx):
    a, b = (ctx.creature("hand", seed=s, resolution=40) for s in (1, 2))
    sa = a.describe("mrg", mrg_resolution=5)
    sb = b.describe("mrg", mrg_resolution=5)
    assert sa.kind == "mrg"
    assert sa.distance(sa) == 0.0
    d = sa.distance(sb)
    assert 0 < d < 1 and d == sb.distance(sa)
    assert sa.distance(sb, {"mrg_weight": 1.0}) != d
    nodes = sa.features
    assert len(nodes) >= 32  # at least one node per interval of 2^5
    assert sum(f.weight for f in nodes) == pytest.approx(1.0, abs=1e-12)
    assert [f.region for f in nodes] == sorted(f.region for f in nodes)
    with ctx.signature_from_bytes(sa.serialize()) as c:
        assert c.distance(sa) == 0.0 and c.serialize() == sa.serialize()
    with pytest.raises(tm.Error) as e:
        sa.distance(a.describe("mrg"))  # resolution 6 against 5
    assert e.value.status == _capi.TM_ERROR_INVALID_ARGUMENT


def test_fused_kind_is_the_emd_plus_the_weighted_strings_distance_times_the_heat_factor(ctx):
    a, b = (ctx.creature("quadruped", seed=s, resolution=40) for s in (1, 2))
    fa, fb = a.describe("fused"), b.describe("fused")
    assert fa.kind == "fused"
    assert fa.distance(fa) == 0.0
    emd = a.describe("bdla").distance(b.describe("bdla"))
    strings = a.describe("strings").distance(b.describe("strings"))
    ha, hb = a.describe("heat"), b.describe("heat")
    assert ha.kind == "heat" and ha.distance(ha) == 0.0 and ha.distance(hb) > 0.0
    heat = ha.distance(hb)
    assert fa.distance(fb) == pytest.approx((emd + 0.4 * strings) * heat ** 0.5, rel=1e-12)
    assert fa.distance(fb, {"fused_heat_exponent": 0.0}) == pytest.approx(emd + 0.4 * strings, rel=1e-12)
    assert fa.distance(fb, {"fused_strings_weight": 0.0, "fused_heat_exponent": 0.0}) == pytest.approx(emd, rel=1e-12)
    assert len(fa.features) == len(a.describe("bdla").features)
    with ctx.signature_from_bytes(fa.serialize()) as c:
        assert c.kind == "fused" and c.distance(fa) == 0.0 and c.serialize() == fa.serialize()
    with pytest.raises(tm.Error) as e:
        fa.distance(fb, {"fused_strings_weight": -1.0})
    assert e.value.status == _capi.TM_ERROR_INVALID_ARGUMENT
    with pytest.raises(tm.Error) as e:
        fa.distance(fb, {"fused_heat_exponent": -1.0})
    assert e.value.status == _capi.TM_ERROR_INVALID_ARGUMENT


def test_heat_kind_adds_the_weighted_spectrum_term(ctx):
    a, b = (ctx.creature("biped", seed=s, resolution=40) for s in (1, 2))
    ha, hb = a.describe("heat"), b.describe("heat")
    with_spectrum = ha.distance(hb)
    quantiles = ha.distance(hb, {"heat_spectrum_weight": 0.0})
    assert 0.0 < quantiles < with_spectrum
    # The term is linear in its weight: weight 0.008 (the default) and 0.016 differ by it once more.
    assert ha.distance(hb, {"heat_spectrum_weight": 0.016}) == pytest.approx(2 * with_spectrum - quantiles, rel=1e-12)
    raw = ha.serialize()
    assert raw[4] == 3  # format version 3: the heat descriptor with its eigenvalues
    with ctx.signature_from_bytes(raw) as c:
        assert c.kind == "heat" and c.distance(ha) == 0.0 and c.serialize() == raw
    with pytest.raises(tm.Error) as e:
        ha.distance(hb, {"heat_spectrum_weight": -1.0})
    assert e.value.status == _capi.TM_ERROR_INVALID_ARGUMENT


def _u32(raw, offset):
    return int.from_bytes(raw[offset:offset + 4], "little")


def test_heat_options_reach_the_descriptor_through_the_chained_link(ctx):
    with ctx.creature("hand", resolution=40) as m:
        raw = m.describe("heat", heat_times=4, heat_quantiles=5, heat_spectrum=12).serialize()
        # The saved heat form: kind, quantiles, times at offsets 8, 12, 16, the spectrum count at 24.
        assert (_u32(raw, 8), _u32(raw, 12), _u32(raw, 16), _u32(raw, 24)) == (_capi.TM_SIGNATURE_HEAT, 5, 4, 12)
        # The times follow as doubles: the first and last are the range asked for.
        times = struct.unpack_from("<4d", raw, 28)
        assert times[0] == pytest.approx(10 ** -2.2, rel=1e-12) and times[-1] == pytest.approx(10 ** 0.2, rel=1e-12)
        narrow = m.describe("heat", heat_times=4, heat_min_time=0.01, heat_max_time=1.0).serialize()
        times = struct.unpack_from("<4d", narrow, 28)
        assert times[0] == pytest.approx(0.01, abs=1e-15) and times[-1] == pytest.approx(1.0, abs=1e-15)
        # heat_eigenpairs travels in the link too (the link replaces the shared field).
        assert m.describe("heat", heat_eigenpairs=30).serialize() != m.describe("heat").serialize()


def test_heat_options_at_their_defaults_change_nothing(ctx):
    d = _core._defaults(_capi.tm_heat_describe_options, "tm_heat_describe_options_init")
    assert (d.struct_size, d.type, d.next) == (ctypes.sizeof(d), _capi.TM_OPTIONS_HEAT_DESCRIBE, None)
    defaults = {"heat_eigenpairs": d.eigenpairs, "heat_times": d.times, "heat_min_time": d.min_time,
                "heat_max_time": d.max_time, "heat_quantiles": d.quantiles, "heat_spectrum": d.spectrum}
    assert defaults == {"heat_eigenpairs": 60, "heat_times": 7, "heat_min_time": pytest.approx(10 ** -2.2),
                        "heat_max_time": pytest.approx(10 ** 0.2), "heat_quantiles": 10, "heat_spectrum": 20}
    with ctx.creature("hand", resolution=40) as m:
        plain = m.describe("heat").serialize()
        assert m.describe("heat", **defaults).serialize() == plain
        assert m.describe("heat", heat_times=7).serialize() == plain
        # The fused kind's heat part takes them as well.
        assert m.describe("fused", **defaults).serialize() == m.describe("fused").serialize()
        assert m.describe("fused", heat_quantiles=5).serialize() != m.describe("fused").serialize()


def test_bad_heat_options_raise_the_librarys_message(ctx):
    with ctx.creature("hand", resolution=40) as m:
        for options, needle in (({"heat_times": 0}, "times must be in [1, 64]"),
                                ({"heat_spectrum": 60}, "spectrum must be below eigenpairs"),
                                ({"heat_min_time": 0.0}, "min_time")):
            with pytest.raises(tm.Error) as e:
                m.describe("heat", **options)
            assert e.value.status == _capi.TM_ERROR_INVALID_ARGUMENT
            assert needle in e.value.message, e.value.message
        # Unknown keywords and the raw chain pointer are still refused before any call.
        for bad in ({"heat_time": 4}, {"next": 0}, {"heat_bogus": 1}):
            with pytest.raises(TypeError, match="unknown describe option"):
                m.describe("heat", **bad)
