"""Potential-energy mesh stiffness: closed forms of Tian (2004) / Chen & Shao (2011), limits, ISO 6336."""
import math

import numpy as np
import pytest
from scipy.integrate import quad

from analytic.iso6336 import single_stiffness
from analytic.potential_energy import (compliance_shares, fillet_coefficients, hertz_compliance, mesh_stiffness,
                                       pair_stiffness, root_half_angle, tooth_compliances)
from geometry.involute import InvoluteGear, InvolutePair, path_of_contact
from geometry.involute.section import thickness_half_angle

E, NU = 206e9, 0.3
SPUR = InvolutePair(2e-3, InvoluteGear(25, face_width=0.02), InvoluteGear(25, face_width=0.02))
WIDE = InvolutePair(2e-3, InvoluteGear(60, face_width=0.02), InvoluteGear(80, face_width=0.02))   # r_f > r_b


def _tian_involute(pair, i, radius, u0):
    """Tian's alpha-integrals (alpha from -alpha1 to alpha2 - u0), by adaptive quadrature."""
    b = 0.02
    rb = pair.base_radius(i)
    a2 = float(thickness_half_angle(pair, i, rb))
    a1 = math.sqrt(radius ** 2 / rb ** 2 - 1) - a2
    den = lambda a: math.sin(a) + (a2 - a) * math.cos(a)
    kb = quad(lambda a: 3 * (1 + math.cos(a1) * ((a2 - a) * math.sin(a) - math.cos(a))) ** 2 * (a2 - a)
              * math.cos(a) / (2 * E * b * den(a) ** 3), -a1, a2 - u0, epsabs=0, epsrel=1e-11)[0]
    ks = quad(lambda a: 1.2 * (1 + NU) * (a2 - a) * math.cos(a) * math.cos(a1) ** 2 / (E * b * den(a)),
              -a1, a2 - u0, epsabs=0, epsrel=1e-11)[0]
    ka = quad(lambda a: (a2 - a) * math.cos(a) * math.sin(a1) ** 2 / (2 * E * b * den(a)),
              -a1, a2 - u0, epsabs=0, epsrel=1e-11)[0]
    return kb, ks, ka, a1, a2


def test_beam_terms_match_tian_closed_form_root_above_base():
    pair, i = WIDE, 1
    rb, rf = pair.base_radius(i), pair.root_radius(i)
    assert rf > rb
    u0 = math.sqrt(rf ** 2 / rb ** 2 - 1)
    for radius in np.linspace(rf * 1.001, pair.tip_radius(i), 5):
        c = tooth_compliances(pair, i, [radius], E, NU, 0.5 * rf)
        kb, ks, ka, _, _ = _tian_involute(pair, i, radius, u0)
        assert c["bending"][0] == pytest.approx(kb, rel=1e-9)
        assert c["shear"][0] == pytest.approx(ks, rel=1e-9)
        assert c["axial"][0] == pytest.approx(ka, rel=1e-9)


def test_beam_terms_match_chen_shao_closed_form_root_below_base():
    pair, i, b = SPUR, 1, 0.02
    rb, rf = pair.base_radius(i), pair.root_radius(i)
    assert rf < rb
    for radius in np.linspace(rb * 1.001, pair.tip_radius(i), 5):
        c = tooth_compliances(pair, i, [radius], E, NU, 0.5 * rf)
        kb, ks, ka, a1, a2 = _tian_involute(pair, i, radius, 0.0)
        # constant-thickness segment h_b = r_b sin(a2) from x_f = sqrt(r_f^2 - h_b^2) to x_b = r_b cos(a2),
        # load at x_P = r_b [cos a1 + (a1 + a2) sin a1], h_P = r_b [(a1 + a2) cos a1 - sin a1]:
        hb, xb = rb * math.sin(a2), rb * math.cos(a2)
        xf = math.sqrt(rf ** 2 - hb ** 2)
        xp, hp = rb * (math.cos(a1) + (a1 + a2) * math.sin(a1)), rb * ((a1 + a2) * math.cos(a1) - math.sin(a1))
        cm, w = math.cos(a1), hp * math.sin(a1)
        moment3 = ((cm * (xp - xf) - w) ** 3 - (cm * (xp - xb) - w) ** 3) / (3 * cm)
        kb += moment3 / (E * 2 / 3 * hb ** 3 * b)
        ks += 1.2 * cm ** 2 * (xb - xf) * 2 * (1 + NU) / (E * 2 * hb * b)
        ka += math.sin(a1) ** 2 * (xb - xf) / (E * 2 * hb * b)
        assert c["bending"][0] == pytest.approx(kb, rel=1e-9)
        assert c["shear"][0] == pytest.approx(ks, rel=1e-9)
        assert c["axial"][0] == pytest.approx(ka, rel=1e-9)


def test_limiting_behaviour_along_the_path():
    p = path_of_contact(SPUR)
    s = np.linspace(p["A"], p["E"], 50)
    c = pair_stiffness(SPUR, s, E, NU)
    hz = c["hertz"]
    assert np.all(hz == hz[0]) and hz[0] == pytest.approx(4 * (1 - NU ** 2) / (math.pi * E * 0.02), rel=1e-14)
    assert np.all(np.diff(c["bending1"]) > 0)          # pinion contact moves towards its tip
    assert np.all(np.diff(c["bending2"]) < 0)          # wheel contact moves towards its root
    # symmetric 25/25 pair: the curve is symmetric about the pitch point (the middle of A..E)
    assert c["k"] == pytest.approx(c["k"][::-1], rel=1e-9)
    assert p["C"] == pytest.approx(0.5 * (p["A"] + p["E"]), abs=1e-15)
    assert hertz_compliance(SPUR, E, NU) == hz[0]


def test_shares_sum_to_one_and_mesh_adds_pairs():
    p = path_of_contact(SPUR)
    shares = compliance_shares(SPUR, p["C"], youngs_modulus=E, poisson=NU)
    assert sum(shares.values()) == pytest.approx(1.0, abs=1e-12)
    assert all(v > 0 for v in shares.values())
    m = mesh_stiffness(SPUR, n=120, youngs_modulus=E, poisson=NU)
    pb = SPUR.base_pitch
    s = m["s_mesh"]
    k1 = pair_stiffness(SPUR, s, E, NU)["k"]
    k2 = np.where(s + pb <= p["E"], pair_stiffness(SPUR, np.minimum(s + pb, p["E"]), E, NU)["k"], 0.0)
    assert m["k_mesh"] == pytest.approx(k1 + k2, rel=1e-12)
    single = (s + pb > p["E"])
    assert m["k_mesh"][single] == pytest.approx(k1[single], rel=1e-12)


def test_fillet_coefficients_hand_computed():
    # theta_f = 0.1 rad, h_f = 2: L* = -5.574e-5/0.01 - 1.9986e-3*4 - 2.3015e-4*20 + 4.7702e-3*10 + 0.0271*2 + 6.8045
    l_, m_, p_, q_ = fillet_coefficients(0.1, 2.0)
    assert l_ == pytest.approx(-0.005574 - 0.0079944 - 0.004603 + 0.047702 + 0.0542 + 6.8045, abs=1e-9)
    assert m_ == pytest.approx(0.060111 + 0.1124 - 0.166862 - 0.099256 + 0.3248 + 0.9086, abs=1e-9)
    assert p_ == pytest.approx(-0.050952 + 0.742 + 0.0001076 + 0.533 + 0.579 + 0.9236, abs=1e-9)
    assert q_ == pytest.approx(-0.0062042 + 0.0363556 - 0.0081928 + 0.078297 - 0.2944 + 0.6904, abs=1e-9)


def test_fillet_foundation_stiffer_with_a_larger_bore():
    """Sainsot's body is held at the bore: less body material between the root and the bore, less compliance."""
    p = path_of_contact(SPUR)
    rf = SPUR.root_radius(1)
    kf = [tooth_compliances(SPUR, 1, [math.hypot(SPUR.base_radius(1), p["C"])], E, NU, f * rf)["fillet"][0]
          for f in (0.3, 0.5, 0.7)]
    assert kf[0] > kf[1] > kf[2] > 0
    with pytest.raises(ValueError, match="bore_radius"):
        tooth_compliances(SPUR, 1, [rf * 1.05], E, NU, 1.01 * rf)
    assert 0.01 <= root_half_angle(WIDE, 1) <= 0.12


def test_against_iso_6336_single_stiffness():
    """Max single-pair stiffness per face width vs ISO c' (which includes C_M = 0.8, C_B = 0.975)."""
    m = mesh_stiffness(SPUR, n=101, youngs_modulus=E, poisson=NU)
    iso = single_stiffness(SPUR)
    ratio = m["k_pair"].max() / 0.02 / iso["c_prime_N_per_m2"]
    assert 0.8 < ratio < 1.2                                             # measured 1.18
    ratio_mesh = m["k_mesh"].mean() / 0.02 / iso["c_gamma_alpha_N_per_m2"]
    assert 0.8 < ratio_mesh < 1.2                                        # measured 1.15


def test_weber_banaschek_contact_by_hand():
    # Weber & Banaschek (1953): 1/k = 2 (1 - nu^2) / (pi E b) [ln(2 h1 / a) + ln(2 h2 / a) - nu / (1 - nu)],
    # a = sqrt(8 F R (1 - nu^2) / (pi E b)); hand-evaluated at the pitch point of SPUR under 2 kN
    from analytic.potential_energy import weber_banaschek_compliance
    s = path_of_contact(SPUR)["C"]
    rho1, rho2 = s, SPUR.line_of_action_length - s
    R = rho1 * rho2 / (rho1 + rho2)
    a = math.sqrt(8 * 2000.0 * R * 0.91 / (math.pi * E * 0.02))
    expected = 2 * 0.91 / (math.pi * E * 0.02) * (2 * math.log(2 * 1.5e-3 / a) - 0.3 / 0.7)
    assert weber_banaschek_compliance(SPUR, s, 1.5e-3, 1.5e-3, 2000.0, E, NU) == pytest.approx(expected, rel=1e-12)
    # softer than Yang & Lin's constant term; per newton stiffer under a larger load (a grows as sqrt(F))
    wb = pair_stiffness(SPUR, np.array([s]), E, NU, contact="weber-banaschek", force=2000.0)
    yl = pair_stiffness(SPUR, np.array([s]), E, NU)
    assert wb["hertz"][0] > 2 * yl["hertz"][0]
    assert wb["bending1"][0] == yl["bending1"][0]
    assert pair_stiffness(SPUR, np.array([s]), E, NU, contact="weber-banaschek", force=4000.0)["hertz"][0] < wb["hertz"][0]
    with pytest.raises(ValueError, match="yang-lin, weber-banaschek"):
        pair_stiffness(SPUR, np.array([s]), E, NU, contact="johnson")
