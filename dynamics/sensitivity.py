"""Sensitivity of the RMS response to k(t), e(t) and b (paper Section 5).

Each parameter is scaled by a list of factors (default 80 .. 120 %) with everything else
unchanged. The damping is kept as the model states it: a damping ratio stays a ratio (c then
follows sqrt(k) when k is scaled), a coefficient in N s/m stays that coefficient. For the
paper-reporting reading the ratio form reproduces the paper's k-table (max deviation 0.07 %),
holding c fixed does not as well (0.21 %); ``keep_damping_coefficient=True`` forces c fixed.
"""
from __future__ import annotations

import math
from dataclasses import replace

from . import model as mdl
from . import paper_values
from .readings import Reading
from .response import run_case

PARAMETERS = ("stiffness", "ste", "backlash")
DEFAULT_FACTORS = paper_values.FACTORS


def scaled_reading(reading: Reading, parameter: str, factor: float, keep_damping_coefficient: bool = False) -> Reading:
    """A copy of ``reading`` with k(t) (``"stiffness"``), e(t) (``"ste"``) or b (``"backlash"``) scaled."""
    if parameter not in PARAMETERS:
        raise ValueError(f"parameter must be one of {PARAMETERS}, got {parameter!r}")
    model = mdl.with_fixed_damping_coefficient(reading.model) if keep_damping_coefficient else reading.model
    model = mdl.scaled_model(model, **{parameter: factor})
    return replace(reading, model=model, name=f"{reading.name}:{parameter}x{factor:g}")


def sensitivity_cases(reading: Reading, factors=DEFAULT_FACTORS, parameters=PARAMETERS,
                      keep_damping_coefficient: bool = False):
    """List of ((parameter, factor), Reading) items, for mapping :func:`run_case` over an executor."""
    return [((p, float(f)), scaled_reading(reading, p, f, keep_damping_coefficient))
            for p in parameters for f in factors]


def assemble_tables(keys, results, reference_factor: float = 1.0):
    """Build the paper-format tables from case results.

    Parameters
    ----------
    keys : list of (parameter, factor)
    results : list of :class:`dynamics.case_response.CaseResponse` from :func:`run_case`, same order.
    reference_factor : float
        The factor the change rates refer to (1.0 = 100 %).

    Returns
    -------
    dict parameter -> list of rows (dicts): factor, x_rms_m, x_change_rate_percent,
    F_rms_N, F_change_rate_percent (rates |value / value at reference - 1| x 100 as in the
    paper), and the signed x_change_percent, F_change_percent.
    """
    tables = {}
    for (p, f), r in zip(keys, results):
        tables.setdefault(p, []).append({"factor": f, "x_rms_m": r.x_rms_m, "F_rms_N": r.F_rms_N})
    for p, rows in tables.items():
        rows.sort(key=lambda row: row["factor"])
        ref = [row for row in rows if math.isclose(row["factor"], reference_factor)]
        if not ref:
            raise ValueError(f"table {p!r} lacks the reference factor {reference_factor}")
        x0, F0 = ref[0]["x_rms_m"], ref[0]["F_rms_N"]
        for row in rows:
            row["x_change_percent"] = 100.0 * (row["x_rms_m"] / x0 - 1.0)
            row["F_change_percent"] = 100.0 * (row["F_rms_N"] / F0 - 1.0)
            row["x_change_rate_percent"] = abs(row["x_change_percent"])
            row["F_change_rate_percent"] = abs(row["F_change_percent"])
    return tables


def sensitivity_tables(reading: Reading, factors=DEFAULT_FACTORS, parameters=PARAMETERS,
                       keep_damping_coefficient: bool = False, map_fn=map):
    """Run the study for one reading and return the tables (see :func:`assemble_tables`).

    ``map_fn(fn, items)`` may be an executor's map; the items are Readings (picklable) and
    ``fn`` is the top-level :func:`run_case`.
    """
    cases = sensitivity_cases(reading, factors, parameters, keep_damping_coefficient)
    keys = [k for k, _ in cases]
    results = list(map_fn(run_case, [c for _, c in cases]))
    return assemble_tables(keys, results)


def compare_with_paper(tables):
    """Put the paper's rows beside ours.

    Returns
    -------
    dict parameter -> list of rows with factor, ours and paper values, the relative deviations
    x_rms_deviation (ours / paper - 1) and F_rms_deviation, and the change-rate differences in
    percentage points; plus ``"max_abs_deviation"`` per parameter (over x_rms and F_rms).
    """
    out = {}
    for p, rows in tables.items():
        paper = {round(r[0], 6): r for r in paper_values.SENSITIVITY.get(p, ())}
        cmp_rows = []
        for row in rows:
            pr = paper.get(round(row["factor"], 6))
            if pr is None:
                continue
            _, px, pxr, pF, pFr = pr
            cmp_rows.append({
                "factor": row["factor"],
                "x_rms_m": row["x_rms_m"], "paper_x_rms_m": px, "x_rms_deviation": row["x_rms_m"] / px - 1.0,
                "x_change_rate_percent": row["x_change_rate_percent"], "paper_x_change_rate_percent": pxr,
                "F_rms_N": row["F_rms_N"], "paper_F_rms_N": pF, "F_rms_deviation": row["F_rms_N"] / pF - 1.0,
                "F_change_rate_percent": row["F_change_rate_percent"], "paper_F_change_rate_percent": pFr,
            })
        out[p] = {"rows": cmp_rows,
                  "max_abs_deviation": max((max(abs(r["x_rms_deviation"]), abs(r["F_rms_deviation"]))
                                            for r in cmp_rows), default=float("nan"))}
    return out


def format_table(parameter, comparison_rows):
    """Plain-text table in the paper's layout (mm, 1e5 N, %), ours beside the paper's."""
    label = {"stiffness": "k(t)", "ste": "e(t)", "backlash": "b"}[parameter]
    lines = [f"{'case':>10} {'x_rms mm':>9} {'paper':>8} {'rate %':>8} {'paper':>8} "
             f"{'F_rms 1e5N':>10} {'paper':>6} {'rate %':>8} {'paper':>7} {'dev x %':>8} {'dev F %':>8}"]
    for r in comparison_rows:
        lines.append(
            f"{r['factor'] * 100:>5.0f}% {label:<4}{r['x_rms_m'] * 1e3:>9.5f} {r['paper_x_rms_m'] * 1e3:>8.5f} "
            f"{r['x_change_rate_percent']:>8.4f} {r['paper_x_change_rate_percent']:>8.4f} "
            f"{r['F_rms_N'] / 1e5:>10.4f} {r['paper_F_rms_N'] / 1e5:>6.2f} {r['F_change_rate_percent']:>8.3f} "
            f"{r['paper_F_change_rate_percent']:>7.3f} {100 * r['x_rms_deviation']:>8.3f} "
            f"{100 * r['F_rms_deviation']:>8.3f}")
    return "\n".join(lines)
