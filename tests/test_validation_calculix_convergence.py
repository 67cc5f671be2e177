"""The convergence report of CalculiX's whole-mesh runs (validation.calculix_ltca_convergence) from
records: the extrapolated rotation of a sequence with a known limit, the verdict against ours,
an angle out of the asymptotic range said to be so, and runs of different CalculiX models refused."""
import json
import math
import re

import pytest

from validation.calculix_ltca_convergence import check_same_model, load_runs, report

DESIGN = "designs/spur-iso.toml"
B_M = 0.1273528e-3  # spur-iso's smallest Hertz half-width [m] (h = 9 b = 1.146 mm is its default size)


def _angle(index, factor, rotation, ours=272.5e-6, band=1e-3):
    return dict(design="spur-iso", index=index, phi_deg=-1.5587504416681697 - index, torque_N_m=200.0, labels=[0],
                force_ours_N=[3800.0],
                rotation_ours_rad=ours, rotation_ours_independent_rad=270.7e-6, rotation_ccx_rad=rotation,
                rotation_unloaded_rad=0.0, gear_teeth_independent=False,
                ccx=dict(dofs=int(1e5 / factor), ccx_s=100.0, ccx_cpu_s=90.0),
                sizes=dict(h_contact_m=factor * B_M, band_m=band, h_max_m=0.012, growth=0.15))


def _write(tmp_path, name, *angles):
    path = tmp_path / f"{name}.json"
    path.write_text(json.dumps(dict(design="spur-iso", design_hash="x", overrides=[], angles=list(angles))))
    return path


def _power_law(factor, f0=275e-6, c=-0.5e-6, p=1.5):
    return f0 + c * factor ** p


def test_a_known_limit_is_extrapolated_and_scored(tmp_path):
    files = [_write(tmp_path, f"run{k}", _angle(24, f, _power_law(f)), _angle(8, f, _power_law(f, f0=550e-6)))
             for k, f in enumerate((9.0, 5.0, 3.5))]
    md = report(DESIGN, files)
    rows = re.findall(r"^\| (\d+) \| [-\d.]+ \| 3 \| ([\d.]+) \| ([\d.]+) \| .*\| ([\d.]+) \| [\d.]+ \| (\w+) \|$", md,
                      re.M)
    assert [r[0] for r in rows] == ["8", "24"]
    by_index = {r[0]: r for r in rows}
    assert float(by_index["24"][1]) == pytest.approx(1.5, abs=2e-3)
    assert float(by_index["24"][2]) == pytest.approx(275.0, abs=0.02)       # urad
    assert float(by_index["24"][3]) == pytest.approx(272.5 / 275.0, abs=2e-4)
    assert by_index["24"][4] == "yes"                                       # 0.991: within 2 %
    assert float(by_index["8"][2]) == pytest.approx(550.0, abs=0.04)
    assert by_index["8"][4] == "no"                                         # 272.5 / 550


def test_two_sizes_take_the_order_observed_at_the_other_angle(tmp_path):
    files = [_write(tmp_path, "a", _angle(24, 9.0, _power_law(9.0)), _angle(8, 9.0, _power_law(9.0, p=1.5))),
             _write(tmp_path, "b", _angle(24, 5.0, _power_law(5.0)), _angle(8, 5.0, _power_law(5.0, p=1.5))),
             _write(tmp_path, "c", _angle(24, 3.5, _power_law(3.5)))]
    md = report(DESIGN, files)
    row = re.search(r"^\| 8 \| [-\d.]+ \| 2 \| ([\d.]+) \(assumed\) \| ([\d.]+) \|", md, re.M)
    assert float(row.group(1)) == pytest.approx(1.5, abs=2e-3)
    assert float(row.group(2)) == pytest.approx(275.0, abs=0.02)


def test_a_rise_at_the_unresolved_contact_rate_gets_no_verdict(tmp_path):
    # 4 urad h^1.5 (h in b): the finest step rises at 2.5 times a one-pair contact's 20.3 urad per ln(1/h)
    files = [_write(tmp_path, f"run{k}", _angle(24, f, _power_law(f, c=-4.0e-6))) for k, f in enumerate((9.0, 5.0, 3.5))]
    md = report(DESIGN, files)
    assert re.search(r"^\| 24 \| .*\| no verdict: the finest step rises at 2\.5\d of the unresolved-contact rate \|$",
                     md, re.M)
    assert "- no verdict, the contact not resolved (above); as a fit: ours coupled is within 2 %" in md


def test_a_non_monotone_sequence_gets_no_verdict(tmp_path):
    files = [_write(tmp_path, f"run{k}", _angle(24, f, r)) for k, (f, r) in
             enumerate(((9.0, 248e-6), (5.0, 262e-6), (3.5, 258e-6)))]
    md = report(DESIGN, files)
    assert "not in the asymptotic range: the differences change sign" in md
    assert re.search(r"^\| 24 \| .*\| no verdict \|$", md, re.M)


def test_runs_of_different_calculix_models_are_not_mixed(tmp_path):
    files = [_write(tmp_path, "a", _angle(24, 9.0, 248e-6)), _write(tmp_path, "b", _angle(24, 5.0, 262e-6, band=2e-3))]
    with pytest.raises(ValueError, match="band_m"):
        check_same_model(load_runs(files, "spur-iso")[24])


def test_the_unresolved_contact_slope_is_the_half_planes_logarithm():
    from design.loader import load_design
    from validation.calculix_ltca_convergence import unresolved_contact_slope
    design = load_design(DESIGN)  # E 206 GPa, nu 0.3, faces 20 mm
    one = dict(torque_N_m=200.0, force_ours_N=[3800.0])
    r = 200.0 / 3800.0
    # two half-planes, each 2 (1 - nu^2) F / (pi E L) per unit ln(1/w), over the lever arm
    assert unresolved_contact_slope(design, one) == pytest.approx(
        2 * 2 * 0.91 * 3800.0 / (math.pi * 206e9 * 0.020) / r, rel=1e-12)
    # two equal pairs in parallel: each sees half the load, the rotation half the rise
    two = dict(torque_N_m=200.0, force_ours_N=[1900.0, 1900.0])
    assert unresolved_contact_slope(design, two) == pytest.approx(0.5 * unresolved_contact_slope(design, one))


def test_four_sizes_extrapolate_from_the_finest_three_and_give_every_triples_order(tmp_path):
    factors = (9.0, 5.0, 3.5, 2.5)
    files = [_write(tmp_path, f"run{k}", _angle(24, f, _power_law(f))) for k, f in enumerate(factors)]
    md = report(DESIGN, files)
    assert md.count("| no | ") == 1 and re.search(r"^\| 1\.146 \|.*\| no \|", md, re.M)
    triples = re.search(r"each three consecutive sizes, finest first: (.*) \(nan", md).group(1)
    assert [float(x) for x in re.findall(r"mm: ([\d.]+)", triples)] == pytest.approx([1.5, 1.5], abs=1e-3)


def test_the_commands_give_a_band_far_field_or_growth_that_is_not_the_default(tmp_path):
    files = [_write(tmp_path, f"run{k}", _angle(24, f, _power_law(f), band=0.8e-3)) for k, f in enumerate((4.0, 2.8))]
    md = report(DESIGN, files)
    commands = re.findall(r"^    (python -m validation\.calculix_ltca .*)$", md, re.M)
    assert len(commands) == 2 and all("--band-mm 0.8 --no-single" in c for c in commands)
    assert not any("--size-max-mm" in c or "--growth" in c for c in commands)   # 12 mm and 0.15: the design's
    assert "band half-width 0.8 mm, far field 12 mm, growth 0.15 (the design's: 1 mm, 12 mm, 0.15)" in md
    default = report(DESIGN, [_write(tmp_path, "wide", _angle(24, 9.0, _power_law(9.0)))])
    assert "--factor 9 --no-single" in default
