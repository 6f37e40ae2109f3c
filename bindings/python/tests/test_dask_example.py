"""examples/dask_describe.py on a local Dask cluster of two worker processes builds exactly the
index a single process builds (Debian's python3-distributed, installed by scripts/setup.sh --tests)."""

import importlib.util
import os

import pytest

import topomatch as tm

distributed = pytest.importorskip("distributed")
# Debian's tornado and distributed 2022.12 warn about their own event-loop use.
pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")

EXAMPLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "examples", "dask_describe.py")


@pytest.fixture(scope="module")
def example():
    spec = importlib.util.spec_from_file_location("dask_describe", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    root = tmp_path_factory.mktemp("assets")
    with tm.Context() as ctx:
        for kind in ("biped", "quadruped", "hand", "table"):
            os.makedirs(root / kind)
            for seed in (1, 2):
                with ctx.creature(kind, seed=seed, resolution=40) as m:
                    m.save(root / kind / ("%s%d.%s" % (kind, seed, "ply" if seed == 1 else "off")), binary=seed == 1)
    return str(root)


def test_two_worker_processes_build_the_single_process_index(example, folder):
    single, single_stats = example.build_single(folder)
    client = example.local_client(2)
    try:
        # the workers are separate processes: they must find the library by TOPOMATCH_LIBRARY too
        data, stats = example.build_distributed(folder, client)
    finally:
        client.close()
        client.cluster.close()
    assert stats["meshes"] == single_stats["meshes"] == 8
    assert len(stats["workers"]) == 2 and os.getpid() not in stats["workers"]
    assert data == single  # byte-identical: same signatures, same ids, same labels, same tree
    with tm.Context() as ctx, ctx.index_from_bytes(data) as index:
        assert len(index) == 8
        assert index.label(0) == os.path.join("biped", "biped1.ply")
        with ctx.load_mesh(os.path.join(folder, "biped", "biped2.off")) as m:
            hits = index.query_mesh(m, 2)
        assert hits[0].id == 1 and hits[0].distance == 0.0  # itself
        assert index.label(hits[1].id).startswith("biped")


def test_command_line_single_run_writes_the_index(example, folder, tmp_path, capsys):
    out = tmp_path / "assets.tmi"
    assert example.main([folder, "-o", str(out), "--single"]) == 0
    assert "described 8 meshes" in capsys.readouterr().out
    with tm.Context() as ctx, ctx.load_index(out) as index:
        assert list(index.ids()) == list(range(8))
