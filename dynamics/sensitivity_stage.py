"""Stage 'sensitivity': the paper's 80-120 % studies of k(t), e(t) and b (Tables 3-5), per reading.

Each of the design's [sensitivity] parameters is scaled by each factor with everything else
unchanged, for all three readings; the tables keep the paper's format (RMS displacement, relative
change rate, RMS force, relative change rate) with the paper's values beside ours.
"""
from __future__ import annotations

import csv

from design.errors import DesignError
from runner.atomic import write_json, write_text

from . import design_model as dm
from . import paper_values
from . import plots
from . import sensitivity as S
from dynamics import dynamics_stage
from .response import run_case, run_cases
from .results import SensitivityResult

LABEL = {"stiffness": "k(t)", "ste": "e(t)", "backlash": "b"}
TITLE = {"stiffness": "time-varying mesh stiffness", "ste": "static transmission error", "backlash": "backlash"}


def preflight(design) -> None:
    """The dynamics stage's checks of the SDOF model (time step against the natural period)."""
    problems = dynamics_stage.sdof_problems(design)
    if problems:
        raise DesignError(design.path, problems)


def cases(design, excitation):
    """[(key, Reading)] for every reading, parameter and factor of the design."""
    readings = dynamics_stage.build_readings(design, excitation)
    params = [dm.SENSITIVITY_PARAMETERS[p] for p in design.sensitivity.parameters]
    out = []
    for name, reading in readings.items():
        for (p, f), case in S.sensitivity_cases(reading, design.sensitivity.factors, params):
            out.append(((name, p, f), case))
    return readings, out


def compute(design, inputs, ctx) -> SensitivityResult:
    readings, items = cases(design, inputs["excitation"])
    keys = [k for k, _ in items]
    # milliseconds each: on threads of this process, not through the run's executor (run_cases)
    results = run_cases(run_case, [c for _, c in items], getattr(ctx, "jobs", 1))
    tables, comparison = {}, {}
    for name in readings:
        sel = [(k[1:], r) for k, r in zip(keys, results) if k[0] == name]
        tables[name] = S.assemble_tables([k for k, _ in sel], [r for _, r in sel])
        comparison[name] = S.compare_with_paper(tables[name])
    return SensitivityResult(
        reading_order=list(readings),
        descriptions={n: r.description for n, r in readings.items()},
        parameters=[dm.SENSITIVITY_PARAMETERS[p] for p in design.sensitivity.parameters],
        factors=[float(f) for f in design.sensitivity.factors],
        tables=tables,
        comparison=comparison,
        force_meaning={n: dm.FORCE_MEANING[r.settings.force_definition] for n, r in readings.items()},
    )


def _reading_summary(result, name):
    s = {"description": result.descriptions[name], "force_reported": result.force_meaning[name]}
    for p in result.parameters:
        rows = result.tables[name][p]
        cmp = result.comparison[name][p]
        s[p] = {
            "factors": [r["factor"] for r in rows],
            "x_rms_m": [r["x_rms_m"] for r in rows],
            "x_change_rate_percent": [r["x_change_rate_percent"] for r in rows],
            "F_rms_N": [r["F_rms_N"] for r in rows],
            "F_change_rate_percent": [r["F_change_rate_percent"] for r in rows],
            "max_abs_relative_deviation_vs_paper": cmp["max_abs_deviation"],
        }
    return s


def summary(result) -> dict:
    """summary.json: the physical reading's tables at the top level, the others nested by name."""
    s = dynamics_stage.nest_readings(result, _reading_summary)
    s["max_abs_relative_deviation_vs_paper"] = {
        name: {p: result.comparison[name][p]["max_abs_deviation"] for p in result.parameters}
        for name in result.reading_order}
    return s


def _paper_rows(p):
    return {round(r[0], 6): r for r in paper_values.SENSITIVITY.get(p, ())}


def table_markdown(result, name, p) -> str:
    """One table in the paper's layout (mm, 1e5 N, %), the paper's values beside ours."""
    paper = _paper_rows(p)
    lines = [f"| {TITLE[p]} | x_rms (mm) | paper | x change rate (%) | paper | F_rms (1e5 N) | paper "
             "| F change rate (%) | paper | deviation x / F (%) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in result.tables[name][p]:
        pr = paper.get(round(r["factor"], 6))
        if pr is None:
            pc = ["-"] * 4
            dev = "-"
        else:
            pc = [f"{pr[1] * 1e3:.5g}", f"{pr[2]:.5g}", f"{pr[3] / 1e5:.3g}", f"{pr[4]:.5g}"]
            dev = f"{100 * (r['x_rms_m'] / pr[1] - 1):+.3f} / {100 * (r['F_rms_N'] / pr[3] - 1):+.3f}"
        lines.append(f"| {100 * r['factor']:.0f} % {LABEL[p]} | {r['x_rms_m'] * 1e3:.5f} | {pc[0]} "
                     f"| {r['x_change_rate_percent']:.5f} | {pc[1]} | {r['F_rms_N'] / 1e5:.4f} | {pc[2]} "
                     f"| {r['F_change_rate_percent']:.4f} | {pc[3]} | {dev} |")
    return "\n".join(lines)


def tables_markdown(result) -> str:
    lines = ["# Sensitivity to mesh stiffness, transmission error and backlash (paper Section 5)", "",
             "Change rates are |value / value at 100 % - 1| x 100, as the paper prints them. The paper's F_rms "
             "has 3 significant figures, its e(t) x_rms 2.", ""]
    for name in result.reading_order:
        lines += [f"## Reading: {name}", "", result.descriptions[name] + ".",
                  f"Reported force: {result.force_meaning[name]}.", ""]
        for p in result.parameters:
            cmp = result.comparison[name][p]
            lines += [table_markdown(result, name, p), "",
                      f"Largest |deviation| from the paper over x_rms and F_rms: {100 * cmp['max_abs_deviation']:.3f} %.",
                      ""]
    return "\n".join(lines)


def _write_csv(result, name, path):
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["reading", "parameter", "factor", "x_rms_m", "x_change_rate_percent", "F_rms_N",
                    "F_change_rate_percent", "paper_x_rms_m", "paper_x_change_rate_percent", "paper_F_rms_N",
                    "paper_F_change_rate_percent", "x_rms_deviation_relative", "F_rms_deviation_relative"])
        for p in result.parameters:
            paper = _paper_rows(p)
            for r in result.tables[name][p]:
                pr = paper.get(round(r["factor"], 6))
                pc = ["", "", "", "", "", ""] if pr is None else [
                    f"{pr[1]:.6e}", f"{pr[2]:.6g}", f"{pr[3]:.6e}", f"{pr[4]:.6g}",
                    f"{r['x_rms_m'] / pr[1] - 1:.6e}", f"{r['F_rms_N'] / pr[3] - 1:.6e}"]
                w.writerow([name, p, f"{r['factor']:.6g}", f"{r['x_rms_m']:.9e}", f"{r['x_change_rate_percent']:.6g}",
                            f"{r['F_rms_N']:.9e}", f"{r['F_change_rate_percent']:.6g}"] + pc)


def write(result, outdir, design):
    write_json(outdir / "summary.json", summary(result))
    write_text(outdir / "tables.md", tables_markdown(result))
    for name in result.reading_order:
        _write_csv(result, name, outdir / f"tables_{name}.csv")
        plots.plot_sensitivity(result.tables[name], outdir / f"sensitivity_{name}.png", paper=paper_values.SENSITIVITY,
                               title=f"reading {name}: {result.force_meaning[name]}")
