"""A tooth solid as its stack of transverse sections, interpolated between the stations.

The sections of :func:`geometry.circular_arc.solids.tooth_sections` turn with the tooth centre
angle c(z) along the face.  Turned back by c(z_k) ("de-rotated"), consecutive sections differ
little, so the section at any z is interpolated from the four stations around it (cubic Lagrange
in z on the uniform stations, the de-rotated points and c(z) alike) and turned by c(z).  Along the
profile each named segment is refined by Catmull-Rom subdivision (the shared segment ends, e.g. the
corner between a flank and its chamfer, stay vertices), so the polygon follows the curved flanks
to well below a micrometre.

:meth:`SectionStack.signed_distance` measures a point against the interpolated section in its own
transverse plane (exact distance to the polygon's segments, sign from the segment or vertex normal:
negative inside the material) and converts it to the distance along the surface normal, first
order: a transverse distance d_T is d_T / |n_xy| along the 3D normal n, whose in-plane part |n_xy|
follows from the segment's tangent and the section's motion along z.  :meth:`SectionStack.points`
samples the surface at any z, for the other member's queries.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

#: "no solid near" distance [m]
FAR = 1.0
#: z-levels per station interval of the candidate-segment search
DENSE_Z = 4


def _turn(P, a):
    """Points (..., 2) turned by a (...) [rad]."""
    c, s = np.cos(a), np.sin(a)
    return np.stack([c * P[..., 0] - s * P[..., 1], s * P[..., 0] + c * P[..., 1]], -1)


def _catmull_rom(P, r):
    """Open polyline P (K, n, 2) refined r times per interval (Catmull-Rom through the points,
    end tangents by reflection); returns (K, (n - 1) r + 1, 2), the old points kept."""
    if r <= 1 or P.shape[1] < 3:
        return P
    ext = np.concatenate([2 * P[:, :1] - P[:, 1:2], P, 2 * P[:, -1:] - P[:, -2:-1]], axis=1)
    t = (np.arange(r) / r)[:, None]
    t2, t3 = t * t, t * t * t
    w = np.concatenate([-0.5 * t3 + t2 - 0.5 * t, 1.5 * t3 - 2.5 * t2 + 1.0,
                        -1.5 * t3 + 2.0 * t2 + 0.5 * t, 0.5 * t3 - 0.5 * t2], axis=1)     # (r, 4)
    n = P.shape[1]
    out = [np.einsum("rj,kjd->krd", w, ext[:, i:i + 4]) for i in range(n - 1)]
    return np.concatenate(out + [P[:, -1:]], axis=1)


def _lagrange(t, nodes):
    """Weights and their d/dt of the Lagrange polynomial through ``nodes`` (m,) at t (P,)."""
    m = len(nodes)
    W = np.ones((len(t), m))
    dW = np.zeros((len(t), m))
    for j in range(m):
        for i in range(m):
            if i == j:
                continue
            W[:, j] *= (t - nodes[i]) / (nodes[j] - nodes[i])
        for i in range(m):
            if i == j:
                continue
            term = np.ones(len(t)) / (nodes[j] - nodes[i])
            for q in range(m):
                if q not in (i, j):
                    term *= (t - nodes[q]) / (nodes[j] - nodes[q])
            dW[:, j] += term
    return W, dW


class SectionStack:
    """Interpolated section stack of one tooth solid.

    Parameters
    ----------
    sec : dict
        ``z`` (K,) uniform stations, ``centre_angle`` (K,), ``loop`` (K, N, 3) counter-clockwise;
        with ``segments`` and ``order`` (the loop's named segments) each is refined along the
        profile by ``refine``.
    regions : (N,) str
        Region name of each loop point (the segment starting there); "cut" for the sector cuts.
    refine : int
        Catmull-Rom subdivisions per loop interval.
    """

    def __init__(self, sec, regions, refine=1):
        self.z = np.asarray(sec["z"], float)
        self.c = np.asarray(sec["centre_angle"], float)
        self.h = float(self.z[1] - self.z[0])
        if not np.allclose(np.diff(self.z), self.h, rtol=1e-9, atol=0.0):
            raise ValueError("SectionStack needs uniformly spaced stations")
        K = len(self.z)
        if "segments" in sec and "order" in sec and refine > 1:
            parts, regs = [], []
            reg_of = {}
            j = 0
            for nm in sec["order"]:
                n = sec["segments"][nm].shape[1] - 1
                reg_of[nm] = regions[j]
                j += n
            for nm in sec["order"]:
                P = _catmull_rom(_turn(sec["segments"][nm][..., :2], -self.c[:, None]), refine)
                parts.append(P[:, :-1])
                regs += [reg_of[nm]] * (P.shape[1] - 1)
            self.D = np.concatenate(parts, axis=1)
            self.regions = np.array(regs)
        else:
            self.D = _turn(np.asarray(sec["loop"], float)[..., :2], -self.c[:, None])
            self.regions = np.asarray(regions)
        N = self.D.shape[1]
        self.N = N
        seg = np.roll(self.D, -1, axis=1) - self.D
        self.spacing = float(np.median(np.linalg.norm(seg[K // 2], axis=-1)))
        # candidate segments of a point: the nearest segment midpoints of the interpolated
        # de-rotated sections at DENSE_Z levels per station interval, with z as third coordinate
        # (a station's own polygon gave wrong candidates where a segment end moves along the profile
        # between stations, e.g. a chamfer start, 0.5 mm per station at a crossed-axes gear face
        # end; the member frame's 3D nearest points lie at other z on a helicoid)
        zl = np.linspace(self.z[0], self.z[-1], (K - 1) * DENSE_Z + 1)
        S, W, _ = self._stencil(zl)
        Dl = np.einsum("pj,pjnd->pnd", W, self.D[S])                    # de-rotated, (Z, N, 2)
        mid = 0.5 * (Dl + np.roll(Dl, -1, axis=1))
        pts = np.concatenate([mid, np.broadcast_to(zl[:, None, None], mid.shape[:2] + (1,))], -1)
        self.tree = cKDTree(pts.reshape(-1, 3))       # (x', y', z): the nearest at about the point's z

    # ---- interpolation in z
    def _stencil(self, zq, order=4):
        """Stations (P, order), weights and d/dz weights of the Lagrange polynomial through them at
        zq (order 4: cubic; 2: linear between the two stations that bracket zq)."""
        K = len(self.z)
        m = min(order, K)
        u = (np.asarray(zq, float) - self.z[0]) / self.h
        k = np.clip(np.floor(u).astype(int), 0, K - 2)
        first = np.clip(k - (m - 1) // 2, 0, K - m)
        S = first[:, None] + np.arange(m)[None, :]
        t = u - first
        if m == 4:                      # nodes 0, 1, 2, 3 (closed form of _lagrange)
            a, b, c, d = t, t - 1.0, t - 2.0, t - 3.0
            W = np.stack([-b * c * d / 6.0, a * c * d / 2.0, -a * b * d / 2.0, a * b * c / 6.0], -1)
            dW = np.stack([-(c * d + b * d + b * c) / 6.0, (c * d + a * d + a * c) / 2.0,
                           -(b * d + a * d + a * b) / 2.0, (b * c + a * c + a * b) / 6.0], -1)
        elif m == 2:
            W = np.stack([1.0 - t, t], -1)
            dW = np.stack([-np.ones_like(t), np.ones_like(t)], -1)
        else:
            W, dW = _lagrange(t, np.arange(m, dtype=float))
        return S, W, dW / self.h

    def centre(self, zq):
        """Tooth centre angle c(z) [rad] and dc/dz at zq (P,)."""
        S, W, dW = self._stencil(np.atleast_1d(zq))
        return np.sum(W * self.c[S], -1), np.sum(dW * self.c[S], -1)

    def points(self, zq, keep=None):
        """Surface points at the axial positions zq (Z,): (Z, N, 3) in the member frame and the
        region of each of the N loop points; ``keep`` (N,) bool selects loop points."""
        zq = np.atleast_1d(np.asarray(zq, float))
        S, W, _ = self._stencil(zq)
        D = np.einsum("pj,pjnd->pnd", W, self.D[S])
        cz = np.sum(W * self.c[S], -1)
        xy = _turn(D, cz[:, None])
        P = np.concatenate([xy, np.broadcast_to(zq[:, None, None], xy.shape[:2] + (1,))], -1)
        if keep is not None:
            return P[:, keep], self.regions[keep]
        return P, self.regions

    # ---- distance
    def signed_distance(self, X, normal=True, n_near=1, order=4, search_radius=np.inf):
        """Signed distance [m] of member-frame points X (M, 3) to the solid, negative inside, and
        the region of the nearest segment.  ``normal``: along the surface normal (first order),
        else in the transverse plane of the point; ``order`` 4: the section interpolated cubically
        in z, 2: linearly (a coarse pass).  Points beyond the face, and points with no segment
        midpoint within ``search_radius`` [m] (inside or outside: the sign is not sought): ``FAR``.
        A finite radius bounds the nearest-midpoint search, which for points far from the surface
        is most of the cost."""
        X = np.asarray(X, float)
        zq = X[:, 2]
        d = np.full(len(X), FAR)
        reg = np.full(len(X), "", dtype=object)
        inside = (zq >= self.z[0]) & (zq <= self.z[-1])
        if not inside.any():
            return d, reg
        idx = np.flatnonzero(inside)
        S, W, dW = self._stencil(zq[idx], order)
        cS = self.c[S]
        cz, dcz = np.sum(W * cS, -1), np.sum(dW * cS, -1)
        Q = _turn(X[idx, :2], -cz)
        N = self.N
        dist0, near = self.tree.query(np.column_stack([Q, zq[idx]]), k=n_near,
                                      distance_upper_bound=search_radius)
        found = np.isfinite(np.reshape(dist0, (len(idx), -1))[:, 0])
        if not found.all():
            idx, S, W, dW, cz, dcz, Q, near = (a[found] for a in (idx, S, W, dW, cz, dcz, Q, near))
            if not len(idx):
                return d, reg
        near = near.reshape(-1, n_near) % N
        cand = np.concatenate([near + o for o in range(-2, 3)], axis=1) % N      # (P, C)
        D = self.D

        def at(ii, Wt):                          # interpolated loop points ii (P, C) at zq: (P, C, 2)
            return np.einsum("pj,pjcd->pcd", Wt, D[S[:, :, None], ii[:, None, :]])
        A, B = at(cand, W), at((cand + 1) % N, W)
        Ap = at((cand - 1) % N, W)
        AB = B - A
        L2 = np.maximum(np.sum(AB * AB, -1), 1e-300)
        R = Q[:, None, :] - A
        tau = np.clip(np.sum(R * AB, -1) / L2, 0.0, 1.0)
        C = A + tau[..., None] * AB
        E = Q[:, None, :] - C
        dist = np.linalg.norm(E, axis=-1)
        best = np.argmin(dist, axis=1)
        r1 = np.arange(len(idx))
        tb, Eb = tau[r1, best], E[r1, best]
        ABb = AB[r1, best]
        n_out = np.stack([ABb[:, 1], -ABb[:, 0]], -1)                            # outward (CCW loop)
        APb = A[r1, best] - Ap[r1, best]
        n_prev = np.stack([APb[:, 1], -APb[:, 0]], -1)
        n_nxt_seg = at(((cand + 2) % N)[r1, best][:, None], W)[:, 0] - B[r1, best]
        n_next = np.stack([n_nxt_seg[:, 1], -n_nxt_seg[:, 0]], -1)
        unit = lambda v: v / np.maximum(np.linalg.norm(v, axis=-1, keepdims=True), 1e-300)
        pseudo = np.where((tb <= 0.0)[:, None], unit(n_out) + unit(n_prev),
                          np.where((tb >= 1.0)[:, None], unit(n_out) + unit(n_next), n_out))
        sgn = np.where(np.sum(Eb * pseudo, -1) < 0, -1.0, 1.0)
        dd = sgn * dist[r1, best]
        if normal:
            # z-motion of the nearest point (de-rotated frame, with the turn of c(z)): t = dC/dz + c' J C
            cb = cand[r1, best][:, None]
            dA, dB = at(cb, dW)[:, 0], at((cb + 1) % N, dW)[:, 0]
            Cb = C[r1, best]
            t = dA + tb[:, None] * (dB - dA) + dcz[:, None] * np.stack([-Cb[:, 1], Cb[:, 0]], -1)
            s = unit(ABb)
            cross = s[:, 0] * t[:, 1] - s[:, 1] * t[:, 0]
            dd = dd / np.sqrt(1.0 + cross * cross)
        d[idx] = dd
        reg[idx] = self.regions[cand[r1, best]]
        return d, reg
