"""The response of one integrated case (:func:`dynamics.response.run_case`), as one frozen type."""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, kw_only=True, eq=False)
class CaseResponse:
    """Headline numbers of one run of the gear-pair model. SI units.

    Three windows: the headline window (``settings.rms_window_s``, default the second half of the
    run), start-up inclusive (0 .. end of run) and steady state (the second half of the run).

    Parameters
    ----------
    reading : str
        The reading's name (``"custom"`` for a bare model).
    force_definition : str
        What the reported force is (``dynamics.model.FORCE_*``).
    start : str
        Initial state: at rest or in static equilibrium.
    x_rms_m, F_rms_N : float
        RMS displacement along the line of action [m] and RMS mesh force [N], headline window.
    F_max_N, F_mean_N : float
        Largest and mean mesh force [N].
    x_mean_m, x_max_m, x_min_m : float
        Mean, largest and smallest displacement [m].
    elastic_force_rms_N : float
        RMS of the elastic force k f(x) [N].
    dynamic_factor : float
        F_max over the static load.
    contact_loss_fraction : float
        Fraction of the window out of contact.
    back_side_contact_fraction : float
        Fraction of the window in back-side contact.
    impacts_per_mesh_period : float
        Contact re-entries per mesh period.
    rms_window_t_start_s, rms_window_t_end_s : float
        The headline window [s].
    x_rms_startup_inclusive_m, F_rms_startup_inclusive_N, F_max_startup_inclusive_N : float
        The same over the whole run [m], [N].
    contact_loss_fraction_startup_inclusive, impacts_per_mesh_period_startup_inclusive : float
        The same over the whole run.
    x_rms_steady_m, F_rms_steady_N, F_max_steady_N : float
        The same over the second half of the run [m], [N].
    steady_window_t_start_s, steady_window_t_end_s : float
        That window [s].
    static_load_N : float
        Mean static mesh load [N].
    static_deflection_m : float
        Static deflection F0 / k_mean [m].
    static_equilibrium_m : float
        Static equilibrium displacement (backlash included) [m].
    equivalent_mass_kg : float
        Equivalent mass of the pair along the line of action [kg].
    natural_frequency_Hz, mesh_frequency_Hz : float
        Linear natural frequency and mesh frequency [Hz].
    damping_ratio : float
        Damping ratio.
    damping_N_s_per_m : float
        Damping coefficient [N s/m].
    step_s, duration_s : float
        RK4 step and run length [s].
    backlash_crossings_located : int
        Steps split where x crossed the backlash.
    history : dict of ndarray, or None
        Decimated histories ``t_s``, ``x_m``, ``v_m_per_s``, ``F_N``, ``elastic_force_N`` (if asked for).
    poincare : dict of ndarray, or None
        Once-per-mesh-period section ``t_s``, ``x_m``, ``v_m_per_s`` (if asked for).
    """

    reading: str
    force_definition: str
    start: str
    x_rms_m: float
    F_rms_N: float
    F_max_N: float
    F_mean_N: float
    x_mean_m: float
    x_max_m: float
    x_min_m: float
    elastic_force_rms_N: float
    dynamic_factor: float
    contact_loss_fraction: float
    back_side_contact_fraction: float
    impacts_per_mesh_period: float
    rms_window_t_start_s: float
    rms_window_t_end_s: float
    x_rms_startup_inclusive_m: float
    F_rms_startup_inclusive_N: float
    F_max_startup_inclusive_N: float
    contact_loss_fraction_startup_inclusive: float
    impacts_per_mesh_period_startup_inclusive: float
    x_rms_steady_m: float
    F_rms_steady_N: float
    F_max_steady_N: float
    steady_window_t_start_s: float
    steady_window_t_end_s: float
    static_load_N: float
    static_deflection_m: float
    static_equilibrium_m: float
    equivalent_mass_kg: float
    natural_frequency_Hz: float
    mesh_frequency_Hz: float
    damping_ratio: float
    damping_N_s_per_m: float
    step_s: float
    duration_s: float
    backlash_crossings_located: int
    history: dict | None = None
    poincare: dict | None = None
