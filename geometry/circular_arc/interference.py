"""Full-pair interference check: every pinion tooth against every gear tooth over one mesh period.

The tooth solids are the exact transverse sections of :func:`geometry.circular_arc.solids.tooth_sections`
(flanks, fillets, chamfers, tips, roots) as interpolated section stacks
(:class:`geometry.circular_arc.section_stack.SectionStack`: cubic in z between the stations,
Catmull-Rom along the profile).  At pinion angles over one mesh period, the surface points of each
member near the other member (inside its tip cylinder and face) are measured against the tooth
whose sector they lie in and its neighbour, both ways: signed distance along the solid's surface
normal (negative inside the material).

The search is coarse to fine: a coarse pass (the surface points at the stations, linear
interpolation between stations, ``angles_per_pitch`` angles) finds every place within
``CANDIDATE_MARGIN_M`` of the smallest value of its class; around each such place the
measurement is repeated on a fine patch of the query surface (``FINE_Z`` z-levels per station
interval, the profile refined ``FINE_PROFILE`` times) with the cubic sections, at the coarse angle
and at angles in between.  The working contact (drive flank against drive flank, zero at the
contact point by construction) is reported on its own (``working_gap_min_m``: what remains is the
sampling's resolution, below a micrometre, docs/geometry.md) and left out of ``min_clearance_m``;
everything else -- coast flanks, tips, chamfers, fillets, roots, and a drive flank against anything
but the mating drive flank -- is in it.  ``validation/cad_interference.py`` checks it against the
OpenCASCADE solids.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
import math

import numpy as np

from geometry.circular_arc import placement, solids
from geometry.circular_arc.section_stack import FAR, SectionStack

#: loop segments that are real tooth surfaces (the sector sides and the inner arc are cuts)
SURFACE_SEGMENTS = ("root_lo", "fillet_lo", "flank_lo", "chamfer_lo", "tip", "chamfer_hi", "flank_hi",
                    "fillet_hi", "root_hi")
_REGION = {"root_lo": "root", "root_hi": "root", "fillet_lo": "root fillet", "fillet_hi": "root fillet",
           "chamfer_lo": "tip chamfer", "chamfer_hi": "tip chamfer", "tip": "tip"}
N_SECTIONS = 33
N_PROFILE = 41
#: coarse pinion angles per angular pitch (the fine pass adds angles in between at each candidate)
ANGLES_PER_PITCH = 40
#: Catmull-Rom subdivisions of the solid's section polygons along the profile
SOLID_REFINE = 4
#: coarse places within this of their class's smallest value are refined [m]
CANDIDATE_MARGIN_M = 40e-6
#: fine patch: z-levels per station interval of the query member, profile subdivisions, and the
#: half-width of the patch in stations and in loop points around the coarse place
FINE_Z, FINE_PROFILE, FINE_STATIONS, FINE_POINTS = 8, 4, 1, 3
#: at most this many coarse places per class are refined (the smallest first, one per place)
MAX_REFINED = 24
#: clearances down to -this count as touching: the check's resolution (the working contact,
#: zero by construction, reads about -1 um, docs/geometry.md)
TOLERANCE_M = 10e-6


def interferes(c: "Clearance") -> bool:
    """True where the teeth penetrate by more than the check's resolution."""
    return c.min_clearance_m < -TOLERANCE_M


@dataclass(frozen=True)
class Clearance:
    """Result of :func:`pair_clearance` (SI).

    ``min_clearance_m`` is the smallest signed clearance between the teeth along the surface
    normal, the working contact left out (negative: penetration); ``where`` says which surfaces, at
    which pinion angle and at which radius / axial position of the solid member;
    ``working_gap_min_m`` is the smallest drive-flank-to-drive-flank value (about 0: the contact
    itself, within the sampling) and ``working_where`` where it is; ``sampling_m`` the fine query
    spacing along the profile.
    """
    min_clearance_m: float
    where: dict
    working_gap_min_m: float
    sampling_m: float
    angles: int
    pairs_tested: int
    working_where: dict | None = None


def _regions(sec):
    """Region name of every loop point (K stations share the same N indices)."""
    drive = "flank_" + sec["drive_side"]
    names = []
    for nm in sec["order"]:
        n = sec["segments"][nm].shape[1] - 1
        r = ("drive flank" if nm == drive else "coast flank" if nm.startswith("flank") else _REGION.get(nm, "cut"))
        names += [r] * n
    return np.array(names)


def _rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


class _Member:
    """One member's stacks: the fine solid, the coarse query points and its radii."""

    def __init__(self, gp, which, sec):
        self.which = which
        reg = _regions(sec)
        self.solid = SectionStack(sec, reg, refine=SOLID_REFINE)
        self.query = SectionStack(sec, reg, refine=1)
        self.surface = reg != "cut"
        P, R = self.query.points(sec["z"], self.surface)
        self.Z = len(sec["z"])
        self.M = int(self.surface.sum())
        self.pts = P.reshape(-1, 3)                     # (Z * M, 3), station-major
        self.reg = np.broadcast_to(R, (self.Z, self.M)).reshape(-1)
        self.pitch = 2 * math.pi / (gp.z1 if which == "pinion" else gp.z2)
        md = solids.member_data(gp, which)
        self.r_tip, self.face = md["r_tip"], (float(sec["z"][0]), float(sec["z"][-1]))
        self.n_teeth = gp.z1 if which == "pinion" else gp.z2

    def fine_points(self, k, j):
        """Fine surface patch around coarse place (station k, surface point j): points (P, 3)
        and regions (P,)."""
        K = self.Z
        z = self.query.z
        k0, k1 = max(0, k - FINE_STATIONS), min(K - 1, k + FINE_STATIONS)
        zs = np.linspace(z[k0], z[k1], (k1 - k0) * FINE_Z + 1)
        idx = np.flatnonzero(self.surface)
        lo, hi = max(0, j - FINE_POINTS), min(len(idx) - 1, j + FINE_POINTS)
        loop = self.query.N
        a, b = idx[lo], idx[hi]
        t = np.linspace(a, b, (b - a) * FINE_PROFILE + 1)
        P, _ = self.query.points(zs)                         # (Z, N, 3)
        i0 = np.floor(t).astype(int)
        f = (t - i0)[None, :, None]
        Q = P[:, i0 % loop] * (1 - f) + P[:, (i0 + 1) % loop] * f
        R = self.query.regions[i0 % loop]
        keep = np.isin(i0 % loop, idx)
        return Q[:, keep].reshape(-1, 3), np.broadcast_to(R[keep], (len(zs), int(keep.sum()))).reshape(-1)


def _frames(gp, phi, delta2):
    """(R, t) of both bodies at pinion angle phi: fixed X = R x + t."""
    return {w: placement.body_transform(gp, w, phi, delta2) for w in ("pinion", "gear")}


def _teeth(mem, qw):
    """Teeth of the query member that can be near the mesh: all pinion teeth, the gear's within
    +-9 pitches of its reference tooth (the gear turns z1/z2 of the pinion's angle)."""
    n = mem[qw].n_teeth
    return range(-(n // 2), n - n // 2) if qw == "pinion" else range(-9, 10)


def _measure(gp, mem, qw, sw, X, phi, delta2, fine, reach, teeth):
    """Signed distances of query-member points X (P, 3; its reference tooth's frame) placed as
    each of ``teeth`` at pinion angle phi to the solid member's teeth near them (the one whose
    sector the point is in and its neighbour on that side).

    Returns per query tooth: (tooth, indices of the points measured, distance, solid tooth, solid
    region, point in the solid tooth's frame)."""
    q, s = mem[qw], mem[sw]
    fr = _frames(gp, phi, delta2)
    (Rq, tq), (Rs, ts) = fr[qw], fr[sw]
    # every query tooth's points at once: the distances are per point, and one call of
    # signed_distance per solid tooth instead of one per query and solid tooth (40 calls a pair
    # of members and angle, most of them on a few points) took most of the check's time
    teeth = list(teeth)
    Ys, owner, index = [], [], []
    for k, qt in enumerate(teeth):
        Y = (X @ (Rq @ _rot_z(qt * q.pitch)).T + tq - ts) @ Rs      # solid member's body frame
        near = ((Y[:, 2] >= s.face[0] - 1e-9) & (Y[:, 2] <= s.face[1] + 1e-9)
                & (np.hypot(Y[:, 0], Y[:, 1]) <= s.r_tip + reach))
        ii = np.flatnonzero(near)
        Ys.append(Y[ii])
        owner.append(np.full(len(ii), k))
        index.append(ii)
    Yn, owner, index = np.concatenate(Ys), np.concatenate(owner), np.concatenate(index)
    if not len(Yn):
        return []
    cz, _ = s.solid.centre(Yn[:, 2])
    rel = np.arctan2(Yn[:, 1], Yn[:, 0]) - cz
    tooth = np.rint(rel / s.pitch).astype(int)
    side = np.where(rel - tooth * s.pitch >= 0, 1, -1)
    best_d = np.full(len(Yn), FAR)
    best_t = np.zeros(len(Yn), int)
    best_r = np.full(len(Yn), "", dtype=object)
    best_y = Yn.copy()
    for cand in (tooth, tooth + side):
        for t in np.unique(cand):
            sel = cand == t
            Yt = Yn[sel] @ _rot_z(t * s.pitch)          # into the reference tooth's frame (rotate by -t p)
            d, r = s.solid.signed_distance(Yt, order=4 if fine else 2, search_radius=SEARCH_RADIUS_M)
            better = d < best_d[sel]
            w = np.flatnonzero(sel)[better]
            best_d[w], best_t[w], best_r[w], best_y[w] = d[better], t, r[better], Yt[better]
    out = []
    for k, qt in enumerate(teeth):
        m = owner == k
        if m.any():
            out.append((qt, index[m], best_d[m], best_t[m], best_r[m], best_y[m]))
    return out


#: points farther than this outside the other member's tip cylinder are not measured [m]
REACH_M = 0.5e-3
#: points with no surface point of the other tooth within this distance [m] are not measured
#: (they are far outside it, or more than this deep inside, which shallower points of the same
#: surface then report: a surface cannot enter a solid 1 mm deep without crossing the depths in
#: between, sampled every 0.1-0.5 mm); bounding the nearest-point search makes the check 3-4 times
#: faster, most points being millimetres away from the other tooth
SEARCH_RADIUS_M = 1e-3


#: sub-angles per coarse step at which the pinion's coast flank is swept for the gear's cut-back
CUTBACK_SUBSTEPS = 3
#: the cut-back clears the deepest point found by this much more, along the normal [m]
CUTBACK_MARGIN_M = 2e-6
#: the pinion surfaces whose sweep cuts the gear's coast side back: its coast flank, and its tip
#: and tip chamfers, which pass the gear's coast flank low in the space
PINION_SWEEPING = ("coast flank", "tip chamfer", "tip")
#: the gear surfaces the cut-back turns: its coast flank and, with it, its tip chamfer
GEAR_CUT = ("coast flank", "tip chamfer")


def is_coast_side(where: dict) -> bool:
    """Whether a clearance's place (``Clearance.where``) is the pinion sweeping into the gear's
    coast side, which :func:`coast_cutback` cuts back."""
    return where.get("pinion_region") in PINION_SWEEPING and where.get("gear_region") in GEAR_CUT


def coast_cutback(gp, phi_ref: float, sections: dict, delta2: float = 0.0,
                  angles_per_pitch: int = ANGLES_PER_PITCH, reach_m: float = REACH_M) -> tuple:
    """How far the gear's coast side must be turned into its tooth, station by station, for the
    pinion (``PINION_SWEEPING``) to sweep past it over one mesh period: ((z [m], angle [rad]), ...)
    at the gear's section stations, () where nothing of it enters the gear's coast flank or tip
    chamfer (``GEAR_CUT``).

    The gear's coast flank is its thinnest station's conjugate profile carried along the face
    (:func:`geometry.circular_arc.solids._carried_sections`); at other stations the conjugate
    profile's shape differs, and near the tip the carried one can stand where the pinion's coast
    flank passes (S = 110 deg, b2 = 60 deg: 0.39 mm into the gear's tip chamfer). The pinion's
    points are placed at ``CUTBACK_SUBSTEPS`` angles per coarse step against the gear, and the
    gear's coast points against the pinion; each point found inside asks for its depth over its
    radius (plus ``CUTBACK_MARGIN_M``) at its own station and the two beside it. The solid the
    cut-back gives is checked again by the caller (:func:`cut_back_gear_coast`)."""
    mem = {w: _Member(gp, w, sections[w]) for w in ("pinion", "gear")}
    p, g = mem["pinion"], mem["gear"]
    Xp = p.pts[np.isin(p.reg, PINION_SWEEPING)]
    Xg = g.pts[np.isin(g.reg, GEAR_CUT)]          # the other way round too: gear points inside the pinion
    zg = np.asarray(sections["gear"]["z"], float)
    need = np.zeros(len(zg))

    def ask(depth, at):                          # depth (n,) [m] at gear-frame points at (n, 3)
        a = (CUTBACK_MARGIN_M + depth) / np.hypot(at[:, 0], at[:, 1])
        k = np.clip(np.searchsorted(zg, at[:, 2]), 0, len(zg) - 1)
        for o in (-1, 0, 1):
            np.maximum.at(need, np.clip(k + o, 0, len(zg) - 1), a)

    step = gp.angular_pitch1 / angles_per_pitch
    n = angles_per_pitch * CUTBACK_SUBSTEPS
    for phi in phi_ref + np.arange(n) * step / CUTBACK_SUBSTEPS:
        for _, _, d, _, sr, Y in _measure(gp, mem, "pinion", "gear", Xp, phi, delta2, True, reach_m,
                                          _teeth(mem, "pinion")):
            hit = (d < 0) & np.isin(sr, GEAR_CUT)
            if hit.any():
                ask(-d[hit], Y[hit])
        for _, ii, d, _, sr, _ in _measure(gp, mem, "gear", "pinion", Xg, phi, delta2, True, reach_m,
                                           _teeth(mem, "gear")):
            hit = (d < 0) & np.isin(sr, PINION_SWEEPING)
            if hit.any():
                ask(-d[hit], Xg[ii[hit]])
    if not np.any(need > 0):
        return ()
    return tuple((float(z), float(a)) for z, a in zip(zg, need))


def pair_clearance(gp, phi_ref: float, delta2: float = 0.0, sections: dict | None = None,
                   angles_per_pitch: int = ANGLES_PER_PITCH, reach_m: float = REACH_M) -> Clearance:
    """Minimum clearance between all pinion and gear teeth over one mesh period.

    Parameters
    ----------
    gp : GearPairGeometry
    phi_ref : float
        A pinion angle [rad] inside the engagement window (the period starts there).
    delta2 : float
        Gear angle offset [rad] (the unloaded transmission error, about 0).
    sections : dict, optional
        ``{"pinion": ..., "gear": ...}`` from :func:`geometry.circular_arc.solids.tooth_sections`.
    angles_per_pitch : int
        Coarse pinion angles over one angular pitch 2 pi / z1.
    reach_m : float
        Points farther than this outside the other member's tip cylinder are not measured.
    """
    sections = sections or {w: solids.tooth_sections(gp, w, N_SECTIONS, N_PROFILE) for w in ("pinion", "gear")}
    mem = {w: _Member(gp, w, sections[w]) for w in ("pinion", "gear")}
    other_of = {"pinion": "gear", "gear": "pinion"}
    step = gp.angular_pitch1 / angles_per_pitch
    angles = phi_ref + np.arange(angles_per_pitch) * step
    # ---- coarse pass: every angle, the station points, linear sections between the stations
    rows = []                     # (d, working, angle index, query member, query tooth, solid tooth, point)
    tested = set()
    for ia, phi in enumerate(angles):
        for iq, qw in enumerate(("pinion", "gear")):
            for qt, ii, d, st, sr, _ in _measure(gp, mem, qw, other_of[qw], mem[qw].pts, phi, delta2, False,
                                                 reach_m, _teeth(mem, qw)):
                work = (mem[qw].reg[ii] == "drive flank") & (sr == "drive flank")
                n = len(ii)
                rows.append(np.column_stack([d, work, np.full(n, ia), np.full(n, iq), np.full(n, qt), st, ii]))
                tested.update((ia, qw, qt, int(t)) for t in np.unique(st))
    rows = np.concatenate(rows) if rows else np.zeros((0, 7))
    # ---- fine pass around the coarse places of each class within CANDIDATE_MARGIN_M of its best
    result = {}
    for cls, flag in (("working", 1.0), ("other", 0.0)):
        sub = rows[rows[:, 1] == flag]
        top = dict(value=FAR)
        if len(sub):
            sub = sub[sub[:, 0] < sub[:, 0].min() + CANDIDATE_MARGIN_M]
            sub = sub[np.argsort(sub[:, 0])]
            places, seen = [], set()
            for d0, _, ia, iq, qt, st, p in sub:
                qw = ("pinion", "gear")[int(iq)]
                k, j = divmod(int(p), mem[qw].M)
                key = (int(ia), qw, int(qt), int(st), k, j // (2 * FINE_POINTS + 1))
                if key not in seen:
                    seen.add(key)
                    places.append((int(ia), qw, int(qt), k, j))
                if len(places) >= MAX_REFINED:
                    break
            for ia, qw, qt, k, j in places:
                X, R = mem[qw].fine_points(k, j)
                sw = other_of[qw]
                for f in np.linspace(-0.5, 0.5, 5):
                    phi = angles[ia] + f * step
                    for qt2, ii, d, st, sr, Y in _measure(gp, mem, qw, sw, X, phi, delta2, True, reach_m, [qt]):
                        work = (R[ii] == "drive flank") & (sr == "drive flank")
                        m = work if cls == "working" else ~work
                        if not m.any():
                            continue
                        w = int(np.argmin(np.where(m, d, np.inf)))
                        if d[w] < top["value"]:
                            top = dict(value=float(d[w]), phi1_rad=float(phi), **{
                                f"{qw}_region": str(R[ii][w]), f"{sw}_region": str(sr[w]),
                                f"{sw}_tooth": int(st[w]), f"{qw}_tooth": int(qt2),
                                "solid_member": sw, "radius_m": float(np.hypot(Y[w, 0], Y[w, 1])),
                                "axial_m": float(Y[w, 2])})
        result[cls] = top
    other = result["other"]
    value = other.pop("value")
    spacing = mem["gear"].query.spacing / FINE_PROFILE
    working = result["working"]
    return Clearance(min_clearance_m=value, where=other, working_gap_min_m=working.pop("value"),
                     sampling_m=spacing, angles=angles_per_pitch, pairs_tested=len(tested), working_where=working)


def describe(c: Clearance) -> str:
    """One line: the smallest clearance and where it is."""
    w = c.where
    return (f"{c.min_clearance_m * 1e3:+.4f} mm between the pinion {w.get('pinion_region')} and the gear "
            f"{w.get('gear_region')} at pinion angle {math.degrees(w.get('phi1_rad', float('nan'))):.2f} deg, "
            f"{w.get('radius_m', float('nan')) * 1e3:.2f} mm from the {w.get('solid_member')} axis")


#: passes of the gear's coast cut-back at most (each measured on the solid the last one gave: a
#: turn moves the helical flank less far along its normal than the depth asked for, so the passes
#: converge geometrically, by about 0.37 a pass at S = 110 deg); they end when one adds less than
#: CUTBACK_DONE_M at the tip radius
CUTBACK_PASSES, CUTBACK_DONE_M = 12, 1e-6


def cut_back_gear_coast(gp, phi_mid: float, fine: dict, log=None):
    """The pair with its gear's coast side turned into the tooth where the pinion sweeps into it
    (:func:`coast_cutback`), and the check's sections of it; the pair as it is where nothing enters
    (every shipped design).

    A turn moves the helical flank less far along its normal than the depth it was asked for
    (``r |n . e_phi|`` per radian, not ``r``), so each pass after the first divides what is still
    asked at a station by how much of the last turn there came off the depth (a secant step,
    clipped to [0.2, 1]): at S = 110 deg the plain passes took 8 (ratio 0.37 a pass)."""
    z = np.asarray(fine["gear"]["z"], float)
    total = np.zeros(len(z))
    last_step = last_need = None
    for _ in range(CUTBACK_PASSES):
        cut = coast_cutback(gp, phi_mid, fine)
        need = np.array([a for _, a in cut]) if cut else np.zeros(len(z))
        if need.max() * gp.tip_radius2 < CUTBACK_DONE_M:
            break
        step = need
        if last_step is not None:
            took = np.where(last_step > 0, (last_need - need) / np.maximum(last_step, 1e-300), 1.0)
            step = need / np.clip(took, 0.2, 1.0)
        total = total + step
        last_step, last_need = step, need
        gp = replace(gp, coast_cutback2=tuple(zip(z.tolist(), total.tolist())))
        if log is not None:
            log(f"gear coast flank cut back where the pinion sweeps it: up to {1e3 * total.max():.3f} mrad "
                f"at {int(np.sum(total > 0))} of {len(z)} stations")
        fine = dict(fine, gear=solids.tooth_sections(gp, "gear", N_SECTIONS, N_PROFILE))
    return gp, fine


def clearance_after_coast_cut_back(gp, phi_ref: float, sections: dict, log=None):
    """:func:`pair_clearance`, and where what interferes is the pinion sweeping into the gear's
    coast side (:func:`is_coast_side`), again after :func:`cut_back_gear_coast`. Returns
    (clearance, the pair, its sections as sampled here): the tca stage checks a pair so (the
    layout search does not cut back: it reports such a layout as "coast side")."""
    c = pair_clearance(gp, phi_ref, sections=sections)
    if interferes(c) and is_coast_side(c.where):
        gp, sections = cut_back_gear_coast(gp, phi_ref, sections, log)
        c = pair_clearance(gp, phi_ref, sections=sections)
    return c, gp, sections
