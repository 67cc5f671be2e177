"""The sweep's ensemble call: many runs of the RK4 kernel, spread over threads.

A *run* is one speed (and torque) integrated from t = 0 over ``settle + record`` mesh periods;
a *chain* is a list of runs where each starts from the state the previous one reached at its last
mesh-period boundary (continuation: up and down sweeps). The chains are independent and are dealt
to the threads (each worker with its own list of chains), so an up sweep, a down sweep and the runs
from static equilibrium proceed side by side.

A run is one call of :func:`dynamics.rk4_kernel.integrate`, the compiled loop of the time response
(``nogil``: the threads run it at once), with the record window as its own segment: a run from
static equilibrium reproduces ``run_case`` at that speed bit for bit, and the sweep compiles no loop
of its own. The threads are Python's: a run is 1e4-1e6 steps, so the call's overhead (tens of
microseconds) is lost in it, and a numba ``prange`` over the runs compiled the loop a second time
inside its own function (about 7 CPU s of a fresh clone's 20 s of compiling). Per run it keeps the
running sums of the record window (columns ``dynamics.rk4_kernel.W_*``, then :data:`S_CROSSINGS`,
:data:`S_X_END`, :data:`S_V_END`) and the Poincare samples x(p T_mesh), p = settle .. settle + record.
"""
from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numpy as np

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
#: flags of its segments, the phase sums, a history row every step (the history array is empty);
#: arguments of the types the time response passes, so that both call one specialisation
SHARED_ARGUMENTS = (RECORD_WINDOW_ONLY, True, 1)
#: the empty history of a sweep run (no rows kept)
NO_HISTORY = np.empty((0, 5))


def run_one(x, v, h, pi, pf, m_e, a, bs, qa, qb, use_q, gamma, b, force_kx, split, record, phase_sums, decimate,
            stats, poinc):
    """Integrate one run from (x, v) at t = 0; fill ``stats`` (N_STAT) and ``poinc`` (x at the
    mesh-period boundaries p = pi[I_PFIRST] .. pi[I_PLAST]). Returns the state at the last one.
    ``record``, ``phase_sums``, ``decimate``: :data:`SHARED_ARGUMENTS`."""
    n_first, n_last, n_int, p_first, p_last = (int(k) for k in pi[[I_FIRST, I_LAST, I_STEPS, I_PFIRST, I_PLAST]])
    # segments: before the record window, the window (segment 1), after it (up to the last boundary)
    seg_start = np.array([0, n_first, n_last + 1, n_int + 1], dtype=np.int64)
    segs = np.zeros((3, N_WINDOW_COLUMNS))
    samples = np.zeros((p_last + 1, 3))
    _x, _v, _nh, n_p, n_cross = integrate(
        x, v, h, n_int, m_e, pf[P_C], pf[P_FMEAN], a, bs, qa, qb, use_q, pf[P_W], pf[P_STE], pf[P_WE], gamma, b,
        force_kx, split, pf[P_XREF], phase_sums, decimate, seg_start, record, pf[P_T], NO_HISTORY, segs,
        samples)
    x_end, v_end = (samples[p_last, 1], samples[p_last, 2]) if n_p > p_last else (x, v)
    stats[:N_WINDOW_COLUMNS] = segs[1]
    stats[S_CROSSINGS] = float(n_cross)
    stats[S_X_END] = x_end
    stats[S_V_END] = v_end
    poinc[:] = samples[p_first:p_last + 1, 1]
    return x_end, v_end


def run_ensemble(runs, chain_ptr, chain_order, worker_ptr, x_start, v_start, h, pi, pf, m_e, a, bs, qa, qb,
                 use_q, gamma, b, force_kx, split, record, phase_sums, decimate, stats, poinc):
    """Run every chain: worker k (a thread) takes the chains chain_order[worker_ptr[k]:worker_ptr[k+1]].

    Chain j holds the runs runs[chain_ptr[j]:chain_ptr[j+1]] and starts from (x_start[j],
    v_start[j]); each further run starts from the state its predecessor reached. ``pi`` (n_runs,
    N_PI) and ``pf`` (n_runs, N_PF) hold the per-run parameters (columns I_*, P_*), ``qa``, ``qb``
    (n_runs, L) the e''-harmonic coefficients; ``record``, ``phase_sums``, ``decimate`` are
    :data:`SHARED_ARGUMENTS`; ``stats`` (n_runs, N_STAT) and ``poinc`` (n_runs, recorded periods + 1) are
    filled (each run writes its own rows: the threads share no state).
    """
    def worker(k):
        for ci in range(worker_ptr[k], worker_ptr[k + 1]):
            j = chain_order[ci]
            x, v = float(x_start[j]), float(v_start[j])
            for q in range(chain_ptr[j], chain_ptr[j + 1]):
                r = runs[q]
                x, v = run_one(x, v, h, pi[r], pf[r], m_e, a, bs, qa[r], qb[r], use_q, gamma, b, force_kx, split,
                               record, phase_sums, decimate, stats[r], poinc[r])

    workers = [k for k in range(worker_ptr.size - 1) if worker_ptr[k + 1] > worker_ptr[k]]
    if len(workers) <= 1:
        for k in workers:
            worker(k)
        return
    with ThreadPoolExecutor(max_workers=len(workers), thread_name_prefix="gearpair-sweep") as pool:
        for fut in [pool.submit(worker, k) for k in workers]:
            fut.result()
