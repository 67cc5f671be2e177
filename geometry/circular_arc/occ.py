"""The circular-arc tooth sector as an OpenCASCADE solid (:func:`geometry.occ.loft` of its exact
transverse sections), its deviation from the exact flank, and its STEP / STL export.

Where a crossed-axes gear flank does not reach mid-depth near one face end, the sections
there are a C1 helical continuation (see :func:`geometry.circular_arc.solids.tooth_sections`);
all circular segments are then splines through their points (their continued end points are
not exactly equidistant from a centre) and the flank face is exact only for z in
``exact_z_range``.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from geometry.circular_arc import solids as _solids
from geometry.circular_arc.pair_geometry import GearPairGeometry
from geometry.circular_arc.trimesh_solid import tooth_trimesh
from geometry.errors import GeometryError
from geometry.occ import loft, occ_mass  # noqa: F401  (occ_mass: the volume of a built solid)


#: OCC model units per metre of the exported solids: millimetres, the unit OpenCASCADE's STEP
#: writer declares and the one CAD and printing tools assume for STL (which has no unit field)
EXPORT_SCALE = 1e3


def tooth_occ(gp: GearPairGeometry, which: str, n_sections: int = 33, n_profile: int = 25,
              sections: dict | None = None, max_degree: int = -1, scale: float = 1.0) -> dict:
    """Build the tooth sector of ``which`` as one OCC volume in the current gmsh model
    (:func:`geometry.occ.loft`); ``sections`` of :func:`geometry.circular_arc.solids.tooth_sections`
    may be passed to avoid recomputing them.  Coordinates in metres times ``scale`` (1: metres,
    the FE's unit; ``EXPORT_SCALE``: millimetres)."""
    sec = sections if sections is not None else _solids.tooth_sections(gp, which, n_sections, n_profile)
    if "kinds" not in sec:
        sec = dict(sec, kinds=_solids.KINDS)
    return loft(sec, which, max_degree, scale=scale)


def flank_deviation(gp: GearPairGeometry, which: str, built: dict, flank: str = "drive_flank",
                    n_check: int | None = None) -> dict:
    """Distance between the OCC solid and exact flank points halfway between the stations.

    The exact points come from the sections at 2 n - 1 stations (the odd ones are midway
    between the lofted stations, where the loft interpolation error is largest); only points
    on the exact part of the flank are used (not the relief, not extrapolated stations).
    Distances are to the flank face and its neighbours (fillet, chamfer): the face boundary
    between the lofted stations is itself interpolated, so an exact end point midway can lie
    just across it on the tangent fillet / chamfer face.

    Returns dict with max_m, rms_m, n (points), the distances ``d`` [m], and
    ``max_interior_m`` over the points off the two profile ends, measured to the flank face only.
    """
    import gmsh
    sec = built["sections"]
    K = len(sec["z"])
    fine = built.get("_fine_sections")
    if fine is None:                 # cached in ``built`` for the other flank
        fine = _solids.tooth_sections(gp, which, 2 * K - 1, len(sec["segments"]["flank_lo"][0]),
                                      fillet=sec["radii"]["fillet"], root_mode=sec["root_mode"])
        built["_fine_sections"] = fine
    side = sec["drive_side"] if flank == "drive_flank" else ("lo" if sec["drive_side"] == "hi" else "hi")
    nm = "flank_" + side
    P = fine["segments"][nm][1::2]
    ex = fine["exact"][nm][1::2].copy()
    z0, z1 = sec.get("exact_z_range", (sec["z"][0], sec["z"][-1]))
    zm = fine["z"][1::2]
    ex &= ((zm > z0) & (zm < z1))[:, None]         # between two complete (exact) stations
    interior = np.zeros_like(ex)
    interior[:, 1:-1] = True
    X, inner = P[ex], interior[ex]
    if n_check is not None and len(X) > n_check:
        pick = np.linspace(0, len(X) - 1, n_check).astype(int)
        X, inner = X[pick], inner[pick]
    if len(X) == 0:
        raise GeometryError(f"{which}: no exact {flank} points to check")
    own = built["surfaces"][flank]
    near = [t for s in ("fillet_" + side, "chamfer_" + side) for t in built["segments"].get(s, ())]
    scale = built.get("scale", 1.0)

    def dist(tags, Q):                 # [m], whatever unit the solid was built in
        d = np.full(len(Q), np.inf)
        for t in tags:
            Y = np.asarray(gmsh.model.getClosestPoint(2, t, (Q * scale).ravel())[0]).reshape(-1, 3) / scale
            d = np.minimum(d, np.linalg.norm(Y - Q, axis=-1))
        return d
    d_own = dist(own, X)
    d = np.minimum(d_own, dist(near, X))
    return {"max_m": float(d.max()), "rms_m": float(np.sqrt(np.mean(d ** 2))), "n": int(len(d)), "d": d,
            "max_interior_m": float(d_own[inner].max()) if inner.any() else float("nan")}


def export(gp: GearPairGeometry, which: str, path, n_sections: int = 33, n_profile: int = 25,
           sections: dict | None = None) -> Path:
    """Write the tooth sector to ``path`` in millimetres: ``.stl`` (trimesh surface; STL has no
    unit field, and CAD and printing tools read it as mm) or ``.step``/``.stp`` (OCC solid built in
    mm; OpenCASCADE's writer declares ``SI_UNIT(.MILLI.,.METRE.)``).

    ``sections`` may be passed from :func:`geometry.circular_arc.solids.tooth_sections` to avoid recomputing them.
    """
    path = Path(path)
    suf = path.suffix.lower()
    if suf == ".stl":
        mesh = tooth_trimesh(gp, which, n_sections, n_profile, sections=sections)
        mesh.vertices = mesh.vertices * EXPORT_SCALE
        mesh.export(str(path))
        return path
    if suf in (".step", ".stp"):
        import gmsh
        own = not gmsh.isInitialized()
        if own:
            gmsh.initialize(["-noenv"], interruptible=False)
            gmsh.option.setNumber("General.Terminal", 0)
        try:
            gmsh.model.add(f"{which}_tooth")
            tooth_occ(gp, which, n_sections, n_profile, sections=sections, scale=EXPORT_SCALE)
            gmsh.write(str(path))
            gmsh.model.remove()
        finally:
            if own:
                gmsh.finalize()
        return path
    raise ValueError(f"unknown export suffix {path.suffix!r}: use .stl, .step or .stp")
