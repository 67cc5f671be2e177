"""Tooth solids: exact sections, watertight trimesh, one OCC volume, volumes, flank deviation, export.

References are independent of the code under test: the helicoid property of the pinion
(sections are rotated copies, never used by the section code), a closest-point solve on the
analytic flank surface (Gauss-Newton on geometry.circular_arc.surfaces.flank) for points sampled on the
OCC faces, the section-area integral (Simpson) against the OCC mass and the trimesh volume.
"""
import math

import numpy as np
import pytest

import presets  # tests/presets.py: the shipped designs as GearPairGeometry
from geometry.circular_arc import solids
from geometry.polygons import section_volume, shoelace_area
from geometry.circular_arc.trimesh_solid import tooth_trimesh
from geometry.circular_arc import occ as gocc
from geometry.circular_arc.feasibility import max_addendum1
from geometry.errors import GeometryError
from geometry.circular_arc.surfaces import flank, pinion_centre_angle

gmsh = pytest.importorskip("gmsh")
trimesh = pytest.importorskip("trimesh")


def _with_large_fillets(make):
    """The shipped pair with 0.3 m_n root fillets, the solids these tests were written on (the
    design files now have 0.05 m_n; with it the face classifier of geometry/occ.py puts the small
    pinion fillet face into the drive-flank group, see docs/solids.md)."""
    def made():
        mn = make().normal_module
        return make(fillet1=0.3 * mn, fillet2=0.3 * mn)
    return made


def _p1():
    return _with_large_fillets(presets.p1)()


def _feasible_hx2():
    """HX2 with the pinion addendum lowered below the pointed-tooth limit if needed."""
    gp = _with_large_fillets(presets.hx2)()
    hmax = max_addendum1(gp)
    if gp.addendum1 > hmax:      # pointed: lower below the limit
        gp = gp.with_(addendum1=hmax - 0.1 * gp.normal_module)
    return gp


CASES = {
    "hx2-pinion": (_feasible_hx2, "pinion"),
    "p1-pinion": (_p1, "pinion"),
    "p1-gear": (_p1, "gear"),
    "hx2-gear": (_feasible_hx2, "gear"),
}


def _case(key):
    make, which = CASES[key]
    return make(), which


_SEC = {}


def sections(key, n_sections=33, n_profile=25):
    k = (key, n_sections, n_profile)
    if k not in _SEC:
        gp, which = _case(key)
        _SEC[k] = solids.tooth_sections(gp, which, n_sections, n_profile)
    return _SEC[k]


_OCC = {}


def built(key, gmsh_session):
    """OCC solid of a case in its own gmsh model (built once per module)."""
    if key not in _OCC:
        gp, which = _case(key)
        gmsh.model.add(key)
        b = gocc.tooth_occ(gp, which, sections=sections(key))
        _OCC[key] = (b, key)
    gmsh.model.setCurrent(key)
    return _OCC[key][0]


# ---------------------------------------------------------------- sections
def test_pinion_sections_are_a_helicoid():
    """Every pinion section is the first one rotated by (z - z0) / p; centre line gamma0 + z / p."""
    gp = _p1()
    s = sections("p1-pinion")
    p = gp.lead_param1
    L = s["loop"]
    for k in (8, 16, 32):
        a = (s["z"][k] - s["z"][0]) / p
        c, sn = math.cos(a), math.sin(a)
        rot = L[0, :, :2] @ np.array([[c, -sn], [sn, c]]).T
        assert np.abs(rot - L[k, :, :2]).max() < 1e-9
    expect = pinion_centre_angle(gp) + s["z"] / p
    assert np.abs(np.angle(np.exp(1j * (s["centre_angle"] - expect)))).max() < 1e-9


@pytest.mark.parametrize("key", list(CASES))
def test_section_topology(key):
    s = sections(key)
    gp, which = _case(key)
    pitch = 2 * math.pi / solids.member_data(gp, which)["z"]
    # consecutive segments share their end points, loops are counter-clockwise
    for a, b in zip(s["order"], s["order"][1:] + s["order"][:1]):
        assert np.abs(s["segments"][a][:, -1] - s["segments"][b][:, 0]).max() < 1e-12
    assert np.all(shoelace_area(s["loop"]) > 0)
    # sector sides are one pitch apart
    lo, hi = s["segments"]["side_lo"][:, 0, :2], s["segments"]["side_hi"][:, -1, :2]
    ang = np.angle((hi[:, 0] + 1j * hi[:, 1]) / (lo[:, 0] + 1j * lo[:, 1]))
    assert np.allclose(ang, pitch, atol=1e-12)
    # flank sample radii between root and tip
    r = s["radii"]
    for nm in ("flank_lo", "flank_hi"):
        rad = np.hypot(*s["segments"][nm][..., :2].transpose(2, 0, 1))
        assert rad.min() > r["r_root"] and rad.max() < r["r_tip"]


def test_pointed_pinion_is_rejected():
    gp = presets.p1(thickness1=0.35)       # 0.6 mm thinner at the pitch circle: flanks cross below the tip
    with pytest.raises(GeometryError, match="pointed"):
        solids.tooth_sections(gp, "pinion", 5)


# ---------------------------------------------------------------- trimesh
@pytest.mark.parametrize("key", list(CASES))
def test_trimesh_closed_and_volume(key):
    s = sections(key, 65)
    gp, which = _case(key)
    m = tooth_trimesh(gp, which, sections=s)
    assert m.is_watertight and m.is_winding_consistent
    assert m.volume > 0
    # against the section-area integral: piecewise-linear sides between stations (chord error
    # of the twisted sections, ~ (twist per step)^2 / 8) bound the difference
    v_ref = section_volume(s)
    assert abs(m.volume / v_ref - 1) < 1e-3


# ---------------------------------------------------------------- OCC
@pytest.mark.parametrize("key", list(CASES))
def test_occ_single_volume_groups_and_mass(key, gmsh_session):
    b = built(key, gmsh_session)
    assert len(gmsh.model.getEntities(3)) == 1
    g = b["surfaces"]
    inner = "bore" if "pinion" in key else "rim"
    for name in ("drive_flank", "coast_flank", "tip", "root", inner, "sides", "ends"):
        assert len(g[name]) > 0, name
    # one face per run of stations between the loft breaks (geometry.occ.loft), no seam on the
    # contact flank (FE): the HX2 gear in 4 runs (breaks where the relief start crosses mid-depth
    # and at the trimmed station), the others in 1
    runs = len(b["sections"].get("loft_breaks", ())) + 1
    assert runs == (4 if key == "hx2-gear" else 1)
    assert len(g["drive_flank"]) == runs
    assert runs <= len(g["coast_flank"]) <= 2 * runs     # OCC may split the 168-deg twisted coast flank of HX2
    assert len(g["ends"]) == 2 and len(g["sides"]) == 2 * runs
    _, faces = gmsh.model.getAdjacencies(3, b["volume"])
    assert sorted(int(f) for f in faces) == sorted(t for v in g.values() for t in v)
    # a closed shell: every edge of the volume bounds exactly two of its faces (the runs sewn)
    edges = [abs(e) for f in faces for _, e in gmsh.model.getBoundary([(2, int(f))], combined=False, oriented=False)]
    assert set(np.unique(edges, return_counts=True)[1]) == {2}
    # OCC mass vs Simpson over stations of section areas with a finer profile sampling, at twice
    # the stations (the gear's face ends change shape along z: Simpson over the 33 lofted stations
    # is itself 7e-5 off on HX2 with the carried coast flank, 65 stations 0.5e-5)
    gp, which = _case(key)
    fine = solids.tooth_sections(gp, which, 65, 193)
    v_ref = section_volume(fine)
    assert abs(gocc.occ_mass(b["volume"]) / v_ref - 1) < 5e-5


def test_gear_relief_starts_where_the_exact_tangent_reaches_the_steepness_limit():
    """The HX2 gear's drive relief starts between the u grid points (it jumped by a grid step
    from station to station) and continues the exact flank's tangent there.  Reference: the
    tangent of the exact transverse curve by central differences of points solved on the
    analytic surface (transverse_flank.transverse_curve), not the normals the start is found from."""
    from geometry.circular_arc.transverse_flank import transverse_curve
    gp, which = _case("hx2-gear")
    drive, _, _ = solids._carried_flanks(gp, which, 33, 1.4, 0.01)
    u = drive.u_ext
    assert np.abs(np.round(u / 0.01) * 0.01 - u).max() > 1e-3          # off the grid
    assert np.abs(np.diff(u, 2)).max() < 1e-3                          # smooth along z (a grid step was 1e-2)
    h = 1e-5
    P = np.stack([transverse_curve(gp, drive.name, drive.z[k:k + 1], np.array([u[k] - h, u[k], u[k] + h]))[1][0]
                  for k in range(len(u))])
    assert np.abs(P[:, 1, :2] - drive.xy_s).max() < 1e-10              # the relief starts on the exact curve
    t_ref = (P[:, 2, :2] - P[:, 0, :2]) / (2 * h)
    cross = t_ref[:, 0] * drive.dxy_s[:, 1] - t_ref[:, 1] * drive.dxy_s[:, 0]
    sin = cross / (np.linalg.norm(t_ref, axis=-1) * np.linalg.norm(drive.dxy_s, axis=-1))
    assert np.abs(sin).max() < 1e-6                                    # along the exact tangent (C1)


def _closest_on_surface(gp, name, X, th0, u0, iters=30):
    """Independent reference: Gauss-Newton for min |flank(theta, u) - X| over (theta, u)."""
    th, u = th0.copy(), u0.copy()
    h = 1e-6
    for _ in range(iters):
        r, _ = flank(gp, name, th, u)
        rt = (flank(gp, name, th + h, u)[0] - flank(gp, name, th - h, u)[0]) / (2 * h)
        ru = (flank(gp, name, th, u + h)[0] - flank(gp, name, th, u - h)[0]) / (2 * h)
        e = r - X
        J = np.stack([rt, ru], -1)                          # (n, 3, 2)
        JtJ = np.einsum("nki,nkj->nij", J, J)
        g = np.einsum("nki,nk->ni", J, e)
        d = np.linalg.solve(JtJ, g[..., None])[..., 0]
        th, u = th - d[:, 0], u - d[:, 1]
        if np.abs(d).max() < 1e-12:
            break
    r, _ = flank(gp, name, th, u)
    return np.linalg.norm(r - X, axis=-1), u


@pytest.mark.parametrize("key", ["hx2-pinion", "p1-gear", "hx2-gear"])
def test_occ_drive_flank_on_analytic_surface(key, gmsh_session):
    """Points of the OCC drive-flank face lie on the analytic surface (< 2 um)."""
    gp, which = _case(key)
    b = built(key, gmsh_session)
    s = b["sections"]
    X = []
    for tag in b["surfaces"]["drive_flank"]:        # one face per run of stations (geometry.occ.loft)
        lo, hi = gmsh.model.getParametrizationBounds(2, tag)
        g = np.linspace(0.03, 0.97, 9)
        U, V = np.meshgrid(lo[0] + g * (hi[0] - lo[0]), lo[1] + g * (hi[1] - lo[1]), indexing="ij")
        X.append(np.asarray(gmsh.model.getValue(2, tag, np.stack([U.ravel(), V.ravel()], -1).ravel())).reshape(-1, 3))
    X = np.concatenate(X)
    # only the exact stations (not the helical continuation at a crossed-axes gear face end)
    z0, z1 = s["exact_z_range"]
    h = s["z"][1] - s["z"][0]
    X = X[(X[:, 2] > z0 + h) & (X[:, 2] < z1 - h)]
    assert len(X) > 20
    name = solids.member_data(gp, which)["drive"]
    # starting guesses from a coarse grid of the analytic surface
    tg, ug = np.meshgrid(np.linspace(-4, 4, 161), np.linspace(-1.2, 1.2, 49), indexing="ij")
    R, _ = flank(gp, name, tg, ug)
    ok = np.isfinite(R[..., 0])
    from scipy.spatial import cKDTree
    _, i = cKDTree(R[ok]).query(X)
    d, u = _closest_on_surface(gp, name, X, tg[ok][i], ug[ok][i])
    # only points on the exact part of the flank (the relief of a trimmed gear flank is not)
    if not s["relief"].any():
        assert np.nanmax(d) < 2e-6
    else:
        assert np.nanmedian(d) < 2e-6


#: The HX2 gear's loft at its face ends (33 stations, 65 check stations: the slow tier) followed its
#: exact flanks to only 19.7 um (drive, last interval, r 80.5-81.6 mm) and 26 um (coast, first
#: interval) until the sections stopped kinking along z where they need not and the loft was split
#: where they must (geometry.occ.loft, ``loft_breaks``): the relief start lay on the u grid and
#: jumped from station to station (now solved between grid points, transverse_flank._Flank._junction);
#: the mid-depth angle the coast follows turns from the envelope's to the relief's where the relief
#: start crosses mid-depth (C1 along z); a station trimmed below the chamfer start lies 11 um below its
#: neighbours. Now 1.7 um / 0.2 um (the design's 0.05 m_n fillets: 2.1 / 0.2 um); the default gear
#: 1.2 / 0.7 um (0.3 / 2.9 um in one piece), HX1's 0.6 / 0.06 um (2.4 / 5.9 um).


# the HX2 gear runs in the slow tier (65 loft-check stations)
@pytest.mark.parametrize("key", [pytest.param(k, marks=pytest.mark.slow) if k == "hx2-gear" else k for k in CASES])
def test_occ_flank_deviation_midway(key, gmsh_session):
    gp, which = _case(key)
    b = built(key, gmsh_session)
    dev = gocc.flank_deviation(gp, which, b, "drive_flank", n_check=300)
    # the FE stage projects flank nodes onto the analytic surface and takes gaps from it, so the
    # loft need not be exact; the HX2 gear's limit is the 5 um (it reads 1.7 um)
    assert dev["n"] >= 100 and dev["max_m"] < (5e-6 if key == "hx2-gear" else 2e-6)
    dev = gocc.flank_deviation(gp, which, b, "coast_flank", n_check=300)
    # the gear's coast follows the drive flank's twist, which turns from the envelope's to the
    # relief's where the relief start crosses mid-depth: a loft break there (0.2 um on HX2)
    assert dev["max_m"] < (5e-6 if key == "hx2-gear" else 2e-6)


# ---------------------------------------------------------------- export
def _step_box(path, unit):
    """Bounding box and volume of a STEP file read by OpenCASCADE (gmsh's importer) converting
    to ``unit`` ("M" or "MM": Geometry.OCCTargetUnit, which reads the file's declared unit)."""
    gmsh.option.setString("Geometry.OCCTargetUnit", unit)
    try:
        gmsh.model.add("step_read_" + unit)
        gmsh.model.occ.importShapes(str(path))
        gmsh.model.occ.synchronize()
        vols = gmsh.model.getEntities(3)
        assert len(vols) == 1
        box = np.array(gmsh.model.occ.getBoundingBox(3, vols[0][1]))
        v = gmsh.model.occ.getMass(3, vols[0][1])
        corners = np.array([gmsh.model.getValue(0, t, []) for _, t in gmsh.model.getEntities(0)])
        gmsh.model.remove()
    finally:
        gmsh.option.setString("Geometry.OCCTargetUnit", "")
    return box[:3], box[3:], v, np.hypot(corners[:, 0], corners[:, 1])


def test_stl_and_step_round_trip_in_millimetres(tmp_path, gmsh_session):
    """STL and STEP hold millimetres: the STEP read back by a unit-aware reader (OpenCASCADE
    converting to metres, then to millimetres) gives the tooth's extent from the design: the
    face width along the axis, the bore and the tip radius (the section corners)."""
    gp = _p1()
    stl = gocc.export(gp, "pinion", tmp_path / "pinion.stl", n_sections=17)
    m = trimesh.load(str(stl))
    ref = tooth_trimesh(gp, "pinion", 17)
    assert m.is_watertight and abs(m.volume / (ref.volume * 1e9) - 1) < 1e-6      # mm^3
    zr = (gp.face_centre1 - gp.face_width1 / 2, gp.face_centre1 + gp.face_width1 / 2)
    assert m.bounds[:, 2] == pytest.approx(np.array(zr) * 1e3, abs=1e-5)     # float32 in STL
    step = gocc.export(gp, "pinion", tmp_path / "pinion.step", n_sections=17)
    assert "SI_UNIT(.MILLI.,.METRE.)" in step.read_text()
    lo_m, hi_m, v_m, r_m = _step_box(step, "M")
    lo_mm, hi_mm, v_mm, r_mm = _step_box(step, "MM")
    # axial extent: the face width, in metres and in millimetres (OCC's box adds its tolerance)
    assert (lo_m[2], hi_m[2]) == pytest.approx(zr, abs=1e-6)
    assert (lo_mm[2], hi_mm[2]) == pytest.approx(np.array(zr) * 1e3, abs=1e-3)
    # radial extent: the section corners lie on the bore and on the tip circle
    assert (r_m.min(), r_m.max()) == pytest.approx((gp.bore_radius1, gp.tip_radius1), abs=1e-9)
    assert (r_mm.min(), r_mm.max()) == pytest.approx((gp.bore_radius1 * 1e3, gp.tip_radius1 * 1e3), abs=1e-6)
    assert v_mm == pytest.approx(v_m * 1e9, rel=1e-9)
    gmsh.model.add("step_ref")
    b = gocc.tooth_occ(gp, "pinion", 17, scale=gocc.EXPORT_SCALE)
    v_ref = gocc.occ_mass(b["volume"]) / gocc.EXPORT_SCALE ** 3
    gmsh.model.remove()
    assert abs(v_m / v_ref - 1) < 1e-9
    assert abs(v_ref / ref.volume - 1) < 2e-3


@pytest.mark.parametrize("key", ["p1-pinion", "hx2-gear"])
def test_occ_volume_meshes_with_positive_jacobians(key, gmsh_session):
    """Check 8 of geometry-model.md: a (coarse, linear) tet mesh of the solid is valid."""
    gp, which = _case(key)
    gmsh.model.add(key + "-mesh")
    gocc.tooth_occ(gp, which, sections=sections(key))
    gmsh.option.setNumber("Mesh.MeshSizeMax", 1.5e-3)
    gmsh.option.setNumber("Mesh.MeshSizeMin", 0.2e-3)
    try:
        gmsh.model.mesh.generate(3)
        _, tags, _ = gmsh.model.mesh.getElements(3)
        assert sum(len(t) for t in tags) > 1000
        _, det, _ = gmsh.model.mesh.getJacobians(4, [0.25, 0.25, 0.25])
        assert det.min() > 0
    finally:
        gmsh.option.setNumber("Mesh.MeshSizeMax", 1e22)
        gmsh.option.setNumber("Mesh.MeshSizeMin", 0.0)
        gmsh.model.remove()


# ---------------------------------------------------------------- gear coast flank (holds the thickness)
def _conjugate_coast_distance(gp, sec):
    """Distance [m] of the section's gear coast points to the conjugate coast envelope's
    transverse curve at the same station (surfaces.gear_coast_flank, dense Newton sections;
    independent of the carried construction), turned by whole pitches onto the tooth."""
    from geometry.circular_arc.transverse_flank import transverse_curve
    from geometry.polygons import _polar
    side = "lo" if sec["drive_side"] == "hi" else "hi"
    P = sec["segments"]["flank_" + side]
    ex = sec["exact"]["flank_" + side]
    u = np.linspace(-1.0, 1.0, 4001)
    _, r, _ = transverse_curve(gp, "gear_coast", sec["z"], u)
    pitch = 2 * math.pi / gp.z2
    worst = 0.0
    for k in range(len(sec["z"])):
        Q = r[k][np.isfinite(r[k, :, 0]), :2]
        turn = np.round((np.median(_polar(P[k, :, :2])) - np.median(_polar(Q))) / pitch) * pitch
        c, s = math.cos(turn), math.sin(turn)
        Q = Q @ np.array([[c, s], [-s, c]])
        X = P[k, ex[k], :2]
        A, AB = Q[:-1], np.diff(Q, axis=0)                  # distance to the polyline's segments
        t = np.clip(np.einsum("nmi,mi->nm", X[:, None] - A[None], AB) / np.sum(AB * AB, -1), 0, 1)
        d = np.min(np.linalg.norm(X[:, None] - (A[None] + t[..., None] * AB[None]), axis=-1), axis=1)
        worst = max(worst, float(d.max()))
    return worst


def test_gear_coast_is_the_conjugate_coast_on_parallel_axes():
    """On parallel axes the conjugate coast envelope is a helicoid of the gear, so the coast
    curve carried along the face by the drive flank's twist is the envelope at every station."""
    gp = presets.p1()
    sec = solids.tooth_sections(gp, "gear", 9)
    assert sec["coast_model"] == "carried"
    assert _conjugate_coast_distance(gp, sec) < 0.01e-6        # dense reference: du = 5e-4 rad


def test_gear_tooth_holds_its_mid_depth_width_along_the_face():
    """Crossed axes (the default design): the conjugate coast envelope would change the tooth's
    mid-depth width by degrees along the face; the carried coast keeps the conjugate tooth's
    smallest width at every station (never wider than the conjugate tooth at mid-depth), and the
    drive flank stays the exact envelope."""
    from geometry.circular_arc.transverse_flank import _Flank, _angle_at_radius
    gp = presets.preset("paper")
    sec = solids.tooth_sections(gp, "gear", 17, 201)
    md = solids.member_data(gp, "gear")
    r_mid = 0.5 * (md["r_root"] + md["r_tip"])
    _, _, width_design = solids.thinnest_conjugate_coast(gp)
    u = np.round(np.arange(-1.4, 1.405, 0.01), 12)
    widths = []
    for nm in ("flank_lo", "flank_hi"):
        P = sec["segments"][nm]
        rad = np.hypot(P[..., 0], P[..., 1])
        ang = np.unwrap(np.arctan2(P[..., 1], P[..., 0]), axis=1)
        widths.append([np.interp(r_mid, *((rad[k], ang[k]) if rad[k, 0] < rad[k, -1] else (rad[k, ::-1], ang[k, ::-1])))
                       for k in range(len(sec["z"]))])
    width = np.abs(np.array(widths[1]) - np.array(widths[0]))
    # the drive's mid-depth angle is read off its dense curve (du = 0.01: chords 0.08 um off the
    # flank, 1.2e-6 rad at 87 mm), the section points are exact: 3e-6 rad = 0.26 um at mid-depth
    assert np.ptp(width) < 3e-6 and width.mean() == pytest.approx(width_design, abs=3e-6)
    # the conjugate envelopes' width would run over degrees (the drive side stays the envelope)
    drive = _Flank(gp, "gear_drive", sec["z"], u, 1.0)
    conj = _Flank(gp, "gear_coast", sec["z"], u, 1.0)
    a_d, _ = _angle_at_radius(drive, r_mid, 1.0)
    a_c, _ = _angle_at_radius(conj, r_mid, 1.0)
    ok = np.isfinite(a_d) & np.isfinite(a_c)
    conj_width = 2 * math.pi / gp.z2 - (a_c[ok] - a_d[ok]) % (2 * math.pi / gp.z2)
    # the block around mid-face where the conjugate width runs continuously (toward the face ends
    # the conjugate space closes and the width wraps by a pitch)
    k0 = len(conj_width) // 2
    jump = np.abs(np.diff(conj_width)) > math.pi / gp.z2
    open_space = np.zeros(len(conj_width), bool)
    lo = k0 - np.argmax(np.r_[jump[:k0][::-1], True])
    hi = k0 + np.argmax(np.r_[jump[k0:], True])
    open_space[lo:hi + 1] = True
    assert open_space.sum() >= 12 and math.degrees(np.ptp(conj_width[open_space])) > 3.0
    assert np.all(conj_width[open_space] >= width_design - 1e-9)
    assert _conjugate_coast_distance(gp, sec) > 0.1e-3


def test_polygon_simplicity():
    from geometry.polygons import ear_clip, is_simple
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]])
    side = np.array([[0, 0], [0.5, 0], [1, 0], [1, 1], [0, 1.0]])          # collinear run on one side
    bow = np.array([[0, 0], [1, 1], [1, 0], [0, 1.0]])
    spike = np.array([[0, 0], [2, 0], [2, 1], [1, 1], [1, -0.5], [0.9, 1], [0, 1.0]])
    assert is_simple(square) and is_simple(side)
    assert not is_simple(bow) and not is_simple(spike)
    assert len(ear_clip(side)) == 3
