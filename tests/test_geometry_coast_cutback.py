"""The gear's coast cut-back (geometry.circular_arc.interference.coast_cutback), on the S = 110 deg
layout it was made for (designs/paper-s110.toml):

- without it the pinion cuts into the gear's coast side (its coast flank into the gear's tip
  chamfer, 0.39 mm: what the carried coast profile leaves in its way near the tip);
- with it the full-pair check finds no interference, and what moved is the gear's coast side:
  its drive flank lies on the same curve (sampled afresh: the widened space bottom moved the
  fillet tangency), and the coast flank has turned into the tooth (the space wider, never
  narrower) at every station;
- a pair that does not interfere on its coast side is left as it is (the default design).

About 1 min (three passes of the sweep on the S = 110 pair): slow tier."""
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from design.loader import load_design
from geometry.circular_arc import interference, solids, tca
from geometry.circular_arc.from_design import pair_geometry
from geometry.errors import GeometryError

ROOT = Path(__file__).resolve().parent.parent


def _pair(name):
    gp = pair_geometry(load_design(str(ROOT / "designs" / f"{name}.toml")))
    a, b = tca.engagement_window(gp)
    sec = {w: solids.tooth_sections(gp, w, interference.N_SECTIONS, interference.N_PROFILE) for w in ("pinion", "gear")}
    return gp, 0.5 * (a + b), sec


@pytest.mark.slow
def test_the_s110_gear_coast_is_cut_back_on_its_coast_side_only_until_nothing_interferes():
    gp, phi, sec = _pair("paper-s110")
    before = interference.pair_clearance(gp, phi, sections=sec)
    assert interference.interferes(before) and interference.is_coast_side(before.where)
    assert before.min_clearance_m < -0.3e-3
    after, cut_gp, cut_sec = interference.clearance_after_coast_cut_back(gp, phi, sec)
    assert not interference.interferes(after)
    assert max(a for _, a in cut_gp.coast_cutback2) > 0
    g0, g1 = sec["gear"], cut_sec["gear"]
    drive = "flank_" + g0["drive_side"]
    coast = "flank_lo" if drive == "flank_hi" else "flank_hi"
    # the drive flank: its points on the same curve (sampled afresh between a fillet tangency that
    # the widened space bottom moved), within the chord error of the 41-point polyline
    for P0, P1 in zip(g0["segments"][drive][..., :2], g1["segments"][drive][..., :2]):
        r0, r1 = np.hypot(*P0.T), np.hypot(*P1.T)
        inside = (r1 >= r0.min()) & (r1 <= r0.max())
        assert _to_polyline(P1[inside], P0).max() < 2e-6
    # the tooth no wider at any station at mid-depth, thinner where it was cut: the coast turned
    # into the tooth
    r_mid = 0.5 * (gp.root_radius2 + gp.tip_radius2)
    width = [np.abs(_angle_at(g["segments"][drive], r_mid) - _angle_at(g["segments"][coast], r_mid)) for g in (g0, g1)]
    assert np.all(width[1] <= width[0] + 1e-9) and np.any(width[1] < width[0] - 1e-5)


def _angle_at(S, r):
    """Polar angle [rad] of each station's polyline S (K, n, 3) at radius r."""
    out = []
    for P in S[..., :2]:
        rad, ang = np.hypot(*P.T), np.unwrap(np.arctan2(P[:, 1], P[:, 0]))
        o = np.argsort(rad)
        out.append(np.interp(r, rad[o], ang[o]))
    return np.array(out)


def _to_polyline(Q, P):
    """Distance [m] of each point Q (n, 2) to the polyline P (m, 2)."""
    A, B = P[:-1], P[1:]
    AB = B - A
    t = np.clip(np.einsum("nmd,md->nm", Q[:, None] - A, AB) / np.sum(AB * AB, -1), 0.0, 1.0)
    return np.min(np.linalg.norm(Q[:, None] - (A + t[..., None] * AB), axis=-1), axis=1)


def test_a_pair_clear_of_its_coast_side_is_not_cut():
    gp, phi, sec = _pair("paper")
    c, same_gp, same_sec = interference.clearance_after_coast_cut_back(gp, phi, sec)
    assert not interference.interferes(c)
    assert same_gp == gp and same_gp.coast_cutback2 == () and same_sec is sec


def test_a_cut_back_is_checked_and_carried_by_the_geometry():
    gp = pair_geometry(load_design(str(ROOT / "designs" / "paper.toml")))
    z = tuple((0.001 * k, 0.001) for k in range(3))
    assert replace(gp, coast_cutback2=[list(p) for p in z]).coast_cutback2 == z      # lists become tuples
    with pytest.raises(GeometryError, match="coast_cutback2"):
        replace(gp, coast_cutback2=((0.0, -0.01),))
