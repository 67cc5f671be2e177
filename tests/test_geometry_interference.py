"""Full-pair interference check, the contact ellipse against the tooth edges, and the tip thickness
from the sections -- each against an independent reference.

- signed distance to a stacked-section solid: a helical round bar, whose distance is analytic;
- the shipped HX2 layout with the 0.3 m_n gear fillet interferes (the gear spaces close in a V
  above the root circle, where the pinion tip passes); with a 0.05 m_n fillet it does not;
- the pinion-tip cut of the Hertz ellipse against the area of an ellipse beyond a chord;
- the pinion tip thickness from the sections against the analytic helicoid thickness.
"""
import math
import re

import numpy as np
import pytest

import presets  # tests/presets.py: the shipped designs as GearPairGeometry
from geometry.circular_arc import (ellipse_edges, feasibility, interference, solids, tca)
from geometry.circular_arc import tca_stage as ca_tca
from geometry.circular_arc.surfaces import flank_derivatives
from runner.registry import BY_NAME


def _helical_bar(R=2e-3, c0=5e-3, twist=20.0, n_sec=41, n_pts=400):
    """Sections of a round bar of radius R whose centre circles the z axis at radius c0, turning
    by ``twist`` rad/m along z (a helix), as tooth_sections lays them out."""
    z = np.linspace(-10e-3, 10e-3, n_sec)
    t = np.linspace(0, 2 * np.pi, n_pts, endpoint=False)
    cang = twist * z
    cx, cy = c0 * np.cos(cang), c0 * np.sin(cang)
    loop = np.stack([cx[:, None] + R * np.cos(t)[None], cy[:, None] + R * np.sin(t)[None],
                     np.broadcast_to(z[:, None], (n_sec, n_pts))], -1)
    sec = dict(z=z, centre_angle=cang, loop=loop)
    return sec, np.array(["drive flank"] * n_pts), (R, c0, twist)


def test_signed_distance_of_a_helical_bar_is_the_transverse_and_the_normal_distance():
    """The section stack against a helical round bar: in the point's transverse plane its distance
    is analytic; along the surface normal it is the minimum over the bar's surface (Nelder-Mead on
    the surface parameters, an independent reference)."""
    from scipy.optimize import minimize
    from geometry.circular_arc.section_stack import FAR, SectionStack
    sec, reg, (R, c0, twist) = _helical_bar()
    solid = SectionStack(sec, reg)
    rng = np.random.default_rng(1)
    X = np.column_stack([rng.uniform(-9e-3, 9e-3, 4000), rng.uniform(-9e-3, 9e-3, 4000),
                         rng.uniform(-9.5e-3, 9.5e-3, 4000)])
    d, _ = solid.signed_distance(X, normal=False)
    cang = twist * X[:, 2]
    exact = np.hypot(X[:, 0] - c0 * np.cos(cang), X[:, 1] - c0 * np.sin(cang)) - R
    near = np.abs(exact) < 1e-3
    # chord of 400 points on R = 2 mm: 0.1 um; the cubic interpolation between stations of the
    # turned circles is exact to well below that
    assert np.max(np.abs(d[near] - exact[near])) < 0.2e-6
    assert np.all(np.sign(d[np.abs(exact) > 1e-6]) == np.sign(exact[np.abs(exact) > 1e-6]))
    dn, _ = solid.signed_distance(X)
    surf = lambda p: np.array([c0 * np.cos(twist * p[0]) + R * np.cos(p[1]),
                               c0 * np.sin(twist * p[0]) + R * np.sin(p[1]), p[0]])
    for i in np.flatnonzero(np.abs(exact) < 30e-6)[:12]:
        x = X[i]
        t0 = math.atan2(x[1] - c0 * math.sin(twist * x[2]), x[0] - c0 * math.cos(twist * x[2]))
        res = minimize(lambda p: np.sum((x - surf(p)) ** 2), [x[2], t0], method="Nelder-Mead",
                       options=dict(xatol=1e-13, fatol=1e-22, maxiter=4000))
        ref = math.sqrt(res.fun) * np.sign(exact[i])
        assert abs(dn[i] - ref) < 0.2e-6 + 0.02 * abs(ref)      # first order in d / R
        assert abs(ref) < abs(exact[i])                         # the normal distance is the shorter
    outside = solid.signed_distance(np.array([[c0, 0.0, 12e-3]]))[0]
    assert outside[0] == FAR                                     # beyond the face: no solid
    # a bounded search: the same distances where a surface point is within the radius, FAR beyond
    db, _ = solid.signed_distance(X, search_radius=0.5e-3)
    assert np.array_equal(db[np.abs(exact) < 0.4e-3], dn[np.abs(exact) < 0.4e-3])
    assert np.all(db[np.abs(exact) > 0.6e-3] == FAR)


@pytest.fixture(scope="module")
def hx2_sections():
    mn = presets.hx2().normal_module
    gp = presets.hx2(fillet1=0.3 * mn, fillet2=0.3 * mn)       # HX2 with its former 0.3 m_n root fillets
    return gp, {w: solids.tooth_sections(gp, w, interference.N_SECTIONS, interference.N_PROFILE)
                for w in ("pinion", "gear")}


def test_shipped_hx2_fillet_cuts_into_the_pinion_tip_and_a_small_fillet_does_not(hx2_sections):
    gp, sec = hx2_sections
    a, b = tca.engagement_window(gp)
    bad = interference.pair_clearance(gp, 0.5 * (a + b), sections=sec, angles_per_pitch=6)
    assert bad.min_clearance_m < -0.15e-3                   # the issue measured about -0.25 mm
    assert bad.where["gear_region"] == "root fillet"
    assert bad.where["pinion_region"] in ("tip", "tip chamfer")
    small = gp.with_(fillet2=0.05 * gp.normal_module)
    sec2 = dict(sec, gear=solids.tooth_sections(small, "gear", interference.N_SECTIONS, interference.N_PROFILE))
    ok = interference.pair_clearance(small, 0.5 * (a + b), sections=sec2, angles_per_pitch=6)
    assert ok.min_clearance_m > 0.0
    assert abs(ok.working_gap_min_m) < 30e-6              # the working contact itself: zero gap


def _chord_fraction(t):
    """Area fraction of an ellipse beyond a chord at t = distance / support half-width."""
    t = np.clip(t, -1, 1)
    return (np.arccos(t) - t * np.sqrt(1 - t * t)) / np.pi


def test_pinion_tip_cut_of_the_ellipse_matches_the_chord_area():
    gp = presets.hx2()
    a, b = tca.engagement_window(gp)
    cs = tca.contact_states(gp, np.array([0.5 * (a + b)]))
    hz = tca.hertz_along_path(cs, tca.nominal_force(gp, 100.0))
    cut = ellipse_edges.ellipse_cuts(gp, cs, hz)["pinion_tip"][0]
    # independent: walk up the profile (u) from the contact to the chamfer start, distance rho1 du;
    # the ellipse's half-width along the profile direction e_u
    th, u = cs.params[0, 0], cs.params[0, 1]
    hi = tca.working_depth(gp)[0][1]
    rad = lambda uu: float(np.hypot(*flank_derivatives(gp, "pinion_drive", np.array([th]), np.array([uu]))[0][0, :2]))
    sgn = 1.0 if rad(u + 1e-3) > rad(u) else -1.0
    lo_u, hi_u = u, u + sgn * 1.0
    for _ in range(60):                                      # bisection for the chamfer-start radius
        mid = 0.5 * (lo_u + hi_u)
        lo_u, hi_u = (mid, hi_u) if rad(mid) < hi else (lo_u, mid)
    dist = gp.rho1 * abs(lo_u - u)                           # arc length along the rho1 profile
    ru = flank_derivatives(gp, "pinion_drive", np.array([th]), np.array([u]))[3][0]
    c, s_ = math.cos(cs.phi1[0]), math.sin(cs.phi1[0])
    e_u = np.array([[c, -s_, 0.0], [s_, c, 0.0], [0.0, 0.0, 1.0]]) @ (ru / np.linalg.norm(ru))
    da, db = cs.directions[0]
    h = math.hypot(hz["a"][0] * float(da @ e_u), hz["b"][0] * float(db @ e_u))
    expected = _chord_fraction(dist / h)
    assert 0.2 < cut < 0.45                                  # the edge contact the issue names
    assert cut == pytest.approx(expected, abs=0.04)


def test_pinion_tip_thickness_from_sections_equals_the_helicoid_formula(hx2_sections):
    gp, sec = hx2_sections
    from_sections = feasibility.tip_thickness_from_sections(gp, "pinion", sec["pinion"])
    analytic = feasibility.pinion_normal_thickness(gp, gp.tip_radius1)
    assert from_sections == pytest.approx(analytic, rel=2e-3)
    assert feasibility.tip_thickness_from_sections(gp, "gear", sec["gear"]) > 0.25 * gp.normal_module


def test_the_stage_refuses_an_interfering_design_naming_the_place_and_the_parameter(hx2_sections, tmp_path,
                                                                                      coarse_interference):
    from design.errors import DesignError
    from design.loader import load_design
    from geometry.circular_arc import tca_stage as stage
    from conftest import ROOT, write_variant
    gp, sec = hx2_sections                                      # presets.hx2(): the 0.3 m_n gear fillet
    path = write_variant(tmp_path, {("gear", "fillet_radius_factor"): "0.3"}, name="fillet03",
                         text=(ROOT / "designs" / "hx2.toml").read_text().replace('name = "hx2"', 'name = "paper"'))
    design = load_design(path)
    a, b = tca.engagement_window(gp)
    with pytest.raises(DesignError) as err:
        stage.check_interference(design, gp, 0.5 * (a + b), sec)
    msg = str(err.value)
    assert "fillet03.toml" in msg and "fillet_radius_factor" in msg and "root fillet" in msg
    assert "interfere" in msg and "mm from the" in msg


def test_every_refusal_advice_names_keys_the_geometry_reads():
    """What an interference refusal tells the user to change is a key of a section the tca stage
    reads (a key it does not read would change nothing: the coast-flank advice once named
    [excitation] backlash_mm, which the geometry never sees)."""
    reads = set(BY_NAME["tca"].reads)
    for *_, advice in ca_tca._INTERFERENCE_FIX:
        named = set(re.findall(r"\[(\w+)\]", advice))
        assert named and named <= reads, (advice, named - reads)
