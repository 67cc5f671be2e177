"""A coupling body whose loft from the tca's fine sections makes gmsh's surface mesh cross
itself is lofted from the member's own coarse sections at the same element size
(ltca.coupling._body); any other meshing failure is raised as it is.

The member is a stand-in: an annular sector of a ring (gmsh OCC), clamped on its bore, whose
``multi_tooth_solid`` fails as gmsh does on the default gear's tooth spaces when it is asked to
build from sections. Checked: which loft was meshed, the element size kept, and the clamp."""
import math

import numpy as np
import pytest

from fem.mesh import MeshingError
from ltca import coupling

CROSSING = "Invalid boundary mesh (overlapping facets) on surface 12 surface 14"


class RingSector:
    """A 60 deg sector of a ring, bore 20 mm, tip 30 mm, 10 mm thick; built from ``sections``
    it fails with ``failure`` (as the default gear's 9-tooth loft from the tca's sections did)."""

    def __init__(self, failure):
        self.failure, self.asked = failure, []

    def member_size(self, which):
        return 0.020, 0.030

    def multi_tooth_solid(self, which, neighbours, sections=None):
        import gmsh  # heavy (the OCC kernel): imported by what builds a solid
        self.asked.append(sections)
        if sections is not None:
            raise MeshingError("generate", self.failure)
        occ = gmsh.model.occ
        outer = occ.addCylinder(0, 0, 0, 0, 0, 0.010, 0.030, angle=math.pi / 3)
        inner = occ.addCylinder(0, 0, -0.001, 0, 0, 0.012, 0.020, angle=math.pi / 3)
        out, _ = occ.cut([(3, outer)], [(3, inner)])
        occ.synchronize()
        return out[0][1], []


def _near():
    a = np.linspace(0.1, 0.9, 5)
    return np.stack([0.03 * np.cos(a), 0.03 * np.sin(a), np.full(5, 0.005)], 1)


def test_a_loft_from_the_tca_sections_that_crosses_itself_is_lofted_from_its_own_at_the_same_size():
    pytest.importorskip("gmsh")
    pair = RingSector(CROSSING)
    body, n_dofs, h = coupling._body(pair, "gear", 1, 0.006, _near(), 2.06e11, 0.3, "scipy", sections="fine")
    assert pair.asked == ["fine", None]
    assert h == 0.006
    assert n_dofs == 3 * body.mesh.doflocs.shape[1]
    r = np.hypot(*body.mesh.doflocs[:2])
    assert r.min() == pytest.approx(0.020, abs=1e-9)
    body.free_memory()


def test_any_other_meshing_failure_is_raised():
    pytest.importorskip("gmsh")
    pair = RingSector("Could not recover boundary mesh: error 2")
    with pytest.raises(MeshingError, match="recover"):
        coupling._body(pair, "gear", 1, 0.006, _near(), 2.06e11, 0.3, "scipy", sections="fine")
    assert pair.asked == ["fine"]
