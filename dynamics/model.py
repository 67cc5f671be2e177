"""Single-degree-of-freedom gear-pair model (paper Section 4): parameters and closed-form pieces.

Equation of motion along the line of action, x = relative normal displacement (m)::

    m_e x'' + c x' + k(t) f(x) = m_e (R1 T1 / I1 + R2 T2 / I2 - e''(t))

with m_e = 1 / (R1^2/I1 + R2^2/I2), f the backlash dead zone of half-width b, k(t) a Fourier
series in the mesh phase w t (w = pi n1 z1 / 30 rad/s, n1 in r/min) and
e(t) = E sin(w_e t + gamma) + sum_j (c_j cos(j w t) + d_j sin(j w t)) the static transmission
error: a manufacturing term (w_e = w, or w / z1 for a once-per-pinion-revolution error) plus optional
mesh-periodic harmonics, e.g. the Fourier series of the loaded tooth deformation delta(t).

Everything here is a plain function of SI floats / numpy arrays; the two frozen dataclasses only
group the numbers.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

STE_MESH = "mesh"
STE_PINION_REVOLUTION = "pinion_revolution"
FORCE_PHYSICAL = "physical"              # F = k(t) f(x) + c x'
FORCE_STIFFNESS_TIMES_DISPLACEMENT = "k_x"  # F = k(t) x(t)   (paper-reporting hypothesis)
START_REST = "rest"
START_STATIC_EQUILIBRIUM = "static_equilibrium"


@dataclass(frozen=True)
class GearPairModel:
    """Physical parameters of the lumped gear-pair model (all SI).

    Attributes
    ----------
    inertia_pinion_kg_m2, inertia_gear_kg_m2 : float
        Polar moments of inertia I1, I2 (kg m^2).
    radius_pinion_m, radius_gear_m : float
        Directional (base) radii R1, R2 (m).
    torque_pinion_N_m : float
        Driving torque T1 (N m).
    torque_gear_N_m : float
        Load torque T2 (N m), entering the right-hand side as + R2 T2 / I2. The balanced value is
        T1 R2 / R1; the paper-reporting reading enters -T1 (see ``dynamics.readings``).
    stiffness_cos_N_per_m : tuple of float
        Fourier cosine coefficients a_0 .. a_N of the mesh stiffness (N/m); a_0 is the mean.
    stiffness_sin_N_per_m : tuple of float
        Fourier sine coefficients b_1 .. b_N (N/m); length N (one shorter than the cosines).
    pinion_speed_rpm : float
        Pinion speed n1 (r/min).
    pinion_teeth : int
        Pinion tooth number z1 (-).
    ste_amplitude_m : float
        Static transmission error amplitude E (m).
    ste_phase_rad : float
        Initial phase gamma of the transmission error (rad).
    ste_frequency : str
        ``"mesh"`` (w_e = w, the paper) or ``"pinion_revolution"`` (w_e = w / z1).
    half_backlash_m : float
        Half backlash b (m).
    damping_N_s_per_m : float or None
        Mesh damping coefficient c (N s/m). Exactly one of this and ``damping_ratio`` is set.
    damping_ratio : float or None
        Damping ratio zeta (-), c = 2 zeta sqrt(a_0 m_e).
    ste_harmonics_cos_m, ste_harmonics_sin_m : tuple of float
        c_1 .. c_M and d_1 .. d_M (m): extra mesh-periodic transmission error
        sum_j c_j cos(j w t) + d_j sin(j w t) (a constant part does not enter the motion, so there
        is no c_0). Empty by default.
    """

    inertia_pinion_kg_m2: float
    inertia_gear_kg_m2: float
    radius_pinion_m: float
    radius_gear_m: float
    torque_pinion_N_m: float
    torque_gear_N_m: float
    stiffness_cos_N_per_m: tuple
    stiffness_sin_N_per_m: tuple
    pinion_speed_rpm: float
    pinion_teeth: int
    ste_amplitude_m: float
    half_backlash_m: float
    damping_N_s_per_m: float | None = None
    damping_ratio: float | None = None
    ste_phase_rad: float = 0.0
    ste_frequency: str = STE_MESH
    ste_harmonics_cos_m: tuple = ()
    ste_harmonics_sin_m: tuple = ()

    def __post_init__(self):
        for name in ("stiffness_cos_N_per_m", "stiffness_sin_N_per_m", "ste_harmonics_cos_m", "ste_harmonics_sin_m"):
            object.__setattr__(self, name, tuple(float(v) for v in getattr(self, name)))
        validate_model(self)


@dataclass(frozen=True)
class SimulationSettings:
    """Numerical and reporting settings of one run (all SI).

    Attributes
    ----------
    step_s : float
        RK4 time step h (s).
    duration_s : float
        Simulated time from t = 0 (s).
    start : str
        ``"rest"`` (x = x' = 0, the paper) or ``"static_equilibrium"`` (x = b + F0/k(0), x' = 0).
    force_definition : str
        Reported mesh force: ``"physical"`` F = k f(x) + c x', or ``"k_x"`` F = k(t) x(t).
    rms_window_s : tuple of float or None
        (t_start, t_end) of the headline RMS window (s); None = the second half of the run
        (steady state).
    split_at_backlash : bool
        Split RK4 steps at the x = +-b crossings (event location) for exact impact timing and
        full 4th order across the kink.
    history_interval_s : float or None
        Spacing of the stored histories (s), rounded to a whole number of steps; None = every
        ``max(1, round(1e-5 / step_s))`` steps (10 us).
    """

    step_s: float = 1e-6
    duration_s: float = 0.2
    start: str = START_REST
    force_definition: str = FORCE_PHYSICAL
    rms_window_s: tuple | None = None
    split_at_backlash: bool = False
    history_interval_s: float | None = None

    def __post_init__(self):
        if self.rms_window_s is not None:
            object.__setattr__(self, "rms_window_s", tuple(float(t) for t in self.rms_window_s))
        validate_settings(self)


# ----------------------------------------------------------------------------------------------
# validation
def _positive(name, value, unit):
    if not (isinstance(value, (int, float, np.floating, np.integer)) and math.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be a positive finite number in {unit}, got {value!r}")


def validate_model(model: GearPairModel) -> None:
    """Raise ValueError with a clear message if the model parameters are not physical."""
    _positive("inertia_pinion_kg_m2 (I1)", model.inertia_pinion_kg_m2, "kg m^2")
    _positive("inertia_gear_kg_m2 (I2)", model.inertia_gear_kg_m2, "kg m^2")
    _positive("radius_pinion_m (R1)", model.radius_pinion_m, "m")
    _positive("radius_gear_m (R2)", model.radius_gear_m, "m")
    _positive("pinion_speed_rpm (n1)", model.pinion_speed_rpm, "r/min")
    if int(model.pinion_teeth) != model.pinion_teeth or model.pinion_teeth < 1:
        raise ValueError(f"pinion_teeth (z1) must be a positive integer, got {model.pinion_teeth!r}")
    for name in ("torque_pinion_N_m", "torque_gear_N_m", "ste_phase_rad"):
        if not math.isfinite(getattr(model, name)):
            raise ValueError(f"{name} must be finite, got {getattr(model, name)!r}")
    a, bs = model.stiffness_cos_N_per_m, model.stiffness_sin_N_per_m
    if len(a) < 1:
        raise ValueError("stiffness_cos_N_per_m needs at least the mean a_0 (N/m)")
    if len(bs) != len(a) - 1:
        raise ValueError(
            f"stiffness_sin_N_per_m must hold b_1..b_N, one fewer than a_0..a_N: got {len(bs)} sine and "
            f"{len(a)} cosine coefficients")
    if not all(math.isfinite(v) for v in a + bs):
        raise ValueError("stiffness Fourier coefficients must be finite (N/m)")
    if a[0] <= 0:
        raise ValueError(f"mean mesh stiffness a_0 must be positive (N/m), got {a[0]!r}"
                         " (the paper prints -1.09e9: read +1.09e9, see NOTES.md)")
    ripple = sum(math.hypot(aj, bj) for aj, bj in zip(a[1:], bs))
    if ripple >= a[0]:
        raise ValueError(f"mesh stiffness k(t) can become negative: ripple bound {ripple:.4g} N/m >= "
                         f"a_0 = {a[0]:.4g} N/m")
    if not (math.isfinite(model.ste_amplitude_m) and model.ste_amplitude_m >= 0):
        raise ValueError(f"ste_amplitude_m must be >= 0 (m), got {model.ste_amplitude_m!r}")
    if not (math.isfinite(model.half_backlash_m) and model.half_backlash_m >= 0):
        raise ValueError(f"half_backlash_m must be >= 0 (m), got {model.half_backlash_m!r}")
    if model.ste_frequency not in (STE_MESH, STE_PINION_REVOLUTION):
        raise ValueError(f"ste_frequency must be {STE_MESH!r} or {STE_PINION_REVOLUTION!r}, "
                         f"got {model.ste_frequency!r}")
    hc, hs = model.ste_harmonics_cos_m, model.ste_harmonics_sin_m
    if len(hc) != len(hs):
        raise ValueError(f"ste_harmonics_cos_m and ste_harmonics_sin_m hold c_1..c_M and d_1..d_M: got {len(hc)} "
                         f"and {len(hs)} coefficients")
    if not all(math.isfinite(v) for v in hc + hs):
        raise ValueError("ste_harmonics_cos_m / ste_harmonics_sin_m must be finite (m)")
    c, z = model.damping_N_s_per_m, model.damping_ratio
    if (c is None) == (z is None):
        raise ValueError("give exactly one of damping_N_s_per_m (N s/m) and damping_ratio (-)")
    if c is not None and not (math.isfinite(c) and c >= 0):
        raise ValueError(f"damping_N_s_per_m must be >= 0 (N s/m), got {c!r}")
    if z is not None and not (math.isfinite(z) and z >= 0):
        raise ValueError(f"damping_ratio must be >= 0 (-), got {z!r}")


def validate_settings(settings: SimulationSettings, model: GearPairModel | None = None) -> None:
    """Raise ValueError if the settings are inconsistent (and, given a model, if the step is too
    large: more than a tenth of the natural period 2 pi sqrt(m_e / a_0))."""
    _positive("step_s", settings.step_s, "s")
    _positive("duration_s", settings.duration_s, "s")
    if settings.duration_s < settings.step_s:
        raise ValueError(f"duration_s ({settings.duration_s} s) is shorter than one step ({settings.step_s} s)")
    if settings.start not in (START_REST, START_STATIC_EQUILIBRIUM):
        raise ValueError(f"start must be {START_REST!r} or {START_STATIC_EQUILIBRIUM!r}, got {settings.start!r}")
    if settings.force_definition not in (FORCE_PHYSICAL, FORCE_STIFFNESS_TIMES_DISPLACEMENT):
        raise ValueError(f"force_definition must be {FORCE_PHYSICAL!r} or "
                         f"{FORCE_STIFFNESS_TIMES_DISPLACEMENT!r}, got {settings.force_definition!r}")
    if settings.rms_window_s is not None:
        validate_window(settings.rms_window_s, settings.duration_s, settings.step_s)
    if settings.history_interval_s is not None:
        _positive("history_interval_s", settings.history_interval_s, "s")
    if model is not None:
        limit = 0.1 * natural_period_s(model)
        if settings.step_s > limit:
            raise ValueError(f"step_s = {settings.step_s:.3g} s is larger than a tenth of the natural period "
                             f"2 pi sqrt(m_e/a_0) = {10 * limit:.3g} s; use step_s <= {limit:.3g} s")


def validate_window(window, duration_s, step_s=0.0):
    """Check an RMS window (t_start, t_end) in s lies inside [0, duration_s] and holds a step."""
    if len(window) != 2:
        raise ValueError(f"an RMS window is (t_start_s, t_end_s), got {window!r}")
    t0, t1 = float(window[0]), float(window[1])
    if not (0.0 <= t0 < t1 <= duration_s * (1 + 1e-12) + 1e-15):
        raise ValueError(f"RMS window ({t0}, {t1}) s must satisfy 0 <= t_start < t_end <= duration "
                         f"({duration_s} s)")
    if t1 - t0 < step_s:
        raise ValueError(f"RMS window ({t0}, {t1}) s is shorter than one step ({step_s} s)")


# ----------------------------------------------------------------------------------------------
# derived quantities
def equivalent_mass_kg(model: GearPairModel) -> float:
    """m_e = 1 / (R1^2/I1 + R2^2/I2) (kg)."""
    return 1.0 / (model.radius_pinion_m ** 2 / model.inertia_pinion_kg_m2
                  + model.radius_gear_m ** 2 / model.inertia_gear_kg_m2)


def mesh_angular_frequency_rad_s(model: GearPairModel) -> float:
    """w = pi n1 z1 / 30 (rad/s), n1 in r/min."""
    return math.pi * model.pinion_speed_rpm * model.pinion_teeth / 30.0


def mesh_frequency_Hz(model: GearPairModel) -> float:
    """Mesh frequency n1 z1 / 60 (Hz)."""
    return model.pinion_speed_rpm * model.pinion_teeth / 60.0


def ste_angular_frequency_rad_s(model: GearPairModel) -> float:
    """w_e of the transmission error (rad/s): the mesh frequency, or once per pinion revolution."""
    w = mesh_angular_frequency_rad_s(model)
    return w if model.ste_frequency == STE_MESH else w / model.pinion_teeth


def mean_load_N(model: GearPairModel) -> float:
    """Static (mean) mesh load F0 = m_e (R1 T1/I1 + R2 T2/I2) (N); T1/R1 when T2 = T1 R2/R1."""
    return equivalent_mass_kg(model) * (model.radius_pinion_m * model.torque_pinion_N_m / model.inertia_pinion_kg_m2
                                        + model.radius_gear_m * model.torque_gear_N_m / model.inertia_gear_kg_m2)


def natural_angular_frequency_rad_s(model: GearPairModel) -> float:
    """sqrt(a_0 / m_e) (rad/s) with the mean stiffness a_0."""
    return math.sqrt(model.stiffness_cos_N_per_m[0] / equivalent_mass_kg(model))


def natural_frequency_Hz(model: GearPairModel) -> float:
    """sqrt(a_0 / m_e) / (2 pi) (Hz)."""
    return natural_angular_frequency_rad_s(model) / (2 * math.pi)


def natural_period_s(model: GearPairModel) -> float:
    """2 pi sqrt(m_e / a_0) (s)."""
    return 2 * math.pi / natural_angular_frequency_rad_s(model)


def critical_damping_N_s_per_m(model: GearPairModel) -> float:
    """2 sqrt(a_0 m_e) (N s/m)."""
    return 2.0 * math.sqrt(model.stiffness_cos_N_per_m[0] * equivalent_mass_kg(model))


def damping_N_s_per_m(model: GearPairModel) -> float:
    """Mesh damping coefficient c (N s/m), from c directly or from zeta: c = 2 zeta sqrt(a_0 m_e)."""
    if model.damping_N_s_per_m is not None:
        return float(model.damping_N_s_per_m)
    return float(model.damping_ratio) * critical_damping_N_s_per_m(model)


def damping_ratio(model: GearPairModel) -> float:
    """Damping ratio zeta = c / (2 sqrt(a_0 m_e)) (-)."""
    if model.damping_ratio is not None:
        return float(model.damping_ratio)
    return float(model.damping_N_s_per_m) / critical_damping_N_s_per_m(model)


def static_deflection_m(model: GearPairModel) -> float:
    """Elastic static deflection F0 / a_0 (m), beyond the backlash."""
    return mean_load_N(model) / model.stiffness_cos_N_per_m[0]


def static_equilibrium_m(model: GearPairModel, t_s: float = 0.0) -> float:
    """Quasi-static contact position x0 = b + F0 / k(t) (m) (drive side, F0 > 0; -b + F0/k if F0 < 0)."""
    F0 = mean_load_N(model)
    k = float(mesh_stiffness_N_per_m(t_s, model.stiffness_cos_N_per_m, model.stiffness_sin_N_per_m,
                                     mesh_angular_frequency_rad_s(model)))
    b = model.half_backlash_m
    return (b if F0 >= 0 else -b) + F0 / k


# ----------------------------------------------------------------------------------------------
# functions of the state
def dead_zone(x_m, half_backlash_m):
    """Backlash function f(x) (m): x - b for x > b, 0 for |x| <= b, x + b for x < -b."""
    x = np.asarray(x_m, dtype=float)
    b = float(half_backlash_m)
    if b < 0:
        raise ValueError(f"half_backlash_m must be >= 0 (m), got {b}")
    out = np.where(x > b, x - b, np.where(x < -b, x + b, 0.0))
    return out if out.ndim else float(out)


def mesh_stiffness_N_per_m(t_s, cos_coeffs_N_per_m, sin_coeffs_N_per_m, mesh_angular_frequency_rad_s):
    """k(t) = a_0 + sum_{j>=1} a_j cos(j w t) + b_j sin(j w t) (N/m).

    Parameters
    ----------
    t_s : float or array
        Time (s).
    cos_coeffs_N_per_m : sequence
        a_0 .. a_N (N/m).
    sin_coeffs_N_per_m : sequence
        b_1 .. b_N (N/m).
    mesh_angular_frequency_rad_s : float
        w (rad/s).
    """
    a = np.asarray(cos_coeffs_N_per_m, dtype=float)
    bs = np.asarray(sin_coeffs_N_per_m, dtype=float)
    if bs.size != a.size - 1:
        raise ValueError("sin coefficients are b_1..b_N: one fewer than the cosines a_0..a_N")
    t = np.asarray(t_s, dtype=float)
    phase = mesh_angular_frequency_rad_s * t
    k = np.full_like(phase, a[0])
    for j in range(1, a.size):
        k = k + a[j] * np.cos(j * phase) + bs[j - 1] * np.sin(j * phase)
    return k if k.ndim else float(k)


def transmission_error_m(t_s, amplitude_m, angular_frequency_rad_s, phase_rad=0.0):
    """e(t) = E sin(w_e t + gamma) (m)."""
    return amplitude_m * np.sin(angular_frequency_rad_s * np.asarray(t_s, dtype=float) + phase_rad)


def transmission_error_acceleration_m_s2(t_s, amplitude_m, angular_frequency_rad_s, phase_rad=0.0):
    """e''(t) = -E w_e^2 sin(w_e t + gamma) (m/s^2)."""
    return -amplitude_m * angular_frequency_rad_s ** 2 * np.sin(
        angular_frequency_rad_s * np.asarray(t_s, dtype=float) + phase_rad)


def mesh_force_N(x_m, v_m_s, k_N_per_m, half_backlash_m, damping_N_s_per_m):
    """Physical mesh force F = k f(x) + c x' (N)."""
    return np.asarray(k_N_per_m) * dead_zone(x_m, half_backlash_m) + damping_N_s_per_m * np.asarray(v_m_s)


def model_stiffness(model: GearPairModel, t_s):
    """k(t) of a model (N/m)."""
    return mesh_stiffness_N_per_m(t_s, model.stiffness_cos_N_per_m, model.stiffness_sin_N_per_m,
                                  mesh_angular_frequency_rad_s(model))


def _ste_harmonics(model: GearPairModel, t_s, derivative_order):
    """The mesh-periodic harmonics of e(t) (p = 0) or their second time derivative (p = 2), in m or m/s^2:
    sum_j s_p (j w)^p (c_j cos(j w t) + d_j sin(j w t)), s_0 = 1, s_2 = -1."""
    w = mesh_angular_frequency_rad_s(model)
    t = np.asarray(t_s, dtype=float)
    out = np.zeros_like(t)
    sign = 1.0 if derivative_order == 0 else -1.0
    for j, (cj, dj) in enumerate(zip(model.ste_harmonics_cos_m, model.ste_harmonics_sin_m), start=1):
        scale = sign * (j * w) ** derivative_order
        out = out + scale * (cj * np.cos(j * w * t) + dj * np.sin(j * w * t))
    return out


def model_ste_m(model: GearPairModel, t_s):
    """e(t) of a model (m): manufacturing sinusoid plus the mesh-periodic harmonics."""
    e = transmission_error_m(t_s, model.ste_amplitude_m, ste_angular_frequency_rad_s(model), model.ste_phase_rad)
    if model.ste_harmonics_cos_m:
        e = e + _ste_harmonics(model, t_s, 0)
    return e if np.ndim(e) else float(e)


def model_ste_acceleration_m_s2(model: GearPairModel, t_s):
    """e''(t) of a model (m/s^2)."""
    acc = transmission_error_acceleration_m_s2(t_s, model.ste_amplitude_m, ste_angular_frequency_rad_s(model),
                                               model.ste_phase_rad)
    if model.ste_harmonics_cos_m:
        acc = acc + _ste_harmonics(model, t_s, 2)
    return acc if np.ndim(acc) else float(acc)


def acceleration_m_s2(t_s, x_m, v_m_s, model: GearPairModel):
    """x'' from the equation of motion (m/s^2) -- a slow reference for tests and solve_ivp."""
    me = equivalent_mass_kg(model)
    k = model_stiffness(model, t_s)
    return (mean_load_N(model) / me - model_ste_acceleration_m_s2(model, t_s)
            - (damping_N_s_per_m(model) * v_m_s + k * dead_zone(x_m, model.half_backlash_m)) / me)


# ----------------------------------------------------------------------------------------------
# parameter variations (sensitivity studies)
def with_fixed_damping_coefficient(model: GearPairModel) -> GearPairModel:
    """The same model with the damping stated as c (N s/m), so that scaling k keeps c unchanged."""
    return replace(model, damping_N_s_per_m=damping_N_s_per_m(model), damping_ratio=None)


def scaled_model(model: GearPairModel, stiffness=1.0, ste=1.0, backlash=1.0) -> GearPairModel:
    """Scale every Fourier coefficient of k(t), the whole e(t) (amplitude and harmonics) and b by the
    given factors (-).

    The damping is kept as given: a damping ratio stays a ratio (c then follows sqrt(k)); call
    :func:`with_fixed_damping_coefficient` first to keep c in N s/m fixed.
    """
    for name, f in (("stiffness", stiffness), ("ste", ste), ("backlash", backlash)):
        if not (math.isfinite(f) and f > 0):
            raise ValueError(f"{name} scale factor must be positive, got {f!r}")
    return replace(model,
                   stiffness_cos_N_per_m=tuple(stiffness * a for a in model.stiffness_cos_N_per_m),
                   stiffness_sin_N_per_m=tuple(stiffness * b for b in model.stiffness_sin_N_per_m),
                   ste_amplitude_m=ste * model.ste_amplitude_m,
                   ste_harmonics_cos_m=tuple(ste * v for v in model.ste_harmonics_cos_m),
                   ste_harmonics_sin_m=tuple(ste * v for v in model.ste_harmonics_sin_m),
                   half_backlash_m=backlash * model.half_backlash_m)
