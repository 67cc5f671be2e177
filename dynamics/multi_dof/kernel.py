"""Fixed-step RK4 of the multi-DOF gear-pair model (numba-compiled): one run with RMS windows and
decimated histories (:func:`integrate`), and an ensemble of runs for speed sweeps
(:func:`run_ensemble`).

Equations of motion in the bodies' local coordinates q (``dynamics.multi_dof.assembly``)::

    q'' = M^-1 f - M^-1 (K q + C q') - F(t) M^-1 G(t),
    F = k(t) f_b(delta) + c delta',  delta = G(t) . q - e(t),  delta' = G(t) . q' - e'(t)

with M diagonal, K and C the (sparse) support stiffness and damping, G the mesh vector, k the mesh
stiffness and e the transmission error, each a Fourier series in the mesh phase w t (e also a
sinusoid at w_e), f_b the backlash dead zone. The mesh and e phasors advance by exact rotations,
re-synchronised with sin / cos every ``RESYNC`` steps, as in the SDOF kernel; G(t + h) of one
step is G(t) of the next, so a step evaluates the series twice (t + h/2, t + h) and the
right-hand side four times. The last of the four, at the new state, is the next step's first.

Kept separate from dynamics/rk4.py and dynamics/sweep/kernel.py (the SDOF model's).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

RESYNC = 256
#: floating-point freedoms for the compiler (fused multiply-add, reassociated sums); no assumptions on
#: inf / NaN, which the running extrema start from
FAST = {"contract", "reassoc", "nsz", "arcp"}

# per-segment running sums (time response); then per bearing B_* columns from BEARING_BASE
(W_COUNT, W_SX, W_SX2, W_SF, W_SF2, W_FMAX, W_FMIN, W_XMAX, W_XMIN, W_LOSS, W_IMPACTS, W_BACK,
 W_SV2) = range(13)
BEARING_BASE = 13
(B_SFX, B_SFY, B_SFR2, B_FRMAX, B_SFA, B_SFA2, B_FAMAX) = range(7)
N_BEARING_COLUMNS = 7

# history columns: then radial force magnitude and axial force per bearing
H_T, H_X, H_V, H_F = range(4)
N_HISTORY_BASE = 4


def n_window_columns(n_bearings: int) -> int:
    return BEARING_BASE + N_BEARING_COLUMNS * n_bearings


@njit(cache=True, inline="always", fastmath=FAST)
def _dead_zone(x, b):
    if x > b:
        return x - b
    if x < -b:
        return x + b
    return 0.0


@njit(cache=True, inline="always", fastmath=FAST)
def _region(x, b):
    if x > b:
        return 1
    if x < -b:
        return -1
    return 0


@njit(cache=True, inline="always", fastmath=FAST)
def _terms(c1, s1, ce, se, cg, sg, a, bs, Gc, Gs, g_const, hc, hs, w, E, w_e, minv, G, g, n):
    """k, e, e' at the phasors (c1, s1) = (cos w t, sin w t), (ce, se) = (cos w_e t, sin w_e t);
    fills G (mesh vector) and g = M^-1 G."""
    k = a[0]
    sa = se * cg + ce * sg                     # sin(w_e t + gamma)
    ca = ce * cg - se * sg
    e = E * sa
    ed = E * w_e * ca
    if not g_const:
        for i in range(n):
            G[i] = Gc[0, i]
    cj = 1.0
    sj = 0.0
    for j in range(1, a.shape[0]):
        cn = cj * c1 - sj * s1
        sj = sj * c1 + cj * s1
        cj = cn
        k += a[j] * cj + bs[j - 1] * sj
        e += hc[j - 1] * cj + hs[j - 1] * sj
        ed += j * w * (hs[j - 1] * cj - hc[j - 1] * sj)
        if not g_const:
            for i in range(n):
                G[i] += Gc[j, i] * cj + Gs[j - 1, i] * sj
    if not g_const:
        for i in range(n):
            g[i] = G[i] * minv[i]
    return k, e, ed


@njit(cache=True, inline="always", fastmath=FAST)
def _rhs(q, v, acc, G, g, k, e, ed, fm, rows, cols, kv, cv, c, b, n):
    """acc = q'' at (q, v); returns the mesh force F, delta and delta'."""
    d = -e
    dd = -ed
    for i in range(n):
        d += G[i] * q[i]
        dd += G[i] * v[i]
    F = k * _dead_zone(d, b) + c * dd
    for i in range(n):
        acc[i] = fm[i] - F * g[i]
    for m in range(rows.shape[0]):
        j = cols[m]
        acc[rows[m]] -= kv[m] * q[j] + cv[m] * v[j]
    return F, d, dd


@njit(cache=True, inline="always", fastmath=FAST)
def _step(q, v, a1, h, W, Gh, gh, kh, eh, edh, G1, g1, k1, e1, ed1, fm, rows, cols, kv, cv, c, b, n):
    """One RK4 step from (q, v) with a1 = q'' there; q, v, a1 become those at t + h.
    W (9, n) is work space. Returns F, delta, delta' at t + h."""
    q2, v2, a2, q3, v3, a3, q4, v4, a4 = W[0], W[1], W[2], W[3], W[4], W[5], W[6], W[7], W[8]
    hh = 0.5 * h
    for i in range(n):
        q2[i] = q[i] + hh * v[i]
        v2[i] = v[i] + hh * a1[i]
    _rhs(q2, v2, a2, Gh, gh, kh, eh, edh, fm, rows, cols, kv, cv, c, b, n)
    for i in range(n):
        q3[i] = q[i] + hh * v2[i]
        v3[i] = v[i] + hh * a2[i]
    _rhs(q3, v3, a3, Gh, gh, kh, eh, edh, fm, rows, cols, kv, cv, c, b, n)
    for i in range(n):
        q4[i] = q[i] + h * v3[i]
        v4[i] = v[i] + h * a3[i]
    _rhs(q4, v4, a4, G1, g1, k1, e1, ed1, fm, rows, cols, kv, cv, c, b, n)
    h6 = h / 6.0
    for i in range(n):
        q[i] += h6 * (v[i] + 2.0 * (v2[i] + v3[i]) + v4[i])
        v[i] += h6 * (a1[i] + 2.0 * (a2[i] + a3[i]) + a4[i])
    return _rhs(q, v, a1, G1, g1, k1, e1, ed1, fm, rows, cols, kv, cv, c, b, n)


@njit(cache=True, inline="always", fastmath=FAST)
def _bearing(q, v, bqi, bqv, bvi, bvv, j, comp):
    """Force component ``comp`` of bearing j: the nonzeros of its row on q and on q'."""
    f = 0.0
    for m in range(bqi.shape[2]):
        f += bqv[j, comp, m] * q[bqi[j, comp, m]] + bvv[j, comp, m] * v[bvi[j, comp, m]]
    return f


@njit(cache=True, inline="always", fastmath=FAST)
def _copy(src, dst, n):
    for i in range(n):
        dst[i] = src[i]


# nogil: the stages' figures are drawn in a thread (runner.run) while this integrates
@njit(cache=True, nogil=True, fastmath=FAST)
def integrate(q, v, h, n_steps, w, w_e, gamma, E, a, bs, Gc, Gs, g_const, hc, hs, minv, fm, rows, cols, kv, cv,
              c, b, bqi, bqv, bvi, bvv, seg_start, decimate, hist, segs):
    """Integrate n_steps RK4 steps of size h from t = 0 and the state (q, v) (updated in place).

    Parameters (SI): w, w_e mesh and transmission-error angular frequencies, gamma the latter's phase,
    E its amplitude; a (a_0..a_L), bs (b_1..b_L) the stiffness series [N/m]; Gc (L+1, n), Gs (L, n)
    the mesh vector's series (constant G: g_const, Gc[0] used); hc, hs (L) the e harmonics [m];
    minv = diag(M)^-1; fm = M^-1 f; rows, cols, kv, cv the nonzeros of M^-1 K and M^-1 C; c, b the
    mesh damping [N s/m] and half backlash [m]; bqi, bqv and bvi, bvv (n_b, 3, m) the nonzeros (indices,
    values) of the bearing force rows on q and on q' (``response.bearing_nonzeros``).

    Fills ``segs`` (running sums per segment: steps seg_start[s] <= n < seg_start[s + 1]; columns
    W_* and per bearing B_* from BEARING_BASE) and ``hist`` (every ``decimate`` steps: t, delta,
    delta', F, then per bearing |F_radial| and F_axial). Returns the number of history rows.
    """
    n = q.shape[0]
    nb = bqi.shape[0]
    W = np.empty((9, n))
    a1 = np.empty(n)
    G0 = np.empty(n)
    g0 = np.empty(n)
    Gh = np.empty(n)
    gh = np.empty(n)
    G1 = np.empty(n)
    g1 = np.empty(n)
    if g_const:
        for i in range(n):
            G0[i] = Gc[0, i]
            g0[i] = Gc[0, i] * minv[i]
        _copy(G0, Gh, n)
        _copy(g0, gh, n)
        _copy(G0, G1, n)
        _copy(g0, g1, n)
    cg, sg = math.cos(gamma), math.sin(gamma)
    ch, sh, cf, sf = math.cos(0.5 * w * h), math.sin(0.5 * w * h), math.cos(w * h), math.sin(w * h)
    ceh, seh, cef, sef = math.cos(0.5 * w_e * h), math.sin(0.5 * w_e * h), math.cos(w_e * h), math.sin(w_e * h)
    segs[:, :] = 0.0
    seg = 0
    seg_end = seg_start[1]
    row = segs[0]
    _init_row(row, nb)
    c1, s1, ce, se = 1.0, 0.0, 1.0, 0.0
    k0, e0, ed0 = _terms(c1, s1, ce, se, cg, sg, a, bs, Gc, Gs, g_const, hc, hs, w, E, w_e, minv, G0, g0, n)
    F, d, dd = _rhs(q, v, a1, G0, g0, k0, e0, ed0, fm, rows, cols, kv, cv, c, b, n)
    region = _region(d, b)
    n_hist = 0
    dec = 0
    resync = RESYNC
    for step in range(n_steps + 1):
        # ---- record the state at t_n
        if step == seg_end:
            seg += 1
            seg_end = seg_start[seg + 1]
            row = segs[seg]
            _init_row(row, nb)
        rg = _region(d, b)
        row[W_COUNT] += 1.0
        row[W_SX] += d
        row[W_SX2] += d * d
        row[W_SV2] += dd * dd
        row[W_SF] += F
        row[W_SF2] += F * F
        row[W_FMAX] = max(row[W_FMAX], F)
        row[W_FMIN] = min(row[W_FMIN], F)
        row[W_XMAX] = max(row[W_XMAX], d)
        row[W_XMIN] = min(row[W_XMIN], d)
        if rg == 0:
            row[W_LOSS] += 1.0
        elif rg < 0:
            row[W_BACK] += 1.0
        if rg != 0 and region == 0 and step > 0:
            row[W_IMPACTS] += 1.0
        region = rg
        rec = dec == 0 and n_hist < hist.shape[0]
        if rec:
            hist[n_hist, H_T] = step * h
            hist[n_hist, H_X] = d
            hist[n_hist, H_V] = dd
            hist[n_hist, H_F] = F
        for j in range(nb):
            fx = _bearing(q, v, bqi, bqv, bvi, bvv, j, 0)
            fy = _bearing(q, v, bqi, bqv, bvi, bvv, j, 1)
            fa = _bearing(q, v, bqi, bqv, bvi, bvv, j, 2)
            fr2 = fx * fx + fy * fy
            base = BEARING_BASE + N_BEARING_COLUMNS * j
            row[base + B_SFX] += fx
            row[base + B_SFY] += fy
            row[base + B_SFR2] += fr2
            row[base + B_FRMAX] = max(row[base + B_FRMAX], math.sqrt(fr2))
            row[base + B_SFA] += fa
            row[base + B_SFA2] += fa * fa
            row[base + B_FAMAX] = max(row[base + B_FAMAX], abs(fa))
            if rec:
                hist[n_hist, N_HISTORY_BASE + 2 * j] = math.sqrt(fr2)
                hist[n_hist, N_HISTORY_BASE + 2 * j + 1] = fa
        if rec:
            n_hist += 1
        dec += 1
        if dec == decimate:
            dec = 0
        if step == n_steps:
            break
        # ---- one step: the series at t + h/2 and t + h
        resync -= 1
        if resync == 0:
            resync = RESYNC
            t = step * h
            c1, s1, ce, se = math.cos(w * t), math.sin(w * t), math.cos(w_e * t), math.sin(w_e * t)
        c2, s2 = c1 * ch - s1 * sh, s1 * ch + c1 * sh
        ce2, se2 = ce * ceh - se * seh, se * ceh + ce * seh
        kh, eh, edh = _terms(c2, s2, ce2, se2, cg, sg, a, bs, Gc, Gs, g_const, hc, hs, w, E, w_e, minv, Gh, gh, n)
        c1, s1 = c1 * cf - s1 * sf, s1 * cf + c1 * sf
        ce, se = ce * cef - se * sef, se * cef + ce * sef
        k1, e1, ed1 = _terms(c1, s1, ce, se, cg, sg, a, bs, Gc, Gs, g_const, hc, hs, w, E, w_e, minv, G1, g1, n)
        F, d, dd = _step(q, v, a1, h, W, Gh, gh, kh, eh, edh, G1, g1, k1, e1, ed1, fm, rows, cols, kv, cv, c, b, n)
    return n_hist


@njit(cache=True, inline="always", fastmath=FAST)
def _init_row(row, nb):
    row[W_FMAX] = -np.inf
    row[W_FMIN] = np.inf
    row[W_XMAX] = -np.inf
    row[W_XMIN] = np.inf
    for j in range(nb):
        row[BEARING_BASE + N_BEARING_COLUMNS * j + B_FRMAX] = 0.0
        row[BEARING_BASE + N_BEARING_COLUMNS * j + B_FAMAX] = 0.0


# ---------------------------------------------------------------------------------------------- sweeps
# per-run statistics over the record window (dx = delta - x_ref), then B_* per bearing from S_BEARING_BASE
(S_COUNT, S_SX, S_SX2, S_SDX, S_SDX2, S_SF, S_SF2, S_FMAX, S_FMIN, S_XMAX, S_XMIN, S_LOSS, S_BACK,
 S_IMPACTS, S_BACK_IMPACTS, S_XC, S_XS, S_FC, S_FS) = range(19)
S_BEARING_BASE = 19

# per-run parameters: floats and integers
(P_W, P_WE, P_STE, P_LOAD, P_XREF, P_T) = range(6)
N_PF = 6
(I_FIRST, I_LAST, I_STEPS, I_PFIRST, I_PLAST) = range(5)
N_PI = 5


def n_run_columns(n_bearings: int) -> int:
    return S_BEARING_BASE + N_BEARING_COLUMNS * n_bearings


@njit(cache=True, inline="always", fastmath=FAST)
def _hermite_state(u, h, q0, v0, a0, q1, v1, a1, qo, vo, n):
    """(q, q') at t + u h by cubic Hermite interpolation between the step ends, into qo, vo."""
    h00 = (1 + 2 * u) * (1 - u) ** 2
    h10 = u * (1 - u) ** 2
    h01 = u * u * (3 - 2 * u)
    h11 = u * u * (u - 1)
    for i in range(n):
        qo[i] = h00 * q0[i] + h10 * h * v0[i] + h01 * q1[i] + h11 * h * v1[i]
        vo[i] = h00 * v0[i] + h10 * h * a0[i] + h01 * v1[i] + h11 * h * a1[i]


@njit(cache=True, fastmath=FAST)
def run_one(state, h, pi, pf, a, bs, Gc, Gs, g_const, hc, hs, gamma, minv, fm0, rows, cols, kv, cv, c, b,
            bqi, bqv, bvi, bvv, stats, poinc):
    """Integrate one run from ``state`` = (q, q') at t = 0 (updated in place to the state at the last
    recorded mesh-period boundary); fill ``stats`` (S_*, B_* per bearing over the record window) and
    ``poinc`` (delta at the boundaries p = pi[I_PFIRST] .. pi[I_PLAST])."""
    n = state.shape[0] // 2
    nb = bqi.shape[0]
    w, w_e, E, load, x_ref, T = pf[P_W], pf[P_WE], pf[P_STE], pf[P_LOAD], pf[P_XREF], pf[P_T]
    n_first, n_last, n_int, p, p_last = pi[I_FIRST], pi[I_LAST], pi[I_STEPS], pi[I_PFIRST], pi[I_PLAST]
    q = state[:n].copy()
    v = state[n:].copy()
    fm = np.empty(n)
    for i in range(n):
        fm[i] = load * fm0[i]
    W = np.empty((9, n))
    a1 = np.empty(n)
    q0 = np.empty(n)
    v0 = np.empty(n)
    a0 = np.empty(n)
    qp = np.empty(n)
    vp = np.empty(n)
    G0 = np.empty(n)
    g0 = np.empty(n)
    Gh = np.empty(n)
    gh = np.empty(n)
    G1 = np.empty(n)
    g1 = np.empty(n)
    Gb = np.empty(n)                    # G at the mesh-period boundaries (phase 0)
    for i in range(n):
        Gb[i] = 0.0
        for j in range(Gc.shape[0]):
            Gb[i] += Gc[j, i]
    if g_const:
        for i in range(n):
            G0[i] = Gc[0, i]
            g0[i] = Gc[0, i] * minv[i]
        _copy(G0, Gh, n)
        _copy(g0, gh, n)
        _copy(G0, G1, n)
        _copy(g0, g1, n)
    e_h = 0.0
    for j in range(hc.shape[0]):
        e_h += hc[j]                     # the harmonics of e at phase 0
    for col in range(stats.shape[0]):
        stats[col] = 0.0
    stats[S_FMAX] = -np.inf
    stats[S_FMIN] = np.inf
    stats[S_XMAX] = -np.inf
    stats[S_XMIN] = np.inf
    cg, sg = math.cos(gamma), math.sin(gamma)
    ch, sh, cf, sf = math.cos(0.5 * w * h), math.sin(0.5 * w * h), math.cos(w * h), math.sin(w * h)
    ceh, seh, cef, sef = math.cos(0.5 * w_e * h), math.sin(0.5 * w_e * h), math.cos(w_e * h), math.sin(w_e * h)
    c1, s1, ce, se = 1.0, 0.0, 1.0, 0.0
    k0, e0, ed0 = _terms(c1, s1, ce, se, cg, sg, a, bs, Gc, Gs, g_const, hc, hs, w, E, w_e, minv, G0, g0, n)
    F, d, dd = _rhs(q, v, a1, G0, g0, k0, e0, ed0, fm, rows, cols, kv, cv, c, b, n)
    region = _region(d, b)
    t_next_p = p * T
    resync = RESYNC
    for step in range(n_int + 1):
        rg = _region(d, b)
        if n_first <= step <= n_last:
            dx = d - x_ref
            stats[S_COUNT] += 1.0
            stats[S_SX] += d
            stats[S_SX2] += d * d
            stats[S_SDX] += dx
            stats[S_SDX2] += dx * dx
            stats[S_SF] += F
            stats[S_SF2] += F * F
            stats[S_XC] += dx * c1
            stats[S_XS] += dx * s1
            stats[S_FC] += F * c1
            stats[S_FS] += F * s1
            stats[S_FMAX] = max(stats[S_FMAX], F)
            stats[S_FMIN] = min(stats[S_FMIN], F)
            stats[S_XMAX] = max(stats[S_XMAX], d)
            stats[S_XMIN] = min(stats[S_XMIN], d)
            if rg == 0:
                stats[S_LOSS] += 1.0
            elif rg < 0:
                stats[S_BACK] += 1.0
            if rg != 0 and region == 0 and step > 0:
                stats[S_IMPACTS] += 1.0
                if rg < 0:
                    stats[S_BACK_IMPACTS] += 1.0
            for j in range(nb):
                fx = _bearing(q, v, bqi, bqv, bvi, bvv, j, 0)
                fy = _bearing(q, v, bqi, bqv, bvi, bvv, j, 1)
                fa = _bearing(q, v, bqi, bqv, bvi, bvv, j, 2)
                fr2 = fx * fx + fy * fy
                base = S_BEARING_BASE + N_BEARING_COLUMNS * j
                stats[base + B_SFX] += fx
                stats[base + B_SFY] += fy
                stats[base + B_SFR2] += fr2
                stats[base + B_FRMAX] = max(stats[base + B_FRMAX], math.sqrt(fr2))
                stats[base + B_SFA] += fa
                stats[base + B_SFA2] += fa * fa
                stats[base + B_FAMAX] = max(stats[base + B_FAMAX], abs(fa))
        region = rg
        if step == n_int:
            break
        t = step * h
        resync -= 1
        if resync == 0:
            resync = RESYNC
            c1, s1, ce, se = math.cos(w * t), math.sin(w * t), math.cos(w_e * t), math.sin(w_e * t)
        c2, s2 = c1 * ch - s1 * sh, s1 * ch + c1 * sh
        ce2, se2 = ce * ceh - se * seh, se * ceh + ce * seh
        kh, eh, edh = _terms(c2, s2, ce2, se2, cg, sg, a, bs, Gc, Gs, g_const, hc, hs, w, E, w_e, minv, Gh, gh, n)
        c1, s1 = c1 * cf - s1 * sf, s1 * cf + c1 * sf
        ce, se = ce * cef - se * sef, se * cef + ce * sef
        k1, e1, ed1 = _terms(c1, s1, ce, se, cg, sg, a, bs, Gc, Gs, g_const, hc, hs, w, E, w_e, minv, G1, g1, n)
        boundary = p <= p_last and t_next_p <= t + h
        if boundary:
            _copy(q, q0, n)
            _copy(v, v0, n)
            _copy(a1, a0, n)
        F, d, dd = _step(q, v, a1, h, W, Gh, gh, kh, eh, edh, G1, g1, k1, e1, ed1, fm, rows, cols, kv, cv, c, b, n)
        while p <= p_last and t_next_p <= t + h:
            u = max(0.0, (t_next_p - t) / h)
            _hermite_state(u, h, q0, v0, a0, q, v, a1, qp, vp, n)
            xp = E * math.sin(w_e * t_next_p + gamma) + e_h
            dp = -xp
            for i in range(n):
                dp += Gb[i] * qp[i]
            poinc[p - pi[I_PFIRST]] = dp
            for i in range(n):
                state[i] = qp[i]
                state[n + i] = vp[i]
            p += 1
            t_next_p = p * T


# nogil: the stages' figures are drawn in a thread (runner.run) while this integrates
@njit(cache=True, parallel=True, nogil=True, fastmath=FAST)
def run_ensemble(runs, chain_ptr, chain_order, worker_ptr, starts, h, pi, pf, a, bs, Gc, Gs, g_const, hc, hs, gamma,
                 minv, fm0, rows, cols, kv, cv, c, b, bqi, bqv, bvi, bvv, stats, poinc, ends):
    """Every chain (worker k takes chain_order[worker_ptr[k]:worker_ptr[k+1]]): chain j holds the runs
    runs[chain_ptr[j]:chain_ptr[j+1]] and starts from starts[j] (q, q'); each further run starts from the
    state its predecessor reached (``ends`` holds each run's final state)."""
    for k in prange(worker_ptr.size - 1):
        for ci in range(worker_ptr[k], worker_ptr[k + 1]):
            j = chain_order[ci]
            state = starts[j].copy()
            for m in range(chain_ptr[j], chain_ptr[j + 1]):
                r = runs[m]
                run_one(state, h, pi[r], pf[r], a, bs, Gc, Gs, g_const, hc, hs, gamma, minv, fm0, rows, cols, kv, cv,
                        c, b, bqi, bqv, bvi, bvv, stats[r], poinc[r])
                for i in range(state.shape[0]):
                    ends[r, i] = state[i]
