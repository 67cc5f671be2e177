"""Stage 'tca' of the circular-arc pair: tooth surfaces, unloaded tooth contact analysis, Hertz
ellipses, FE positions, solids (the stage itself is :mod:`geometry.tca_stage`).

``preflight`` refuses infeasible designs before any work (DesignError naming the [gear] / [fe]
keys); ``compute`` returns a :class:`geometry.circular_arc.results.CircularArcTca` (SI); ``write`` writes summary.json, tca.csv,
fe_positions.csv and the contact-path / ellipse figures.
"""
from __future__ import annotations

import csv
import dataclasses
import math

import numpy as np

from design.errors import DesignError
from runner.atomic import write_json

from geometry.circular_arc import ellipse_edges, feasibility, interference, pair_figure, plots, solids, tca
from geometry.columns import write_columns
from geometry.circular_arc.from_design import pair_geometry
from geometry.circular_arc.pair_geometry import GearPairGeometry
from geometry.errors import GeometryError
from geometry.tooth_pair import EDGE_CONTACT_FRACTION
from geometry.circular_arc.results import CircularArcTca

N_PATH = 65           # path samples over the engagement window
FE_TOLERANCE_DEG = 1.0

#: (pinion region, gear region) of the smallest clearance -> what to change, for the refusal message
_INTERFERENCE_FIX = (
    (("tip", "tip chamfer"), ("root fillet", "root"),
     "lower [gear] fillet_radius_factor (the gear's tooth spaces close in a V above the root circle, "
     "where the pinion tip passes) or addendum_pinion_factor, or raise dedendum_gear_factor"),
    (("root fillet", "root"), ("tip", "tip chamfer"),
     "lower [gear] addendum_gear_factor or fillet_radius_factor, or raise dedendum_pinion_factor"),
    # the geometry's coast-side thinning is its own 0.06 m_p (docs/geometry.md), not [excitation]
    # backlash_mm: that key would change nothing here
    (("coast flank",), None, "change [gear] shaft_angle_deg or the helix angles (the gear's coast flank is its "
     "thinnest station's conjugate profile carried along the face, docs/geometry.md)"),
)

# which [gear] keys move each GearPairGeometry quantity named in a GeometryError message
_KEYS = (
    ("addendum1", "addendum_pinion_factor"), ("dedendum1", "dedendum_pinion_factor"),
    ("addendum2", "addendum_gear_factor"), ("dedendum2", "dedendum_gear_factor"),
    ("face_width1", "face_width_pinion_mm"), ("face_width2", "face_width_gear_mm"),
    ("shaft_angle", "shaft_angle_deg"), ("helix1", "helix_angle_pinion_deg"), ("helix2", "helix_angle_gear_deg"),
    ("l_K", "contact_height_factor"), ("rho1", "profile_radius_pinion_mm"), ("rho2", "profile_radius_gear_mm"),
    ("normal_module", "module_mm"), ("pressure_angle", "pressure_angle_deg"), ("fillet", "fillet_radius_factor"),
    ("chamfer", "tip_chamfer_factor"), ("z1", "teeth_pinion"), ("z2", "teeth_gear"),
)


def _gear_keys(message):
    keys = [k for q, k in _KEYS if q in message]
    return keys or ["module_mm", "shaft_angle_deg", "helix_angle_pinion_deg", "helix_angle_gear_deg"]


def _geometry(design):
    gp = None
    try:
        gp = pair_geometry(design)
        checks = feasibility.check_feasible(gp)
    except GeometryError as exc:
        msg = str(exc)
        if gp is not None and msg.startswith("pointed"):
            mp = gp.rho1 / 1.5
            lo = gp.l_K * math.sin(gp.pressure_angle) / mp
            hi = feasibility.max_addendum1(gp) / mp
            raise DesignError(design.path, [
                f"[gear] addendum_pinion_factor = {design.gear.addendum_pinion_factor:g}: {msg}; "
                f"allowed addendum_pinion_factor in [{lo:.3f}, {hi:.3f}] (x m_p = rho1 / 1.5 = {mp * 1e3:.3f} mm)"]) from None
        raise DesignError(design.path, [f"[gear] {', '.join(_gear_keys(msg))}: {msg}"]) from None
    return gp, checks


def _fe_span(design, window):
    """FE engagement span [rad]: [fe] engagement_deg, or the TCA window if 0."""
    W = window[1] - window[0]
    want = design.fe.engagement_rad
    if want == 0:
        return W
    if want > W + math.radians(FE_TOLERANCE_DEG):
        raise DesignError(design.path, [
            f"[fe] engagement_deg = {math.degrees(want):.3f} exceeds the contact-analysis window "
            f"{math.degrees(W):.3f} deg by more than {FE_TOLERANCE_DEG} deg; allowed: 0 (use the window) or "
            f"(0, {math.degrees(W) + FE_TOLERANCE_DEG:.3f}] deg"])
    return want


def _interference_advice(where) -> str:
    p, g = where.get("pinion_region"), where.get("gear_region")
    for pr, gr, fix in _INTERFERENCE_FIX:
        if p in pr and (gr is None or g in gr):
            return fix
    return "change [gear] shaft_angle_deg / helix angles, the addenda or fillet_radius_factor"


def check_interference(design, gp, phi_mid, sections, ctx=None):
    """Full-pair clearance over one mesh period, with the gear's coast side cut back first where
    that is what interferes (:func:`geometry.circular_arc.interference.clearance_after_coast_cut_back`);
    DesignError (exit 2) where the teeth still interfere. Returns (clearance, the pair, the
    check's sections of it)."""
    c, gp, sections = interference.clearance_after_coast_cut_back(gp, phi_mid, sections,
                                                                  ctx.log if ctx is not None else None)
    if interference.interferes(c):
        raise DesignError(design.path, [
            f"[gear]: the teeth interfere: {interference.describe(c)} (allowed: clearance >= "
            f"-{interference.TOLERANCE_M * 1e3:.3f} mm, the check's resolution); {_interference_advice(c.where)}"])
    return c, gp, sections


def preflight(design):
    """Refuse a design whose geometry is infeasible or whose [fe] span exceeds the TCA window."""
    gp, checks = _geometry(design)
    _fe_span(design, checks["engagement_rad"])
    if design.fe.positions < 2:
        raise DesignError(design.path, [f"[fe] positions = {design.fe.positions}: at least 2 are needed"])


def compute(design, inputs, ctx):
    gp, checks = _geometry(design)
    a, b = checks["engagement_rad"]
    span = _fe_span(design, (a, b))
    ctx.log(f"engagement window {math.degrees(a):.2f} .. {math.degrees(b):.2f} deg")
    phi = np.linspace(a, b, N_PATH)
    cs = tca.contact_states(gp, phi)
    R1 = float(np.mean(cs.lever_arm1))
    F = tca.nominal_force(gp, design.load.torque_pinion_N_m, R1)
    E, nu = design.material.youngs_modulus_Pa, design.material.poisson_ratio
    hz = tca.hertz_along_path(cs, F, E, nu)
    zc1, zc2 = cs.face_coord_pinion - gp.face_centre1, cs.face_coord_gear - gp.face_centre2
    # profile coordinate: arc length along the normal profile from the design contact curve
    prof1, prof2 = cs.params[:, 1] * gp.rho1, cs.params[:, 3] * gp.rho2
    fe_phi = tca.fe_positions(gp, design.fe.positions, span)
    # the check on its own, finer profile sampling: at the solids' 25 points per flank the working
    # contact read -0.088 um on HX1 and -0.31 um on the default (at 41: -0.066 and -0.13 um, about 0 as
    # it should; not -88 um, as this comment once said: a mm/um slip, docs/geometry.md)
    fine = {w: solids.tooth_sections(gp, w, interference.N_SECTIONS, interference.N_PROFILE) for w in ("pinion", "gear")}
    ctx.log("interference check: every pinion tooth against every gear tooth over one mesh period")
    clearance, gp, _ = check_interference(design, gp, float(0.5 * (a + b)), fine, ctx)
    sections = pair_figure.member_sections(gp)
    try:
        gear_tip = feasibility.check_gear_pointed(gp, sections["gear"])
    except GeometryError as exc:
        raise DesignError(design.path, [f"[gear] addendum_gear_factor = {design.gear.addendum_gear_factor:g}: {exc}"]) from None
    cuts = ellipse_edges.ellipse_cuts(gp, cs, hz)
    fe_states = tca.contact_states(gp, fe_phi, strict=False)     # handed to the FE stage
    cuts_fe = ellipse_edges.ellipse_cuts(gp, fe_states, tca.hertz_along_path(fe_states, F, E, nu))
    return CircularArcTca(
        sections=sections,
        clearance=dataclasses.asdict(clearance),
        ellipse_cuts=cuts, fe_ellipse_cut_fraction=cuts_fe["area"],
        fe_ellipse_cut_edge=[ellipse_edges.worst_edge(cuts_fe, i) for i in range(len(fe_phi))],
        geometry=dataclasses.asdict(gp), gear_type="circular-arc",
        phi_rad=phi,
        contact_point_m=cs.point, normal=cs.normal,
        contact_point_pinion_m=cs.point_pinion, contact_point_gear_m=cs.point_gear,
        surface_params=cs.params,
        lever_arm_m=cs.lever_arm1, lever_arm_gear_m=cs.lever_arm2,
        transmission_error_rad=cs.transmission_error,
        normal_misalignment=cs.normal_misalignment,
        curvature_1_per_m=cs.kappa, curvature_directions=cs.directions,
        meshing_slope_m=tca.meshing_slope(gp, phi),
        hertz_a_m=np.asarray(hz["a"]), hertz_b_m=np.asarray(hz["b"]),
        hertz_p0_Pa=np.asarray(hz["p0"]), hertz_approach_m=np.asarray(hz["approach"]),
        face_coord_pinion_m=zc1, face_coord_gear_m=zc2,
        profile_coord_pinion_m=prof1, profile_coord_gear_m=prof2,
        engagement_rad=(float(a), float(b)), engagement_angle_rad=float(b - a),
        contact_ratio=float((b - a) / gp.angular_pitch1), pitch_rad=float(gp.angular_pitch1),
        pairs_in_contact=tca.pairs_in_contact(gp, phi),
        fe_positions_rad=fe_phi, fe_engagement_rad=float(span), fe_contact_states=fe_states,
        nominal_force_N=F, E_Pa=E, poisson_ratio=nu,
        tip_thickness_pinion_m=float(checks["tip_thickness1_m"]), tip_thickness_gear_m=gear_tip,
        envelope_trimmed_fraction=checks["envelope"]["trimmed_fraction"],
    )


def summary(r):
    g = r.geometry
    return dict(
        design_layout=g["name"],
        engagement_angle_deg=math.degrees(r.engagement_angle_rad),
        meshing_in_deg=math.degrees(r.engagement_rad[0]), meshing_out_deg=math.degrees(r.engagement_rad[1]),
        contact_ratio=r.contact_ratio, pitch_deg=math.degrees(r.pitch_rad),
        pairs_in_contact_min=int(np.min(r.pairs_in_contact)), pairs_in_contact_max=int(np.max(r.pairs_in_contact)),
        lever_arm_pinion_m=float(np.mean(r.lever_arm_m)), lever_arm_gear_m=float(np.mean(r.lever_arm_gear_m)),
        lever_arm_variation_m=float(np.ptp(r.lever_arm_m)),
        max_abs_transmission_error_rad=float(np.max(np.abs(r.transmission_error_rad))),
        max_normal_misalignment=float(np.max(r.normal_misalignment)),
        min_meshing_slope_m=float(np.min(r.meshing_slope_m)),
        curvature_min_1_per_m=float(np.min(r.curvature_1_per_m[:, 0])),
        curvature_max_1_per_m=float(np.max(r.curvature_1_per_m[:, 1])),
        nominal_force_N=r.nominal_force_N,
        hertz_a_max_m=float(np.max(r.hertz_a_m)), hertz_b_max_m=float(np.max(r.hertz_b_m)),
        hertz_p0_max_Pa=float(np.max(r.hertz_p0_Pa)), hertz_approach_max_m=float(np.max(r.hertz_approach_m)),
        fe_positions=int(len(r.fe_positions_rad)), fe_engagement_deg=math.degrees(r.fe_engagement_rad),
        tip_thickness_pinion_m=r.tip_thickness_pinion_m, tip_thickness_gear_m=r.tip_thickness_gear_m,
        envelope_trimmed_fraction=r.envelope_trimmed_fraction,
        face_centre_pinion_m=g["face_centre1"], face_centre_gear_m=g["face_centre2"],
        min_clearance_mm=r.clearance["min_clearance_m"] * 1e3,
        min_clearance_where=r.clearance["where"],
        working_contact_gap_min_mm=r.clearance["working_gap_min_m"] * 1e3,
        ellipse_cut_fraction_max=float(np.max(r.ellipse_cuts["area"])),
        ellipse_cut_fraction_mean=float(np.mean(r.ellipse_cuts["area"])),
        ellipse_cut_load_fraction_max=float(np.max(r.ellipse_cuts["load"])),
        ellipse_cut_worst_edge=ellipse_edges.worst_edge(r.ellipse_cuts, int(np.argmax(r.ellipse_cuts["area"]))),
        fe_positions_edge_contact=int(np.sum(r.fe_ellipse_cut_fraction > EDGE_CONTACT_FRACTION)),
    )


def write(result, outdir, design):
    write_json(outdir / "summary.json", summary(result))
    r = result
    cols = [("phi_rad", r.phi_rad)]
    cols += [(f"contact_{c}_m", r.contact_point_m[:, i]) for i, c in enumerate("xyz")]
    cols += [(f"normal_{c}", r.normal[:, i]) for i, c in enumerate("xyz")]
    cols += [("lever_arm_pinion_m", r.lever_arm_m), ("lever_arm_gear_m", r.lever_arm_gear_m),
             ("transmission_error_rad", r.transmission_error_rad),
             ("curvature_min_1_per_m", r.curvature_1_per_m[:, 0]), ("curvature_max_1_per_m", r.curvature_1_per_m[:, 1]),
             ("hertz_a_m", r.hertz_a_m), ("hertz_b_m", r.hertz_b_m), ("hertz_p0_Pa", r.hertz_p0_Pa),
             ("hertz_approach_m", r.hertz_approach_m),
             ("face_coord_pinion_m", r.face_coord_pinion_m), ("face_coord_gear_m", r.face_coord_gear_m),
             ("ellipse_cut_fraction", r.ellipse_cuts["area"]), ("ellipse_cut_load_fraction", r.ellipse_cuts["load"])]
    cols += [(f"ellipse_cut_{k}", r.ellipse_cuts[k]) for k in r.ellipse_cuts if k not in ("area", "load")]
    cols += [("pairs_in_contact", r.pairs_in_contact)]
    write_columns(outdir / "tca.csv", cols)
    with open(outdir / "fe_positions.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["index", "phi_rad", "phi_deg", "phi_from_meshing_in_deg", "ellipse_cut_fraction", "ellipse_cut_by"])
        for i, p in enumerate(r.fe_positions_rad):
            w.writerow([i, f"{p:.12e}", f"{math.degrees(p):.6f}", f"{math.degrees(p - r.fe_positions_rad[0]):.6f}",
                        f"{r.fe_ellipse_cut_fraction[i]:.4f}", r.fe_ellipse_cut_edge[i]])
    plots.contact_path(r, outdir / "contact_path_pinion.png", "pinion")
    plots.contact_path(r, outdir / "contact_path_gear.png", "gear")
    plots.contact_ellipses(r, outdir / "contact_ellipses.png")
    plots.ellipse_cuts(r, outdir / "contact_ellipse_cut.png")
    gp = GearPairGeometry(**r.geometry)
    mid = len(r.phi_rad) // 2
    sections = r.sections
    pair_figure.tooth_pair(gp, float(r.phi_rad[mid]), r.contact_point_m[mid], r.normal[mid],
                           outdir / "tooth_pair.png", sections)
    pair_figure.export_solids(gp, outdir, sections)
