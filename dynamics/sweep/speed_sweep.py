"""Speed sweeps of the gear-pair model: runs, chains (continuation) and the ensemble call.

Plain functions over :class:`dynamics.model.GearPairModel` objects; no design objects, no files.
One *run* is a model (one speed, one torque) integrated over ``settle + record`` mesh periods from
a start state; a *chain* is a list of runs where each starts from the state its predecessor reached
at its last mesh-period boundary (the mesh phase is 0 there, as at the start of every run). An up
sweep is one chain in increasing speed, a down sweep one in decreasing speed, and a run from static
equilibrium a chain of one.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numba
import numpy as np

from dynamics import model as mdl
from dynamics import rk4_kernel as RK
from dynamics.sweep import ensemble as K

#: default sweep range, as multiples of the speed at which the mesh frequency equals sqrt(a_0/m_e)
DEFAULT_RANGE_OF_RESONANCE = (0.1, 1.5)


@dataclass(frozen=True)
class Numerics:
    """How every run of a sweep is integrated and recorded.

    Attributes
    ----------
    step_s : float
        RK4 step (s).
    settle_mesh_periods, record_mesh_periods : int
        Mesh periods integrated before the record window and inside it (-).
    split_at_backlash : bool
        Event location at x = +-b (see dynamics.rk4_kernel).
    force_definition : str
        ``"physical"`` (k f(x) + c x') or ``"k_x"``.
    """

    step_s: float
    settle_mesh_periods: int
    record_mesh_periods: int
    split_at_backlash: bool = False
    force_definition: str = mdl.FORCE_PHYSICAL


def resonance_speed_rpm(model) -> float:
    """Pinion speed (r/min) at which the mesh frequency equals the linear natural frequency
    sqrt(a_0 / m_e): 60 f_n / z1."""
    return 60.0 * mdl.natural_frequency_Hz(model) / model.pinion_teeth


def at_speed(model, speed_rpm: float, torque_factor: float = 1.0):
    """The model at pinion speed ``speed_rpm`` (r/min) with both torques scaled by ``torque_factor``."""
    return replace(model, pinion_speed_rpm=float(speed_rpm), torque_pinion_N_m=torque_factor * model.torque_pinion_N_m,
                   torque_gear_N_m=torque_factor * model.torque_gear_N_m)


def with_ste_factor(model, factor: float):
    """The model with the whole transmission error e(t) scaled by ``factor`` >= 0 (0: k(t) and the
    mean load are the only excitations)."""
    if not (math.isfinite(factor) and factor >= 0):
        raise ValueError(f"transmission error factor must be >= 0, got {factor!r}")
    return replace(model, ste_amplitude_m=factor * model.ste_amplitude_m,
                   ste_harmonics_cos_m=tuple(factor * v for v in model.ste_harmonics_cos_m),
                   ste_harmonics_sin_m=tuple(factor * v for v in model.ste_harmonics_sin_m))


def run_windows(model, numerics: Numerics) -> tuple:
    """(duration_s, record window (t0, t1) in s) of one run, as ``run_case`` would be given them:
    the grid time t_end nearest (S + R) T_mesh and (S T_mesh, t_end)."""
    T = 1.0 / mdl.mesh_frequency_Hz(model)
    S, R = numerics.settle_mesh_periods, numerics.record_mesh_periods
    t_end = round((S + R) * T / numerics.step_s) * numerics.step_s
    return t_end, (S * T, t_end)


def _run_parameters(model, numerics: Numerics):
    """Per-run float (P_*) and integer (I_*) parameters, with the window arithmetic of dynamics.rk4.simulate."""
    h = numerics.step_s
    duration, (w0, _w1) = run_windows(model, numerics)
    n_steps = int(round(duration / h))
    T = 1.0 / mdl.mesh_frequency_Hz(model)
    p_last = numerics.settle_mesh_periods + numerics.record_mesh_periods
    pf = np.zeros(K.N_PF)
    pf[K.P_W] = mdl.mesh_angular_frequency_rad_s(model)
    pf[K.P_WE] = mdl.ste_angular_frequency_rad_s(model)
    pf[K.P_STE] = model.ste_amplitude_m
    pf[K.P_FMEAN] = mdl.mean_load_N(model)
    pf[K.P_C] = mdl.damping_N_s_per_m(model)
    pf[K.P_XREF] = mdl.static_equilibrium_m(model)
    pf[K.P_T] = T
    pi = np.zeros(K.N_PI, dtype=np.int64)
    pi[K.I_FIRST] = int(math.ceil(w0 / h - 1e-9))
    pi[K.I_LAST] = n_steps
    pi[K.I_STEPS] = max(n_steps, int(math.ceil(p_last * T / h)) + 1)   # reach the last boundary
    pi[K.I_PFIRST] = numerics.settle_mesh_periods
    pi[K.I_PLAST] = p_last
    return pf, pi


def run_steps(models, numerics: Numerics) -> np.ndarray:
    """RK4 steps of each run (its cost)."""
    return np.array([_run_parameters(m, numerics)[1][K.I_STEPS] for m in models], dtype=np.int64)


def _common(models):
    """Kernel arguments shared by all runs; refuses runs that differ in anything but speed, torque
    and the transmission-error amplitude."""
    m0 = models[0]
    a, bs, _qa, _qb = RK.kernel_coefficients(m0)
    for m in models[1:]:
        if (m.stiffness_cos_N_per_m, m.stiffness_sin_N_per_m, m.half_backlash_m, m.ste_phase_rad,
                mdl.equivalent_mass_kg(m)) != (m0.stiffness_cos_N_per_m, m0.stiffness_sin_N_per_m, m0.half_backlash_m,
                                               m0.ste_phase_rad, mdl.equivalent_mass_kg(m0)):
            raise ValueError("the runs of one ensemble must share k(t), b, gamma and m_e")
    return a, bs, mdl.equivalent_mass_kg(m0), m0.ste_phase_rad, m0.half_backlash_m


def deal(chain_costs, workers: int) -> tuple:
    """Longest-processing-time assignment of chains to workers: (chain order, worker pointers)."""
    loads = [0.0] * workers
    lists = [[] for _ in range(workers)]
    for j in sorted(range(len(chain_costs)), key=lambda j: -chain_costs[j]):
        k = min(range(workers), key=loads.__getitem__)
        lists[k].append(j)
        loads[k] += chain_costs[j]
    order = np.array([j for lst in lists for j in lst], dtype=np.int64)
    ptr = np.cumsum([0] + [len(lst) for lst in lists]).astype(np.int64)
    return order, ptr


def integrate(models, chains, starts, numerics: Numerics, workers: int | None = None):
    """Integrate the runs of ``models`` along ``chains`` in one ensemble call.

    Parameters
    ----------
    models : list of GearPairModel
        One per run (same k(t), b, gamma, m_e; any speed, torque, e amplitude, damping).
    chains : list of list of int
        Run indices; every run in exactly one chain.
    starts : list of (x_m, v_m_per_s) or None
        Start state of each chain; None = the static equilibrium of its first run.
    numerics : Numerics
    workers : int, optional
        Threads to deal the chains to (default numba.get_num_threads()).

    Returns
    -------
    stats : array (n_runs, N_STAT)
        Running sums over each run's record window (columns ``dynamics.rk4_kernel.W_*`` and ``dynamics.sweep.ensemble.S_*``).
    poincare_x_m : array (n_runs, record + 1)
        x at the mesh-period boundaries of the record window (m).
    """
    n = len(models)
    if sorted(r for c in chains for r in c) != list(range(n)):
        raise ValueError("every run must be in exactly one chain")
    a, bs, m_e, gamma, b = _common(models)
    L = bs.size
    pf = np.zeros((n, K.N_PF))
    pi = np.zeros((n, K.N_PI), dtype=np.int64)
    qa = np.zeros((n, L))
    qb = np.zeros((n, L))
    use_q = False
    for r, m in enumerate(models):
        pf[r], pi[r] = _run_parameters(m, numerics)
        _a, _bs, qa[r], qb[r] = RK.kernel_coefficients(m)
        use_q |= bool(m.ste_harmonics_cos_m)
    x0 = np.array([mdl.static_equilibrium_m(models[c[0]]) if s is None else s[0] for c, s in zip(chains, starts)])
    v0 = np.array([0.0 if s is None else s[1] for s in starts])
    runs = np.array([r for c in chains for r in c], dtype=np.int64)
    chain_ptr = np.cumsum([0] + [len(c) for c in chains]).astype(np.int64)
    costs = [float(sum(pi[r, K.I_STEPS] for r in c)) for c in chains]
    order, worker_ptr = deal(costs, workers or numba.get_num_threads())
    stats = np.zeros((n, K.N_STAT))
    poinc = np.zeros((n, numerics.record_mesh_periods + 1))
    K.run_ensemble(runs, chain_ptr, order, worker_ptr, x0, v0, float(numerics.step_s), pi, pf, m_e, a, bs, qa, qb,
                   use_q, gamma, b, numerics.force_definition == mdl.FORCE_STIFFNESS_TIMES_DISPLACEMENT,
                   bool(numerics.split_at_backlash), *K.SHARED_ARGUMENTS, stats, poinc)
    return stats, poinc


def response_period(poincare_x_m, x_range_m: float, max_period: int, tolerance: float):
    """Period of the response in mesh periods from its Poincare samples, or None if not periodic.

    The smallest q <= max_period with |x_p - x_(p+q)| <= tolerance * x_range (+ 1e-15 m) at every
    sample of the record window; None when no q fits (quasi-periodic, chaotic or not settled).
    """
    x = np.asarray(poincare_x_m, dtype=float)
    tol = tolerance * x_range_m + 1e-15
    for q in range(1, max_period + 1):
        if x.size > 2 * q and np.max(np.abs(x[q:] - x[:-q])) <= tol:
            return q
    return None


def run_metrics(stats_row, model, numerics: Numerics) -> dict:
    """Headline numbers of one run from its record-window sums (SI, unit-suffixed keys)."""
    s = stats_row
    n = s[RK.W_COUNT]
    F_static = mdl.mean_load_N(model)
    dx_mean = s[RK.W_SDX] / n
    R = numerics.record_mesh_periods
    h1x = 2.0 / n * complex(s[RK.W_SXC], -s[RK.W_SXS])       # x ~ Re(h1x e^{i w t})
    h1F = 2.0 / n * complex(s[RK.W_SFC], -s[RK.W_SFS])
    impacts = s[RK.W_IMPACTS]
    return {
        "speed_rpm": model.pinion_speed_rpm,
        "mesh_frequency_Hz": mdl.mesh_frequency_Hz(model),
        "frequency_ratio": mdl.mesh_angular_frequency_rad_s(model) / mdl.natural_angular_frequency_rad_s(model),
        "torque_pinion_N_m": model.torque_pinion_N_m,
        "x_rms_m": math.sqrt(s[RK.W_SX2] / n),
        "x_mean_m": s[RK.W_SX] / n,
        "x_fluctuation_rms_m": math.sqrt(max(s[RK.W_SDX2] / n - dx_mean * dx_mean, 0.0)),
        "x_max_m": s[RK.W_XMAX],
        "x_min_m": s[RK.W_XMIN],
        "x_peak_to_peak_m": s[RK.W_XMAX] - s[RK.W_XMIN],
        "x_h1_amplitude_m": abs(h1x),
        "x_h1_phase_rad": math.atan2(h1x.imag, h1x.real),
        "F_rms_N": math.sqrt(s[RK.W_SF2] / n),
        "F_mean_N": s[RK.W_SF] / n,
        "F_max_N": s[RK.W_FMAX],
        "F_min_N": s[RK.W_FMIN],
        "F_h1_amplitude_N": abs(h1F),
        "static_load_N": F_static,
        "dynamic_factor": s[RK.W_FMAX] / F_static if F_static != 0 else float("nan"),
        "contact_loss_fraction": s[RK.W_LOSS] / n,
        "backside_fraction": s[RK.W_BACK] / n,
        "impacts": int(impacts),
        "impacts_per_mesh_period": impacts / R,
        "backside_impacts_per_mesh_period": s[RK.W_BACK_IMPACTS] / R,
        "backside_impact_share": s[RK.W_BACK_IMPACTS] / impacts if impacts else 0.0,
        "samples": int(n),
        "backlash_crossings_located": int(s[K.S_CROSSINGS]),
    }


#: contact regimes of a run (regime map colours)
NO_SEPARATION, SINGLE_SIDED, DOUBLE_SIDED = 0, 1, 2
REGIME_NAMES = {NO_SEPARATION: "no separation", SINGLE_SIDED: "single-sided impacts",
                DOUBLE_SIDED: "double-sided impacts"}


def regime(metrics: dict) -> int:
    """No separation (never inside the backlash), single-sided impacts (drive flank only) or
    double-sided impacts (the back flank is hit)."""
    if metrics["backside_fraction"] > 0:
        return DOUBLE_SIDED
    if metrics["contact_loss_fraction"] > 0:
        return SINGLE_SIDED
    return NO_SEPARATION


def jumps(speeds_rpm, amplitude, ratio: float) -> list:
    """Speeds where a sweep jumps between branches.

    A jump from speed i to i + 1: the amplitude changes by more than ``ratio`` (> 1), and the change
    persists -- A[i-1] -> A[i+1] and A[i] -> A[i+2] change by more than ``ratio`` the same way (where
    those speeds exist) -- so that the erratic neighbours inside a chaotic band are not jumps.

    Returns a list of dicts: speed_from_rpm, speed_to_rpm, amplitude_from, amplitude_to (in the
    sweep's order).
    """
    A = np.log(np.maximum(np.asarray(amplitude, dtype=float), 1e-300))
    lr = math.log(ratio)
    out = []
    for i in range(len(A) - 1):
        step = A[i + 1] - A[i]
        if abs(step) <= lr:
            continue
        checks = [A[i + 1] - A[i - 1]] if i > 0 else []
        checks += [A[i + 2] - A[i]] if i + 2 < len(A) else []
        if all(abs(c) > lr and c * step > 0 for c in checks):
            out.append(dict(speed_from_rpm=float(speeds_rpm[i]), speed_to_rpm=float(speeds_rpm[i + 1]),
                            amplitude_from=float(np.exp(A[i])), amplitude_to=float(np.exp(A[i + 1]))))
    return out
