"""Figure helpers: the spectrum against a known sinusoid, and every figure writes a PNG."""
import numpy as np
import pytest

from dynamics import plots
from dynamics import readings as R
from dynamics import sensitivity as S
from dynamics import paper_values as P
from dynamics.response import run_case


def test_amplitude_spectrum_of_known_sine():
    t = np.arange(20000) * 1e-5            # 0.2 s at 10 us
    y = 3e-6 + 2e-6 * np.sin(2 * np.pi * 300 * t) + 0.5e-6 * np.cos(2 * np.pi * 900 * t)
    f, A = plots.amplitude_spectrum(t, y)
    i300 = np.argmin(abs(f - 300))
    i900 = np.argmin(abs(f - 900))
    assert A[i300] == pytest.approx(2e-6, rel=1e-2)
    assert A[i900] == pytest.approx(0.5e-6, rel=1e-2)


def test_figures_are_written(tmp_path):
    out = run_case(R.physical(duration_s=0.02), history=True, poincare=True)
    h, p = out.history, out.poincare
    paths = [
        plots.plot_time_history(h["t_s"], h["x_m"], h["F_N"], tmp_path / "time.png", startup_end_s=0.005),
        plots.plot_phase_portrait(h["x_m"], h["v_m_per_s"], tmp_path / "phase.png", p["x_m"], p["v_m_per_s"], 0.12e-3),
        plots.plot_spectrum(h["t_s"], h["x_m"], tmp_path / "spec.png", out.mesh_frequency_Hz, window_s=(0.01, 0.02)),
        plots.plot_poincare(p["x_m"], p["v_m_per_s"], tmp_path / "poinc.png", skip=1),
    ]
    tables = S.sensitivity_tables(R.paper_reporting(duration_s=0.005, rms_window_s=(0.0, 0.005)),
                                  factors=(0.9, 1.0, 1.1))
    paths.append(plots.plot_sensitivity(tables, tmp_path / "sens.png", paper=P.SENSITIVITY))
    for path in paths:
        assert path.stat().st_size > 1000
