"""Closed-form pieces of the gear-pair model against hand values; bad inputs raise clear errors."""
import math

import numpy as np
import pytest

from dynamics import model as mdl
from dynamics import readings as R


def test_dead_zone_hand_values():
    b = 0.12e-3
    x = np.array([-0.5e-3, -0.12e-3, -0.05e-3, 0.0, 0.12e-3, 0.2e-3])
    expected = np.array([-0.38e-3, 0.0, 0.0, 0.0, 0.0, 0.08e-3])
    np.testing.assert_allclose(mdl.dead_zone(x, b), expected, rtol=0, atol=1e-18)
    assert mdl.dead_zone(1.0, 0.0) == 1.0
    assert isinstance(mdl.dead_zone(0.3, 0.1), float)


def test_fourier_stiffness_hand_values():
    a = (1.0e9, 2.0e7, 3.0e6)
    bs = (5.0e6, 7.0e5)
    w = 100.0
    # w t = pi/2: cos = 0, sin = 1; cos 2 = -1, sin 2 = 0
    t = (math.pi / 2) / w
    assert mdl.mesh_stiffness_N_per_m(t, a, bs, w) == pytest.approx(1.0e9 + 5.0e6 - 3.0e6, rel=1e-14)
    assert mdl.mesh_stiffness_N_per_m(0.0, a, bs, w) == pytest.approx(1.0e9 + 2.0e7 + 3.0e6, rel=1e-15)
    # paper coefficients at t = 0: a0 + a1 + a2 + a3
    m = R.paper_model()
    assert mdl.model_stiffness(m, 0.0) == pytest.approx(1.09e9 - 9.36e7 - 5.23e7 - 3.92e7, rel=1e-14)
    # mean over one mesh period is a0
    T = 1 / mdl.mesh_frequency_Hz(m)
    tt = np.arange(1000) * T / 1000
    assert np.mean(mdl.model_stiffness(m, tt)) == pytest.approx(1.09e9, rel=1e-12)
    with pytest.raises(ValueError, match="one fewer"):
        mdl.mesh_stiffness_N_per_m(0.0, a, (1.0,), w)


def test_ste_hand_values():
    m = R.paper_model()
    w = mdl.mesh_angular_frequency_rad_s(m)
    assert w == pytest.approx(0.3 * math.pi * 2000, rel=1e-15)       # paper: 0.3 pi n1
    assert mdl.mesh_frequency_Hz(m) == pytest.approx(300.0)
    t = (math.pi / 2) / w
    assert mdl.model_ste_m(m, t) == pytest.approx(99e-6, rel=1e-14)
    assert mdl.model_ste_acceleration_m_s2(m, t) == pytest.approx(-99e-6 * w ** 2, rel=1e-14)
    # once per pinion revolution: w_e = w / z1
    m2 = R.paper_model(ste_frequency=mdl.STE_PINION_REVOLUTION, ste_phase_rad=0.3)
    we = w / 9
    assert mdl.ste_angular_frequency_rad_s(m2) == pytest.approx(we)
    assert mdl.model_ste_m(m2, 1e-3) == pytest.approx(99e-6 * math.sin(we * 1e-3 + 0.3), rel=1e-14)
    # second derivative against a finite difference of e(t)
    h = 1e-6
    t0 = 2.3e-3
    fd = (mdl.model_ste_m(m2, t0 + h) - 2 * mdl.model_ste_m(m2, t0) + mdl.model_ste_m(m2, t0 - h)) / h ** 2
    assert mdl.model_ste_acceleration_m_s2(m2, t0) == pytest.approx(fd, rel=1e-5)


def test_derived_values_match_notes():
    m = R.paper_model()
    assert mdl.equivalent_mass_kg(m) == pytest.approx(4.2179, rel=1e-4)
    assert mdl.natural_angular_frequency_rad_s(m) == pytest.approx(16075, rel=1e-4)
    assert mdl.mean_load_N(m) == pytest.approx(100 / 1.559e-2, rel=1e-12)       # T1 / R1
    assert mdl.static_deflection_m(m) == pytest.approx(5.885e-6, rel=1e-3)
    assert mdl.static_equilibrium_m(m) == pytest.approx(0.12e-3 + (100 / 1.559e-2) / mdl.model_stiffness(m, 0.0))
    # paper-reporting mean load m_e (R1 T1/I1 - R2 T1/I2)
    mc = R.paper_reporting().model
    me = mdl.equivalent_mass_kg(mc)
    assert mdl.mean_load_N(mc) == pytest.approx(me * (1.559e-2 * 100 / 2.42e-3 - 7.101e-2 * 100 / 3.69e-2), rel=1e-12)


def test_damping_both_ways():
    m = R.paper_model(damping_ratio=0.05)
    c = mdl.damping_N_s_per_m(m)
    assert c == pytest.approx(2 * 0.05 * math.sqrt(1.09e9 * mdl.equivalent_mass_kg(m)), rel=1e-14)
    m2 = R.paper_model(damping_N_s_per_m=c)
    assert mdl.damping_ratio(m2) == pytest.approx(0.05, rel=1e-14)
    assert mdl.damping_ratio(R.paper_model()) == pytest.approx(0.79 / (2 * math.sqrt(1.09e9 * 4.2179)), rel=1e-4)
    # mesh force
    assert mdl.mesh_force_N(0.2e-3, 0.01, 1e9, 0.12e-3, 100.0) == pytest.approx(1e9 * 0.08e-3 + 1.0)


def test_scaling():
    m = R.paper_model(damping_ratio=0.06)
    s = mdl.scaled_model(m, stiffness=1.1, ste=0.9, backlash=1.2)
    assert s.stiffness_cos_N_per_m[2] == pytest.approx(1.1 * -5.23e7)
    assert s.stiffness_sin_N_per_m[2] == pytest.approx(1.1 * -8.73e6)
    assert s.ste_amplitude_m == pytest.approx(0.9 * 99e-6)
    assert s.half_backlash_m == pytest.approx(1.2 * 0.12e-3)
    assert mdl.damping_N_s_per_m(s) == pytest.approx(math.sqrt(1.1) * mdl.damping_N_s_per_m(m))
    fixed = mdl.scaled_model(mdl.with_fixed_damping_coefficient(m), stiffness=1.1)
    assert mdl.damping_N_s_per_m(fixed) == pytest.approx(mdl.damping_N_s_per_m(m))


@pytest.mark.parametrize("override, message", [
    ({"inertia_pinion_kg_m2": -1.0}, "inertia_pinion"),
    ({"inertia_gear_kg_m2": 0.0}, "inertia_gear"),
    ({"radius_gear_m": -0.07}, "radius_gear"),
    ({"stiffness_cos_N_per_m": (-1.09e9, -9.36e7, -5.23e7, -3.92e7)}, "mean mesh stiffness"),
    ({"stiffness_cos_N_per_m": (1e8, -9.36e7, -5.23e7, -3.92e7)}, "negative"),
    ({"stiffness_sin_N_per_m": (1.0,)}, "b_1..b_N"),
    ({"half_backlash_m": -1e-4}, "half_backlash"),
    ({"ste_amplitude_m": -1e-6}, "ste_amplitude"),
    ({"ste_frequency": "weekly"}, "ste_frequency"),
    ({"pinion_teeth": 0}, "pinion_teeth"),
    ({"damping_N_s_per_m": -0.1}, "damping_N_s_per_m"),
    ({"pinion_speed_rpm": float("nan")}, "pinion_speed"),
])
def test_bad_model_inputs(override, message):
    with pytest.raises(ValueError, match=message):
        R.paper_model(**override)


def test_both_dampings_rejected():
    m = R.paper_model()
    with pytest.raises(ValueError, match="exactly one"):
        mdl.GearPairModel(**{**m.__dict__, "damping_ratio": 0.05})


def test_bad_settings():
    m = R.paper_model()
    T = mdl.natural_period_s(m)
    with pytest.raises(ValueError, match="tenth of the natural period"):
        mdl.validate_settings(mdl.SimulationSettings(step_s=0.2 * T, duration_s=1.0), m)
    with pytest.raises(ValueError, match="step_s"):
        mdl.SimulationSettings(step_s=-1e-6)
    with pytest.raises(ValueError, match="RMS window"):
        mdl.SimulationSettings(duration_s=0.01, rms_window_s=(0.0, 0.02))
    with pytest.raises(ValueError, match="force_definition"):
        mdl.SimulationSettings(force_definition="kx")
    with pytest.raises(ValueError, match="start"):
        mdl.SimulationSettings(start="running")
    with pytest.raises(ValueError, match="unknown reading"):
        R.reading("as-remembered")


def test_ste_harmonics_hand_values():
    m = R.paper_model(ste_amplitude_m=0.0, ste_harmonics_cos_m=(1e-6, 0.0), ste_harmonics_sin_m=(0.0, 2e-6))
    w = mdl.mesh_angular_frequency_rad_s(m)
    # w t = pi/4: cos(wt) = sqrt(2)/2, sin(2 w t) = 1
    t = (math.pi / 4) / w
    assert mdl.model_ste_m(m, t) == pytest.approx(1e-6 * math.sqrt(0.5) + 2e-6, rel=1e-13)
    assert mdl.model_ste_acceleration_m_s2(m, t) == pytest.approx(
        -(w ** 2) * 1e-6 * math.sqrt(0.5) - (2 * w) ** 2 * 2e-6, rel=1e-13)
    s = mdl.scaled_model(m, ste=0.5)
    assert s.ste_harmonics_sin_m == pytest.approx((0.0, 1e-6))
    with pytest.raises(ValueError, match="ste_harmonics"):
        R.paper_model(ste_harmonics_cos_m=(1e-6,), ste_harmonics_sin_m=())
