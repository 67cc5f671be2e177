"""The sweep's ensemble call: many runs of the RK4 kernel in one compiled call, spread over threads.

A *run* is one speed (and torque) integrated from t = 0 over ``settle + record`` mesh periods;
a *chain* is a list of runs where each starts from the state the previous one reached at its last
mesh-period boundary (continuation: up and down sweeps). The chains are independent and are dealt
to the threads (``numba.prange`` over workers, each with its own list of chains), so an up sweep, a
down sweep and the runs from static equilibrium proceed side by side.

A run is :func:`dynamics.rk4_kernel.integrate`, the loop of the time response, with the record
window as its own segment: a run from static equilibrium reproduces ``run_case`` at that speed bit
for bit. Per run it keeps the running sums of the record window (columns
``dynamics.rk4_kernel.W_*``, then :data:`S_CROSSINGS`, :data:`S_X_END`, :data:`S_V_END`) and the
Poincare samples x(p T_mesh), p = settle .. settle + record.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

from dynamics.rk4_kernel import N_WINDOW_COLUMNS, integrate

# columns of the per-run statistics: the record window's sums (W_*), then the backlash crossings
# located over the whole run and the state at its last mesh-period boundary
S_CROSSINGS, S_X_END, S_V_END = range(N_WINDOW_COLUMNS, N_WINDOW_COLUMNS + 3)
N_STAT = N_WINDOW_COLUMNS + 3

# columns of the per-run parameters: floats and integers
(P_W, P_WE, P_STE, P_FMEAN, P_C, P_XREF, P_T) = range(7)
N_PF = 7
(I_FIRST, I_LAST, I_STEPS, I_PFIRST, I_PLAST) = range(5)
N_PI = 5

#: the run's segments (before the record window, the window, after it): sums of the window only
RECORD_WINDOW_ONLY = np.array([False, True, False])
#: what every run asks of :func:`dynamics.rk4_kernel.integrate` besides its own parameters: the record
#: flags of its segments, the phase sums, a history row every step (the history array is empty).
#: :func:`run_ensemble` takes them as arguments instead of constants written in :func:`run_one`: numba
#: types a constant argument as a literal (and a global array as read-only), which made a second
#: specialisation of ``integrate`` beside the time response's (5 of the 12 CPU s that the sweep's
#: kernels took to compile in a fresh clone; the same steps, bit for bit, and the same ns per step within
#: the shared machine's noise: A/B medians 35.9 and 36.3 ns, +-1 ns between repeats)
SHARED_ARGUMENTS = (RECORD_WINDOW_ONLY, True, 1)


@njit(cache=True)
def run_one(x, v, h, pi, pf, m_e, a, bs, qa, qb, use_q, gamma, b, force_kx, split, record, phase_sums, decimate,
            stats, poinc):
    """Integrate one run from (x, v) at t = 0; fill ``stats`` (N_STAT) and ``poinc`` (x at the
    mesh-period boundaries p = pi[I_PFIRST] .. pi[I_PLAST]). Returns the state at the last one.
    ``record``, ``phase_sums``, ``decimate``: :data:`SHARED_ARGUMENTS`."""
    n_first, n_last, n_int, p_first, p_last = pi[I_FIRST], pi[I_LAST], pi[I_STEPS], pi[I_PFIRST], pi[I_PLAST]
    # segments: before the record window, the window (segment 1), after it (up to the last boundary)
    seg_start = np.array([0, n_first, n_last + 1, n_int + 1], dtype=np.int64)
    segs = np.zeros((3, N_WINDOW_COLUMNS))
    samples = np.zeros((p_last + 1, 3))
    _x, _v, _nh, n_p, n_cross = integrate(
        x, v, h, n_int, m_e, pf[P_C], pf[P_FMEAN], a, bs, qa, qb, use_q, pf[P_W], pf[P_STE], pf[P_WE], gamma, b,
        force_kx, split, pf[P_XREF], phase_sums, decimate, seg_start, record, pf[P_T], np.empty((0, 5)), segs,
        samples)
    x_end, v_end = (samples[p_last, 1], samples[p_last, 2]) if n_p > p_last else (x, v)
    stats[:N_WINDOW_COLUMNS] = segs[1]
    stats[S_CROSSINGS] = float(n_cross)
    stats[S_X_END] = x_end
    stats[S_V_END] = v_end
    poinc[:] = samples[p_first:p_last + 1, 1]
    return x_end, v_end


# nogil: the stages' figures are drawn in a thread (runner.run) while this integrates
@njit(cache=True, parallel=True, nogil=True)
def run_ensemble(runs, chain_ptr, chain_order, worker_ptr, x_start, v_start, h, pi, pf, m_e, a, bs, qa, qb,
                 use_q, gamma, b, force_kx, split, record, phase_sums, decimate, stats, poinc):
    """Run every chain: worker k takes the chains chain_order[worker_ptr[k]:worker_ptr[k+1]].

    Chain j holds the runs runs[chain_ptr[j]:chain_ptr[j+1]] and starts from (x_start[j],
    v_start[j]); each further run starts from the state its predecessor reached. ``pi`` (n_runs,
    N_PI) and ``pf`` (n_runs, N_PF) hold the per-run parameters (columns I_*, P_*), ``qa``, ``qb``
    (n_runs, L) the e''-harmonic coefficients; ``record``, ``phase_sums``, ``decimate`` are
    :data:`SHARED_ARGUMENTS`; ``stats`` (n_runs, N_STAT) and ``poinc`` (n_runs, recorded periods + 1) are
    filled.
    """
    for k in prange(worker_ptr.size - 1):
        for ci in range(worker_ptr[k], worker_ptr[k + 1]):
            j = chain_order[ci]
            x = x_start[j]
            v = v_start[j]
            for q in range(chain_ptr[j], chain_ptr[j + 1]):
                r = runs[q]
                x, v = run_one(x, v, h, pi[r], pf[r], m_e, a, bs, qa[r], qb[r], use_q, gamma, b, force_kx, split,
                               record, phase_sums, decimate, stats[r], poinc[r])
