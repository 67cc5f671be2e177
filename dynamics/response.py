"""Run one case and report its headline numbers (:class:`dynamics.case_response.CaseResponse`, SI)."""
from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

from . import model as mdl
from . import rk4
from .case_response import CaseResponse
from .readings import Reading


def _unpack(params, settings):
    if isinstance(params, Reading):
        return params.name, params.model, (settings if settings is not None else params.settings)
    if isinstance(params, mdl.GearPairModel):
        if settings is None:
            raise ValueError("run_case(model, settings): settings (SimulationSettings) are required with a bare model")
        return "custom", params, settings
    raise ValueError(f"run_case expects a Reading or a GearPairModel, got {type(params).__name__}")


def run_case(params, settings=None, history=False, poincare=False):
    """Integrate one case and return its headline numbers.

    Top-level and picklable, so it can be mapped over an executor.

    Parameters
    ----------
    params : dynamics.readings.Reading or dynamics.model.GearPairModel
    settings : dynamics.model.SimulationSettings, optional
        Overrides the reading's settings (required with a bare model).
    history : bool
        Include the decimated histories (dict of arrays) as ``history``.
    poincare : bool
        Include the once-per-mesh-period Poincare section as ``poincare``.

    Returns
    -------
    dynamics.case_response.CaseResponse
        Headline window (``settings.rms_window_s``, default the second half of the run):
        x_rms_m, F_rms_N, F_max_N, F_mean_N, x_mean_m, dynamic_factor (F_max / F_static),
        contact_loss_fraction, back_side_contact_fraction, impacts_per_mesh_period,
        rms_window_t_start_s, rms_window_t_end_s. Start-up inclusive (0 .. end of run):
        x_rms_startup_inclusive_m, F_rms_startup_inclusive_N, F_max_startup_inclusive_N,
        contact_loss_fraction_startup_inclusive, impacts_per_mesh_period_startup_inclusive.
        Steady state (second half of the run): x_rms_steady_m, F_rms_steady_N, F_max_steady_N,
        steady_window_t_start_s, steady_window_t_end_s. Model: static_load_N, static_deflection_m,
        static_equilibrium_m, equivalent_mass_kg, natural_frequency_Hz, mesh_frequency_Hz,
        damping_ratio, damping_N_s_per_m, step_s, duration_s, plus the strings reading,
        force_definition, start.
    """
    name, model, settings = _unpack(params, settings)
    mdl.validate_settings(settings, model)
    h = settings.step_s
    t_end = round(settings.duration_s / h) * h
    headline = settings.rms_window_s if settings.rms_window_s is not None else (0.5 * t_end, t_end)
    windows = [tuple(headline), (0.0, t_end), (0.5 * t_end, t_end)]
    sim = rk4.simulate(model, settings, windows=windows, poincare=poincare)
    w_head, w_all, w_steady = sim["windows"]
    F_static = mdl.mean_load_N(model)
    return CaseResponse(
        reading=name,
        force_definition=settings.force_definition,
        start=settings.start,
        x_rms_m=w_head["x_rms_m"],
        F_rms_N=w_head["F_rms_N"],
        F_max_N=float(w_head["F_max_N"]),
        F_mean_N=float(w_head["F_mean_N"]),
        x_mean_m=float(w_head["x_mean_m"]),
        x_max_m=float(w_head["x_max_m"]),
        x_min_m=float(w_head["x_min_m"]),
        elastic_force_rms_N=w_head["elastic_force_rms_N"],
        dynamic_factor=float(w_head["F_max_N"]) / F_static if F_static != 0 else float("nan"),
        contact_loss_fraction=float(w_head["contact_loss_fraction"]),
        back_side_contact_fraction=float(w_head["back_side_contact_fraction"]),
        impacts_per_mesh_period=w_head["impacts_per_mesh_period"],
        rms_window_t_start_s=w_head["t_start_s"],
        rms_window_t_end_s=w_head["t_end_s"],
        x_rms_startup_inclusive_m=w_all["x_rms_m"],
        F_rms_startup_inclusive_N=w_all["F_rms_N"],
        F_max_startup_inclusive_N=float(w_all["F_max_N"]),
        contact_loss_fraction_startup_inclusive=float(w_all["contact_loss_fraction"]),
        impacts_per_mesh_period_startup_inclusive=w_all["impacts_per_mesh_period"],
        x_rms_steady_m=w_steady["x_rms_m"],
        F_rms_steady_N=w_steady["F_rms_N"],
        F_max_steady_N=float(w_steady["F_max_N"]),
        steady_window_t_start_s=w_steady["t_start_s"],
        steady_window_t_end_s=w_steady["t_end_s"],
        static_load_N=F_static,
        static_deflection_m=mdl.static_deflection_m(model),
        static_equilibrium_m=mdl.static_equilibrium_m(model),
        equivalent_mass_kg=mdl.equivalent_mass_kg(model),
        natural_frequency_Hz=mdl.natural_frequency_Hz(model),
        mesh_frequency_Hz=mdl.mesh_frequency_Hz(model),
        damping_ratio=mdl.damping_ratio(model),
        damping_N_s_per_m=mdl.damping_N_s_per_m(model),
        step_s=h,
        duration_s=t_end,
        backlash_crossings_located=sim["backlash_crossings_located"],
        history=sim["history"] if history else None, poincare=sim["poincare"] if poincare else None,
    )


def run_cases(fn, cases, threads: int = 1) -> list:
    """``[fn(case) for case in cases]`` on up to ``threads`` threads of this process.

    The cases of the dynamics and sensitivity stages take milliseconds each (a few 1e5 RK4 steps
    at 30-40 ns): shipping them to worker processes, which first import the dynamics modules and
    load numba's cache, and storing each on its own would cost more than integrating them. The
    kernel releases the GIL (``nogil``), so the threads integrate side by side, and beside the
    thread that draws the figures of the stages before.
    """
    cases = list(cases)
    if threads <= 1 or len(cases) <= 1:
        return [fn(c) for c in cases]
    with ThreadPoolExecutor(max_workers=min(threads, len(cases)), thread_name_prefix="gearpair-case") as pool:
        return list(pool.map(fn, cases))
