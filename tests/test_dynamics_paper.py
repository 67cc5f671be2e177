"""Readings against the paper's published numbers and against exact balances."""
import math
from dataclasses import replace

import pytest

from dynamics import model as mdl
from dynamics import paper_values as P
from dynamics import readings as R
from dynamics import sensitivity as S
from dynamics.response import run_case


def test_paper_reporting_reproduces_headline_numbers():
    out = run_case(R.paper_reporting())
    assert out.rms_window_t_start_s == 0.0 and out.rms_window_t_end_s == pytest.approx(0.0275)
    assert out.x_rms_m == pytest.approx(P.HEADLINE["x_rms_m"], rel=5e-3)
    assert out.F_rms_N == pytest.approx(P.HEADLINE["F_rms_N"], rel=5e-3)
    assert out.damping_ratio == pytest.approx(R.PAPER_REPORTING_DAMPING_RATIO)


def test_paper_reporting_reproduces_sensitivity_tables():
    tables = S.sensitivity_tables(R.paper_reporting())
    cmp = S.compare_with_paper(tables)
    for p in S.PARAMETERS:
        assert len(cmp[p]["rows"]) == 5
        assert cmp[p]["max_abs_deviation"] < 0.01, (p, S.format_table(p, cmp[p]["rows"]))
    # trends the paper describes: x falls and F rises with k; both rise with b
    k_rows = tables["stiffness"]
    assert k_rows[0]["x_rms_m"] > k_rows[-1]["x_rms_m"] and k_rows[0]["F_rms_N"] < k_rows[-1]["F_rms_N"]
    b_rows = tables["backlash"]
    assert b_rows[0]["x_rms_m"] < b_rows[-1]["x_rms_m"]


def test_physical_reading_steady_state_balances():
    """In periodic steady state, mean(F) = F0 exactly (mean x'' and mean e'' vanish over whole
    mesh periods), and with no contact loss x oscillates about b + F0/k."""
    r = R.physical(duration_s=0.05)
    T_mesh = 1 / mdl.mesh_frequency_Hz(r.model)
    n = 6
    t1 = 0.05 - (0.05 % T_mesh)
    settings = replace(r.settings, rms_window_s=(t1 - n * T_mesh, t1))
    out = run_case(r, settings)
    assert out.F_mean_N == pytest.approx(mdl.mean_load_N(r.model), rel=2e-4)
    assert out.contact_loss_fraction == 0.0 and out.impacts_per_mesh_period == 0.0
    assert out.x_mean_m == pytest.approx(r.model.half_backlash_m + out.static_deflection_m, rel=2e-3)
    assert out.damping_ratio == pytest.approx(0.05)
    assert out.damping_N_s_per_m == pytest.approx(0.05 * 2 * math.sqrt(1.09e9 * out.equivalent_mass_kg))


def test_as_printed_rattles():
    """NOTES.md: the printed model loses contact most of the time (81 % over 1 s); short check."""
    out = run_case(R.as_printed(duration_s=0.1))
    assert out.contact_loss_fraction > 0.5
    assert out.impacts_per_mesh_period > 1.0
    # momentum balance: mean(F) = F0 - m_e (mean e'' + (v_end - v_0) / duration), ~F0 over 30 mesh periods
    assert out.F_mean_N == pytest.approx(mdl.mean_load_N(R.as_printed().model), rel=0.05)
