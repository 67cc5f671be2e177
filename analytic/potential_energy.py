"""Potential-energy (analytic) mesh stiffness of an involute spur pair.

Each tooth is a non-uniform cantilever on the tooth centreline x (from the gear centre), of
half thickness h(x) and face width b, loaded at the contact point (x_P, h_P) by a unit normal
force F along the line of action. The force makes the angle alpha_m with the normal to the
centreline (alpha_m = tan alpha_k - psi_b, alpha_k the pressure angle at the contact radius,
psi_b the half tooth angle at the base circle). Strain energies U = F^2 / (2 k) give
(Yang & Lin 1987; Tian 2004; Chen & Shao 2011):

    1/k_b = int [(x_P - x) cos alpha_m - h_P sin alpha_m]^2 / (E I_x) dx,   I_x = 2/3 h^3 b
    1/k_s = int 1.2 cos^2 alpha_m / (G A_x) dx,                             A_x = 2 h b
    1/k_a = int sin^2 alpha_m / (E A_x) dx,                                 G = E / (2 (1 + nu))
    1/k_h = 4 (1 - nu^2) / (pi E b)                                          (Hertz, Yang & Lin)

over the involute from max(r_b, r_f) to the contact point (roll parameter u = tan alpha:
x = r_b (cos t - u sin t), h = r_b (sin t + u cos t), t = psi_b - u, dx = r_b u cos t du); when
the root circle lies below the base circle (r_f < r_b), the tooth continues from the base circle
down to the root circle with the constant half thickness h_b = r_b sin psi_b (Tian 2004; Chen &
Shao 2011), i.e. x from sqrt(r_f^2 - h_b^2) to r_b cos psi_b. The beam is clamped there, on a
flexible gear body (fillet foundation, Sainsot, Velex & Duverger 2004, J. Mech. Des. 126:748):

    1/k_f = cos^2 alpha_m / (E b) [L* (u_f/S_f)^2 + M* (u_f/S_f) + P* (1 + Q* tan^2 alpha_m)]
    X* = A/theta_f^2 + B h_f^2 + C h_f/theta_f + D/theta_f + E h_f + F   (X = L, M, P, Q)
    u_f = x_P - h_P tan alpha_m - r_f  (load line meets the centreline, measured from the root circle),
    S_f = 2 r_f theta_f (root thickness), theta_f the half tooth angle at the root circle (where the
    trochoid fillet meets it, :func:`geometry.involute.fillet_trochoid`), h_f = r_f / r_int,
    r_int the bore (inner rim) radius. The fit covers 1.4 <= h_f <= 7, 0.01 <= theta_f <= 0.12.

The coefficients (Sainsot et al. 2004, Table 1) were cross-checked against the public
implementation in petrobras/ross (ross/gear_mesh_TVMS.py, ``_gear_body_polynominal``) -- read,
not copied. The tooth-pair stiffness is k = 1 / (1/k_h + sum over both teeth (1/k_b + 1/k_s +
1/k_a + 1/k_f)); the mesh stiffness sums the pairs in contact. Spur gears only; plane stress (E)
as in Tian (2004). SI units: m, N, Pa; stiffness in N/m, compliance in m/N.
"""
from __future__ import annotations

import math

import numpy as np

from geometry.involute import fillet_trochoid, path_of_contact
from geometry.involute.section import thickness_half_angle

# Sainsot, Velex & Duverger (2004), Table 1: rows L, M, P, Q; columns A, B, C, D, E, F.
SAINSOT = np.array([
    [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
    [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],
    [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
    [-6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904],
])
SAINSOT_RANGE = {"h_f": (1.4, 7.0), "theta_f": (0.01, 0.12)}
_GL_X, _GL_W = np.polynomial.legendre.leggauss(48)


def _gauss(a, b):
    """Gauss-Legendre nodes (..., n) and weights on [a, b] (arrays broadcast)."""
    a, b = np.asarray(a, float)[..., None], np.asarray(b, float)[..., None]
    half = 0.5 * (b - a)
    return a + half * (_GL_X + 1.0), half * _GL_W


def root_half_angle(pair, i):
    """Half tooth angle theta_f [rad] at the root circle (trochoid fillet end)."""
    end = fillet_trochoid(pair, i, 8)[0][-1]
    return math.atan2(end[0], end[1])


def fillet_coefficients(theta_f, h_f):
    """Sainsot's L*, M*, P*, Q* for root half angle theta_f [rad] and h_f = r_f / r_int [-]."""
    basis = np.array([1 / theta_f ** 2, h_f ** 2, h_f / theta_f, 1 / theta_f, h_f, 1.0])
    return SAINSOT @ basis


def tooth_compliances(pair, i, radius, youngs_modulus, poisson, bore_radius):
    """Compliances [m/N] of tooth ``i`` loaded by a unit normal force at contact radii ``radius``.

    Parameters
    ----------
    pair : geometry.involute.InvolutePair
        Spur pair (helix 0).
    i : int
        1 (pinion) or 2 (wheel).
    radius : array_like
        Contact radii on the involute [m], in [max(r_b, r_f), r_a].
    youngs_modulus, poisson : float
        E [Pa], nu [-].
    bore_radius : float
        r_int [m], bore or inner rim radius of the gear body.

    Returns
    -------
    dict
        ``bending``, ``shear``, ``axial``, ``fillet`` compliances (arrays like ``radius``), and
        ``alpha_m`` [rad], ``fillet_in_range`` (Sainsot's fit range respected), ``contact_depth``
        [m]: the distance from the contact point to the tooth centreline along the load.
    """
    if pair.helix != 0.0:
        raise ValueError("the potential-energy model here is for spur pairs (helix = 0)")
    radius = np.asarray(radius, float)
    if not 0.0 < bore_radius < pair.root_radius(i):
        raise ValueError(f"gear{i}: bore_radius = {bore_radius!r} m must lie in (0, r_f = {pair.root_radius(i):.6g} m)")
    e, g_mod = youngs_modulus, youngs_modulus / (2 * (1 + poisson))
    b = min(pair.gear1.face_width, pair.gear2.face_width)
    rb, rf = pair.base_radius(i), pair.root_radius(i)
    psi_b = float(thickness_half_angle(pair, i, rb))
    u_k = np.sqrt(np.maximum(radius ** 2 / rb ** 2 - 1, 0.0))         # roll parameter at the contact
    alpha_m = u_k - psi_b
    t_k = psi_b - u_k
    x_p, h_p = rb * (np.cos(t_k) - u_k * np.sin(t_k)), rb * (np.sin(t_k) + u_k * np.cos(t_k))
    cm, sm = np.cos(alpha_m)[..., None], np.sin(alpha_m)[..., None]

    def integrals(x, h, w):
        arm = (x_p[..., None] - x) * cm - h_p[..., None] * sm
        area, inertia = 2 * h * b, 2.0 / 3.0 * h ** 3 * b
        return (np.sum(w * arm ** 2 / (e * inertia), -1), np.sum(w * 1.2 * cm ** 2 / (g_mod * area), -1),
                np.sum(w * sm ** 2 / (e * area), -1))

    u0 = math.sqrt(rf ** 2 / rb ** 2 - 1) if rf > rb else 0.0
    u, w = _gauss(np.full_like(u_k, u0), u_k)
    t = psi_b - u
    kb, ks, ka = integrals(rb * (np.cos(t) - u * np.sin(t)), rb * (np.sin(t) + u * np.cos(t)), w * rb * u * np.cos(t))
    if rf < rb:                                        # constant-thickness segment, root circle -> base circle
        h_b = rb * math.sin(psi_b)
        x, w = _gauss(np.full_like(u_k, math.sqrt(rf ** 2 - h_b ** 2)), np.full_like(u_k, rb * math.cos(psi_b)))
        extra = integrals(x, np.full_like(x, h_b), w)
        kb, ks, ka = kb + extra[0], ks + extra[1], ka + extra[2]
    theta_f = root_half_angle(pair, i)
    h_f = rf / bore_radius
    l_, m_, p_, q_ = fillet_coefficients(theta_f, h_f)
    u_f = x_p - h_p * np.tan(alpha_m) - rf
    s_f = 2 * rf * theta_f
    kf = np.cos(alpha_m) ** 2 / (e * b) * (l_ * (u_f / s_f) ** 2 + m_ * u_f / s_f + p_ * (1 + q_ * np.tan(alpha_m) ** 2))
    in_range = (SAINSOT_RANGE["h_f"][0] <= h_f <= SAINSOT_RANGE["h_f"][1]
                and SAINSOT_RANGE["theta_f"][0] <= theta_f <= SAINSOT_RANGE["theta_f"][1])
    return {"bending": kb, "shear": ks, "axial": ka, "fillet": kf, "alpha_m": alpha_m, "fillet_in_range": in_range,
            "contact_depth": h_p / np.cos(alpha_m)}


def hertz_compliance(pair, youngs_modulus, poisson):
    """1/k_h = 4 (1 - nu^2) / (pi E b) [m/N] (Yang & Lin 1987), independent of the position."""
    b = min(pair.gear1.face_width, pair.gear2.face_width)
    return 4 * (1 - poisson ** 2) / (math.pi * youngs_modulus * b)


def weber_banaschek_compliance(pair, s, depth1, depth2, force, youngs_modulus, poisson):
    """Contact compliance [m/N] of two involute teeth after Weber & Banaschek (1953)::

        1/k_c = 2 (1 - nu^2) / (pi E b) [ln(2 h_1 / a) + ln(2 h_2 / a) - nu / (1 - nu)]

    a = sqrt(8 F R (1 - nu^2) / (pi E b)) the Hertz half-width under the normal load F, R the
    relative radius of the involutes at ``s`` (rho_1 = s, rho_2 = T1T2 - s), h_i the distance from
    the contact to tooth i's centreline along the load (``depth1``, ``depth2``). Load-dependent,
    unlike Yang & Lin's constant: the approach of a line contact grows with the log of the body size
    over the contact width (the form Sainsot, Velex & Duverger 2004 and Chaari et al. 2009 use).
    """
    b = min(pair.gear1.face_width, pair.gear2.face_width)
    rho1, rho2 = np.asarray(s, float), pair.line_of_action_length - np.asarray(s, float)
    R = rho1 * rho2 / (rho1 + rho2)
    a = np.sqrt(8 * force * R * (1 - poisson ** 2) / (math.pi * youngs_modulus * b))
    return 2 * (1 - poisson ** 2) / (math.pi * youngs_modulus * b) * (
        np.log(2 * depth1 / a) + np.log(2 * depth2 / a) - poisson / (1 - poisson))


#: PE contact term -> description (pair_stiffness ``contact``)
CONTACT_TERMS = {"yang-lin": "Hertz after Yang & Lin 1987, 4 (1 - nu^2) / (pi E b), constant",
                 "weber-banaschek": "Weber & Banaschek 1953, load-dependent line contact"}


def pair_stiffness(pair, s, youngs_modulus=206e9, poisson=0.3, bore_radius=(None, None), contact="yang-lin",
                   force=None):
    """Single tooth-pair stiffness [N/m] at positions ``s`` [m] from T1 on the line of action.

    Parameters
    ----------
    bore_radius : (float, float)
        r_int of pinion and wheel [m]; None: half the root radius (h_f = 2).
    contact : str
        The contact term, a key of :data:`CONTACT_TERMS`.
    force : float
        Normal load [N]; needed by ``contact = "weber-banaschek"``.

    Returns
    -------
    dict
        ``k`` [N/m], and the compliances [m/N]: ``hertz`` and per tooth ``bending1``, ``shear1``,
        ``axial1``, ``fillet1``, ``bending2``, ... ; ``fillet_in_range``.
    """
    s = np.asarray(s, float)
    radii = (np.hypot(pair.base_radius(1), s), np.hypot(pair.base_radius(2), pair.line_of_action_length - s))
    if contact not in CONTACT_TERMS:
        raise ValueError(f"unknown contact term {contact!r}; valid: {', '.join(CONTACT_TERMS)}")
    if contact == "weber-banaschek" and not (force and force > 0):
        raise ValueError("contact = 'weber-banaschek' needs the normal load force > 0 [N]")
    out, total, in_range, depth = {}, np.zeros(s.shape), True, {}
    for i, r_k in zip((1, 2), radii):
        r_int = bore_radius[i - 1] if bore_radius[i - 1] is not None else 0.5 * pair.root_radius(i)
        c = tooth_compliances(pair, i, r_k, youngs_modulus, poisson, r_int)
        in_range &= c["fillet_in_range"]
        depth[i] = c["contact_depth"]
        for key in ("bending", "shear", "axial", "fillet"):
            out[f"{key}{i}"] = c[key]
            total = total + c[key]
    out["hertz"] = (np.full(s.shape, hertz_compliance(pair, youngs_modulus, poisson)) if contact == "yang-lin" else
                    weber_banaschek_compliance(pair, s, depth[1], depth[2], force, youngs_modulus, poisson))
    total = total + out["hertz"]
    out["k"] = 1.0 / total
    out["fillet_in_range"] = in_range
    return out


def mesh_stiffness(pair, n=200, **material):
    """Single-pair curve over the path of contact and the mesh stiffness over one base pitch.

    Parameters
    ----------
    n : int
        Points per curve.
    **material
        ``youngs_modulus``, ``poisson``, ``bore_radius``, ``contact``, ``force`` as in
        :func:`pair_stiffness`.

    Returns
    -------
    dict
        ``s_pair`` [m] (A..E), ``k_pair`` [N/m]; ``s_mesh`` [m] (A..A + p_bt) and ``k_mesh`` [N/m],
        the sum over the pairs in contact (a reference pair at s, the others at s + j p_bt).
    """
    p = path_of_contact(pair)
    s_pair = np.linspace(p["A"], p["E"], n)
    k_pair = pair_stiffness(pair, s_pair, **material)["k"]
    pb = pair.base_pitch
    s_mesh = np.linspace(p["A"], p["A"] + pb, n, endpoint=False)
    k_mesh = np.zeros(n)
    for j in range(int(math.ceil(pair.transverse_contact_ratio)) + 1):
        sj = s_mesh + j * pb
        inside = sj <= p["E"] * (1 + 1e-14)
        if inside.any():
            k_mesh[inside] += pair_stiffness(pair, sj[inside], **material)["k"]
    return {"s_pair": s_pair, "k_pair": k_pair, "s_mesh": s_mesh, "k_mesh": k_mesh}


def compliance_shares(pair, s, **material):
    """Share of each compliance term in the pair compliance at position ``s`` [m] (sums to 1)."""
    c = pair_stiffness(pair, np.atleast_1d(float(s)), **material)
    total = 1.0 / c["k"][0]
    keys = ["hertz"] + [f"{t}{i}" for i in (1, 2) for t in ("bending", "shear", "axial", "fillet")]
    return {key: float(c[key][0]) / total for key in keys}
