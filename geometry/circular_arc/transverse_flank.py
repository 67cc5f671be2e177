"""Exact flank curves in the transverse planes of a tooth (plane z = z_k of the member's body frame).

For every profile parameter u the screw parameter theta that puts the analytic flank surface
point (:func:`geometry.circular_arc.surfaces.flank`) in the plane z = z_k is solved by Newton's method
(:func:`transverse_curve`).  :class:`_Flank` holds the dense curve at all stations: exact from
the contact curve toward the root while it is steep, then a straight relief (C1), with an
evaluator at any u, its valid (radius-monotone) range, and the vectorised bracketed root
finder (Illinois) used for the fillet tangency and the chamfer start.
:func:`_angle_at_radius` gives the polar angle of the curve at one radius per station.
"""
from __future__ import annotations

import math

import numpy as np

from geometry.errors import GeometryError
from geometry.polygons import _polar
from geometry.circular_arc.surfaces import flank


def _z_and_dz(gp, name, theta, u, h=1e-6):
    """Flank point, normal and dz/dtheta (central difference); one surface call for the three
    evaluations (the per-call overhead dominates on a few stations)."""
    theta, u = np.broadcast_arrays(np.asarray(theta, float), np.asarray(u, float))
    r3, n3 = flank(gp, name, np.stack([theta, theta + h, theta - h]), np.stack([u, u, u]))
    return r3[0], n3[0], (r3[1][..., 2] - r3[2][..., 2]) / (2 * h)


def _solve_theta(gp, name, z, u, theta0, iters=8):
    """Newton: theta with flank_z(theta, u) = z (vectorised); returns theta, point, normal."""
    th = np.array(theta0, float)
    for _ in range(iters):
        r, n, dz = _z_and_dz(gp, name, th, u)
        step = (r[..., 2] - z) / dz
        step = np.clip(step, -0.3, 0.3)
        th = th - step
        if np.nanmax(np.abs(step)) < 1e-13:
            break
    r, n = flank(gp, name, th, u)
    bad = ~(np.abs(r[..., 2] - z) < 1e-11)
    th = np.where(bad, np.nan, th)
    r = np.where(bad[..., None], np.nan, r)
    n = np.where(bad[..., None], np.nan, n)
    return th, r, n


def _theta_on_contact_curve(gp, name, z, grid=np.linspace(-8.0, 8.0, 1601)):
    """theta at u = 0 with flank_z = z for each station z, on the branch through theta = 0."""
    r, _ = flank(gp, name, grid, np.zeros_like(grid))
    zz = r[:, 2]
    ok = np.isfinite(zz)
    i0 = int(np.argmin(np.abs(grid)))
    # monotone branch around theta = 0
    sgn = np.sign(zz[min(i0 + 1, len(grid) - 1)] - zz[i0])
    lo = i0
    while lo > 0 and ok[lo - 1] and np.sign(zz[lo] - zz[lo - 1]) == sgn:
        lo -= 1
    hi = i0
    while hi < len(grid) - 1 and ok[hi + 1] and np.sign(zz[hi + 1] - zz[hi]) == sgn:
        hi += 1
    zb, tb = zz[lo:hi + 1], grid[lo:hi + 1]
    if sgn < 0:
        zb, tb = zb[::-1], tb[::-1]
    z = np.asarray(z, float)
    if z.min() < zb[0] or z.max() > zb[-1]:
        raise GeometryError(f"{name}: the contact curve does not span the face z in [{z.min():.4g}, {z.max():.4g}] m")
    th0 = np.interp(z, zb, tb)
    th, _, _ = _solve_theta(gp, name, z, np.zeros_like(z), th0)
    return th


def transverse_curve(gp, name, z, u, du_march=0.05):
    """Exact transverse section curve of a flank at stations z (K,) and parameters u (M,).

    theta is continued in u from the contact curve u = 0 (coarse march with Newton steps,
    then a Newton solve of every (z, u) from the interpolated march).

    Returns
    -------
    theta : (K, M) screw parameter (NaN where the surface has no point in the plane).
    r : (K, M, 3) points (r[..., 2] = z), n : (K, M, 3) unit outward normals.
    """
    z = np.asarray(z, float)
    u = np.asarray(u, float)
    th_c = _theta_on_contact_curve(gp, name, z)
    n_hi = max(1, int(math.ceil(max(u.max(), 0.0) / du_march)))
    n_lo = max(1, int(math.ceil(max(-u.min(), 0.0) / du_march)))
    uc = np.concatenate([np.linspace(min(u.min(), 0.0), 0.0, n_lo + 1)[:-1],
                         np.linspace(0.0, max(u.max(), 0.0), n_hi + 1)])
    j0 = n_lo
    thc = np.full((len(z), len(uc)), np.nan)
    thc[:, j0] = th_c
    for rng in (range(j0 + 1, len(uc)), range(j0 - 1, -1, -1)):
        prev = th_c.copy()
        for j in rng:
            t, _, _ = _solve_theta(gp, name, z, np.full_like(z, uc[j]), prev)
            thc[:, j] = t
            prev = np.where(np.isfinite(t), t, prev)
    # guesses on the requested grid (NaN beyond the last coarse solution)
    th0 = np.stack([np.interp(u, uc, row, left=np.nan, right=np.nan) for row in thc])
    U = np.broadcast_to(u, th0.shape)
    Z = np.broadcast_to(z[:, None], th0.shape)
    th0f = np.where(np.isfinite(th0), th0, 0.0)
    th, r, n = _solve_theta(gp, name, Z, U, th0f)
    bad = ~np.isfinite(th0)
    th[bad] = np.nan
    r[bad] = np.nan
    n[bad] = np.nan
    return th, r, n


def _inplane_normal(n):
    """Unit projection of the outward surface normal on the transverse plane (the curve normal)."""
    v = n[..., :2]
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _first_crossing(g):
    """Index i of the first sign change of g along the last axis (g[i], g[i+1]), -1 if none."""
    s = np.sign(g)
    ch = (s[..., :-1] * s[..., 1:] <= 0) & np.isfinite(g[..., :-1]) & np.isfinite(g[..., 1:])
    has = ch.any(-1)
    return np.where(has, np.argmax(ch, axis=-1), -1)


def _illinois(fun, a, b, fa, fb, iters=40, tol=1e-13, ftol=1e-14):
    """Vectorised Illinois (regula falsi) root of fun on brackets [a, b] with fa fb <= 0; stops
    when every bracket is narrower than ``tol`` or every |fun| at the new point is below ``ftol``
    (regula falsi keeps one end, so the bracket itself need not shrink)."""
    a, b, fa, fb = (np.array(v, float) for v in (a, b, fa, fb))
    side = np.zeros(a.shape, int)
    for _ in range(iters):
        c = (a * fb - b * fa) / (fb - fa)
        c = np.where(np.isfinite(c), c, 0.5 * (a + b))
        fc = fun(c)
        left = fa * fc > 0                          # root in [c, b]
        # Illinois: halve the retained end's value when it is kept twice
        fb = np.where(left & (side == 1), 0.5 * fb, fb)
        fa = np.where(~left & (side == -1), 0.5 * fa, fa)
        a, fa = np.where(left, c, a), np.where(left, fc, fa)
        b, fb = np.where(left, b, c), np.where(left, fb, fc)
        side = np.where(left, 1, -1)
        if np.max(np.abs(b - a)) < tol or np.max(np.abs(fc)) < ftol:
            break
    return np.where(np.abs(fa) < np.abs(fb), a, b)


def _tangent_from_normal(nT, ref):
    """Unit in-plane tangent perpendicular to the curve normal nT, oriented along ref."""
    t = np.stack([-nT[..., 1], nT[..., 0]], -1)
    return t * np.sign(np.sum(t * ref, -1, keepdims=True))


class _Flank:
    """Dense transverse curve of one flank at all stations, with an evaluator.

    The curve is exact (Newton on the analytic surface) from u = 0 toward the root while it is
    steep (in-plane tangent within 60 degrees of the radial direction, ``STEEP``; with
    ``steep_relative`` f, within min(STEEP, f x its radial component at the contact curve), for
    a flank that is valid but already less steep there, the gear's above 57 deg helix) and regular;
    beyond that last steep exact point (u_ext) it continues along its tangent (a straight
    relief, C1) so that a fillet can always be fitted.  Points with u beyond u_ext are flagged
    in ``exact`` and are not on the analytic surface.
    """

    STEEP = 0.5     # minimum |radial component| of the unit in-plane tangent
    STRETCH = 5.0   # relief speed / flank speed (the relief is G1, parameterised faster)

    def __init__(self, gp, name, z, u, tip_sign, rot=0.0, steep_relative=None):
        self.gp, self.name, self.z, self.u, self.rot, self.tip_sign = gp, name, z, u, rot, tip_sign
        self.theta, r, n = transverse_curve(gp, name, z, u)
        xy, nT = self._place(r, n)
        K, M = self.theta.shape
        j0 = int(np.argmin(np.abs(u)))
        d = -int(tip_sign)                      # grid step toward the root
        rad = np.hypot(xy[..., 0], xy[..., 1])
        js = np.full(K, j0)
        alive = np.isfinite(rad[:, j0])
        j = j0
        steep = np.full(K, self.STEEP)
        while 0 <= j + d < M:
            step = xy[:, j + d] - xy[:, j]
            ln = np.linalg.norm(step, axis=-1)
            er = xy[:, j] / rad[:, j, None]
            radial = -np.sum(step * er, -1) / ln
            if j == j0 and steep_relative is not None:     # a flank less steep than STEEP at the contact
                steep = np.minimum(steep, steep_relative * np.where(np.isfinite(radial), radial, 1.0))
            alive &= np.isfinite(radial) & (radial >= steep)
            js = np.where(alive, j + d, js)
            j += d
        if np.any(js == j0):
            raise GeometryError(f"{name}: the flank is not steep toward the root at the contact curve")
        rows = np.arange(K)
        fd = (xy[rows, js] - xy[rows, js - d]) / (u[js] - u[js - d])[:, None]
        self.u_ext, self.xy_s, self.nT_s, fd, js = self._junction(xy, nT, js, d, steep, fd)
        self.j_ext = js
        self.dxy_s = self.STRETCH * np.linalg.norm(fd, axis=-1, keepdims=True) * _tangent_from_normal(self.nT_s, fd)
        beyond = (u[None, :] - self.u_ext[:, None]) * d > 0
        du = (u[None, :] - self.u_ext[:, None])
        xy = np.where(beyond[..., None], self.xy_s[:, None] + du[..., None] * self.dxy_s[:, None], xy)
        nT = np.where(beyond[..., None], self.nT_s[:, None], nT)
        self.exact = ~beyond & np.isfinite(self.theta)
        self.xy, self.nT = xy, nT
        self.rad = np.hypot(xy[..., 0], xy[..., 1])

    def _junction(self, xy, nT, js, d, steep, fd, h=1e-4):
        """Start of the straight relief where the exact in-plane tangent's radial component falls
        to ``steep``, between the grid points (per station).

        The grid scan (chords between grid points) puts the last steep point on the u grid, so the
        relief start jumped by a grid step from station to station and the relief, the fillet on it
        and the mid-depth angle the gear's coast follows kinked along z (HX2 gear: second
        differences of the flank's root end up to 40 um between stations, a lofted flank 20-26 um
        off at the face ends).  Here the crossing of the tangent's radial component (from the exact
        normals) is bracketed at the grid points around the scan's last steep point and solved on
        the exact curve; the relief tangent and speed are taken there.  Stations without such a
        bracket keep the grid point.

        Returns u_ext (K,), the exact point xy_s and normal nT_s there (K, 2), dxy/du there (K, 2)
        and the last exact grid index (K,).
        """
        K, M = self.theta.shape
        u = self.u
        rows = np.arange(K)
        u_ext, xy_s, nT_s, fd, j_ext = u[js].copy(), xy[rows, js].copy(), nT[rows, js].copy(), fd.copy(), js.copy()
        # tangent toward the root: the normal turned by 90 degrees, oriented along the last steep chord
        t_js = np.stack([-nT[rows, js, 1], nT[rows, js, 0]], -1)
        sgn = np.sign(np.sum(t_js * (xy[rows, js] - xy[rows, js - d]), -1))

        def excess(P, N, sg, st):    # radial component of the unit tangent toward the root, minus steep
            t = sg[:, None] * np.stack([-N[:, 1], N[:, 0]], -1)
            return -np.sum(t * P, -1) / np.linalg.norm(P, axis=-1) - st

        ja = np.full(K, -1)
        for off in (0, -1, -2):     # the bracket (js + off d, js + (off + 1) d) nearest the scan's end
            a, b = js + off * d, js + (off + 1) * d
            inside = (a >= 0) & (a < M) & (b >= 0) & (b < M)
            a_c, b_c = np.clip(a, 0, M - 1), np.clip(b, 0, M - 1)
            ga = excess(xy[rows, a_c], nT[rows, a_c], sgn, steep)
            gb = excess(xy[rows, b_c], nT[rows, b_c], sgn, steep)
            with np.errstate(invalid="ignore"):
                ok = (ja < 0) & inside & (sgn != 0) & (ga >= 0) & (gb < 0)
            ja = np.where(ok, a, ja)
        f = np.flatnonzero(ja >= 0)
        if len(f) == 0:
            return u_ext, xy_s, nT_s, fd, j_ext
        a = ja[f]
        th_row = self.theta[f]

        def exact(uq):
            th0 = np.array([np.interp(uq[i], u, th_row[i]) for i in range(len(f))])
            _, r, n = _solve_theta(self.gp, self.name, self.z[f], uq, th0)
            return self._place(r, n)

        def fun(uq):
            return excess(*exact(uq), sgn[f], steep[f])
        ua, ub = u[a], u[a + d]
        ue = _illinois(fun, ua, ub, fun(ua), fun(ub))
        P, N = exact(ue)
        Pm, _ = exact(ue - d * h)
        good = np.all(np.isfinite(P), -1) & np.all(np.isfinite(Pm), -1)
        f = f[good]
        u_ext[f], xy_s[f], nT_s[f] = ue[good], P[good], N[good]
        fd[f] = (P[good] - Pm[good]) / (d * h)
        j_ext[f] = a[good]          # the last grid point on the exact side of u_ext
        return u_ext, xy_s, nT_s, fd, j_ext

    def _place(self, r, n):
        c, s = math.cos(self.rot), math.sin(self.rot)
        R = np.array([[c, -s], [s, c]])
        xy = r[..., :2] @ R.T
        nT = _inplane_normal(n) @ R.T
        return xy, nT

    def rotated(self, rot):
        new = object.__new__(type(self))
        new.__dict__.update(self.__dict__)
        new.rot = self.rot + rot
        c, s = math.cos(rot), math.sin(rot)
        R = np.array([[c, -s], [s, c]])
        for k in ("xy", "nT", "xy_s", "dxy_s", "nT_s"):
            setattr(new, k, getattr(self, k) @ R.T)
        return new

    def at(self, uq):
        """(xy, nT) at parameters uq (K, ...): exact (Newton from the dense curve) up to u_ext,
        the straight relief beyond."""
        uq = np.asarray(uq, float)
        shp = uq.shape
        uq2 = uq.reshape(len(self.z), -1)
        d = -self.tip_sign
        beyond = (uq2 - self.u_ext[:, None]) * d > 0
        uc = np.where(beyond, self.u_ext[:, None], uq2)
        # the guesses from the exact grid points and the one just beyond u_ext (u_ext lies between
        # grid points, :meth:`_junction`); the last exact grid point's where that one is not finite
        th_ok = np.where(self.exact, self.theta, np.nan)
        rows = np.arange(len(self.z))
        j_next = np.clip(self.j_ext + d, 0, len(self.u) - 1).astype(int)
        th_ok[rows, j_next] = np.where(np.isfinite(self.theta[rows, j_next]), self.theta[rows, j_next],
                                       self.theta[rows, self.j_ext])
        th0 = np.stack([np.interp(uc[k], self.u, th_ok[k]) for k in range(len(self.z))])
        Z = np.broadcast_to(self.z[:, None], uq2.shape)
        _, r, n = _solve_theta(self.gp, self.name, Z, uc, np.where(np.isfinite(th0), th0, 0.0))
        xy, nT = self._place(r, n)
        du = uq2 - self.u_ext[:, None]
        xy = np.where(beyond[..., None], self.xy_s[:, None] + du[..., None] * self.dxy_s[:, None], xy)
        nT = np.where(beyond[..., None], self.nT_s[:, None], nT)
        return xy.reshape(shp + (2,)), nT.reshape(shp + (2,))

    def covers(self, r, relief=False):
        """Per station: the exact part of the curve (with ``relief``: the curve with its straight
        relief toward the root) reaches radius r (from both sides)."""
        rad = self.rad if relief else np.where(self.exact, self.rad, np.nan)
        with np.errstate(invalid="ignore"):
            return (np.nanmin(rad, axis=1) <= r) & (np.nanmax(rad, axis=1) >= r)

    def subset(self, idx):
        """The same curve at the stations idx only."""
        new = object.__new__(_Flank)
        new.__dict__.update(self.__dict__)
        for k in ("z", "theta", "xy", "nT", "rad", "exact", "j_ext", "u_ext", "xy_s", "dxy_s", "nT_s"):
            setattr(new, k, getattr(self, k)[idx])
        return new

    def is_exact(self, uq):
        """True where uq (K, ...) lies on the exact part of the curve."""
        uq = np.asarray(uq, float)
        return ((uq.reshape(len(self.z), -1) - self.u_ext[:, None]) * (-self.tip_sign) <= 0).reshape(uq.shape)

    def valid_range(self, tip_sign):
        """Per station: last valid grid index toward the tip and toward the root from u = 0.

        Valid = finite and radius strictly monotone (increasing toward the tip)."""
        j0 = int(np.argmin(np.abs(self.u)))
        K, M = self.rad.shape
        out = {}
        for key, d in (("tip", int(tip_sign)), ("root", -int(tip_sign))):
            last = np.full(K, j0)
            alive = np.isfinite(self.rad[:, j0])
            j = j0
            while True:
                jn = j + d
                if jn < 0 or jn >= M:
                    break
                dr = self.rad[:, jn] - self.rad[:, j]
                ok = np.isfinite(self.rad[:, jn]) & ((dr > 0) if key == "tip" else (dr < 0))
                alive &= ok
                last = np.where(alive, jn, last)
                j = jn
            out[key] = last
        return out

    def root_of(self, g_grid, g_exact, j_from, j_to):
        """u of the first zero of g along the grid from j_from toward j_to (per station)."""
        K = len(self.z)
        ua, ub, fa, fb = (np.full(K, np.nan) for _ in range(4))
        for k in range(K):
            d = 1 if j_to[k] >= j_from[k] else -1
            idx = np.arange(j_from[k], j_to[k] + d, d)
            g = g_grid[k, idx]
            i = _first_crossing(g[None, :])[0]
            if i < 0:
                continue
            ua[k], ub[k] = self.u[idx[i]], self.u[idx[i + 1]]
            fa[k], fb[k] = g[i], g[i + 1]
        found = np.isfinite(ua)
        res = np.full(K, np.nan)
        if found.any():
            def fun(uq):
                uu = np.zeros(K)
                uu[found] = uq
                return g_exact(uu)[found]
            res[found] = _illinois(fun, ua[found], ub[found], fa[found], fb[found])
        return res


class _CarriedFlank(_Flank):
    """The curve of a one-station flank ``src`` carried to every station ``z`` by a rotation
    about the axis, ``turn`` (K,) [rad]: a coast flank whose profile is the same at every station
    and which follows the drive flank's twist along the face (the gear, see
    :func:`geometry.circular_arc.solids._carried_sections`).

    ``at`` turns the source's exact evaluation, so every station carries the source station's
    exact curve; ``exact`` is the source's (the surface it lies on is the carried one).
    """

    @classmethod
    def of(cls, src: _Flank, z, turn, name):
        K = len(z)
        new = object.__new__(cls)
        new.__dict__.update(src.__dict__)
        new.src, new.name, new.z = src, name, np.asarray(z, float)
        new.turn = np.asarray(turn, float)
        for k in ("theta", "exact", "j_ext", "u_ext", "rad"):
            A = getattr(src, k)
            setattr(new, k, np.repeat(A[:1], K, axis=0))
        for k in ("xy", "nT", "xy_s", "dxy_s", "nT_s"):
            setattr(new, k, _turn(np.repeat(getattr(src, k)[:1], K, axis=0), new.turn))
        return new

    def rotated(self, rot):
        new = _Flank.rotated(self, rot)
        new.turn = self.turn + rot
        return new

    def at(self, uq):
        uq = np.asarray(uq, float)
        K = len(self.z)
        xy, nT = self.src.at(uq.reshape(1, -1))
        return (_turn(xy.reshape(K, -1, 2), self.turn).reshape(uq.shape + (2,)),
                _turn(nT.reshape(K, -1, 2), self.turn).reshape(uq.shape + (2,)))

    def is_exact(self, uq):
        uq = np.asarray(uq, float)
        return self.src.is_exact(uq.reshape(1, -1)).reshape(uq.shape)

    def subset(self, idx):
        new = _CarriedFlank.of(self.src, self.z[idx], self.turn[idx], self.name)
        return new


def _turn(A, a):
    """Points / vectors A (K, ..., 2) turned about the axis by a (K,) [rad], station by station."""
    c, s = np.cos(a), np.sin(a)
    R = np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)
    return np.einsum("kij,k...j->k...i", R, A)


def _wrap_pi(x):
    return (x + math.pi) % (2 * math.pi) - math.pi


def _angle_at_radius(fl: _Flank, r, tip_sign):
    """Polar angle of each station's flank where its radius is r (from the valid range)."""
    rng = fl.valid_range(tip_sign)
    out = np.full(len(fl.z), np.nan)
    nt = np.full(len(fl.z), np.nan)
    for k in range(len(fl.z)):
        a, b = sorted((rng["tip"][k], rng["root"][k]))
        rad = fl.rad[k, a:b + 1]
        if not (rad.min() <= r <= rad.max()):
            continue
        order = np.argsort(rad)
        ang = np.unwrap(_polar(fl.xy[k, a:b + 1]))
        # the point at radius r on the chord that crosses it (the curve's own polyline, which the
        # continued stations are evaluated on; the angle interpolated linearly in r was up to
        # 1e-5 rad off along the 5x stretched relief)
        i = min(int(np.searchsorted(rad[order], r)), len(rad) - 1)
        i = max(i, 1)
        P, Q = fl.xy[k, a + order[i - 1]], fl.xy[k, a + order[i]]
        dd = Q - P
        qa, qb, qc = dd @ dd, 2 * (P @ dd), P @ P - r * r
        t = (-qb + math.sqrt(max(qb * qb - 4 * qa * qc, 0.0))) / (2 * qa) if qa > 0 else 0.0
        X = P + min(max(t, 0.0), 1.0) * dd
        a_lin = np.interp(r, rad[order], ang[order])
        out[k] = a_lin + _wrap_pi(math.atan2(X[1], X[0]) - a_lin)
        ephi_n = np.interp(r, rad[order], (fl.nT[k, a:b + 1, 1] * np.cos(ang) - fl.nT[k, a:b + 1, 0] * np.sin(ang))[order])
        nt[k] = ephi_n
    return out, nt
