"""Whole tooth sections continued along the helix beyond the complete stations.

The fallback of :func:`geometry.circular_arc.solids.tooth_sections` when continuing only the short flank
(:mod:`geometry.circular_arc.continued_flank`) fails: the stations outside the complete block are copied
from the nearest complete section, screwed along the helix and frozen smoothly (C1).
"""
from __future__ import annotations

import math

import numpy as np


def _extend_helically(s, z, idx):
    """Fill the stations outside idx from the nearest complete section screwed along the helix.

    The section shape is continued C1: with the rate of change D of the (de-rotated) shape at
    the block end, the shape at distance t beyond it is P_end + D lam (1 - exp(-t / lam)),
    lam = 2 station spacings, i.e. it freezes smoothly (a slope jump would make the smooth
    loft ring into the exact part of the flank).
    """
    K = len(z)
    cz = s["centre_angle"]
    zc = s["z"]
    n = len(zc)
    lam = 2.0 * (zc[1] - zc[0])

    def rot_xy(P, a):
        a = np.asarray(a, float)
        shp = a.shape + (1,) * (P.ndim - 1 - a.ndim)
        c, sn = np.cos(a).reshape(shp), np.sin(a).reshape(shp)
        Q = P.copy()
        Q[..., 0] = c * P[..., 0] - sn * P[..., 1]
        Q[..., 1] = sn * P[..., 0] + c * P[..., 1]
        return Q

    ends = {}
    for side, (ke, kp) in (("lo", (0, 1)), ("hi", (n - 1, n - 2))):
        slope = (cz[ke] - cz[kp]) / (zc[ke] - zc[kp])
        ends[side] = (ke, kp, slope)

    def move(P):
        out = np.empty((K,) + P.shape[1:])
        out[idx] = P
        for k in range(K):
            if k in idx:
                continue
            side = "lo" if k < idx[0] else "hi"
            ke, kp, slope = ends[side]
            dzp = zc[kp] - zc[ke]
            D = (rot_xy(P[kp], -slope * dzp) - P[ke]) / dzp          # shape rate at the end (end frame)
            t = z[k] - zc[ke]
            ta = abs(t)
            Q = P[ke] + D * np.sign(t) * lam * (1.0 - math.exp(-ta / lam))
            Q = rot_xy(Q, slope * t)
            Q[..., 2] = z[k]
            out[k] = Q
        return out

    out = dict(s)
    src_k = np.clip(np.arange(K) - idx[0], 0, n - 1)
    out["z"] = z
    out["segments"] = {k: move(v) for k, v in s["segments"].items()}
    out["arc_centres"] = {k: move(v[:, None, :])[:, 0] for k, v in s["arc_centres"].items()}
    out["loop"] = move(s["loop"])
    ca = np.empty(K)
    ca[idx] = cz
    for k in range(K):
        if k not in idx:
            ke, _, slope = ends["lo" if k < idx[0] else "hi"]
            ca[k] = cz[ke] + slope * (z[k] - zc[ke])
    out["centre_angle"] = ca
    ext = np.ones(K, bool)
    ext[idx] = False
    out["exact"] = {k: v[src_k] & ~ext[:, None] for k, v in s["exact"].items()}
    out["trimmed"], out["relief"] = s["trimmed"][src_k], s["relief"][src_k]
    out["tip_width_transverse"] = np.where(ext, np.nan, s["tip_width_transverse"][src_k])
    out["u_limits"] = {k: tuple(np.where(ext, np.nan, a[src_k]) for a in v) for k, v in s["u_limits"].items()}
    out["extrapolated"] = ext
    out["exact_z_range"] = (float(zc[0]), float(zc[-1]))
    # the complete block's breaks at their stations, and the block's ends (the continuation
    # freezes the shape from there: a kink along z, geometry.occ.loft)
    out["loft_breaks"] = _with_breaks(tuple(int(idx[k]) for k in s.get("loft_breaks", ())), (idx[0], idx[-1]), K)
    return out


def _with_breaks(breaks, more, K):
    """The sorted interior stations (0 < k < K - 1) of ``breaks`` and ``more``."""
    return tuple(sorted({int(k) for k in (*breaks, *more) if 0 < k < K - 1}))
