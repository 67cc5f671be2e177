"""A tooth gmsh cannot mesh ends the stiffness stage with a bad-input error naming the [mesh] keys
to change (pipeline.py turns it into exit code 2), never with a dead process or a traceback.

gmsh reports a failure through its Python API as ``Exception(<its last error>)`` (General.
AbortOnError = 2, the API's setting). The failure is injected there, in the pinion's 3D
meshing, with the message gmsh's Delaunay mesher gives when it cannot recover a boundary; the
stage runs inline (no executor), as with ``--jobs 1``. The abort the project once saw
(gmsh's high-order optimiser throwing "Failed to reach critical value ... ScaledJac" inside an
OpenMP region) cannot recur: that optimiser is no longer called (fem/mesh.py).
"""
import pickle

import pytest

from conftest import write_variant
from design.errors import DesignError
from design.loader import load_design
from design.view import view
from fem import stiffness_stage
from fem.mesh import MeshingError, mesh_finer_while_self_crossing
from runner import registry
from runner.cache import Cache
from runner.context import StageContext

COARSE = {("mesh", "contact_size_factor"): "3.0", ("mesh", "size_max_mm"): "6.0", ("fe", "positions"): "3",
          ("fe", "engagement_deg"): "100.0"}
GMSH_ERROR = "Invalid boundary mesh (overlapping facets) on surface 12 surface 14"


def test_meshing_error_survives_a_worker_process():
    exc = pickle.loads(pickle.dumps(MeshingError("generate", GMSH_ERROR)))
    assert (exc.stage, exc.detail) == ("generate", GMSH_ERROR)


def test_a_tooth_gmsh_cannot_mesh_is_a_design_error_naming_the_mesh_keys(tmp_path, monkeypatch):
    gmsh = pytest.importorskip("gmsh")
    calls = []

    def failing_generate(dim=3):
        calls.append(dim)
        raise Exception(GMSH_ERROR)

    monkeypatch.setattr(gmsh.model.mesh, "generate", failing_generate)
    path = write_variant(tmp_path, COARSE, name="coarse")
    design = load_design(path)
    stage = registry.get("stiffness")
    ctx = StageContext("stiffness", "k", Cache(tmp_path / "cache"), quiet=True)
    with pytest.raises(DesignError) as info:
        stiffness_stage.compute(view(design, stage), {}, ctx)
    assert calls == [3]                                   # failed in the pinion, the first body
    msg = str(info.value)
    assert str(path) in msg
    for text in ("[mesh]", "the pinion", GMSH_ERROR, "generate step", "contact_size_factor = 3 (allowed 0.05 to 20)",
                 "size_max_mm = 6 (allowed 0.1 to 100)", "growth = 0.5"):
        assert text in msg, text
    assert not list((tmp_path / "cache").rglob("*.pkl"))   # nothing of the failing item was stored


def test_a_self_crossing_surface_mesh_is_retried_finer_and_other_failures_are_not():
    sizes = []

    def crossing_above(limit, message="generate: Invalid boundary mesh (overlapping facets) on surface 12"):
        def mesh_at(h):
            sizes.append(h)
            if h > limit:
                raise MeshingError("generate", message)
            return f"mesh at {h:g}"
        return mesh_at

    assert mesh_finer_while_self_crossing(crossing_above(0.3), 1.0, 4, 0.5) == ("mesh at 0.25", 0.25)
    assert sizes == [1.0, 0.5, 0.25]
    assert mesh_finer_while_self_crossing(crossing_above(0.01), 1.0, 3, 0.5) == (None, 0.125)
    with pytest.raises(MeshingError, match="ScaledJac"):      # not a self-crossing: no retry
        mesh_finer_while_self_crossing(crossing_above(0.3, "order: Failed to reach critical value ScaledJac"),
                                       1.0, 4, 0.5)
