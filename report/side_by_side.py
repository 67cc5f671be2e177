"""Two or more runs side by side, with the paper's value where the paper gives one.

    python -m report.side_by_side results/paper results/hx1 [--out FILE]

Reads only what the stages wrote: each stage's ``summary.json`` under ``<results folder>/<stage>/``
(the keys carry their SI unit). One row per quantity of :data:`ROWS`, each with its display unit;
a quantity a run lacks prints ``-`` with the reason (the stage was not run, or its summary has no
such key: an older run). Nothing is recomputed except the static deflection F / k, a ratio of two
written numbers.

The paper column takes the paper's numbers from where the code keeps them (:data:`PAPER`):
Table 1/2 and Section 3.1 values of :mod:`dynamics.readings` (R1, R2, T1, a0, z1) and the FE
settings of :mod:`design.fe` (32 positions over 160 deg). A derived paper value (contact ratio
160 / 40, force T1 / R1, deflection F / a0) says how it is derived.
"""
from __future__ import annotations

import argparse
import json
import re
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from design import fe as fe_section
from dynamics import readings

from runner.atomic import write_text


class MissingQuantity(Exception):
    """A quantity a run's folder does not hold; the message is the reason printed in its cell."""


class Run:
    """One results folder, ``results/<design>/``, read stage by stage.

    Parameters
    ----------
    folder : pathlib.Path
        The run's results folder (one sub-folder per stage, each with a ``summary.json``).
    """

    def __init__(self, folder):
        self.folder = Path(folder)
        self.name = self.folder.name
        self._summaries = {}

    def summary(self, stage: str) -> dict:
        """The stage's ``summary.json``; :class:`MissingQuantity` if the stage was not run."""
        if stage not in self._summaries:
            path = self.folder / stage / "summary.json"
            self._summaries[stage] = json.loads(path.read_text()) if path.is_file() else None
        if self._summaries[stage] is None:
            raise MissingQuantity(f"{stage} not run")
        return self._summaries[stage]

    def value(self, stage: str, key: str):
        """``summary[key]`` of a stage; :class:`MissingQuantity` naming what is missing."""
        s = self.summary(stage)
        if key not in s or s[key] is None:
            raise MissingQuantity(f"no {key} in {stage}/summary.json")
        return s[key]


def _get(*specs) -> Callable:
    """A getter of the values ``(stage, key, factor)`` (factor: SI to the row's unit; None for
    text) of a run, in order."""
    def getter(run: Run) -> tuple:
        return tuple(run.value(stage, key) if factor is None else run.value(stage, key) * factor
                     for stage, key, factor in specs)
    return getter


def _ratio(numerator, denominator, factor: float) -> Callable:
    """A getter of ``factor * numerator / denominator``, each given as ``(stage, key)``."""
    def getter(run: Run) -> tuple:
        return (factor * run.value(*numerator) / run.value(*denominator),)
    return getter


def _coupled_members(run: Run) -> tuple:
    """The members whose multi-tooth body coupled the teeth in the LTCA (``ltca.coupling`` holds
    one entry per such member)."""
    coupling = run.value("ltca", "coupling")
    return (", ".join(m for m in ("pinion", "gear") if m in coupling) or "none",)


def _field_default(section, key: str):
    return next(f.default for f in section.fields if f.key == key)


#: The paper's numbers, from where the code keeps them (SI).
PAPER = dict(
    engagement_deg=_field_default(fe_section.SECTION, "engagement_deg"),   # [fe] default: "paper: 160 deg"
    positions=_field_default(fe_section.SECTION, "positions"),             # [fe] default: "paper: 32"
    pitch_deg=360.0 / readings.PAPER_PINION_TEETH,
    lever_arm_pinion_m=readings.PAPER_R1_M, lever_arm_gear_m=readings.PAPER_R2_M,
    torque_pinion_N_m=readings.PAPER_T1_N_M,
    mesh_stiffness_mean_N_per_m=readings.PAPER_STIFFNESS_COS_N_PER_M[0],  # Table 2 a0 (sign corrected)
)
_PAPER_FORCE_N = PAPER["torque_pinion_N_m"] / PAPER["lever_arm_pinion_m"]


@dataclass(frozen=True)
class Row:
    """One quantity of the side-by-side table.

    Attributes
    ----------
    label : str
        What the row shows.
    unit : str
        The display unit of its numbers ("1" for a ratio, "-" for a count).
    getter : callable
        ``getter(run) -> tuple`` of the run's values in ``unit``; raises :class:`MissingQuantity`.
    fmt : str
        Format of the getter's tuple (``str.format`` with positional fields).
    source : str
        Which stage summary keys it reads.
    paper : str
        The paper's value in ``unit`` (and how it is derived), or "" where the paper gives none.
    """

    label: str
    unit: str
    getter: Callable
    fmt: str
    source: str
    paper: str = ""

    def cell(self, run: Run) -> str:
        """The run's entry: its formatted values, or ``-`` and the reason it has none."""
        try:
            return _short_exponents(self.fmt.format(*self.getter(run)))
        except MissingQuantity as why:
            return f"- ({why})"


def _short_exponents(text: str) -> str:
    """``9.021e+07`` -> ``9.021e7`` (the project's docs write exponents so)."""
    return re.sub(r"e([+-])0*(\d)", lambda m: "e" + ("-" if m.group(1) == "-" else "") + m.group(2), text)


K = "{:.4g}"
#: The rows, in the order printed.
ROWS = (
    Row("engagement (pinion rotation, meshing-in to meshing-out)", "deg",
        _get(("tca", "engagement_angle_deg", 1.0)), "{:.2f}", "tca.engagement_angle_deg",
        f"{PAPER['engagement_deg']:g} ({PAPER['positions']} FE positions)"),
    Row("pairs in contact min-max (contact ratio)", "-",
        _get(("tca", "pairs_in_contact_min", None), ("tca", "pairs_in_contact_max", None), ("tca", "contact_ratio", 1.0)),
        "{}-{} ({:.3f})", "tca.pairs_in_contact_min/max, contact_ratio",
        f"{PAPER['engagement_deg'] / PAPER['pitch_deg']:g} (= {PAPER['engagement_deg']:g} / {PAPER['pitch_deg']:g} deg pitch)"),
    Row("lever arms R1 / R2", "mm",
        _get(("tca", "lever_arm_pinion_m", 1e3), ("tca", "lever_arm_gear_m", 1e3)), "{:.3f} / {:.3f}",
        "tca.lever_arm_pinion_m/gear_m",
        f"{PAPER['lever_arm_pinion_m'] * 1e3:.2f} / {PAPER['lever_arm_gear_m'] * 1e3:.2f}"),
    Row("static mesh force T1 / R1", "N", _get(("tca", "nominal_force_N", 1.0)), "{:.0f}", "tca.nominal_force_N",
        f"{_PAPER_FORCE_N:.0f} (= {PAPER['torque_pinion_N_m']:g} N m / R1)"),
    Row("pinion / gear tip thickness", "mm",
        _get(("tca", "tip_thickness_pinion_m", 1e3), ("tca", "tip_thickness_gear_m", 1e3)), "{:.2f} / {:.2f}",
        "tca.tip_thickness_pinion_m/gear_m"),
    Row("Hertz ellipse cut by the edges, mean / max (worst edge)", "%",
        _get(("tca", "ellipse_cut_fraction_mean", 100.0), ("tca", "ellipse_cut_fraction_max", 100.0),
             ("tca", "ellipse_cut_worst_edge", None)), "{:.1f} / {:.1f} ({})",
        "tca.ellipse_cut_fraction_mean/max, ellipse_cut_worst_edge"),
    Row("min clearance of the interference check", "um", _get(("tca", "min_clearance_mm", 1e3)), "{:+.2f}",
        "tca.min_clearance_mm"),
    Row("min working contact gap (full-pair check)", "um", _get(("tca", "working_contact_gap_min_mm", 1e3)),
        "{:+.2f}", "tca.working_contact_gap_min_mm"),
    Row("FE positions in contact / with edge contact, of all", "-",
        _get(("stiffness", "positions_in_contact", None), ("stiffness", "positions_edge_contact", None),
             ("stiffness", "positions", None)), "{} / {} of {}",
        "stiffness.positions_in_contact, positions_edge_contact, positions"),
    Row("single-pair stiffness mean (min to max)", "N/m",
        _get(("stiffness", "stiffness_mean_N_per_m", 1.0), ("stiffness", "stiffness_min_N_per_m", 1.0),
             ("stiffness", "stiffness_max_N_per_m", 1.0)), f"{K} ({K} to {K})", "stiffness.stiffness_mean/min/max_N_per_m"),
    Row("mesh stiffness, superposed single pairs, mean", "N/m", _get(("ltca", "superposed_mean_N_per_m", 1.0)), K,
        "ltca.superposed_mean_N_per_m", f"{PAPER['mesh_stiffness_mean_N_per_m']:.4g} (Table 2 a0)"),
    Row("LTCA secant mean (superposed ratio)", "N/m",
        _get(("ltca", "mesh_stiffness_secant_mean_N_per_m", 1.0), ("ltca", "superposition_ratio", 1.0)),
        f"{K} ({{:.3f}})", "ltca.mesh_stiffness_secant_mean_N_per_m, superposition_ratio"),
    Row("LTCA tangent mean (superposed ratio)", "N/m",
        _get(("ltca", "mesh_stiffness_tangent_mean_N_per_m", 1.0), ("ltca", "tangent_superposition_ratio", 1.0)),
        f"{K} ({{:.3f}})", "ltca.mesh_stiffness_tangent_mean_N_per_m, tangent_superposition_ratio"),
    Row("static deflection F / k (k: superposed mean)", "um",
        _ratio(("tca", "nominal_force_N"), ("ltca", "superposed_mean_N_per_m"), 1e6), "{:.1f}",
        "tca.nominal_force_N / ltca.superposed_mean_N_per_m",
        f"{_PAPER_FORCE_N / PAPER['mesh_stiffness_mean_N_per_m'] * 1e6:.2f} (= {_PAPER_FORCE_N:.0f} N / a0)"),
    Row("LTCA members coupled through their bodies", "-", _coupled_members, "{}", "ltca.coupling"),
    Row("LTCA loaded pairs min-max", "-", _get(("ltca", "pairs_loaded_min", None), ("ltca", "pairs_loaded_max", None)),
        "{}-{}", "ltca.pairs_loaded_min/max"),
    Row("LTCA peak pressure", "MPa", _get(("ltca", "max_pressure_Pa", 1e-6)), "{:.0f}", "ltca.max_pressure_Pa"),
    Row("LTCA peak pressure / Hertz p0", "1", _get(("ltca", "max_pressure_over_hertz", 1.0)), "{:.2f}",
        "ltca.max_pressure_over_hertz"),
)


def table(folders, rows=ROWS) -> str:
    """The markdown table of ``rows`` for the runs in ``folders``, one column per run."""
    runs = [Run(f) for f in folders]
    names = [r.name for r in runs]
    if len(set(names)) < len(names):            # two folders of one design: name them by path
        names = [str(r.folder) for r in runs]
    head = ["quantity", "unit", "the paper"] + names + ["read from"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for row in rows:
        cells = [row.label, row.unit, _short_exponents(row.paper) or "-"] + [row.cell(r) for r in runs] + [f"`{row.source}`"]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv=None) -> int:
    """Command line: print the table (and write it to ``--out``); exit 2 if a folder is missing."""
    p = argparse.ArgumentParser(prog="python -m report.side_by_side", description=__doc__.split("\n\n")[0])
    p.add_argument("runs", type=Path, nargs="+", help="results folders results/<design>, one column each")
    p.add_argument("--out", type=Path, help="also write the table to this markdown file")
    a = p.parse_args(argv)
    missing = [f for f in a.runs if not f.is_dir()]
    if missing:
        print(f"error: {', '.join(map(str, missing))}: no such results folder", file=sys.stderr)
        return 2
    text = table(a.runs)
    print(text)
    if a.out:
        write_text(a.out, text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
