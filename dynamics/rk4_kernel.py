"""The RK4 kernel of the gear-pair model (numba): one step, one integration loop.

Both the time response (:func:`dynamics.rk4.simulate`, one trajectory with histories) and the
speed sweep (:mod:`dynamics.sweep.ensemble`, many runs on threads) integrate with
:func:`integrate`, so a sweep run from static equilibrium is the time response at that speed,
bit for bit.

The loop keeps running sums over *segments* of the steps (count, sums of x, x^2, F, F^2, ...;
columns ``W_*``), so RMS values over a window need no stored history; histories are decimated.
The mesh and transmission-error phases advance by exact complex rotations, re-synchronised with
sin/cos every ``_RESYNC`` steps, so a step costs a few tens of flops. Poincare samples
(t, x, x' at t = p T) are interpolated inside the step by cubic Hermite interpolation.

With ``split`` a step whose end lies on the other side of x = +-b is split at the crossing
(located by Illinois iteration on the RK4 sub-step length), which keeps 4th order across the kink
of the dead zone and times the impacts exactly.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from dynamics import model as mdl

_RESYNC = 256

# columns of the per-segment running sums (dx = x - x_ref; c1, s1 = cos, sin of the mesh phase w t)
W_COUNT, W_SX, W_SX2, W_SF, W_SF2, W_SKF, W_SKF2, W_FMAX, W_FMIN, W_XMAX, W_XMIN, \
    W_LOSS, W_IMPACTS, W_BACK, W_SV2, W_SDX, W_SDX2, W_SXC, W_SXS, W_SFC, W_SFS, W_BACK_IMPACTS = range(22)
N_WINDOW_COLUMNS = 22

# columns of the history array
H_T, H_X, H_V, H_F, H_KF = range(5)


@njit(cache=True, inline="always")
def _dead_zone(x, b):
    if x > b:
        return x - b
    if x < -b:
        return x + b
    return 0.0


@njit(cache=True, inline="always")
def _region(x, b):
    if x > b:
        return 1
    if x < -b:
        return -1
    return 0


@njit(cache=True, inline="always")
def _harmonics(c1, s1, a, bs, qa, qb, use_q):
    """k and the harmonic part of -e'' from cos(w t), sin(w t) by the harmonic recurrence.

    a: a_0..a_L, bs: b_1..b_L (N/m); qa, qb: (j w)^2 c_j, (j w)^2 d_j for j = 1..L (m/s^2).
    """
    k = a[0]
    qx = 0.0
    cj = 1.0
    sj = 0.0
    for j in range(1, a.shape[0]):
        cn = cj * c1 - sj * s1
        sj = sj * c1 + cj * s1
        cj = cn
        k += a[j] * cj + bs[j - 1] * sj
        if use_q:
            qx += qa[j - 1] * cj + qb[j - 1] * sj
    return k, qx


@njit(cache=True, inline="always")
def _accel(x, v, k, q, inv_me, c, b):
    # q = F0/m_e - e''(t)
    return q - (c * v + k * _dead_zone(x, b)) * inv_me


@njit(cache=True, inline="always")
def _rk4(x, v, h, k0, q0, kh, qh, k1, q1, inv_me, c, b):
    """One RK4 step given k and q at the start, middle and end of the step."""
    a1 = _accel(x, v, k0, q0, inv_me, c, b)
    x2 = x + 0.5 * h * v
    v2 = v + 0.5 * h * a1
    a2 = _accel(x2, v2, kh, qh, inv_me, c, b)
    x3 = x + 0.5 * h * v2
    v3 = v + 0.5 * h * a2
    a3 = _accel(x3, v3, kh, qh, inv_me, c, b)
    x4 = x + h * v3
    v4 = v + h * a3
    a4 = _accel(x4, v4, k1, q1, inv_me, c, b)
    xn = x + h / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4)
    vn = v + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
    return xn, vn


@njit(cache=True, inline="always")
def _kq_at(t, a, bs, qa, qb, use_q, w, q_mean, ste_acc, w_e, gamma):
    """k(t) and q(t) = F0/m_e - e''(t) by direct trigonometry (used off the grid)."""
    k, qx = _harmonics(math.cos(w * t), math.sin(w * t), a, bs, qa, qb, use_q)
    q = q_mean + ste_acc * math.sin(w_e * t + gamma) + qx
    return k, q


@njit(cache=True)
def _rk4_direct(t, x, v, h, a, bs, qa, qb, use_q, w, q_mean, ste_acc, w_e, gamma, inv_me, c, b):
    k0, q0 = _kq_at(t, a, bs, qa, qb, use_q, w, q_mean, ste_acc, w_e, gamma)
    kh, qh = _kq_at(t + 0.5 * h, a, bs, qa, qb, use_q, w, q_mean, ste_acc, w_e, gamma)
    k1, q1 = _kq_at(t + h, a, bs, qa, qb, use_q, w, q_mean, ste_acc, w_e, gamma)
    return _rk4(x, v, h, k0, q0, kh, qh, k1, q1, inv_me, c, b)


@njit(cache=True)
def _split_step(t, x, v, h, region, a, bs, qa, qb, use_q, w, q_mean, ste_acc, w_e, gamma, inv_me, c, b):
    """Advance by h, splitting at every crossing of x = +-b. Returns x, v, new region, n_crossings."""
    remaining = h
    tc = t
    n_cross = 0
    for _ in range(8):
        xe, ve = _rk4_direct(tc, x, v, remaining, a, bs, qa, qb, use_q, w, q_mean, ste_acc, w_e, gamma, inv_me, c, b)
        re = _region(xe, b)
        if re == region:
            return xe, ve, region, n_cross
        # boundary crossed first when leaving `region` towards re
        if region == 0:
            xb = b if re > 0 else -b
            new_region = 1 if re > 0 else -1
        else:
            xb = b if region > 0 else -b
            new_region = 0
        # Illinois iteration on s in (0, remaining): g(s) = x_RK4(s) - xb
        s_lo, g_lo = 0.0, x - xb
        s_hi, g_hi = remaining, xe - xb
        side = 0
        s = remaining * g_lo / (g_lo - g_hi)
        xs, vs = xe, ve
        tol_x = 1e-13 * (abs(xb) + abs(x) + 1e-12)
        for _it in range(60):
            s = (s_lo * g_hi - s_hi * g_lo) / (g_hi - g_lo)
            if not (s_lo < s < s_hi):
                s = 0.5 * (s_lo + s_hi)
            xs, vs = _rk4_direct(tc, x, v, s, a, bs, qa, qb, use_q, w, q_mean, ste_acc, w_e, gamma, inv_me, c, b)
            g = xs - xb
            if abs(g) <= tol_x or (s_hi - s_lo) <= 1e-15 * h:
                break
            if (g > 0) == (g_lo > 0):
                s_lo, g_lo = s, g
                if side == -1:
                    g_hi *= 0.5
                side = -1
            else:
                s_hi, g_hi = s, g
                if side == 1:
                    g_lo *= 0.5
                side = 1
        x, v = xs, vs
        tc += s
        remaining -= s
        region = new_region
        n_cross += 1
        if remaining <= 1e-15 * h:
            return x, v, region, n_cross
    xe, ve = _rk4_direct(tc, x, v, remaining, a, bs, qa, qb, use_q, w, q_mean, ste_acc, w_e, gamma, inv_me, c, b)
    return xe, ve, _region(xe, b), n_cross


@njit(cache=True, inline="always")
def _rotations(w, w_e, h, gamma):
    """Rotations of the mesh and e(t) phasors per half and full step, and (cos, sin) of gamma."""
    return (math.cos(0.5 * w * h), math.sin(0.5 * w * h), math.cos(w * h), math.sin(w * h),
            math.cos(0.5 * w_e * h), math.sin(0.5 * w_e * h), math.cos(w_e * h), math.sin(w_e * h),
            math.cos(gamma), math.sin(gamma))


@njit(cache=True, inline="always")
def _advance(x, v, h, c1, s1, ce, se, k_now, qx_now, ch, sh, cf, sf, ceh, seh, cef, sef, cg, sg,
             a, bs, qa, qb, use_q, q_mean, ste_acc, inv_me, c, b):
    """One RK4 step from t with the phasors (c1, s1) = (cos w t, sin w t), (ce, se) of w_e t and
    k_now, qx_now at t; the half- and full-step rotations (ch, sh), (cf, sf), (ceh, seh), (cef, sef).

    Returns x, v at t + h (without event location: see :func:`_split_step`), the phasors at t + h,
    k and q at t, k, qx and q at t + h.
    """
    k0 = k_now
    q0 = q_mean + ste_acc * (se * cg + ce * sg) + qx_now
    _c2, _s2, _ce2, _se2, kh, _qxh, qh = _rotated(c1, s1, ce, se, ch, sh, ceh, seh, cg, sg, a, bs, qa, qb, use_q,
                                                  q_mean, ste_acc)
    c3, s3, ce3, se3, k1, qx1, q1 = _rotated(c1, s1, ce, se, cf, sf, cef, sef, cg, sg, a, bs, qa, qb, use_q,
                                             q_mean, ste_acc)
    xn, vn = _rk4(x, v, h, k0, q0, kh, qh, k1, q1, inv_me, c, b)
    return xn, vn, c3, s3, ce3, se3, k0, q0, k1, qx1, q1


@njit(cache=True, inline="always")
def _rotated(c1, s1, ce, se, cr, sr, cer, ser, cg, sg, a, bs, qa, qb, use_q, q_mean, ste_acc):
    """The phasors rotated by (cr, sr) and (cer, ser), and k, the harmonic part qx of -e'' and
    q = F0/m_e - e'' there."""
    c2 = c1 * cr - s1 * sr
    s2 = s1 * cr + c1 * sr
    ce2 = ce * cer - se * ser
    se2 = se * cer + ce * ser
    k, qx = _harmonics(c2, s2, a, bs, qa, qb, use_q)
    return c2, s2, ce2, se2, k, qx, q_mean + ste_acc * (se2 * cg + ce2 * sg) + qx


@njit(cache=True, inline="always")
def _phasors_at(t, w, w_e, a, bs, qa, qb, use_q):
    """(cos w t, sin w t, cos w_e t, sin w_e t, k, qx) by direct trigonometry (re-synchronisation)."""
    k, qx = _harmonics(math.cos(w * t), math.sin(w * t), a, bs, qa, qb, use_q)
    return math.cos(w * t), math.sin(w * t), math.cos(w_e * t), math.sin(w_e * t), k, qx


@njit(cache=True, inline="always")
def _count_contact(rg, region, n, n_loss, n_back, n_imp):
    """Add the sample's region rg to the loss / back-side counts and count an impact (entry into
    contact from inside the backlash). Returns the counts and whether it was an impact."""
    if rg == 0:
        n_loss += 1.0
    elif rg < 0:
        n_back += 1.0
    impact = rg != 0 and region == 0 and n > 0
    if impact:
        n_imp += 1.0
    return n_loss, n_back, n_imp, impact


@njit(cache=True, inline="always")
def _hermite(u, h, xo, vo, xn, vn, k0, q0, k1, q1, inv_me, c, b):
    """(x, x') at t + u h (0 <= u <= 1) by cubic Hermite interpolation between the step ends."""
    ao = _accel(xo, vo, k0, q0, inv_me, c, b)
    an = _accel(xn, vn, k1, q1, inv_me, c, b)
    h00 = (1 + 2 * u) * (1 - u) ** 2
    h10 = u * (1 - u) ** 2
    h01 = u * u * (3 - 2 * u)
    h11 = u * u * (u - 1)
    return h00 * xo + h10 * h * vo + h01 * xn + h11 * h * vn, h00 * vo + h10 * h * ao + h01 * vn + h11 * h * an


@njit(cache=True, inline="always")
def _flush(row, cnt, sx, sx2, sv2, sF, sF2, skf, skf2, Fmax, Fmin, xmax, xmin, n_loss, n_imp, n_back,
           sdx, sdx2, sxc, sxs, sfc, sfs, n_bimp):
    row[W_COUNT] = cnt
    row[W_SX] = sx
    row[W_SX2] = sx2
    row[W_SV2] = sv2
    row[W_SF] = sF
    row[W_SF2] = sF2
    row[W_SKF] = skf
    row[W_SKF2] = skf2
    row[W_FMAX] = Fmax
    row[W_FMIN] = Fmin
    row[W_XMAX] = xmax
    row[W_XMIN] = xmin
    row[W_LOSS] = n_loss
    row[W_IMPACTS] = n_imp
    row[W_BACK] = n_back
    row[W_SDX] = sdx
    row[W_SDX2] = sdx2
    row[W_SXC] = sxc
    row[W_SXS] = sxs
    row[W_SFC] = sfc
    row[W_SFS] = sfs
    row[W_BACK_IMPACTS] = n_bimp


# nogil: the stages' figures are drawn in a thread (runner.run) while this integrates, and the
# dynamics and sensitivity cases run on threads (dynamics.response.run_cases)
@njit(cache=True, nogil=True)
def integrate(x0, v0, h, n_steps, m_e, c, F_mean, a, bs, qa, qb, use_q, w, ste_amp, w_e, gamma, b,
              force_kx, split, x_ref, phase_sums, decimate, seg_start, seg_record, poincare_period, hist, segs, poinc):
    """Integrate n_steps RK4 steps of size h from t = 0, state (x0, v0).

    Parameters
    ----------
    x0, v0 : float
        Start state: x [m], x' [m/s].
    h : float
        Step [s].
    n_steps : int
        Steps; the samples are the grid times t_n = n h, n = 0 .. n_steps.
    m_e, c, F_mean : float
        Equivalent mass [kg], damping [N s/m], mean load F0 [N].
    a, bs : ndarray
        Stiffness Fourier coefficients a_0..a_L, b_1..b_L [N/m] in the mesh phase w t.
    qa, qb : ndarray (L,)
        The mesh-periodic part of -e''(t), (j w)^2 c_j and (j w)^2 d_j [m/s^2], used if ``use_q``.
    w : float
        Mesh angular frequency [rad/s].
    ste_amp, w_e, gamma : float
        e(t) = ste_amp sin(w_e t + gamma) [m, rad/s, rad].
    b : float
        Half backlash [m].
    force_kx, split : bool
        Report F = k x instead of k f(x) + c x'; locate the backlash crossings inside the steps.
    x_ref : float
        Reference of the dx = x - x_ref sums (W_SDX, W_SDX2) [m].
    phase_sums : bool
        Also keep the sums of dx, dx^2, dx and F times cos / sin of the mesh phase and the
        back-side impacts (W_SDX .. W_SFS, W_BACK_IMPACTS; zeros otherwise).
    decimate : int
        A history row every ``decimate`` steps (taken in the recorded segments).
    seg_start : ndarray of int
        Segment s holds the samples seg_start[s] <= n < seg_start[s + 1] (seg_start[0] = 0,
        seg_start[-1] = n_steps + 1; a segment may be empty). The sums of a window are those of its
        segments (:func:`combine_segments`); the sums of the current segment are kept in
        registers and flushed when it ends.
    seg_record : ndarray of bool
        Per segment: keep its sums (and history rows); the others are integrated only (a sweep
        run's settling), their rows of ``segs`` are left empty.
    poincare_period : float
        Poincare samples at t = p * poincare_period, p = 0, 1, ... (0: none) [s].
    hist : ndarray (rows, 5)
        Filled with rows t, x, x', F, k f(x) (columns H_*) until full.
    segs : ndarray (segments, N_WINDOW_COLUMNS)
        Filled with the running sums of every segment (columns W_*).
    poinc : ndarray (rows, 3)
        Filled with t, x, x' at the Poincare times until full.

    Returns
    -------
    (x, v, number of history rows, number of Poincare points, number of backlash crossings located)
    """
    inv_me = 1.0 / m_e
    q_mean = F_mean * inv_me
    ste_acc = ste_amp * w_e * w_e          # -e'' = E w_e^2 sin(w_e t + gamma)
    segs[:, :] = 0.0
    seg = 0
    seg_end = seg_start[1]
    rec = seg_record[0]
    cnt = sx = sx2 = sv2 = sF = sF2 = skf = skf2 = 0.0
    sdx = sdx2 = sxc = sxs = sfc = sfs = 0.0
    n_loss = n_back = n_imp = n_bimp = 0.0
    Fmax = xmax = -np.inf
    Fmin = xmin = np.inf
    ch, sh, cf, sf, ceh, seh, cef, sef, cg, sg = _rotations(w, w_e, h, gamma)
    x = x0
    v = v0
    n_hist = 0
    n_poinc = 0
    n_cross_total = 0
    max_poinc = poinc.shape[0]
    max_hist = hist.shape[0]
    t_next_p = 0.0
    dec_count = 0
    region = _region(x, b)
    # phasors at t = 0
    c1, s1 = 1.0, 0.0
    ce, se = 1.0, 0.0
    k_now, qx_now = _harmonics(c1, s1, a, bs, qa, qb, use_q)
    resync = 0
    for n in range(n_steps + 1):
        t = n * h
        if resync == 0:
            resync = _RESYNC
            c1, s1, ce, se, k_now, qx_now = _phasors_at(t, w, w_e, a, bs, qa, qb, use_q)
        resync -= 1
        # ---- record the state at t_n
        rg = _region(x, b)
        while n == seg_end:
            _flush(segs[seg], cnt, sx, sx2, sv2, sF, sF2, skf, skf2, Fmax, Fmin, xmax, xmin, n_loss, n_imp, n_back,
                   sdx, sdx2, sxc, sxs, sfc, sfs, n_bimp)
            seg += 1
            seg_end = seg_start[seg + 1]
            rec = seg_record[seg]
            cnt = sx = sx2 = sv2 = sF = sF2 = skf = skf2 = 0.0
            sdx = sdx2 = sxc = sxs = sfc = sfs = 0.0
            n_loss = n_back = n_imp = n_bimp = 0.0
            Fmax = xmax = -np.inf
            Fmin = xmin = np.inf
        if rec:
            kf = k_now * _dead_zone(x, b)
            if force_kx:
                F = k_now * x
            else:
                F = kf + c * v
            cnt += 1.0
            sx += x
            sx2 += x * x
            sv2 += v * v
            sF += F
            sF2 += F * F
            skf += kf
            skf2 += kf * kf
            Fmax = max(Fmax, F)
            Fmin = min(Fmin, F)
            xmax = max(xmax, x)
            xmin = min(xmin, x)
            n_loss, n_back, n_imp, impact = _count_contact(rg, region, n, n_loss, n_back, n_imp)
            if phase_sums:
                dx = x - x_ref
                sdx += dx
                sdx2 += dx * dx
                sxc += dx * c1
                sxs += dx * s1
                sfc += F * c1
                sfs += F * s1
                if impact and rg < 0:
                    n_bimp += 1.0
            if dec_count == 0 and n_hist < max_hist:
                hist[n_hist, H_T] = t
                hist[n_hist, H_X] = x
                hist[n_hist, H_V] = v
                hist[n_hist, H_F] = F
                hist[n_hist, H_KF] = kf
                n_hist += 1
        region = rg
        dec_count += 1
        if dec_count == decimate:
            dec_count = 0
        if n == n_steps:
            _flush(segs[seg], cnt, sx, sx2, sv2, sF, sF2, skf, skf2, Fmax, Fmin, xmax, xmin, n_loss, n_imp, n_back,
                   sdx, sdx2, sxc, sxs, sfc, sfs, n_bimp)
            break
        # ---- one step
        xo, vo = x, v
        xn, vn, c3, s3, ce3, se3, k0, q0, k1, qx1, q1 = _advance(
            x, v, h, c1, s1, ce, se, k_now, qx_now, ch, sh, cf, sf, ceh, seh, cef, sef, cg, sg,
            a, bs, qa, qb, use_q, q_mean, ste_acc, inv_me, c, b)
        if split and _region(xn, b) != region:
            xn, vn, _r, nc = _split_step(t, x, v, h, region, a, bs, qa, qb, use_q, w, q_mean, ste_acc, w_e, gamma,
                                         inv_me, c, b)
            n_cross_total += nc
        # ---- Poincare points inside (t, t + h]
        if poincare_period > 0.0:
            while n_poinc < max_poinc and t_next_p <= t + h:
                u = max(0.0, (t_next_p - t) / h)
                poinc[n_poinc, 0] = t_next_p
                poinc[n_poinc, 1], poinc[n_poinc, 2] = _hermite(u, h, xo, vo, xn, vn, k0, q0, k1, q1, inv_me, c, b)
                n_poinc += 1
                t_next_p = n_poinc * poincare_period
        x, v = xn, vn
        c1, s1, ce, se = c3, s3, ce3, se3
        k_now = k1
        qx_now = qx1
    return x, v, n_hist, n_poinc, n_cross_total


# ----------------------------------------------------------------------------------------------
def kernel_coefficients(model):
    """Stiffness and e''-harmonic coefficients padded to one common order L for the kernel.

    Returns a (a_0..a_L), bs (b_1..b_L) in N/m and qa, qb (length L) = (j w)^2 c_j, (j w)^2 d_j in m/s^2.
    """
    nk = len(model.stiffness_sin_N_per_m)
    ne = len(model.ste_harmonics_cos_m)
    L = max(nk, ne)
    a = np.zeros(L + 1)
    bs = np.zeros(L)
    qa = np.zeros(L)
    qb = np.zeros(L)
    a[:nk + 1] = model.stiffness_cos_N_per_m
    bs[:nk] = model.stiffness_sin_N_per_m
    w = mdl.mesh_angular_frequency_rad_s(model)
    j = np.arange(1, ne + 1)
    qa[:ne] = (j * w) ** 2 * np.asarray(model.ste_harmonics_cos_m, dtype=float)
    qb[:ne] = (j * w) ** 2 * np.asarray(model.ste_harmonics_sin_m, dtype=float)
    return a, bs, qa, qb


def combine_segments(segs, seg_start, first, last):
    """Running sums of the window of steps first..last from the per-segment sums (additive columns
    added, extrema combined); the window must be a union of whole segments (empty ones are left out)."""
    sel = (seg_start[:-1] >= first) & (seg_start[1:] - 1 <= last) & (seg_start[1:] > seg_start[:-1])
    covered = int(np.sum(seg_start[1:][sel] - seg_start[:-1][sel]))
    if covered != last - first + 1:
        raise ValueError(f"window of steps {first}..{last} is not a union of segments")
    part = segs[sel]
    out = part.sum(axis=0)
    out[W_FMAX] = part[:, W_FMAX].max()
    out[W_XMAX] = part[:, W_XMAX].max()
    out[W_FMIN] = part[:, W_FMIN].min()
    out[W_XMIN] = part[:, W_XMIN].min()
    return out
