"""The B-rep arbiter (validation.cad_interference) against the full-pair sampling check on a
coarse case: the default pair at 2 of the 40 angles the check takes over a mesh period."""
from pathlib import Path

import pytest

pytest.importorskip("gmsh")

from validation import cad_interference  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.slow
def test_default_pair_arbiter_agrees_with_the_sampling_check():
    """Two independent measures of the smallest clearance between surfaces that should not touch
    (the check's interpolated sections; OCC's exact face-to-face distance on the lofts) agree
    within 5 um (measured: 1.48 um at these angles); the drive flanks only touch (turned back by
    2 um of arc they come apart), so no pair of teeth shares a volume; the lofts follow the exact
    flanks within 5 um. The nearest surfaces that should not touch are the gear's tip chamfer and
    the pinion's drive flank: the working contact running onto the gear's tip edge, 0.29 um apart
    before the gear was lofted in runs (geometry.occ.loft), since touching (0) and coming apart
    when turned back, the arbiter's edge touch."""
    out = cad_interference.arbiter(ROOT / "designs/paper.toml", angles=2)
    assert 0.0 <= out["min_distance_mm"] < 0.01
    if out["min_distance_mm"] < cad_interference.TOUCH_M * 1e3:
        assert out["edge_touches"] >= 1 and {out["where"]["pinion_region"], out["where"]["gear_region"]} == {
            "drive flank", "tip chamfer"}
    assert abs(out["difference_um"]) < 5.0
    assert out["working_flanks_separated"] and 0.0 < out["working_separation_min_um"] <= 2.0
    assert out["common_volume_mm3_max"] == 0.0
    assert out["face_pairs_measured"] > 10 and out["tooth_pairs"] >= 8
    assert max(v for m in out["loft_deviation_um"].values() for v in m.values()) < 5.0


def test_an_involute_design_exits_2_naming_the_field(capsys):
    assert cad_interference.main([str(ROOT / "designs/spur-iso.toml"), "--angles", "1"]) == 2
    err = capsys.readouterr().err
    assert "spur-iso.toml" in err and "[gear] type" in err and "allowed: 'circular-arc'" in err


def test_table_shows_each_run_in_micrometres(tmp_path, capsys):
    run = dict(design="designs/paper.toml", angles=40, min_distance_mm=0.000115, angle_deg=-14.84,
               where=dict(pinion_region="drive flank", gear_region="tip chamfer", pinion_tooth=2, gear_tooth=-2),
               sampling_check_min_clearance_mm=0.00148, difference_um=1.365, common_volume_mm3_max=0.0,
               working_separation_min_um=1.027, loft_deviation_um=dict(gear=dict(drive_flank=0.73, coast_flank=2.88)),
               face_pairs_measured=560, seconds=905.0)
    f = tmp_path / "paper.json"
    f.write_text(__import__("json").dumps(run))
    assert cad_interference.main(["--table", str(f)]) == 0
    row = capsys.readouterr().out.splitlines()[-1]
    assert row.startswith("| paper | 40 | 0.115 | drive flank / tip chamfer, 2 / -2, -14.84 deg | +1.480 | +1.365 |")
    assert cad_interference.main(["--table", str(tmp_path / "missing.json")]) == 2
