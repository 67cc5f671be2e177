"""OpenCASCADE (gmsh) solid of a tooth sector lofted through its exact transverse sections, for
every gear type.

Each section becomes one closed wire: circle arcs (``occ.addCircleArc``) for the bore / rim,
root, fillet and tip segments, lines for the sector sides and chamfers, and interpolating
splines (``occ.addSpline``) through the exact flank points.  ``occ.addThruSections`` (smooth,
not ruled) lofts the wires into one volume with one B-spline face per section segment plus
the two planar end faces.  The lofted flank faces are open patches (no seam, no pole) because
each flank is one edge of every wire.

OCC's smooth loft approximates all its stations by one B-spline (degree up to 8) along z, which
cannot follow sections that kink along z: where the section dict lists such stations
(``loft_breaks``) the runs of stations between them are lofted separately, as open shells that
share the wires of the break stations, and sewn into one volume with the two end planes (a
segment is then one face per run).

Faces are classified afterwards by sampling each face and finding the nearest section
segment (a KD-tree over the section points), so the result does not depend on the order in
which OpenCASCADE returns them.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from geometry.errors import GeometryError

GROUPS = ("drive_flank", "coast_flank", "tip", "root", "bore", "rim", "sides", "ends")


def _add_wire(occ, sec, k, order, scale=1.0):
    """Curves of station k as one closed wire (coordinates times ``scale``); returns the wire tag."""
    seg, cen = sec["segments"], sec["arc_centres"]
    kinds = sec["kinds"]
    extrapolated = bool(np.any(sec.get("extrapolated", False)))
    # junction points shared by consecutive segments
    first = {nm: seg[nm][k, 0] * scale for nm in order}
    junction = {}
    for nm in order:
        x, y, z = first[nm]
        junction[nm] = occ.addPoint(float(x), float(y), float(z))
    curves = []
    for i, nm in enumerate(order):
        p0 = junction[nm]
        p1 = junction[order[(i + 1) % len(order)]]
        kind = kinds[nm]
        pts = seg[nm][k] * scale
        if extrapolated and kind in ("arc0", "arc"):
            kind = "spline"          # continued shapes: arc end points need not be equidistant
        if kind in ("arc0", "arc"):
            c = cen[nm][k] * scale
            pc = occ.addPoint(float(c[0]), float(c[1]), float(c[2]))
            curves.append(occ.addCircleArc(p0, pc, p1))
        elif kind == "line":
            curves.append(occ.addLine(p0, p1))
        else:
            mid = [occ.addPoint(float(x), float(y), float(z)) for x, y, z in pts[1:-1]]
            curves.append(occ.addSpline([p0] + mid + [p1]))
    return occ.addWire(curves, checkClosed=True)


def _polyline_distance(P, Q):
    """Distance of points P (n, 2) to the polyline Q (m, 2)."""
    A, B = Q[:-1], Q[1:]
    AB = B - A
    den = np.maximum(np.sum(AB * AB, -1), 1e-300)
    t = np.clip(np.einsum("nmi,mi->nm", P[:, None] - A[None], AB) / den, 0.0, 1.0)
    X = A[None] + t[..., None] * AB[None]
    return np.min(np.linalg.norm(P[:, None] - X, axis=-1), axis=1)


def _breaks(sec):
    """The interior stations at which the loft is split (``sec["loft_breaks"]``), sorted."""
    K = len(sec["z"])
    return sorted({int(k) for k in sec.get("loft_breaks", ()) if 0 < int(k) < K - 1})


def _end_curve_segment(gmsh, sec, s, tol_end, scale):
    """Section segment of a lofted face from its edges in the end planes of its piece (the section
    curves of the first and last station, and of the stations the loft is split at): the segment
    whose polyline there is nearest their points, or None if the face has no edge in such a plane."""
    order = sec["order"]
    K = len(sec["z"])
    z_end = {k: sec["z"][k] * scale for k in (0, K - 1, *_breaks(sec))}
    score = np.zeros(len(order))
    found = False
    t = np.linspace(0.2, 0.8, 5)
    for _, c in gmsh.model.getBoundary([(2, s)], combined=False, oriented=False):
        lo, hi = gmsh.model.getParametrizationBounds(1, abs(c))
        X = np.asarray(gmsh.model.getValue(1, abs(c), list(lo[0] + t * (hi[0] - lo[0])))).reshape(-1, 3)
        for k, zk in z_end.items():
            if np.all(np.abs(X[:, 2] - zk) < tol_end):
                found = True
                score += [np.max(_polyline_distance(X[:, :2], sec["segments"][nm][k, :, :2] * scale)) for nm in order]
    return order[int(np.argmin(score))] if found else None


def classify_faces(gmsh, sec, surfaces, tol_end, scale=1.0):
    """Group name of each surface tag.

    A lofted face is the section segment whose curve at the first / last station of its piece
    (:func:`loft`) is its edge in that plane (:func:`_end_curve_segment`); a face with no such edge (one that OCC split
    between stations) goes to the nearest segment of its sample points (majority).  The segment
    points are ``sec["classify_segments"]`` if given (e.g. sampled at more z than the lofted
    stations, where a twisted section moves across short segments between them).  (The nearest-
    point vote alone put the short root fillets of the 0.05 m_n designs into the flank groups.)
    """
    order = sec["order"]
    pts, lab = [], []
    for j, nm in enumerate(order):
        P = sec.get("classify_segments", sec["segments"])[nm].reshape(-1, 3) * scale
        pts.append(P)
        lab.append(np.full(len(P), j))
    tree = cKDTree(np.concatenate(pts))
    lab = np.concatenate(lab)
    z0, z1 = sec["z"][0] * scale, sec["z"][-1] * scale
    out = {}
    g = np.linspace(0.2, 0.8, 4)
    for s in surfaces:
        lo, hi = gmsh.model.getParametrizationBounds(2, s)
        U, V = np.meshgrid(lo[0] + g * (hi[0] - lo[0]), lo[1] + g * (hi[1] - lo[1]), indexing="ij")
        X = np.asarray(gmsh.model.getValue(2, s, np.stack([U.ravel(), V.ravel()], -1).ravel())).reshape(-1, 3)
        if np.all(np.abs(X[:, 2] - z0) < tol_end) or np.all(np.abs(X[:, 2] - z1) < tol_end):
            out[s] = ("ends", None)
            continue
        nm = _end_curve_segment(gmsh, sec, s, tol_end, scale)
        if nm is None:
            _, idx = tree.query(X)
            nm = order[np.bincount(lab[idx], minlength=len(order)).argmax()]
        out[s] = (sec["names"][nm], nm)
    return out


def loft(sec: dict, which: str, max_degree: int = -1, scale: float = 1.0) -> dict:
    """Loft a tooth sector's transverse sections into one OCC volume in the current
    (initialised) gmsh model.

    ``sec``: the sections of a gear type (the keys of
    :func:`geometry.circular_arc.solids.tooth_sections`: ``order``, ``segments``, ``arc_centres``,
    ``z``, ``names``, ``kinds`` {segment: 'arc0' / 'arc' / 'line' / 'spline'}, optionally
    ``groups`` (the group names), ``classify_segments``, ``exact_z_range``, ``loft_breaks`` (interior
    stations where the sections kink along z: the loft is split there, see the module docstring)).

    The caller owns gmsh (``gmsh.initialize()`` and ``gmsh.model.add(...)`` done); the model
    is synchronised on return.  Body frame of the member; coordinates are the sections' metres
    times ``scale`` (1000 for a solid in millimetres, the unit OpenCASCADE's STEP writer declares).

    Returns
    -------
    dict
        ``volume``: tag of the (single) volume; ``surfaces``: {group: [surface tags]} with the
        groups drive_flank, coast_flank, tip (tip + chamfers), root (root + fillets), bore
        (pinion) or rim (gear), sides, ends; ``exact_z_range``: (z_min, z_max) [m] of the part
        of the face where the flanks are exact (the whole face except at a crossed-axes gear
        face end continued along the helix); ``segments``: {section segment: [surface tags]};
        ``sections``: the section dict used.
    """
    import gmsh  # heavy (the OCC kernel): imported by what builds a solid
    occ = gmsh.model.occ
    order = sec["order"]
    K = len(sec["z"])
    cuts = [0, *_breaks(sec), K - 1]
    if len(cuts) > 2:        # the model's entities before this loft (what it leaves unused is removed)
        occ.synchronize()
        before = {d: {t for _, t in gmsh.model.getEntities(d)} for d in (0, 1, 2)}
    wires = [_add_wire(occ, sec, k, order, scale) for k in range(K)]
    if len(cuts) == 2:
        out = occ.addThruSections(wires, makeSolid=True, makeRuled=False, maxDegree=max_degree)
        vols = [t for d, t in out if d == 3]
    else:
        faces = []
        for a, b in zip(cuts[:-1], cuts[1:]):
            out = occ.addThruSections(wires[a:b + 1], makeSolid=False, makeRuled=False, maxDegree=max_degree)
            faces += [t for d, t in out if d == 2]
        faces += [occ.addPlaneSurface([wires[0]]), occ.addPlaneSurface([wires[-1]])]
        vols = [occ.addVolume([occ.addSurfaceLoop(faces, sewing=True)])]
        # the sewn loop holds copies of the pieces' faces and edges: the originals would be meshed
        # on their own, on the volume's points (gmsh: "mesh edges from different curves share nodes")
        occ.synchronize()
        used = {(d, abs(t)) for d, t in gmsh.model.getBoundary([(3, vols[0])], combined=False, oriented=False,
                                                               recursive=True)}
        faces_v = [t for _, t in gmsh.model.getBoundary([(3, vols[0])], combined=False, oriented=False)]
        used |= {(2, abs(t)) for t in faces_v}
        used |= {(1, abs(t)) for _, t in gmsh.model.getBoundary([(2, f) for f in faces_v], combined=False,
                                                                oriented=False)}
        for d in (2, 1, 0):
            occ.remove([(d, t) for _, t in gmsh.model.getEntities(d) if t not in before[d] and (d, t) not in used])
    occ.synchronize()
    if len(vols) != 1:
        raise GeometryError(f"{which}: the loft gave {len(vols)} volumes, expected 1")
    vol = vols[0]
    # drop the construction curves/points not used by the volume
    _, surf = gmsh.model.getAdjacencies(3, vol)
    cls = classify_faces(gmsh, sec, [int(s) for s in surf], tol_end=1e-7 * scale, scale=scale)
    group_names = sec.get("groups", ("drive_flank", "coast_flank", "tip", "root",
                                     "bore" if which == "pinion" else "rim", "sides", "ends"))
    groups = {g: [] for g in group_names}
    segs = {nm: [] for nm in order}
    for s, (g, nm) in cls.items():
        groups[g].append(s)
        if nm is not None:
            segs[nm].append(s)
    return {"volume": vol, "surfaces": groups, "segments": segs, "sections": sec, "scale": scale,
            "exact_z_range": sec.get("exact_z_range", (float(sec["z"][0]), float(sec["z"][-1])))}


def occ_mass(vol: int) -> float:
    """Volume [m^3] of an OCC volume (gmsh.model.occ.getMass)."""
    import gmsh
    return float(gmsh.model.occ.getMass(3, vol))


@dataclass(frozen=True)
class ToothSolid:
    """A tooth solid built in the current gmsh model: what every gear type's
    :meth:`geometry.tooth_pair.ToothPair.tooth_solid` returns.

    Attributes
    ----------
    volume_tag : int
        gmsh tag of the (single) OCC volume.
    surface_tags : dict
        Surface group -> list of gmsh surface tags: ``drive_flank``, ``coast_flank``, ``tip``,
        ``root``, the clamped group (``bore`` or ``rim``), ``sides``, ``ends`` and any further
        groups of the gear type (the involute ring's ``flanks``).
    segment_tags : dict
        Section segment name -> its surface tags ({} where the faces are not traced to segments).
    sections : dict
        The transverse sections the solid was lofted through (``z`` [m] the stations, ...).
    exact_z_range_m : (float, float)
        Axial range [m] of the face over which the flanks are exact (the whole face except at a
        crossed-axes gear's face end continued along the helix).
    """

    volume_tag: int
    surface_tags: dict
    segment_tags: dict
    sections: dict
    exact_z_range_m: tuple

    @classmethod
    def from_loft(cls, built: dict) -> "ToothSolid":
        """From the dict of :func:`loft` (``volume``, ``surfaces``, ``segments``, ``sections``,
        ``exact_z_range``)."""
        return cls(volume_tag=int(built["volume"]), surface_tags=built["surfaces"], segment_tags=built["segments"],
                   sections=built["sections"], exact_z_range_m=tuple(built["exact_z_range"]))
