"""RK4 kernel against independent references: closed-form oscillator, scipy DOP853 with events."""
import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from dynamics import model as mdl
from dynamics import readings as R
from dynamics import rk4

K = 1.0e9          # N/m
F0 = 6414.0        # N (T1/R1 with the paper's balance)


def linear_model(zeta, b=0.0):
    """Constant stiffness K, no transmission error, load F0 (T2 chosen for a clean F0)."""
    return R.paper_model(stiffness_cos_N_per_m=(K,), stiffness_sin_N_per_m=(), ste_amplitude_m=0.0,
                         half_backlash_m=b, damping_ratio=zeta)


def closed_form(t, m, x0=0.0):
    """Step response of m x'' + c x' + K x = F0 from x(0) = x0, x'(0) = 0 (underdamped)."""
    me = mdl.equivalent_mass_kg(m)
    wn = math.sqrt(K / me)
    z = mdl.damping_ratio(m)
    wd = wn * math.sqrt(1 - z ** 2)
    xs = mdl.mean_load_N(m) / K
    u0 = x0 - xs
    e = np.exp(-z * wn * t)
    x = xs + u0 * e * (np.cos(wd * t) + z * wn / wd * np.sin(wd * t))
    v = -u0 * e * (wn ** 2 / wd) * np.sin(wd * t)
    return x, v


def test_rk4_fourth_order_on_linear_oscillator():
    m = linear_model(zeta=0.02)
    T = 2e-3
    errors = []
    steps = [8e-6, 4e-6, 2e-6]
    for h in steps:
        s = mdl.SimulationSettings(step_s=h, duration_s=T, history_interval_s=h)
        out = rk4.simulate(m, s, windows=[(0.0, None)], poincare=False)
        t = out["history"]["t_s"]
        x_ref, _ = closed_form(t, m)
        errors.append(np.max(np.abs(out["history"]["x_m"] - x_ref)))
    orders = [math.log2(errors[i] / errors[i + 1]) for i in range(len(errors) - 1)]
    assert all(3.8 < p < 4.2 for p in orders), (errors, orders)
    # x_rms from the running sums against the closed form sampled on the same grid
    x_ref, _ = closed_form(np.arange(int(round(T / steps[-1])) + 1) * steps[-1], m)
    assert out["windows"][0]["x_rms_m"] == pytest.approx(np.sqrt(np.mean(x_ref ** 2)), rel=1e-9)


def test_poincare_points_on_closed_form():
    m = linear_model(zeta=0.02)
    s = mdl.SimulationSettings(step_s=1e-6, duration_s=0.011)
    out = rk4.simulate(m, s, windows=[(0.0, None)], poincare=True)
    p = out["poincare"]
    T_mesh = 1 / mdl.mesh_frequency_Hz(m)
    np.testing.assert_allclose(p["t_s"], np.arange(p["t_s"].size) * T_mesh, rtol=0, atol=1e-15)
    assert p["t_s"].size == 4          # t = 0, T, 2T, 3T inside 0.011 s
    x_ref, v_ref = closed_form(p["t_s"], m)
    np.testing.assert_allclose(p["x_m"], x_ref, rtol=0, atol=1e-7 * np.max(np.abs(x_ref)))  # RK4 global error
    np.testing.assert_allclose(p["v_m_per_s"], v_ref, rtol=0, atol=1e-6 * np.max(np.abs(v_ref)))


def test_static_equilibrium_with_backlash():
    b = 0.12e-3
    m = linear_model(zeta=0.9, b=b)
    s = mdl.SimulationSettings(step_s=2e-6, duration_s=0.01)
    out = rk4.simulate(m, s, windows=[(0.008, None)], poincare=False)
    x_final, v_final = out["final_state"]
    assert x_final == pytest.approx(b + mdl.mean_load_N(m) / K, rel=1e-10)
    assert abs(v_final) < 1e-12
    w = out["windows"][0]
    assert w["contact_loss_fraction"] == 0.0
    assert w["F_mean_N"] == pytest.approx(mdl.mean_load_N(m), rel=1e-9)
    # starting at the static equilibrium, nothing moves
    out2 = rk4.simulate(m, replace(s, start=mdl.START_STATIC_EQUILIBRIUM), windows=[(0.0, None)])
    assert out2["windows"][0]["x_max_m"] - out2["windows"][0]["x_min_m"] < 1e-18


def _solve_ivp_reference(model, x0, v0, t_grid, rtol=1e-13):
    """DOP853 with terminal events at x = +-b, restarted after each crossing."""
    b = model.half_backlash_m
    t_end = t_grid[-1]

    def rhs(t, y):
        return [y[1], mdl.acceleration_m_s2(t, y[0], y[1], model)]

    def hit_plus(t, y):
        return y[0] - b

    def hit_minus(t, y):
        return y[0] + b

    hit_plus.terminal = hit_minus.terminal = True
    x = np.full(t_grid.size, np.nan)
    t, y = 0.0, np.array([x0, v0])
    crossings = 0
    while t < t_end:
        sol = solve_ivp(rhs, (t, t_end), y, method="DOP853", rtol=rtol, atol=1e-16,
                        events=[hit_plus, hit_minus], dense_output=True)
        sel = (t_grid >= t) & (t_grid <= sol.t[-1]) & np.isnan(x)
        x[sel] = sol.sol(t_grid[sel])[0]
        if sol.status != 1:
            break
        crossings += 1
        # step a hair past the event so that it does not trigger again
        nudge = solve_ivp(rhs, (sol.t[-1], sol.t[-1] + 1e-12), sol.y[:, -1], method="DOP853", rtol=rtol, atol=1e-18)
        t, y = nudge.t[-1], nudge.y[:, -1]
    return x, crossings


def test_nonlinear_model_against_solve_ivp_with_events():
    """As-printed reading (rattling through the backlash) over 10 ms from rest."""
    r = R.as_printed(duration_s=0.01)
    h = 1e-6
    s = replace(r.settings, step_s=h, split_at_backlash=True, history_interval_s=h)
    out = rk4.simulate(r.model, s, windows=[(0.0, None)], poincare=False)
    t_grid = out["history"]["t_s"]
    x_ref, crossings = _solve_ivp_reference(r.model, 0.0, 0.0, t_grid)
    assert crossings >= 10                      # the window really crosses the kink many times
    x_rms_ref = np.sqrt(np.mean(x_ref ** 2))
    assert out["windows"][0]["x_rms_m"] == pytest.approx(x_rms_ref, rel=1e-6)
    assert np.max(np.abs(out["history"]["x_m"] - x_ref)) < 1e-8 * np.max(np.abs(x_ref))
    assert out["backlash_crossings_located"] == crossings
    # contact loss and impacts from the reference samples
    b = r.model.half_backlash_m
    free = np.abs(x_ref) <= b
    assert out["windows"][0]["contact_loss_fraction"] == pytest.approx(np.mean(free), abs=2.0 / free.size)
    impacts_ref = int(np.sum(free[:-1] & ~free[1:]))
    assert out["windows"][0]["impacts"] == impacts_ref


def test_event_splitting_restores_fourth_order_through_the_kink():
    r = R.as_printed(duration_s=0.005)
    h_ref = 0.25e-6
    ref = rk4.simulate(r.model, replace(r.settings, step_s=h_ref, split_at_backlash=True), poincare=False)
    errs = {}
    for split in (False, True):
        e = []
        for h in (4e-6, 2e-6):
            o = rk4.simulate(r.model, replace(r.settings, step_s=h, split_at_backlash=split), poincare=False)
            e.append(abs(o["final_state"][0] - ref["final_state"][0]))
        errs[split] = e
    order_split = math.log2(errs[True][0] / errs[True][1])
    assert order_split > 3.5, errs
    assert errs[True][1] < 0.1 * errs[False][1], errs


def test_ste_harmonics_and_pinion_revolution_error_against_solve_ivp():
    """Mesh-periodic e(t) harmonics (loaded deformation) and a once-per-revolution error with phase,
    in contact and rattling (from rest): numba recurrence against numpy cos/sin in DOP853."""
    r = R.as_printed(duration_s=0.006)
    model = replace(r.model, damping_N_s_per_m=None, damping_ratio=0.03, ste_frequency=mdl.STE_PINION_REVOLUTION,
                    ste_phase_rad=0.7, ste_harmonics_cos_m=(0.4e-6, -0.2e-6, 0.1e-6, 0.05e-6),
                    ste_harmonics_sin_m=(0.3e-6, 0.1e-6, -0.05e-6, 0.02e-6))   # order 4 > stiffness order 3
    h = 1e-6
    s = replace(r.settings, step_s=h, split_at_backlash=True, history_interval_s=h)
    out = rk4.simulate(model, s, windows=[(0.0, None)], poincare=False)
    t_grid = out["history"]["t_s"]
    x_ref, crossings = _solve_ivp_reference(model, 0.0, 0.0, t_grid)
    assert crossings >= 2
    assert out["windows"][0]["x_rms_m"] == pytest.approx(np.sqrt(np.mean(x_ref ** 2)), rel=1e-6)
    assert np.max(np.abs(out["history"]["x_m"] - x_ref)) < 1e-8 * np.max(np.abs(x_ref))


def test_high_order_stiffness_against_solve_ivp():
    """k(t) of order 7 (as an FE fit may give), in contact from static equilibrium, heavy ripple."""
    r = R.physical(duration_s=0.004)
    a = (1.09e9, -9.36e7, -5.23e7, -3.92e7, 2.0e7, -1.5e7, 1.0e7, 0.8e7)
    bs = (-1.79e7, -1.77e6, -8.73e6, 1.2e7, 0.9e7, -0.6e7, 0.4e7)
    model = replace(r.model, stiffness_cos_N_per_m=a, stiffness_sin_N_per_m=bs)
    h = 1e-6
    out = rk4.simulate(model, replace(r.settings, step_s=h, history_interval_s=h), windows=[(0.0, None)],
                       poincare=False)
    t_grid = out["history"]["t_s"]
    x0 = mdl.static_equilibrium_m(model)
    x_ref, crossings = _solve_ivp_reference(model, x0, 0.0, t_grid)
    assert crossings == 0
    # k(t) seen by the kernel: F - c x' = k f(x) against the closed-form series
    k_kernel = out["history"]["elastic_force_N"] / mdl.dead_zone(out["history"]["x_m"], model.half_backlash_m)
    np.testing.assert_allclose(k_kernel, mdl.model_stiffness(model, t_grid), rtol=1e-12)
    assert out["windows"][0]["x_rms_m"] == pytest.approx(np.sqrt(np.mean(x_ref ** 2)), rel=1e-9)
    assert np.max(np.abs(out["history"]["x_m"] - x_ref)) < 1e-9 * np.max(np.abs(x_ref))
