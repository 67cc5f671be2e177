"""Tooth solids: one tooth with its body sector, from exact transverse sections.

Each member ("pinion", "gear") is built in its own body frame (axis z; for the gear these
are the ``r2`` coordinates of :mod:`geometry.circular_arc.surfaces`).  At ``n_sections`` stations along
the face (z in face_centre +- face_width / 2) the transverse section is computed from the
analytic flank surfaces and closed by circles and lines.  One section is a closed loop of
12 segments, counter-clockwise about +z (material on the left)::

    0 inner   arc r_in, angle c + pi/z -> c - pi/z      pinion bore / gear rim inner face
    1 side_lo radial line r_in -> r_root at c - pi/z    sector boundary
    2 root_lo arc on the root circle
    3 fillet_lo arc of radius fillet, tangent to root circle and flank
    4 flank_lo  exact flank (root -> tip)
    5 chamfer_lo 45-degree line (transverse plane) to the tip circle
    6 tip     arc on the tip circle
    7 chamfer_hi, 8 flank_hi (tip -> root), 9 fillet_hi, 10 root_hi
    11 side_hi radial line r_root -> r_in at c + pi/z

c(z) is the tooth centre angle (mean polar angle of the two flanks at mid-depth); the
sector spans one angular pitch, so rotated copies of a sector tile the body exactly.
Which of flank_lo / flank_hi is the drive flank follows from the outward normal of the
drive flank (material on its -n side).

Flank points are exact: for every profile parameter u the screw parameter theta that puts
the surface point in the plane z = z_k is solved by Newton's method on the analytic surface
(:func:`geometry.circular_arc.surfaces.flank`).  Where the gear envelope has no solution or turns back
(near the gear tip at one face end) the flank is trimmed and the chamfer starts at the last
valid point ("trimmed" in the result).

This module assembles the sections (:func:`tooth_sections`) from the pieces in
:mod:`geometry.circular_arc.transverse_flank` (exact flank curves), :mod:`geometry.circular_arc.fillet_chamfer` (fillet
tangency and chamfer of one flank side), :mod:`geometry.circular_arc.continued_flank` and
:mod:`geometry.circular_arc.helical_extension` (the face ends where a flank falls short of mid-depth) and
:mod:`geometry.polygons` (arcs, lines, areas).  The solid is then (a) a ``trimesh.Trimesh``
(:mod:`geometry.circular_arc.trimesh_solid`) and (b) an OpenCASCADE volume in gmsh (splines through the
section points, lofted with ``occ.addThruSections``), see :mod:`geometry.occ`.
"""
from __future__ import annotations

import functools
import math

import numpy as np

from geometry.circular_arc.continued_flank import _continue_flanks, continue_drive
from geometry.circular_arc.fillet_chamfer import _chamfer_ends, _flank_side
from geometry.circular_arc.helical_extension import _extend_helically, _with_breaks
from geometry.circular_arc.pair_geometry import GearPairGeometry
from geometry.circular_arc import surfaces
from geometry.circular_arc.surfaces import design_point, gear_axis
from geometry.errors import GeometryError
from geometry.polygons import _arc_points, _line_points, _polar, _wrap, ear_clip, is_simple, shoelace_area
from geometry.circular_arc.transverse_flank import _angle_at_radius, _CarriedFlank, _Flank

SEGMENTS = ("inner", "side_lo", "root_lo", "fillet_lo", "flank_lo", "chamfer_lo", "tip",
            "chamfer_hi", "flank_hi", "fillet_hi", "root_hi", "side_hi")
#: kind of each segment: 'arc0' arc about the axis, 'arc' fillet arc, 'line', 'spline'
KINDS = {"inner": "arc0", "side_lo": "line", "root_lo": "arc0", "fillet_lo": "arc", "flank_lo": "spline",
         "chamfer_lo": "line", "tip": "arc0", "chamfer_hi": "line", "flank_hi": "spline",
         "fillet_hi": "arc", "root_hi": "arc0", "side_hi": "line"}


#: the gear drive flank is followed toward the root while the radial component of its unit
#: in-plane tangent is at least min(0.5, GEAR_STEEP_RELATIVE x its value at the contact curve)
#: (then a straight relief, transverse_flank._Flank): 0.5 alone (60 deg from radial, the
#: pinion's) refused valid gear flanks above about 57 deg helix, whose tangent is already
#: flatter at the contact curve (issue 23); a fixed lower limit (0.2) made the default gear's
#: exact flank run far into the face ends, where 33 lofted stations cannot follow it (29 um)
GEAR_STEEP_RELATIVE = 0.9


def member_data(gp: GearPairGeometry, which: str) -> dict:
    """Radii, face and flank names of one member (SI).

    ``coast_model``: "surface", the coast flank is its own analytic surface (the pinion's mirror
    helicoid); "carried", the coast flank is one station's conjugate coast curve carried along
    the face by the drive flank's twist (the gear: :func:`_carried_sections`)."""
    if which == "pinion":
        return dict(z=gp.z1, r_tip=gp.tip_radius1, r_root=gp.root_radius1, r_in=gp.bore_radius1,
                    fillet=gp.fillet1, chamfer=gp.tip_chamfer1, face_centre=gp.face_centre1,
                    face_width=gp.face_width1, drive="pinion_drive", coast="pinion_coast",
                    tip_sign=-1.0, inner_name="bore", coast_model="surface", steep_relative=None)
    if which == "gear":
        return dict(z=gp.z2, r_tip=gp.tip_radius2, r_root=gp.root_radius2, r_in=gp.rim_radius2,
                    fillet=gp.fillet2, chamfer=gp.tip_chamfer2, face_centre=gp.face_centre2,
                    face_width=gp.face_width2, drive="gear_drive", coast="gear_coast",
                    tip_sign=1.0, inner_name="rim", coast_model="carried",
                    steep_relative=GEAR_STEEP_RELATIVE)
    raise ValueError(f"which = {which!r} must be 'pinion' or 'gear'")


def station_positions(gp, which, n_sections):
    md = member_data(gp, which)
    return md["face_centre"] + md["face_width"] * np.linspace(-0.5, 0.5, n_sections)


def tooth_sections(gp: GearPairGeometry, which: str, n_sections: int = 33, n_profile: int = 25,
                   u_span: float = 1.4, du: float = 0.01, fillet: float | None = None,
                   root_mode: str | None = None) -> dict:
    """Exact transverse sections of one tooth with its body sector.

    Parameters
    ----------
    gp : GearPairGeometry
    which : {'pinion', 'gear'}
    n_sections : int
        Stations along the face (uniform, both end faces included), 17-65 recommended.
    n_profile : int
        Exact points per flank per section (root fillet tangency to chamfer start).
    u_span, du : float
        Profile-parameter window |u| <= u_span [rad] and grid step searched for the
        fillet tangency / chamfer start (then refined exactly).
    fillet, root_mode : optional
        Force the fillet radius [m] and the root mode ('circle' / 'boundary') instead of the
        automatic choice (used to compare two samplings of the same solid).

    Returns
    -------
    dict with
        ``z`` (K,) station positions [m]; ``centre_angle`` (K,) tooth centre c(z) [rad];
        ``segments`` {name: (K, n_i, 3) points, endpoints shared with the neighbours, in the
        loop order ``SEGMENTS``}; ``arc_centres`` {name: (K, 3)} for the arc segments;
        ``loop`` (K, N, 3) the closed section polylines (no repeated point), counter-clockwise
        about +z; ``drive_side`` 'hi' or 'lo'; ``names`` {segment: surface group};
        ``trimmed`` (K, 2) bool, flank (lo, hi) trimmed below the chamfer start;
        ``exact`` {flank_lo/flank_hi: (K, n_profile) bool} points on the analytic surface;
        ``relief`` (K, 2) bool, flank continued by its straight relief toward the root;
        ``extrapolated`` (K,) bool, station copied from the nearest complete station along the
        tooth helix because the flanks do not reach mid-depth there (crossed-axes gear, one face
        end); ``exact_z_range`` (z_min, z_max) of the complete stations; ``loft_breaks`` the
        interior stations where the sections kink along z (:func:`_kink_stations`, and where a
        continuation starts), at which :func:`geometry.occ.loft` splits the solid;
        ``radii`` dict (r_in, r_root, r_tip, fillet, chamfer); ``which``; ``root_mode``
        'circle' (fillet to the root circle) or 'boundary' (V-bottomed space: fillet to the
        sector side).
    """
    md = member_data(gp, which)
    fillet, chamfer, opts, z, u = _station_grid(gp, which, md, n_sections, u_span, du, fillet, root_mode)
    if md["coast_model"] == "carried":
        return _carried_sections(gp, which, md, n_profile, u_span, du, fillet, chamfer, opts, z)
    r_tip, r_root = md["r_tip"], md["r_root"]
    tip_sign = md["tip_sign"]
    drive = _Flank(gp, md["drive"], z, u, tip_sign)
    coast = _Flank(gp, md["coast"], z, u, tip_sign)
    r_mid = 0.5 * (r_root + r_tip)
    complete = drive.covers(r_mid) & coast.covers(r_mid)
    if complete.all():
        s = _sections_at(gp, which, md, drive, coast, n_profile, fillet, chamfer, **opts)
        s["extrapolated"] = np.zeros(len(z), bool)
        s["exact_z_range"] = (float(z[0]), float(z[-1]))
        return s
    idx = np.flatnonzero(complete)
    if len(idx) < 3 or np.any(np.diff(idx) != 1):
        raise GeometryError(f"{which}: the flanks reach mid-depth {r_mid:.6g} m only at {len(idx)} of {len(z)} "
                            "stations, not in one block of at least 3")
    # Only the flank that falls short is continued along the helix; the other stays the exact
    # envelope (the drive flank at the gear's face ends carries the contact, which the whole-station
    # copy below moved by up to 1 mm off the envelope). Whole stations are copied only if that fails.
    try:
        dh, ch = _continue_flanks(drive, coast, r_mid, tip_sign)
        s = _sections_at(gp, which, md, dh, ch, n_profile, fillet, chamfer, **opts)
        if not np.all(shoelace_area(s["loop"]) > 0):
            raise GeometryError("continued sections are not counter-clockwise")
        if not all(is_simple(s["loop"][k, :, :2]) for k in range(len(z))):
            raise GeometryError("continued sections are not simple polygons")
        for k in (0, len(z) - 1):        # the end caps are ear-clipped (trimesh_solid)
            ear_clip(s["loop"][k, :, :2])
    except GeometryError:
        s = _sections_at(gp, which, md, drive.subset(idx), coast.subset(idx), n_profile, fillet, chamfer, **opts)
        return _extend_helically(s, z, idx)
    copied = {"drive": dh.copied, "coast": ch.copied}
    s["copied_flank"] = copied
    s["extrapolated"] = copied["drive"] & copied["coast"]
    ok = np.flatnonzero(~copied["drive"])
    s["exact_z_range"] = (float(z[ok[0]]), float(z[ok[-1]]))
    s["loft_breaks"] = _with_breaks(s["loft_breaks"], (ok[0], ok[-1]), len(z))     # where the continuation starts
    return s


#: stations of the gear face scanned for its thinnest conjugate tooth (then a parabola through
#: the three around the thinnest, :func:`thinnest_conjugate_coast`)
CONJUGATE_SCAN_STATIONS = 9


def thinnest_conjugate_coast(gp: GearPairGeometry, which: str = "gear", u_span: float = 1.4, du: float = 0.01):
    """The conjugate tooth where it is thinnest at mid-depth along the face: its coast flank there
    (the envelope of the mirrored generating surface, thinned by the backlash,
    :func:`surfaces.gear_coast_flank`) as a one-station ``_Flank``, the drive flank's mid-depth
    polar angle there [rad] and the tooth's angular width at mid-depth [rad].

    The conjugate coast envelope is what the pinion's coast flank sweeps; a coast flank that holds
    one width along the face must hold the smallest one, else it stands proud of the envelope
    where the conjugate tooth is thinner (HX2 with the design station's width: -0.25 mm against
    the pinion's coast flank).  The width is scanned at ``CONJUGATE_SCAN_STATIONS`` stations
    (those where both envelopes reach mid-depth) and its minimum refined by a parabola.
    """
    md = member_data(gp, which)
    tip_sign = md["tip_sign"]
    r_mid = 0.5 * (md["r_root"] + md["r_tip"])
    u = np.round(np.arange(-u_span, u_span + 0.5 * du, du), 12)
    pitch = 2 * np.pi / md["z"]

    def conjugate(z):
        z = np.atleast_1d(np.asarray(z, float))
        coast = _Flank(gp, md["coast"], z, u, tip_sign, steep_relative=md["steep_relative"])
        a_d, nt = _angle_at_radius(_Flank(gp, md["drive"], z, u, tip_sign, steep_relative=md["steep_relative"]),
                                   r_mid, tip_sign)
        a_c, _ = _angle_at_radius(coast, r_mid, tip_sign)
        gap = (a_d - a_c) % pitch                        # coast turned by whole pitches below the drive
        return coast, a_d, np.where(nt > 0, gap, pitch - gap)

    z = station_positions(gp, which, CONJUGATE_SCAN_STATIONS)
    _, _, w = conjugate(z)
    # the width is continued from the design contact point's station (where the coast envelope is
    # conjugate to the pinion's coast flank): toward the face ends it grows until the space closes
    # (the width passes the pitch and wraps); only the block of stations before that counts
    O2, B2 = gear_axis(gp)
    k0 = int(np.argmin(np.abs(z - float((design_point(gp)["K0"] - O2) @ B2[:, 2]))))
    ok = np.zeros(len(z), bool)
    if np.isfinite(w[k0]):
        ok[k0] = True
        for step in (1, -1):
            k = k0 + step
            while 0 <= k < len(z) and np.isfinite(w[k]) and abs(w[k] - w[k - step]) < 0.5 * pitch:
                ok[k] = True
                k += step
    if not ok.any():
        raise GeometryError(f"{which}: the conjugate flanks do not reach mid-depth {r_mid:.6g} m at the design "
                            "contact point's station")
    i = int(np.nanargmin(np.where(ok, w, np.nan)))
    z_min = z[i]
    if 0 < i < len(z) - 1 and ok[i - 1] and ok[i + 1]:
        den = w[i - 1] - 2 * w[i] + w[i + 1]
        if den > 0:
            z_min = z[i] + 0.5 * (z[1] - z[0]) * (w[i - 1] - w[i + 1]) / den
    coast, a_d, width = conjugate(z_min)
    if not (np.isfinite(width[0]) and width[0] <= w[i] + 1e-12):
        coast, a_d, width = conjugate(z[i])
    return coast, float(a_d[0]), float(width[0])


def _station_grid(gp, which, md, n_sections, u_span, du, fillet, root_mode):
    """What every member's sections share: the fillet and chamfer radii [m] (at least 0.05 and
    0.02 m_n), the root options, the stations z [m] and the flank parameter grid u."""
    if md["r_in"] <= 0:
        raise GeometryError(f"{which}: inner radius (bore_radius1 / rim_thickness2) must be set for a solid")
    mn = gp.normal_module
    fillet = max(md["fillet"], 0.05 * mn) if fillet is None else float(fillet)
    chamfer = max(md["chamfer"], 0.02 * mn)
    opts = dict(force_fillet=fillet if root_mode is not None else None, root_mode=root_mode)
    z = station_positions(gp, which, n_sections)
    u = np.round(np.arange(-u_span, u_span + 0.5 * du, du), 12)
    return fillet, chamfer, opts, z, u


def _carried_sections(gp, which, md, n_profile, u_span, du, fillet, chamfer, opts, z):
    """Sections of a tooth whose coast flank holds the tooth thickness along the face
    (``coast_model = "carried"``, the gear).

    On crossed axes the gear's conjugate coast envelope (the envelope of the mirrored generating
    surface) twists along the face at another rate than its drive envelope: the tooth's mid-depth
    width changed by 7.6 deg along the default gear's face and the space closed at the face ends
    (issue 10); a gear's coast side is cut to hold the tooth thickness instead.  Here the coast
    flank is the conjugate coast curve where the conjugate tooth is thinnest
    (:func:`thinnest_conjugate_coast`, where the coast is conjugate to the pinion's) carried to
    every station by the drive flank's twist (the change of its mid-depth polar angle): the tooth
    keeps that mid-depth width, and the coast its profile, along the face.  Where the drive
    flank's exact part does not reach mid-depth (a crossed-axes face end) it is continued along
    the helix and eased off the envelope
    (:func:`geometry.circular_arc.continued_flank.continue_drive`).
    """
    drive, coast, short = _carried_flanks(gp, which, len(z), u_span, du)
    s = _sections_at(gp, which, md, drive, coast, n_profile, fillet, chamfer, **opts)
    s["copied_flank"] = {"drive": short.copy(), "coast": short.copy()}
    s["extrapolated"] = short.copy()
    ok = np.flatnonzero(~short)
    s["exact_z_range"] = (float(z[ok[0]]), float(z[ok[-1]]))      # the relief is flagged in "exact"
    s["loft_breaks"] = _with_breaks(s["loft_breaks"], (ok[0], ok[-1]), len(z))     # where the continuation starts
    s["coast_model"] = "carried"
    return s


@functools.lru_cache(maxsize=4)
def _carried_flanks(gp: GearPairGeometry, which: str, n_sections: int, u_span: float, du: float):
    """The drive flank (continued where short), the carried coast flank and the stations where the
    drive was continued, of :func:`_carried_sections`: what its sections at any number of profile
    points share (the tca stage samples the gear at 25 points for the solids and 41 for the
    interference check; these curves are 1.2 of the 1.3 s each took). Cached per pair and
    stations: callers only read them."""
    md = member_data(gp, which)
    _, _, _, z, u = _station_grid(gp, which, md, n_sections, u_span, du, None, None)
    r_tip, r_root = md["r_tip"], md["r_root"]
    tip_sign = md["tip_sign"]
    r_mid = 0.5 * (r_root + r_tip)
    drive = _Flank(gp, md["drive"], z, u, tip_sign, steep_relative=md["steep_relative"])
    # the drive flank with its straight relief toward the root is a complete C1 curve at every
    # station; it is continued along the helix only where even that misses mid-depth (the
    # continuation's ease-off turned whole stations by up to 5 mrad at the default gear's face
    # ends, and the smooth loft through them stood 0.1 mm off the envelope one station inside)
    short = ~drive.covers(r_mid, relief=True)
    if short.any():
        drive = continue_drive(drive, r_mid, tip_sign)
    a_d, _ = _angle_at_radius(drive, r_mid, tip_sign)
    if not np.all(np.isfinite(a_d)):
        raise GeometryError(f"{which}: the drive flank does not reach the mid-depth radius {r_mid:.6g} m at every station")
    coast_K, a_dK, _ = thinnest_conjugate_coast(gp, which, u_span, du)
    turn = a_d - a_dK
    if gp.coast_cutback2:
        # into the tooth: in these sections that is against the sense in which gear_coast_flank turns
        # the envelope by the backlash (with that sense the S = 110 deg interference grew pass by
        # pass; tests/test_geometry_coast_cutback.py checks the tooth thinner at the cut stations)
        zc, ac = np.asarray(gp.coast_cutback2, float).T
        turn = turn - surfaces._gear_thinning_sign(gp) * np.interp(z, zc, ac)
    coast = _CarriedFlank.of(coast_K, z, turn, md["coast"])
    short.flags.writeable = False
    return drive, coast, short


def _kink_stations(flanks, trimmed, r_mid):
    """Interior stations at which the sections change non-smoothly along z: where the lofted
    solid is split (:func:`geometry.occ.loft`, ``loft_breaks``).

    * The relief start of a flank (``_Flank.xy_s``) crosses the mid-depth radius between two
      stations: the mid-depth polar angle, which places the sector (the tooth centre c(z)) and
      which the gear's coast follows (its twist, :func:`_carried_flanks`), turns from the exact
      flank's to the straight relief's there, C1 but with a jump of its second derivative (HX2
      gear: 250-850 urad per station squared, 20 um of a face-end flank midway between stations
      for a smooth loft through it).  The station nearest the crossing (linear in the radius).
    * A flank trimmed below the chamfer start (``trimmed``): the chamfer start follows the
      envelope's turning point instead of the chamfer radius, a kink of the flank's tip end along
      z (HX2 gear: one station 11 um below its neighbours).  The first and last station of each
      run of trimmed stations.
    """
    K = trimmed.shape[0]
    out = set()
    for fl in flanks:
        g = np.hypot(fl.xy_s[:, 0], fl.xy_s[:, 1]) - r_mid
        for k in np.flatnonzero(np.sign(g[:-1]) * np.sign(g[1:]) < 0):
            t = g[k] / (g[k] - g[k + 1])
            out.add(int(k + (t > 0.5)))
    for j in range(trimmed.shape[1]):
        t = trimmed[:, j]
        for k in range(1, K):
            if t[k] != t[k - 1]:
                out.add(k if t[k] else k - 1)
    return tuple(sorted(k for k in out if 0 < k < K - 1))


def _sections_at(gp, which, md, drive, coast, n_profile, fillet, chamfer, force_fillet=None, root_mode=None):
    """Sections at the stations of the two flank curves (all complete): see tooth_sections."""
    zt, r_tip, r_root, r_in = md["z"], md["r_tip"], md["r_root"], md["r_in"]
    tip_sign = md["tip_sign"]
    mn = gp.normal_module
    z = drive.z
    r_mid = 0.5 * (r_root + r_tip)
    a_d, nt_d = _angle_at_radius(drive, r_mid, tip_sign)
    a_c, _ = _angle_at_radius(coast, r_mid, tip_sign)
    if not (np.all(np.isfinite(a_d)) and np.all(np.isfinite(a_c))):
        raise GeometryError(f"{which}: a flank does not reach the mid-depth radius {r_mid:.6g} m at every station")
    pitch = 2 * np.pi / zt
    km = len(z) // 2
    if nt_d[km] > 0:      # material below the drive flank in angle: drive is the hi flank
        drive_side = "hi"
        k_rot = math.floor((a_d[km] - a_c[km]) / pitch)      # coast + k pitch in (a_d - pitch, a_d)
        rot = k_rot * pitch
        coast = coast.rotated(rot)
        lo, hi = coast, drive
        a_lo, a_hi = a_c + rot, a_d
    else:
        drive_side = "lo"
        k_rot = math.ceil((a_d[km] - a_c[km]) / pitch)        # coast + k pitch in (a_d, a_d + pitch)
        rot = k_rot * pitch
        coast = coast.rotated(rot)
        lo, hi = drive, coast
        a_lo, a_hi = a_d, a_c + rot
    width = _wrap(a_hi - a_lo)
    if np.any(width <= 0) or np.any(width >= pitch):
        raise GeometryError(f"{which}: tooth angular width at mid-depth {np.degrees(width).min():.3f} deg is not "
                            f"inside (0, {math.degrees(pitch):.3f}) deg")
    c = a_lo + 0.5 * width
    forced = root_mode
    root_mode = "circle"
    try:
        if forced == "boundary":
            raise GeometryError("boundary mode forced")
        S_lo = _flank_side(lo, tip_sign, r_root, r_tip, fillet, chamfer, n_profile, +1.0)
        S_hi = _flank_side(hi, tip_sign, r_root, r_tip, fillet, chamfer, n_profile, -1.0)
        ok = (np.all(_wrap(_polar(S_lo["root_point"]) - (c - pitch / 2)) > 0)
              and np.all(_wrap((c + pitch / 2) - _polar(S_hi["root_point"])) > 0))
    except GeometryError:
        ok = False
    if not ok:
        # V-bottomed space: the flanks of a space meet above root circle + fillet, so the
        # fillet is made tangent to the flank and to the half-pitch sector boundary instead
        # (its radius is reduced where the space is narrower than 2 fillet radii at the contact
        # curve, so that the tangency stays below u = 0)
        root_mode = "boundary"
        j0 = int(np.argmin(np.abs(lo.u)))
        bounds = []
        for fl, tc, bnd in ((lo, 1.0, c - pitch / 2), (hi, -1.0, c + pitch / 2)):
            m_b = tc * np.stack([-np.sin(bnd), np.cos(bnd)], -1)
            dist = np.sum(fl.xy[:, j0] * m_b, -1)
            bounds.append(dist / (1.0 - np.sum(fl.nT[:, j0] * m_b, -1)))
        f_max = 0.5 * float(np.min(bounds))
        if not f_max > 0.01 * mn:
            raise GeometryError(f"{which}: the tooth space at the contact curve is only {2 * f_max:.3e} m wide "
                                "(a flank crosses the half-pitch sector boundary)")
        fillet = min(fillet, f_max) if force_fillet is None else force_fillet
        S_lo = _flank_side(lo, tip_sign, r_root, r_tip, fillet, chamfer, n_profile, +1.0, boundary=c - pitch / 2)
        S_hi = _flank_side(hi, tip_sign, r_root, r_tip, fillet, chamfer, n_profile, -1.0, boundary=c + pitch / 2)

    _chamfer_ends(S_lo, S_hi, r_tip)
    # transverse tooth thickness at the tip circle, before the chamfers (the pointed-tooth check)
    t_lo, _ = _angle_at_radius(lo, r_tip, tip_sign)
    t_hi, _ = _angle_at_radius(hi, r_tip, tip_sign)
    tip_width = r_tip * _wrap(t_hi - t_lo)
    # point counts per segment from the middle station (same for every station)
    flank_len = np.sum(np.linalg.norm(np.diff(S_hi["flank"][km], axis=0), axis=-1))
    h = flank_len / (n_profile - 1)

    def count(length, nmin=2):
        return int(max(nmin, math.ceil(length / h) + 1))

    e = lambda a: np.stack([np.cos(a), np.sin(a)], -1)
    P_in_hi, P_in_lo = r_in * e(c + pitch / 2), r_in * e(c - pitch / 2)
    if root_mode == "circle":
        P_rt_hi, P_rt_lo = r_root * e(c + pitch / 2), r_root * e(c - pitch / 2)
        order = SEGMENTS
    else:
        P_rt_hi, P_rt_lo = S_hi["root_point"], S_lo["root_point"]
        order = tuple(s for s in SEGMENTS if not s.startswith("root"))
    O = np.zeros((len(z), 2))
    seg, centres, arc_angle = {}, {}, {}
    n_in = count(r_in * pitch, 5)
    seg["inner"], arc_angle["inner"] = _arc_points(O, P_in_hi, P_in_lo, n_in, ccw=False)
    n_side = count(np.linalg.norm(P_rt_lo[km] - P_in_lo[km]), 3)
    seg["side_lo"] = _line_points(P_in_lo, P_rt_lo, n_side)
    nf = count(fillet * np.pi / 2, 4)
    seg["fillet_lo"], arc_angle["fillet_lo"] = _arc_points(S_lo["fillet_centre"], S_lo["root_point"],
                                                           S_lo["flank"][:, 0], nf, ccw=False)
    centres["fillet_lo"] = S_lo["fillet_centre"]
    seg["flank_lo"] = S_lo["flank"]
    nch = count(np.linalg.norm(S_hi["tip_point"][km] - S_hi["chamfer_start"][km]), 3)
    seg["chamfer_lo"] = _line_points(S_lo["chamfer_start"], S_lo["tip_point"], nch)
    tip_ang = _wrap(_polar(S_hi["tip_point"]) - _polar(S_lo["tip_point"]))
    if np.any(tip_ang <= 0):
        raise GeometryError(f"{which}: pointed tooth (tip width {r_tip * tip_ang.min():.3e} m <= 0 after chamfers)")
    seg["tip"], arc_angle["tip"] = _arc_points(O, S_lo["tip_point"], S_hi["tip_point"], count(r_tip * tip_ang[km], 3))
    seg["chamfer_hi"] = _line_points(S_hi["tip_point"], S_hi["chamfer_start"], nch)
    seg["flank_hi"] = S_hi["flank"][:, ::-1]
    seg["fillet_hi"], arc_angle["fillet_hi"] = _arc_points(S_hi["fillet_centre"], S_hi["flank"][:, 0],
                                                           S_hi["root_point"], nf, ccw=False)
    centres["fillet_hi"] = S_hi["fillet_centre"]
    seg["side_hi"] = _line_points(P_rt_hi, P_in_hi, n_side)
    if root_mode == "circle":
        ang_root_lo = _wrap(_polar(S_lo["root_point"]) - (c - pitch / 2))
        ang_root_hi = _wrap((c + pitch / 2) - _polar(S_hi["root_point"]))
        seg["root_lo"], arc_angle["root_lo"] = _arc_points(O, P_rt_lo, S_lo["root_point"],
                                                           count(r_root * ang_root_lo[km], 3))
        seg["root_hi"], arc_angle["root_hi"] = _arc_points(O, S_hi["root_point"], P_rt_hi,
                                                           count(r_root * ang_root_hi[km], 3))
        centres["root_lo"] = centres["root_hi"] = O
    # fillet arcs must turn the short way (tangent continuation root -> flank)
    for nm in ("fillet_lo", "fillet_hi"):
        if np.any(np.abs(arc_angle[nm]) >= np.pi):
            raise GeometryError(f"{which}: {nm} arc is not a proper tangent fillet")
    seg3 = {}
    for nm in order:
        p = seg[nm]
        seg3[nm] = np.concatenate([p, np.broadcast_to(z[:, None, None], p.shape[:2] + (1,))], -1)
    for nm in ("inner", "tip"):
        centres[nm] = O
    arc_centres = {nm: np.concatenate([v, z[:, None]], -1) for nm, v in centres.items()}
    loop = np.concatenate([seg3[nm][:, :-1] for nm in order], axis=1)
    d_name = "flank_" + drive_side
    c_name = "flank_" + ("lo" if drive_side == "hi" else "hi")
    names = {"inner": md["inner_name"], "side_lo": "sides", "side_hi": "sides",
             "root_lo": "root", "root_hi": "root", "fillet_lo": "root", "fillet_hi": "root",
             d_name: "drive_flank", c_name: "coast_flank",
             "chamfer_lo": "tip", "chamfer_hi": "tip", "tip": "tip"}
    names = {k: v for k, v in names.items() if k in order}
    trimmed = np.stack([S_lo["trimmed"], S_hi["trimmed"]], -1)
    return dict(which=which, z=z, centre_angle=c, segments=seg3, order=order, arc_centres=arc_centres,
                loop=loop, drive_side=drive_side, names=names, root_mode=root_mode,
                loft_breaks=_kink_stations((lo, hi), trimmed, r_mid),
                trimmed=trimmed,
                exact={"flank_lo": S_lo["exact"], "flank_hi": S_hi["exact"][:, ::-1]},
                relief=np.stack([~S_lo["exact"].all(1), ~S_hi["exact"].all(1)], -1),
                u_limits={"lo": (S_lo["u_fillet"], S_lo["u_chamfer"]), "hi": (S_hi["u_fillet"], S_hi["u_chamfer"])},
                radii=dict(r_in=r_in, r_root=r_root, r_tip=r_tip, fillet=fillet, chamfer=chamfer),
                tip_width_transverse=tip_width)
