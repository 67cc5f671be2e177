"""Unloaded tooth contact analysis (TCA) from the two flank surfaces alone.

At each pinion angle phi1 the unknowns (theta1, u1) on the pinion drive flank, (theta2, u2)
on the gear drive flank and the gear rotation error delta2 (phi2 = phi1 z1/z2 + delta2)
are found by Newton's method on

    Rz(phi1) r1(theta1, u1) = O2 + B2 Rz(-phi2) r2(theta2, u2)        (3 equations)
    (n1_f + n2_f) . e_i = 0,  i = 1, 2  (outward normals opposite)     (2 equations)

with e_i two tangents of the pinion flank.  The design formulas are not used: the
starting guess comes from a coarse table of the u = 0 meshing roots and is perturbed in
the tests.  delta2 is the transmission error (gear angle, rad).
"""
from __future__ import annotations

from functools import lru_cache
import math

import numpy as np
from scipy.optimize import brentq

from geometry.hertz import E_STEEL, NU_STEEL, hertz_ellipse  # noqa: F401  (tca.hertz_ellipse: the path's Hertz)
from geometry.circular_arc.pair_geometry import GearPairGeometry
from geometry.errors import GeometryError
from geometry.contact_state import ContactState
from geometry import tooth_pair
from geometry.tooth_pair import normal_force
from geometry.circular_arc.surfaces import (EZ, contact_root_table, gear_axis, gear_drive_flank, gear_drive_flank_phi, pinion_drive_flank, rot_z)



# ---------------------------------------------------------------- placement helpers (vectorised)
def _to_fixed_pinion(phi1, r, n):
    R = rot_z(phi1)
    return np.einsum("...ij,...j->...i", R, r), np.einsum("...ij,...j->...i", R, n)


def _to_fixed_gear(gp, phi2, r, n):
    O2, B2 = gear_axis(gp)
    M = np.einsum("ij,...jk->...ik", B2, rot_z(-phi2))
    return O2 + np.einsum("...ij,...j->...i", M, r), np.einsum("...ij,...j->...i", M, n)


def _residual(gp, phi1, x):
    th1, u1, th2, u2, d2 = x.T
    r1, n1, rt1, _ = pinion_drive_flank(gp, th1, u1, derivs=True)
    X1, N1 = _to_fixed_pinion(phi1, r1, n1)
    e1 = np.einsum("...ij,...j->...i", rot_z(phi1), rt1)
    e1 /= np.linalg.norm(e1, axis=-1, keepdims=True)
    e2 = np.cross(N1, e1)
    r2, n2 = gear_drive_flank(gp, th2, u2)
    X2, N2 = _to_fixed_gear(gp, phi1 * gp.ratio + d2, r2, n2)
    dn = N1 + N2
    res = np.concatenate([(X1 - X2) / gp.rho1,
                          np.sum(dn * e1, -1)[:, None], np.sum(dn * e2, -1)[:, None]], axis=1)
    return res


def _contact_table(gp: GearPairGeometry):
    """Table theta -> phi1 of the u = 0 meshing roots (starting guesses only).

    The continuous root of :func:`geometry.circular_arc.surfaces.contact_root_table` (continued from the
    design point, so that the table never jumps by 2 pi).
    """
    return contact_root_table(gp)


def initial_guess(gp, phi1):
    """Starting (theta1, u1, theta2, u2, delta2) for the TCA Newton at pinion angles phi1."""
    th, ph = _contact_table(gp)
    order = np.argsort(ph)
    t = np.interp(np.asarray(phi1, float), ph[order], th[order], left=np.nan, right=np.nan)
    z = np.zeros_like(t)
    return np.stack([t, z, t, z, z], -1)


def _newton(residual, x, h, max_step, tol, maxiter):
    """Batched Newton on ``residual(x) -> (M, n)`` for x (M, n), central-difference Jacobian.

    Steps are clipped to +-max_step; a row whose residual or Jacobian is not finite becomes NaN.
    """
    n = x.shape[1]
    for _ in range(maxiter):
        F = residual(x)
        J = np.empty((len(x), n, n))
        for j in range(n):
            dx = np.zeros(n)
            dx[j] = h
            J[:, :, j] = (residual(x + dx) - residual(x - dx)) / (2 * h)
        bad = ~np.all(np.isfinite(J), axis=(1, 2)) | ~np.all(np.isfinite(F), axis=1)
        J[bad] = np.eye(n)
        F[bad] = 0.0
        step = np.clip(np.linalg.solve(J, -F[..., None])[..., 0], -max_step, max_step)
        x = x + step
        x[bad] = np.nan
        if np.all(np.abs(step[~bad]) < tol):
            break
    return x


def solve_contact(gp, phi1, x0=None, tol=1e-13, maxiter=40, h=1e-7, strict=True):
    """Newton solution of the TCA equations at pinion angles phi1 (array).

    Returns x (M, 5) = (theta1, u1, theta2, u2, delta2) and the final residual norm (M,).
    Raises GeometryError if Newton does not converge (strict) or returns NaN there (not strict).
    """
    phi1 = np.atleast_1d(np.asarray(phi1, float))
    x = initial_guess(gp, phi1) if x0 is None else np.array(np.broadcast_to(x0, (phi1.size, 5)), float)
    x = _newton(lambda v: _residual(gp, phi1, v), x, h, 0.2, tol, maxiter)
    F = _residual(gp, phi1, x)
    res = np.linalg.norm(F, axis=1)
    if not strict:
        fail = ~np.isfinite(res) | (res > 1e-9)
        x[fail] = np.nan
        res[fail] = np.nan
        return x, res
    if not np.all(np.isfinite(res)) or np.any(res > 1e-9):
        raise GeometryError(f"TCA Newton did not converge (max residual {np.nanmax(res):.3e}) at phi1 = "
                            f"{phi1[np.argmax(np.nan_to_num(res, nan=1e9))]:.6g} rad")
    return x, res


# ---------------------------------------------------------------- curvature
def _second_derivs(f, th, u, h=2e-4):
    r0, n0 = f(th, u)
    rp, _ = f(th + h, u)
    rm, _ = f(th - h, u)
    rup, _ = f(th, u + h)
    rum, _ = f(th, u - h)
    rpp, _ = f(th + h, u + h)
    rpm, _ = f(th + h, u - h)
    rmp, _ = f(th - h, u + h)
    rmm, _ = f(th - h, u - h)
    rt = (rp - rm) / (2 * h)
    ru = (rup - rum) / (2 * h)
    rtt = (rp - 2 * r0 + rm) / h**2
    ruu = (rup - 2 * r0 + rum) / h**2
    rtu = (rpp - rpm - rmp + rmm) / (4 * h * h)
    return r0, n0, rt, ru, rtt, rtu, ruu


def _curvature_tensor(rt, ru, rtt, rtu, ruu, n, e1, e2):
    """Second fundamental form (normal n) in the orthonormal tangent basis (e1, e2)."""
    Jm = np.stack([rt, ru], -1)                       # (..., 3, 2)
    Amat = np.linalg.pinv(Jm) @ np.stack([e1, e2], -1)  # parameter directions of e1, e2
    L = np.sum(rtt * n, -1)
    M = np.sum(rtu * n, -1)
    N = np.sum(ruu * n, -1)
    II = np.stack([np.stack([L, M], -1), np.stack([M, N], -1)], -2)
    return np.swapaxes(Amat, -1, -2) @ II @ Amat


def relative_curvature(gp, phi1, x):
    """Relative curvature tensor K_rel (2x2, 1/m) in the tangent basis (e1, e2) at the contact.

    The gap between the flanks near the contact point is g = 1/2 s^T K_rel s for a tangent
    offset s.  e1 is the unit tangent of the pinion theta-line, e2 = n x e1, n = pinion outward.
    Returns K_rel (M, 2, 2), e1, e2 (M, 3) in the fixed frame.
    """
    phi1 = np.atleast_1d(phi1)
    th1, u1, th2, u2, d2 = x.T
    R1 = rot_z(phi1)
    O2, B2 = gear_axis(gp)
    M2 = np.einsum("ij,...jk->...ik", B2, rot_z(-(phi1 * gp.ratio + d2)))
    rot = lambda R, v: np.einsum("...ij,...j->...i", R, v)
    p = _second_derivs(lambda a, b: pinion_drive_flank(gp, a, b), th1, u1)
    g = _second_derivs(lambda a, b: gear_drive_flank(gp, a, b), th2, u2)
    p = [rot(R1, v) for v in p]
    g = [rot(M2, v) for v in g]
    n = p[1]
    e1 = p[2] / np.linalg.norm(p[2], axis=-1, keepdims=True)
    e2 = np.cross(n, e1)
    K1 = _curvature_tensor(p[2], p[3], p[4], p[5], p[6], n, e1, e2)
    K2 = _curvature_tensor(g[2], g[3], g[4], g[5], g[6], n, e1, e2)
    # heights along n: pinion h1 = 1/2 s K1 s, gear h2 = 1/2 s K2 s; gap = h2 - h1
    return K2 - K1, e1, e2




# ---------------------------------------------------------------- results along the path
def contact_states(gp: GearPairGeometry, phi1, x0=None, strict=True) -> ContactState:
    """Full TCA at pinion angles phi1 (array, rad); NaN rows where unsolved if not strict."""
    phi1 = np.atleast_1d(np.asarray(phi1, float))
    x, res = solve_contact(gp, phi1, x0, strict=strict)
    th1, u1, th2, u2, d2 = x.T
    r1, n1 = pinion_drive_flank(gp, th1, u1)
    r2, n2 = gear_drive_flank(gp, th2, u2)
    X1, N1 = _to_fixed_pinion(phi1, r1, n1)
    X2, N2 = _to_fixed_gear(gp, phi1 * gp.ratio + d2, r2, n2)
    O2, B2 = gear_axis(gp)
    k2 = B2[:, 2]
    K = 0.5 * (X1 + X2)
    Rl1 = np.cross(K, N1) @ EZ
    Rl2 = -(np.cross(K - O2, N1) @ k2)
    Krel, e1, e2 = relative_curvature(gp, phi1, x)
    Ks = 0.5 * (Krel + np.swapaxes(Krel, -1, -2))
    w, v = np.linalg.eigh(Ks)
    dirs = np.einsum("mk,mi->mik", v[:, 0, :], e1) + np.einsum("mk,mi->mik", v[:, 1, :], e2)
    dirs = np.swapaxes(dirs, 1, 2)
    return ContactState(
        phi1=phi1, params=x, point=K, point_pinion=r1, point_gear=r2, normal=N1,
        normal_pinion=n1, normal_gear=n2, lever_arm1=Rl1, lever_arm2=Rl2,
        transmission_error=d2, residual=res,
        normal_misalignment=np.linalg.norm(np.cross(N1, N2), axis=-1),
        curvature=Krel, kappa=w, directions=dirs,
        face_coord_pinion=r1[:, 2], face_coord_gear=r2[:, 2])


def hertz_along_path(cs: ContactState, force, E=E_STEEL, nu=NU_STEEL):
    """Hertz ellipse (a, b, p0, approach) at each contact state for the normal load force [N]."""
    return hertz_ellipse(cs.kappa[:, 0], cs.kappa[:, 1], force, E, nu)


# ---------------------------------------------------------------- engagement window
def working_depth(gp):
    """Radial band [m] of each member's flank that can carry the contact point:
    ((r_min1, r_max1), (r_min2, r_max2)), from the end of the root fillet to the start of the
    tip chamfer (radii about each member's own axis)."""
    return ((gp.r1 - gp.dedendum1 + gp.fillet1, gp.r1 + gp.addendum1 - gp.tip_chamfer1),
            (gp.r2 - gp.dedendum2 + gp.fillet2, gp.r2 + gp.addendum2 - gp.tip_chamfer2))


def _face_excess(gp, phi1, x0=None):
    """How far [m] the contact point lies outside the teeth; <= 0 inside.

    The largest of: |axial coordinate - face centre| - half face width (both members), and the
    radial distance outside each member's working depth (:func:`working_depth`). On crossed
    axes the contact point migrates radially on the gear along the path, so the tooth depth,
    not only the face width, ends the engagement. +inf where the TCA has no solution.
    """
    ex = np.max(np.stack(list(excess_terms(gp, phi1, x0).values())), axis=0)
    return np.where(np.isfinite(ex), ex, np.inf)


#: what each term of the excess measures (the edge that ends the engagement when it reaches 0)
EXCESS_TERMS = ("pinion face", "gear face", "pinion depth", "gear depth")


def excess_terms(gp, phi1, x0=None) -> dict:
    """{term: excess [m]} over each edge at pinion angles phi1 (see :func:`_face_excess`)."""
    x, _ = solve_contact(gp, np.atleast_1d(phi1), x0=x0, strict=False)
    return excess_on_path(gp, path_coordinates(gp, x))


def excess_on_path(gp, fc) -> dict:
    """{term: excess [m]} of contact points whose :func:`path_coordinates` are ``fc``, against
    the faces and depths of ``gp`` (the same path measured against other face placements)."""
    (lo1, hi1), (lo2, hi2) = working_depth(gp)
    return dict(zip(EXCESS_TERMS, (
        np.abs(fc.face_coord_pinion - gp.face_centre1) - 0.5 * gp.face_width1,
        np.abs(fc.face_coord_gear - gp.face_centre2) - 0.5 * gp.face_width2,
        np.maximum(fc.radius_pinion - hi1, lo1 - fc.radius_pinion),
        np.maximum(fc.radius_gear - hi2, lo2 - fc.radius_gear))))


def window_ends_by(gp) -> tuple:
    """(edge that ends meshing-in, edge that ends meshing-out), names from EXCESS_TERMS."""
    a, b = engagement_window(gp)
    t = excess_terms(gp, np.array([a, b]))
    return tuple(max(EXCESS_TERMS, key=lambda k: t[k][i]) for i in range(2))


class _FC:
    pass


def path_coordinates(gp, x):
    """Axial coordinates and radii [m] of the contact points of TCA solutions ``x`` (M, 5) about
    each member's own axis (``face_coord_*``, ``radius_*``): what the window's edges are measured on."""
    r1, _ = pinion_drive_flank(gp, x[:, 0], x[:, 1])
    r2, _ = gear_drive_flank(gp, x[:, 2], x[:, 3])
    fc = _FC()
    fc.face_coord_pinion, fc.face_coord_gear = r1[:, 2], r2[:, 2]
    fc.radius_pinion, fc.radius_gear = np.hypot(r1[:, 0], r1[:, 1]), np.hypot(r2[:, 0], r2[:, 1])
    return fc


def face_coordinates(gp, phi1):
    """Axial face coordinates [m] of the contact point: (pinion along z, gear along k2), each
    measured from that member's face mid-plane (inside the face for |c| <= face width / 2)."""
    x, _ = solve_contact(gp, np.atleast_1d(np.asarray(phi1, float)), strict=False)
    fc = path_coordinates(gp, x)
    return fc.face_coord_pinion - gp.face_centre1, fc.face_coord_gear - gp.face_centre2


def scan_angles(gp: GearPairGeometry, n_scan=181) -> np.ndarray:
    """The pinion angles [rad] the engagement window is scanned on: the range of the continuous
    contact-root table, at most +-pi (it does not depend on where the faces sit)."""
    _, ph = _contact_table(gp)
    return np.linspace(max(ph.min(), -math.pi), min(ph.max(), math.pi), n_scan)


def window_on_scan(gp: GearPairGeometry, phis, ex) -> tuple:
    """Indices (i0, i1) of the first and last scanned angle ``phis`` whose excess ``ex`` over the
    teeth (:func:`_face_excess`) is <= 0; the :class:`GeometryError` of :func:`engagement_window`
    where there is none, the window is not connected, or it reaches the scanned range's ends."""
    inside = ex <= 0
    if not inside.any():
        raise GeometryError(
            "no contact inside both faces: the contact path misses the face widths or the tooth depths "
            f"(face_width1 = {gp.face_width1:.4g} m, face_width2 = {gp.face_width2:.4g} m, "
            f"face centres {gp.face_centre1:.4g} / {gp.face_centre2:.4g} m, working depths "
            f"{tuple(round(v, 6) for d in working_depth(gp) for v in d)} m); "
            f"the smallest excess over the faces is {np.min(ex):.3g} m, it must be <= 0")
    idx = np.where(inside)[0]
    i0, i1 = idx[0], idx[-1]
    if np.any(~inside[i0:i1 + 1]):
        raise GeometryError("the contact leaves the teeth and comes back: engagement window not simply "
                            "connected (check face_centre1/face_centre2, the face widths and the tooth depths)")
    if i0 == 0 or i1 == len(phis) - 1:
        raise GeometryError(
            f"engagement window wider than the scanned range [{math.degrees(phis[0]):.1f}, "
            f"{math.degrees(phis[-1]):.1f}] deg: faces too wide for this model (reduce face_width1/face_width2)")
    return int(i0), int(i1)


@lru_cache(maxsize=64)
def engagement_window(gp: GearPairGeometry, n_scan=181):
    """(phi_in, phi_out) [rad]: pinion angles of meshing-in and meshing-out.

    The contact point lies inside both faces and inside both teeth's working depth for
    phi_in <= phi1 <= phi_out (pinion turning in +phi1).  Found by scanning the TCA over the pinion angles of the continuous contact-root
    table (at most +-pi) and refining both ends with Brent's method (|error| < 1e-12 rad).

    Raises
    ------
    GeometryError
        If the contact never lies inside both faces, leaves them and comes back, or the window
        is wider than the scanned range.
    """
    phis = scan_angles(gp, n_scan)
    i0, i1 = window_on_scan(gp, phis, _face_excess(gp, phis))
    f = lambda p: float(_face_excess(gp, p)[0])
    a = brentq(f, phis[i0 - 1], phis[i0], xtol=1e-13)
    b = brentq(f, phis[i1], phis[i1 + 1], xtol=1e-13)
    return a, b


def engagement_angle(gp):
    """Pinion rotation [rad] from meshing-in to meshing-out (contact inside both teeth)."""
    a, b = engagement_window(gp)
    return b - a


def contact_ratio(gp):
    """Engagement angle / angular pitch 2 pi / z1."""
    return engagement_angle(gp) / gp.angular_pitch1


def pairs_in_contact(gp, phi1):
    """Number of tooth pairs whose contact lies inside both teeth at pinion angle(s) phi1."""
    # pair k is at phi1 + k tau (tooth k behind/ahead of the reference tooth)
    return tooth_pair.pairs_in_contact(phi1, engagement_window(gp), gp.angular_pitch1)


def fe_positions(gp, n=32, engagement=None):
    """The n pinion angles [rad] at which the FE stage solves the single-pair stiffness.

    Equally spaced from meshing-in to meshing-out, ends included:
    phi_i = phi_c - W/2 + i W/(n - 1), i = 0..n-1, with phi_c the centre of the TCA window and
    W = ``engagement`` [rad] (default: the TCA window phi_out - phi_in).  With W larger than
    the TCA window the end positions lie slightly outside the faces (the contact ellipse is
    then cut by the face edge; the FE stage sees a partial contact there).
    """
    if n < 2:
        raise GeometryError(f"n = {n} FE positions: at least 2 are needed (meshing-in and meshing-out)")
    return tooth_pair.spread(engagement_window(gp), n, engagement)


def path(gp, n=65):
    """Contact states at n equally spaced angles over the closed engagement window."""
    a, b = engagement_window(gp)
    return contact_states(gp, np.linspace(a, b, n))


# ---------------------------------------------------------------- checks along the path
def meshing_slope(gp, phi1):
    """|df/dphi1| [m] of the meshing equation on the contact curve at pinion angles phi1.

    f = N . v12 / w; a root that stays away from df/dphi1 = 0 is a regular, continuous branch.
    """
    th, ph = _contact_table(gp)
    order = np.argsort(ph)
    t = np.interp(np.atleast_1d(np.asarray(phi1, float)), ph[order], th[order])
    _, _, _, dfd = gear_drive_flank_phi(gp, t, np.zeros_like(t))
    return np.abs(dfd)


def _gap_residual(gp, X1, N1, d2phi, y):
    th2, u2, g = y.T
    r2, _ = gear_drive_flank(gp, th2, u2)
    X2, _ = _to_fixed_gear(gp, d2phi, r2, np.zeros_like(r2))
    return (X1 + g[:, None] * N1 - X2) / gp.rho1


def flank_gap(gp, phi1, s1, u_off, x=None, tol=1e-14, maxiter=50, h=1e-7):
    """Gap [m] between the flanks along the pinion normal near the contact at pinion angle phi1.

    The pinion flank point at arc length s1 [m] along the pinion theta-line from the contact point
    (theta1 + s1/|r_theta|) and profile offset u_off [rad] (u1 + u_off) is pushed along its
    outward normal until it meets the gear drive flank (placed at phi2 = q phi1 + delta2).
    Returns the signed distance g (> 0: clearance, < 0: interference), NaN where unsolved.
    """
    phi1 = float(phi1)
    if x is None:
        x, _ = solve_contact(gp, np.array([phi1]))
    x = np.asarray(x, float).reshape(5)
    s1, u_off = np.broadcast_arrays(np.asarray(s1, float), np.asarray(u_off, float))
    shape = s1.shape
    s1, u_off = s1.ravel(), u_off.ravel()
    _, _, rt, _ = pinion_drive_flank(gp, x[0], x[1], derivs=True)
    th1 = x[0] + s1 / np.linalg.norm(rt)
    u1 = x[1] + u_off
    r1, n1 = pinion_drive_flank(gp, th1, u1)
    X1, N1 = _to_fixed_pinion(np.full(th1.shape, phi1), r1, n1)
    phi2 = phi1 * gp.ratio + x[4]
    # start: the gear point with the same surface parameters shifted along the path
    y = np.stack([th1, u1, np.zeros_like(th1)], -1)
    y = _newton(lambda v: _gap_residual(gp, X1, N1, phi2, v), y, h, 0.1, tol, maxiter)
    res = np.linalg.norm(_gap_residual(gp, X1, N1, phi2, y), axis=1)
    g = np.where(res < 1e-9, y[:, 2], np.nan)
    return g.reshape(shape)


def nominal_force(gp, torque_pinion, lever_arm=None):
    """Normal tooth force F = T1 / R1 [N] for pinion torque T1 [N m], R1 = k . (K x n) [m]."""
    if lever_arm is None:
        a, b = engagement_window(gp)
        lever_arm = float(contact_states(gp, np.array([0.5 * (a + b)])).lever_arm1[0])
    return normal_force(torque_pinion, lever_arm)
