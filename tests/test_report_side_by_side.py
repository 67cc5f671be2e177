"""python -m report.side_by_side: each cell holds the run's own summary value in the row's unit, a
stage a run did not run prints '-' with the reason, a missing folder exits 2.

The two folders are the committed reference run's summaries (results/reference/paper, a real run)
trimmed to the keys the table reads; the second one lacks its ltca stage and has another
engagement, so a column mix-up shows."""
import json
import re

from conftest import ROOT
from report import side_by_side as S

REF = ROOT / "results" / "reference" / "paper"


def _trimmed_run(folder, stages, change=None):
    for stage in stages:
        full = json.loads((REF / stage / "summary.json").read_text())
        keep = {k: v for k, v in full.items() if k in KEYS[stage]}
        keep.update((change or {}).get(stage, {}))
        (folder / stage).mkdir(parents=True)
        (folder / stage / "summary.json").write_text(json.dumps(keep))
    return folder


#: The keys the rows read, per stage (from the reference's summaries: every key a row's source names).
KEYS = {
    "tca": {"engagement_angle_deg", "pairs_in_contact_min", "pairs_in_contact_max", "contact_ratio",
            "lever_arm_pinion_m", "lever_arm_gear_m", "nominal_force_N", "tip_thickness_pinion_m",
            "tip_thickness_gear_m", "ellipse_cut_fraction_mean", "ellipse_cut_fraction_max",
            "ellipse_cut_worst_edge", "min_clearance_mm", "working_contact_gap_min_mm"},
    "stiffness": {"positions_in_contact", "positions_edge_contact", "positions", "stiffness_mean_N_per_m",
                  "stiffness_min_N_per_m", "stiffness_max_N_per_m"},
    "ltca": {"superposed_mean_N_per_m", "mesh_stiffness_secant_mean_N_per_m", "superposition_ratio",
             "mesh_stiffness_tangent_mean_N_per_m", "tangent_superposition_ratio", "pairs_loaded_min",
             "pairs_loaded_max", "max_pressure_Pa", "max_pressure_over_hertz", "coupling"},
}


def _cells(text):
    """row label -> list of the cells after 'the paper' (one per run, then 'read from')."""
    return {cells[0]: cells[3:] for cells in _split(text)}


def _split(text):
    return [[c.strip() for c in line.strip("|").split("|")] for line in text.splitlines()[2:]]


def _numbers(cell):
    return [float(x) for x in re.findall(r"[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?", cell)]


def test_the_cells_are_the_runs_values_and_a_missing_stage_prints_a_dash(tmp_path, capsys):
    a = _trimmed_run(tmp_path / "a" / "paper", ("tca", "stiffness", "ltca"))
    b = _trimmed_run(tmp_path / "b" / "hx1", ("tca", "stiffness"), change={"tca": {"engagement_angle_deg": 97.09}})
    out = tmp_path / "table.md"
    assert S.main([str(a), str(b), "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert out.read_text().strip() == text.strip()
    header = text.splitlines()[0]
    assert "| paper | hx1 |" in header
    rows = _cells(text)
    assert not [label for label, cells in rows.items() if cells[0].startswith("- (")]   # KEYS covers every row
    tca = json.loads((REF / "tca" / "summary.json").read_text())
    st = json.loads((REF / "stiffness" / "summary.json").read_text())
    lt = json.loads((REF / "ltca" / "summary.json").read_text())
    # the reference's values in each row's unit, against the numbers printed (4-5 significant figures)
    expected = {
        "engagement (pinion rotation, meshing-in to meshing-out)": [tca["engagement_angle_deg"]],
        "lever arms R1 / R2": [tca["lever_arm_pinion_m"] * 1e3, tca["lever_arm_gear_m"] * 1e3],
        "static mesh force T1 / R1": [tca["nominal_force_N"]],
        "Hertz ellipse cut by the edges, mean / max (worst edge)": [100 * tca["ellipse_cut_fraction_mean"],
                                                                    100 * tca["ellipse_cut_fraction_max"]],
        "single-pair stiffness mean (min to max)": [st["stiffness_mean_N_per_m"], st["stiffness_min_N_per_m"],
                                                 st["stiffness_max_N_per_m"]],
        "LTCA secant mean (superposed ratio)": [lt["mesh_stiffness_secant_mean_N_per_m"], lt["superposition_ratio"]],
        "static deflection F / k (k: superposed mean)": [1e6 * tca["nominal_force_N"] / lt["superposed_mean_N_per_m"]],
        "LTCA peak pressure / Hertz p0": [lt["max_pressure_over_hertz"]],
    }
    for label, values in expected.items():
        got = _numbers(rows[label][0])
        assert len(got) == len(values), (label, rows[label][0])
        for g, v in zip(got, values):
            assert abs(g - v) <= 5e-3 * abs(v), (label, g, v)
    assert rows["FE positions in contact / with edge contact, of all"][0] == (
        f"{st['positions_in_contact']} / {st['positions_edge_contact']} of {st['positions']}")
    assert rows["LTCA members coupled through their bodies"][0] == "pinion"   # designs/paper.toml's coupling_members
    assert "gear tip" in rows["Hertz ellipse cut by the edges, mean / max (worst edge)"][0]
    assert _numbers(rows["engagement (pinion rotation, meshing-in to meshing-out)"][1]) == [97.09]
    # the second run has no ltca stage: every ltca row says so, and F / k too (it needs ltca's k)
    for label in ("LTCA secant mean (superposed ratio)", "LTCA peak pressure / Hertz p0",
                  "static deflection F / k (k: superposed mean)", "mesh stiffness, superposed single pairs, mean"):
        assert rows[label][1] == "- (ltca not run)", label
    assert rows["lever arms R1 / R2"][1] == rows["lever arms R1 / R2"][0]
    paper = {cells[0]: cells[2] for cells in _split(text)}
    assert _numbers(paper["lever arms R1 / R2"]) == [15.59, 71.01]          # the paper's R1, R2 in mm
    assert paper["LTCA peak pressure"] == "-"


def test_a_key_an_older_run_lacks_is_named_and_a_missing_folder_exits_2(tmp_path, capsys):
    run = _trimmed_run(tmp_path / "old", ("tca",))
    s = json.loads((run / "tca" / "summary.json").read_text())
    del s["working_contact_gap_min_mm"]
    (run / "tca" / "summary.json").write_text(json.dumps(s))
    rows = _cells(S.table([run]))
    assert rows["min working contact gap (full-pair check)"][0] == "- (no working_contact_gap_min_mm in tca/summary.json)"
    assert S.main([str(tmp_path / "none")]) == 2
    assert "no such results folder" in capsys.readouterr().err
