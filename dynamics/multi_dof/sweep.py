"""Speed sweeps of the multi-DOF model ([dynamics] model = "multi-dof"): the runs, their cache, their metrics.

The sweep stage's plan (``dynamics.sweep.plan.build``: speeds, up / down chains with continuation,
runs from static equilibrium, the regime map's torques) is kept as it is; each of its SDOF runs
becomes the multi-DOF model at that speed and torque (``assembly.at_speed``), integrated by
``kernel.run_ensemble`` over the same settle and record mesh periods. A continued run starts from
the whole state (every coordinate and velocity) its predecessor reached at its last mesh-period
boundary. Every run is cached on its own under a content key, as the SDOF sweep's
(``dynamics.sweep.runs.RunStore``).

The per-run metrics have the keys of ``dynamics.sweep.speed_sweep.run_metrics`` (x is the mesh
deflection delta along the normal, F the mesh force; ``frequency_ratio`` is against the SDOF
model's sqrt(k/m_e), as the range is) plus each bearing's radial and axial force (RMS, peak).
"""
from __future__ import annotations

import hashlib
import json
import math
from dataclasses import asdict

import numba
import numpy as np

from dynamics import model as mdl
from dynamics.sweep import speed_sweep as SW
from dynamics.sweep.runs import RunStore, round_slices
from runner.sources import source_hashes

from . import kernel as K
from . import response as resp
from .assembly import MultiDofModel, at_speed

EQUILIBRIUM = "static-equilibrium"


def bearing_columns(bearing_names) -> tuple:
    """The sweep.csv columns of the bearings: radial and axial RMS and peak per bearing [N]."""
    return tuple(f"bearing_{name}_{part}_{stat}_N" for name in bearing_names for part in ("radial", "axial")
                 for stat in ("rms", "max"))


def models_for_plan(base: MultiDofModel, plan, ste_factor: float) -> list:
    """The multi-DOF model of every run of an SDOF sweep plan (same speed, same torque factor)."""
    T0 = plan.reading.model.torque_pinion_N_m
    return [at_speed(base, m.pinion_speed_rpm, m.torque_pinion_N_m / T0, ste_factor) for m in plan.models]


def _digest(model: MultiDofModel) -> str:
    h = hashlib.sha256()
    for name in ("mass", "stiffness", "damping", "force_N", "G_cos", "G_sin", "stiffness_cos_N_per_m",
                 "stiffness_sin_N_per_m", "ste_harmonics_cos_m", "ste_harmonics_sin_m", "bearing_rows"):
        h.update(np.ascontiguousarray(getattr(model, name), dtype=float).tobytes())
    h.update(json.dumps([model.ste_amplitude_m, model.ste_phase_rad, model.ste_per_mesh, model.mesh_damping_N_s_per_m,
                         model.half_backlash_m, model.pinion_speed_rpm, model.pinion_teeth]).encode())
    return h.hexdigest()


def run_keys(models, chains, numerics: SW.Numerics) -> list:
    """Content key of every run (index = run), chained along the chains (``dynamics.sweep.runs.run_keys``)."""
    base = {"code": source_hashes("dynamics.multi_dof.sweep"), "numerics": asdict(numerics), "model": "multi-dof"}
    keys = [None] * len(models)
    for chain in chains:
        prev = EQUILIBRIUM
        for r in chain:
            text = json.dumps({**base, "run": _digest(models[r]), "start": prev}, sort_keys=True)
            keys[r] = prev = hashlib.sha256(text.encode()).hexdigest()[:32]
    return keys


def _run_parameters(model: MultiDofModel, sdof, numerics: SW.Numerics):
    """Per-run float (P_*) and integer (I_*) parameters, the windows as the SDOF sweep's."""
    h = numerics.step_s
    duration, (w0, _w1) = SW.run_windows(sdof, numerics)
    n_steps = int(round(duration / h))
    T = 1.0 / model.mesh_frequency_Hz
    p_last = numerics.settle_mesh_periods + numerics.record_mesh_periods
    w = model.mesh_angular_frequency_rad_s
    k0 = float(np.sum(model.stiffness_cos_N_per_m))
    F0 = model.static_mesh_load_N
    pf = np.zeros(K.N_PF)
    pf[K.P_W], pf[K.P_WE], pf[K.P_STE] = w, w * model.ste_per_mesh, model.ste_amplitude_m
    pf[K.P_LOAD] = 1.0
    pf[K.P_XREF] = (model.half_backlash_m if F0 >= 0 else -model.half_backlash_m) + F0 / k0
    pf[K.P_T] = T
    pi = np.zeros(K.N_PI, dtype=np.int64)
    pi[K.I_FIRST] = int(math.ceil(w0 / h - 1e-9))
    pi[K.I_LAST] = n_steps
    pi[K.I_STEPS] = max(n_steps, int(math.ceil(p_last * T / h)) + 1)
    pi[K.I_PFIRST] = numerics.settle_mesh_periods
    pi[K.I_PLAST] = p_last
    return pf, pi


def run_steps(models, sdof_models, numerics: SW.Numerics) -> np.ndarray:
    """RK4 steps of each run (its cost)."""
    return np.array([_run_parameters(m, s, numerics)[1][K.I_STEPS] for m, s in zip(models, sdof_models)], dtype=np.int64)


def integrate(models, sdof_models, chains, starts, numerics: SW.Numerics, workers=None):
    """One ensemble call over ``chains``; ``starts`` per chain: a state (2 n,) or None (static equilibrium).

    Returns (stats (runs, n_run_columns), poincare delta (runs, record + 1), end states (runs, 2 n)).
    """
    m0 = models[0]
    n = m0.n_dofs
    arr = resp.kernel_arrays(m0)
    pf = np.zeros((len(models), K.N_PF))
    pi = np.zeros((len(models), K.N_PI), dtype=np.int64)
    for r, (m, s) in enumerate(zip(models, sdof_models)):
        pf[r], pi[r] = _run_parameters(m, s, numerics)
        pf[r, K.P_LOAD] = m.force_N[m.drive_index] / m0.force_N[m0.drive_index]
    x0 = np.zeros((len(chains), 2 * n))
    for j, (chain, st) in enumerate(zip(chains, starts)):
        if st is None:
            q, v = resp.initial_state(models[chain[0]], mdl.START_STATIC_EQUILIBRIUM)
            x0[j] = np.concatenate([q, v])
        else:
            x0[j] = st
    runs = np.array([r for c in chains for r in c], dtype=np.int64)
    chain_ptr = np.cumsum([0] + [len(c) for c in chains]).astype(np.int64)
    costs = [float(sum(pi[r, K.I_STEPS] for r in c)) for c in chains]
    order, worker_ptr = SW.deal(costs, workers or numba.get_num_threads())
    nb = len(m0.bearing_names)
    stats = np.zeros((len(models), K.n_run_columns(nb)))
    poinc = np.zeros((len(models), numerics.record_mesh_periods + 1))
    ends = np.zeros((len(models), 2 * n))
    K.run_ensemble(runs, chain_ptr, order, worker_ptr, x0, float(numerics.step_s), pi, pf, arr["a"], arr["bs"],
                   arr["Gc"], arr["Gs"], arr["g_const"], arr["hc"], arr["hs"], float(m0.ste_phase_rad), arr["minv"],
                   arr["fm"], arr["rows"], arr["cols"], arr["kv"], arr["cv"], arr["c"], arr["b"], *arr["bearings"],
                   stats, poinc, ends)
    return stats, poinc, ends


def run_all(models, sdof_models, chains, numerics: SW.Numerics, store: RunStore | None = None, progress=None,
            rounds=20):
    """Integrate every run (cached runs loaded); returns (stats, poincare delta, n_computed, n_cached)."""
    store = store or RunStore()
    keys = run_keys(models, chains, numerics)
    n = len(models)
    nb = len(models[0].bearing_names)
    stats = np.zeros((n, K.n_run_columns(nb)))
    poinc = np.zeros((n, numerics.record_mesh_periods + 1))
    todo, starts, planned, duplicate = [], [], {}, {}
    for chain in chains:
        start, i = None, 0
        while i < len(chain) and (hit := store.get(keys[chain[i]])) is not None:
            stats[chain[i]], poinc[chain[i]], start = hit
            i += 1
        if i == len(chain):
            continue
        if len(chain) == 1 and keys[chain[0]] in planned:
            duplicate[chain[0]] = planned[keys[chain[0]]]
            continue
        for r in chain[i:]:
            planned.setdefault(keys[r], r)
        todo.append(chain[i:])
        starts.append(start)
    n_computed = sum(len(c) for c in todo)
    if progress:
        progress(n - n_computed)
    costs = SW.run_steps(sdof_models, numerics)        # the runs' RK4 steps: the SDOF model's windows
    for part in round_slices(todo, max(1, min(rounds, max((len(c) for c in todo), default=1))), costs,
                             numba.get_num_threads()):
        runs = [r for _j, seg in part for r in seg]
        local = {r: i for i, r in enumerate(runs)}
        st, pc, ends = integrate([models[r] for r in runs], [sdof_models[r] for r in runs],
                                 [[local[r] for r in seg] for _j, seg in part], [starts[j] for j, _seg in part],
                                 numerics)
        for r, i in local.items():
            stats[r], poinc[r] = st[i], pc[i]
            store.put(keys[r], (st[i].copy(), pc[i].copy(), ends[i].copy()))
        for j, seg in part:
            starts[j] = ends[local[seg[-1]]].copy()
        if progress:
            progress(len(runs))
    for r, src in duplicate.items():
        stats[r], poinc[r] = stats[src], poinc[src]
    return stats, poinc, n_computed, n - n_computed


def run_metrics(stats_row, model: MultiDofModel, sdof, numerics: SW.Numerics) -> dict:
    """Headline numbers of one run (the keys of ``dynamics.sweep.speed_sweep.run_metrics``, and the bearings')."""
    s = stats_row
    n = s[K.S_COUNT]
    F_static = model.static_mesh_load_N
    dx_mean = s[K.S_SDX] / n
    R = numerics.record_mesh_periods
    h1x = 2.0 / n * complex(s[K.S_XC], -s[K.S_XS])
    h1F = 2.0 / n * complex(s[K.S_FC], -s[K.S_FS])
    impacts = s[K.S_IMPACTS]
    out = {
        "speed_rpm": model.pinion_speed_rpm,
        "mesh_frequency_Hz": model.mesh_frequency_Hz,
        "frequency_ratio": model.mesh_angular_frequency_rad_s / mdl.natural_angular_frequency_rad_s(sdof),
        "torque_pinion_N_m": float(model.force_N[model.drive_index]),
        "x_rms_m": math.sqrt(s[K.S_SX2] / n),
        "x_mean_m": s[K.S_SX] / n,
        "x_fluctuation_rms_m": math.sqrt(max(s[K.S_SDX2] / n - dx_mean * dx_mean, 0.0)),
        "x_max_m": s[K.S_XMAX],
        "x_min_m": s[K.S_XMIN],
        "x_peak_to_peak_m": s[K.S_XMAX] - s[K.S_XMIN],
        "x_h1_amplitude_m": abs(h1x),
        "x_h1_phase_rad": math.atan2(h1x.imag, h1x.real),
        "F_rms_N": math.sqrt(s[K.S_SF2] / n),
        "F_mean_N": s[K.S_SF] / n,
        "F_max_N": s[K.S_FMAX],
        "F_min_N": s[K.S_FMIN],
        "F_h1_amplitude_N": abs(h1F),
        "static_load_N": F_static,
        "dynamic_factor": s[K.S_FMAX] / F_static if F_static != 0 else float("nan"),
        "contact_loss_fraction": s[K.S_LOSS] / n,
        "backside_fraction": s[K.S_BACK] / n,
        "impacts": int(impacts),
        "impacts_per_mesh_period": impacts / R,
        "backside_impacts_per_mesh_period": s[K.S_BACK_IMPACTS] / R,
        "backside_impact_share": s[K.S_BACK_IMPACTS] / impacts if impacts else 0.0,
        "samples": int(n),
        "backlash_crossings_located": 0,
    }
    for j, name in enumerate(model.bearing_names):
        base = K.S_BEARING_BASE + K.N_BEARING_COLUMNS * j
        out[f"bearing_{name}_radial_rms_N"] = math.sqrt(s[base + K.B_SFR2] / n)
        out[f"bearing_{name}_radial_max_N"] = s[base + K.B_FRMAX]
        out[f"bearing_{name}_axial_rms_N"] = math.sqrt(s[base + K.B_SFA2] / n)
        out[f"bearing_{name}_axial_max_N"] = s[base + K.B_FAMAX]
    return out
