"""The per-kind links of 0.5.0 through the Python keywords: Mesh.describe's link-only keywords
(bdla_*, mlsd_*, strings_tip_radius_factor, strings_node_spacing_factor) and the distance keywords
of Signature.distance / match and Context.index, each sent as its kind's link and giving what the
shared field of the same meaning gives."""

import ctypes

import pytest

import topomatch as tm
from topomatch import _capi, _core


@pytest.fixture(scope="module")
def ctx():
    with tm.Context() as c:
        yield c


@pytest.fixture(scope="module")
def hands(ctx):
    meshes = [ctx.creature("hand", seed=s, resolution=40) for s in (1, 7)]
    yield meshes
    for m in meshes:
        m.close()


def test_capabilities_list_every_link_type():
    assert tm.capabilities().options_types == tuple(range(_capi.TM_OPTIONS_HEAT_DESCRIBE,
                                                          _capi.TM_OPTIONS_TREESHA_DISTANCE + 1))


def test_link_keywords_send_their_kinds_link():
    o = _core._defaults(_capi.tm_describe_options, "tm_describe_options_init")
    links = _core._describe_fields(o, "bdla", {"seed_count": 3, "bdla_min_final_fraction": 0.2})
    assert [link.type for link in links] == [_capi.TM_OPTIONS_BDLA_DESCRIBE]
    assert o.next == ctypes.addressof(links[0]) and links[0].next is None
    assert (links[0].seed_count, links[0].min_final_fraction, o.seed_count) == (3, 0.2, 3)
    # A shared keyword alone keeps to the shared field.
    o = _core._defaults(_capi.tm_describe_options, "tm_describe_options_init")
    assert _core._describe_fields(o, "bdla", {"seed_count": 3}) == [] and o.next is None

    d, chain = _core._distance_struct({"mlsd_w_s": 0.2}, mlsd_w_t=0.3, heat_spectrum_weight=0.05)
    assert [link.type for link in chain] == [_capi.TM_OPTIONS_HEAT_DISTANCE, _capi.TM_OPTIONS_MLSD_DISTANCE]
    assert d.next == ctypes.addressof(chain[0]) and chain[0].next == ctypes.addressof(chain[1])
    # The link carries the shared fields given in weights, so it replaces nothing by a default.
    assert (chain[1].w_t, chain[1].w_s, d.mlsd_w_t, d.mlsd_w_s) == (0.3, 0.2, 0.5, 0.2)


def test_describe_link_keywords_reach_the_descriptor(hands):
    m = hands[0]
    plain = m.describe("bdla").serialize()
    assert m.describe("bdla", bdla_min_final_fraction=0.3).serialize() == plain  # the default
    assert m.describe("bdla", bdla_min_final_fraction=0.1).serialize() != plain
    assert m.describe("bdla", bdla_distances="fast_marching").serialize() != plain
    mlsd = m.describe("mlsd").serialize()
    assert m.describe("mlsd", mlsd_min_branch_fraction=0.05, mlsd_centre_samples=24,
                      mlsd_noise_filter=True).serialize() == mlsd
    assert m.describe("mlsd", mlsd_min_branch_fraction=0.0).serialize() != mlsd
    cheap = {"strings_sdf_rays": 8, "strings_base_vertices": 32}
    strings = m.describe("strings", **cheap).serialize()
    assert m.describe("strings", strings_tip_radius_factor=3.0, **cheap).serialize() == strings
    assert m.describe("strings", strings_tip_radius_factor=1.5, **cheap).serialize() != strings


def test_bad_describe_link_values_raise_the_librarys_message(hands):
    for options, needle in (({"bdla_min_final_fraction": 2.0}, "tm_bdla_describe_options.min_final_fraction"),
                            ({"mlsd_centre_samples": 0}, "tm_mlsd_describe_options.centre_samples"),
                            ({"strings_node_spacing_factor": -1.0}, "node_spacing_factor")):
        with pytest.raises(tm.Error) as e:
            hands[0].describe("heat", **options)  # checked whatever the kind
        assert e.value.status == _capi.TM_ERROR_INVALID_ARGUMENT
        assert needle in e.value.message
    with pytest.raises(ValueError):
        hands[0].describe("bdla", bdla_distances="geodesic")


@pytest.mark.parametrize("kind, keywords", [
    ("mlsd", {"mlsd_w_t": 0.3, "mlsd_w_s": 0.8}),
    ("mrg", {"mrg_weight": 0.2}),
    ("heat", {"heat_spectrum_weight": 0.05}),
    ("fused", {"fused_strings_weight": 1.5, "fused_heat_exponent": 1.0, "strings_alpha": 0.9}),
])
def test_distance_keywords_give_what_the_shared_fields_give(hands, kind, keywords):
    cheap = {"strings_sdf_rays": 8, "strings_base_vertices": 32} if kind == "fused" else {}
    a, b = (m.describe(kind, **cheap) for m in hands)
    want = a.distance(b, dict(keywords))
    assert want != a.distance(b)
    assert a.distance(b, **keywords) == want
    if kind != "heat":  # heat has no correspondence
        assert a.match(b, **keywords).distance == want


def test_distance_keywords_are_checked(hands):
    a, b = (m.describe("mlsd") for m in hands)
    with pytest.raises(tm.Error) as e:
        a.distance(b, mlsd_w_t=2.0)
    assert "tm_mlsd_distance_options" in e.value.message and "w_t" in e.value.message
    with pytest.raises(TypeError):
        a.distance(b, mlsd_bogus=1.0)
    with pytest.raises(TypeError):
        a.distance(b, {"mlsd_w_t": 0.3}, mlsd_w_t=0.4)


def test_an_index_takes_the_distance_keywords(ctx, hands):
    a, b = (m.describe("heat") for m in hands)
    with ctx.index("heat", heat_spectrum_weight=0.05) as index:
        index.add(1, b)
        hit = index.knn(a, 1)[0]
        assert hit.distance == a.distance(b, heat_spectrum_weight=0.05)
        assert hit.distance != a.distance(b)
        assert index.info()["heat_spectrum_weight"] == 0.05
    with pytest.raises(tm.Error) as e:
        ctx.index("heat", heat_spectrum_weight=-1.0)
    assert "spectrum_weight" in e.value.message
