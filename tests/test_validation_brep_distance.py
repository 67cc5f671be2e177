"""The full-pair check's closest place measured again on the B-rep (validation.brep_distance):
the sampling check and OCC's exact distance between the same two surfaces agree."""
import json
from pathlib import Path

import pytest

pytest.importorskip("gmsh")

from validation import brep_distance  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent


def test_default_pair_tip_chamfer_clearance_agrees_with_the_brep():
    """The reference run's smallest clearance (pinion tip chamfer to gear drive flank, +1.48 um)
    is OCC's exact distance between those faces of the lofted solids within 0.1 um (measured:
    1.2 nm); a check that read the working contact or the wrong tooth would be millimetres off."""
    summary = ROOT / "results/reference/paper/tca/summary.json"
    out = brep_distance.check(ROOT / "designs/paper.toml", summary)
    ref = json.loads(summary.read_text())["min_clearance_mm"]
    assert out["sampling_check_min_clearance_mm"] == ref
    assert out["regions"] == {"pinion": "tip chamfer", "gear": "drive flank"}
    assert 0.0 < out["brep_distance_mm"] < 0.01
    assert abs(out["difference_um"]) < 0.1


def test_unknown_region_names_the_valid_ones():
    with pytest.raises(ValueError, match="drive flank, coast flank"):
        brep_distance.region_faces({"segments": {}}, {"drive_side": "hi"}, "flank")


def test_bad_input_exits_2_with_the_file_and_field(capsys):
    assert brep_distance.main([str(ROOT / "designs/spur-iso.toml")]) == 2
    err = capsys.readouterr().err
    assert "spur-iso.toml" in err and "[gear] type" in err and "allowed: 'circular-arc'" in err
    assert brep_distance.main([str(ROOT / "designs/paper.toml"), "--summary", str(ROOT / "nope.json")]) == 2
    assert "--summary" in capsys.readouterr().err
