"""The layout search on a one-layout grid: it places the faces for the target window, checks the
solids and the interference, and writes a design file whose window a fresh contact analysis
confirms; bad arguments exit 2."""
import math

import pytest

from conftest import ROOT
from design.loader import load_design
from geometry.circular_arc import layout_search, tca
from geometry.circular_arc.from_design import pair_geometry

GRID = dict(shaft_angle_deg=(104.0,), helix_angle_pinion_deg=(50.0,), addendum_gear_factor=(0.2,),
            contact_height_factor=(1.0,))


@pytest.mark.slow   # 16 s of CPU: the solids and the interference of four candidates (the arguments: fast)
def test_search_writes_a_design_whose_window_meets_the_target(tmp_path, monkeypatch, coarse_interference):
    monkeypatch.setattr(layout_search, "GEAR_OFFSETS_MM", (-4.0, -2.0))
    monkeypatch.setattr(layout_search, "PINION_OFFSETS_MM", (-3.0,))
    base = ROOT / "designs" / "hx2.toml"
    cands = layout_search.search(base, 160.0, 3.0, grid=GRID, fillets=(0.3, 0.05), log=lambda m: None)
    best = cands[0]
    assert best.status == "ok"
    assert best.values["fillet_radius_factor"] == 0.05        # 0.3 m_n cuts into the pinion tip
    assert any("root fillet" in n for n in best.notes)
    assert best.min_clearance_mm >= 0.0
    out = tmp_path / "found.toml"
    layout_search.write_design(base, best, cands, out, 160.0, name="found")
    d = load_design(out)
    assert d.name == "found" and math.degrees(d.gear.shaft_angle_rad) == pytest.approx(104.0)
    a, b = tca.engagement_window(pair_geometry(d))
    assert math.degrees(b - a) == pytest.approx(best.engagement_deg, abs=1e-9)
    assert abs(math.degrees(b - a) - 160.0) <= 3.0
    assert 3.9 <= (b - a) / (2 * math.pi / 9) <= 4.1


def test_bad_arguments_exit_2(capsys):
    assert layout_search.main([str(ROOT / "designs" / "hx2.toml"), "--target-engagement-deg", "0"]) == 2
    assert "--target-engagement-deg" in capsys.readouterr().err
    assert layout_search.main([str(ROOT / "designs" / "missing.toml")]) == 2


def test_a_variant_base_is_refused(capsys):
    assert layout_search.main([str(ROOT / "designs" / "paper-table2.toml")]) == 2
    assert "extends" in capsys.readouterr().err


def test_face_placements_compared_on_one_path_match_the_exact_window():
    """The search compares face placements on the layout's contact path solved once; each window
    read there agrees with the contact analysis solved for that placement (Brent-refined ends)."""
    gp = pair_geometry(load_design(ROOT / "designs" / "paper.toml"))
    path = layout_search._Path(gp)
    for d1, d2 in ((0.0, 0.0), (-1e-3, 2e-3), (2e-3, -3e-3)):
        moved = gp.with_(face_centre1=gp.face_centre1 + d1, face_centre2=gp.face_centre2 + d2)
        a, b = tca.engagement_window(moved)
        assert path.window(moved) == pytest.approx(b - a, abs=math.radians(0.01))
    assert layout_search.main([str(ROOT / "designs" / "hx2.toml"), "--jobs", "0"]) == 2
