"""Search the crossed-axes layout the paper leaves open, for a target engagement angle.

    python -m geometry.circular_arc.layout_search designs/paper.toml --target-engagement-deg 160 --out designs/new.toml

Table 1 fixes the module, tooth numbers, faces, pressure angle and profile radii; the shaft angle,
the helix angles, where the faces sit, the addenda and the contact height are open.  The search
walks a grid of them (shaft angle S 103-112 deg, pinion helix b1 with b2 = S - b1, gear addendum,
contact height) and, for each, places the faces (a coarse-to-fine scan of both face offsets).  A layout is
kept when

1. the engagement window (contact point inside both faces and both working depths) is within
   ``tolerance`` of the target, the contact ratio with it;
2. the pinion is not pointed (tip thickness >= 0.25 m_n) and the gear envelope is regular
   (:func:`geometry.circular_arc.feasibility.check_feasible`);
3. both tooth solids build, the gear is not pointed, and the full-pair interference check
   (:mod:`geometry.circular_arc.interference`) finds no penetration -- the largest root fillet of
   ``fillets`` that passes is taken (checked for the best few layouts only: it costs ~15 s).

Among the kept layouts the one whose Hertz ellipse loses the least area over the tooth edges
(mean over the path, :mod:`geometry.circular_arc.ellipse_edges`) wins: the contact kept off the edges as far as
the geometry allows.  The module reading stays the base design's (the literal "normal module"
reading reaches at most ~115 deg, docs/geometry.md).  The winner is written as a design file:
the base text with the chosen [gear] values, each commented with why, and the search table.
"""
from __future__ import annotations

import argparse
import contextlib
import itertools
import math
import os
import sys
import tempfile
import time
import tomllib
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from design.errors import DesignError
from design.loader import load_design
from design.toml_edit import edit_toml

from geometry.circular_arc import ellipse_edges, feasibility, interference, solids, tca
from geometry.circular_arc.from_design import pair_geometry
from geometry.errors import GeometryError

#: contact height 1.0 only: 0.9 made the pinion pointed in every layout searched (docs/geometry.md);
#: shaft angles up to 112 deg since the gear solid builds at high gear helix (its coast flank holds
#: the tooth thickness, issue 23)
GRID = dict(shaft_angle_deg=(103.0, 104.0, 105.0, 106.0, 108.0, 110.0, 112.0), helix_angle_pinion_deg=(50.0,),
            addendum_gear_factor=(0.0, 0.1, 0.2), contact_height_factor=(1.0,))
GEAR_OFFSETS_MM = tuple(np.arange(-8.0, 8.01, 2.0))
PINION_OFFSETS_MM = (-3.0, 0.0)
FILLETS = (0.3, 0.2, 0.1, 0.05)
SOLID_CHECKS = 2          # layouts (best first) that must pass the solids and interference check
MAX_SOLID_CHECKS = 8      # at most this many are checked (the rest are reported "window ok": deferred)


@dataclass
class Candidate:
    """One layout: the [gear] values it sets and what was measured on it (degrees, mm)."""
    values: dict
    engagement_deg: float = float("nan")
    contact_ratio: float = float("nan")
    ends_by: tuple = ("", "")
    ellipse_cut_mean: float = float("nan")
    ellipse_cut_max: float = float("nan")
    tip_pinion_mm: float = float("nan")
    tip_gear_mm: float = float("nan")
    min_clearance_mm: float = float("nan")
    status: str = "not evaluated"
    notes: list = field(default_factory=list)


def _design(base_text: str, values: dict, folder: Path):
    text = base_text
    for k, v in values.items():
        text = edit_toml(text, "gear", k, f"{v:g}")
    path = folder / f"candidate-{os.getpid()}.toml"        # one per worker process
    path.write_text(text)
    return load_design(path)


#: pinion angles of the shared path on which the face placements are compared (0.5 deg apart)
PATH_SCAN = 721


class _Path:
    """The contact path of one layout on a dense grid of pinion angles, in the coordinates the
    window's edges are measured on.  Where the faces sit does not move the path (the flanks and
    the contact-root table do not depend on it), so one solve serves every face placement."""

    def __init__(self, gp):
        self.phis = tca.scan_angles(gp, PATH_SCAN)
        x, _ = tca.solve_contact(gp, self.phis, strict=False)
        self.fc = tca.path_coordinates(gp, x)

    def window(self, gp) -> float:
        """Engagement angle [rad] of ``gp``'s face placement on this path (the zero crossings of
        the excess interpolated linearly between the scanned angles: within 0.01 deg of
        :func:`tca.engagement_window`); GeometryError as that."""
        ex = np.max(np.stack(list(tca.excess_on_path(gp, self.fc).values())), axis=0)
        ex = np.where(np.isfinite(ex), ex, np.inf)
        i0, i1 = tca.window_on_scan(gp, self.phis, ex)
        cross = lambda j, k: self.phis[j] + (self.phis[k] - self.phis[j]) * ex[j] / (ex[j] - ex[k])
        return float(cross(i1, i1 + 1) - cross(i0 - 1, i0))


def place_faces(base_text, layout: dict, folder, target_rad, tolerance_rad):
    """Face offsets of ``layout`` whose window is nearest the target: (values, gp, (a, b)) or None.

    The placements are compared on the layout's path solved once (:class:`_Path`); the chosen
    one's window is then solved exactly (:func:`tca.engagement_window`)."""
    best, path = None, None
    grid = [(o1, o2) for o1 in PINION_OFFSETS_MM for o2 in GEAR_OFFSETS_MM]
    seen = {}
    for stage in (0, 1):
        if stage == 1 and best is not None:
            o1b, o2b = best[0]["face_offset_pinion_mm"], best[0]["face_offset_gear_mm"]
            grid = [(o1b, o2b + d) for d in (-1.5, -1.0, -0.5, 0.5, 1.0, 1.5)]
        for o1, o2 in grid:
            vals = dict(layout, face_offset_pinion_mm=o1, face_offset_gear_mm=o2)
            key = (o1, o2)
            if key in seen:
                continue
            try:
                gp = pair_geometry(_design(base_text, vals, folder))
                path = path or _Path(gp)
                width = path.window(gp)
            except (GeometryError, DesignError):
                seen[key] = None
                continue
            seen[key] = (vals, gp, width)
            if best is None or abs(width - target_rad) < abs(best[2] - target_rad):
                best = seen[key]
    if best is None:
        return None, False
    vals, gp, _ = best
    try:
        a, b = tca.engagement_window(gp)
    except GeometryError:
        return None, False
    return (vals, gp, (a, b)), abs((b - a) - target_rad) <= tolerance_rad


def _ellipse(design, gp, window):
    F = tca.nominal_force(gp, design.load.torque_pinion_N_m)
    return ellipse_edges.cuts_at(gp, np.linspace(window[0], window[1], 33), F,
                                 design.material.youngs_modulus_Pa, design.material.poisson_ratio)["area"]


def evaluate(base_text, layout, folder, target_rad, tolerance_rad) -> Candidate:
    """Steps 1-2 for one layout (cheap): face placement, window, pinion and envelope checks, ellipse."""
    c = Candidate(values=dict(layout))
    found, ok = place_faces(base_text, layout, folder, target_rad, tolerance_rad)
    if found is None:
        c.status = "no feasible face placement"
        return c
    vals, gp, (a, b) = found
    c.values = vals
    c.engagement_deg, c.contact_ratio = math.degrees(b - a), (b - a) / gp.angular_pitch1
    c.ends_by = tca.window_ends_by(gp)
    if not ok:
        c.status = f"window {c.engagement_deg:.1f} deg, off the target"
        return c
    try:
        checks = feasibility.check_feasible(gp)
    except GeometryError as exc:
        c.status = f"infeasible: {exc}"[:120]
        return c
    c.tip_pinion_mm = checks["tip_thickness1_m"] * 1e3
    cut = _ellipse(_design(base_text, vals, folder), gp, (a, b))
    c.ellipse_cut_mean, c.ellipse_cut_max = float(np.mean(cut)), float(np.max(cut))
    c.status = "window ok"
    return c


def check_solids(base_text, c: Candidate, folder, fillets=FILLETS) -> Candidate:
    """Step 3: solids, gear tip, interference; the largest fillet that passes."""
    for f in fillets:
        vals = dict(c.values, fillet_radius_factor=f)
        d = _design(base_text, vals, folder)
        gp = pair_geometry(d)
        try:                           # sampled as the tca stage's interference check samples
            sections = {w: solids.tooth_sections(gp, w, interference.N_SECTIONS, interference.N_PROFILE)
                        for w in ("pinion", "gear")}
            c.tip_gear_mm = feasibility.check_gear_pointed(gp, sections["gear"]) * 1e3
        except GeometryError as exc:
            c.status = f"solids: {exc}"[:120]
            return c
        a, b = tca.engagement_window(gp)
        # not cut back here (interference.clearance_after_coast_cut_back): a layout whose pinion
        # sweeps into the gear's coast side keeps no coast backlash where the tca stage would cut it,
        # and its passes cost 35-45 s a candidate; the search ranks the layouts that need none
        cl = interference.pair_clearance(gp, 0.5 * (a + b), sections=sections)
        c.min_clearance_mm = cl.min_clearance_m * 1e3
        if not interference.interferes(cl):
            c.values, c.status = vals, "ok"
            return c
        c.notes.append(f"fillet {f:g} m_n: {interference.describe(cl)}")
        if interference.is_coast_side(cl.where):
            c.status = ("coast side: the tca stage would cut the gear's coast back "
                        f"({interference.describe(cl)})")[:120]
            return c                   # a smaller fillet cannot help
        if "root fillet" not in (cl.where.get("gear_region"), cl.where.get("pinion_region")):
            c.status = f"interferes away from the root fillets ({interference.describe(cl)})"[:120]
            return c                   # a smaller fillet cannot help
    c.status = "interferes with every fillet tried"
    return c


def _evaluate_one(args):
    base_text, layout, folder, target, tol = args
    return evaluate(base_text, layout, folder, target, tol)


def _check_one(args):
    base_text, c, folder, fillets = args
    return check_solids(base_text, c, folder, fillets)


def search(base_path, target_deg=160.0, tolerance_deg=4.0, grid=None, fillets=FILLETS,
           solid_checks=SOLID_CHECKS, log=print, jobs=1):
    """All candidates, best first (``status == "ok"`` are the feasible ones); ``jobs`` worker
    processes evaluate the layouts (and check their solids, ``jobs`` at a time)."""
    grid = dict(GRID if grid is None else grid)
    base_text = Path(base_path).read_text()
    target, tol = math.radians(target_deg), math.radians(tolerance_deg)
    names = list(grid)
    with tempfile.TemporaryDirectory() as tmp, \
            (ProcessPoolExecutor(jobs) if jobs > 1 else contextlib.nullcontext()) as pool:
        run = pool.map if pool is not None else map
        folder = Path(tmp)
        layouts = []
        for combo in itertools.product(*(grid[n] for n in names)):
            layout = dict(zip(names, combo))
            layout["helix_angle_gear_deg"] = layout["shaft_angle_deg"] - layout["helix_angle_pinion_deg"]
            layouts.append(layout)
        out = []
        for c in run(_evaluate_one, [(base_text, lay, folder, target, tol) for lay in layouts]):
            out.append(c)
            log(f"[{len(out)}/{len(layouts)}] " + _row(c))
        ranked = sorted(out, key=_rank)
        todo = [c for c in ranked if c.status == "window ok"][:MAX_SOLID_CHECKS]
        passed, step = 0, max(jobs, 1)
        while todo and passed < solid_checks:
            batch, todo = todo[:step], todo[step:]
            for old, c in zip(batch, run(_check_one, [(base_text, c, folder, fillets) for c in batch])):
                out[out.index(old)] = c
                log("solids: " + _row(c))
                passed += c.status == "ok"
    return sorted(out, key=_rank)


def _rank(c: Candidate):
    order = {"ok": 0, "window ok": 1}.get(c.status, 2)
    return (order, c.ellipse_cut_mean if np.isfinite(c.ellipse_cut_mean) else 9.0)


COLUMNS = ("shaft_angle_deg", "helix_angle_pinion_deg", "helix_angle_gear_deg", "addendum_gear_factor",
           "contact_height_factor", "face_offset_pinion_mm", "face_offset_gear_mm")


def _row(c: Candidate) -> str:
    v = c.values
    return (" | ".join(f"{v.get(k, float('nan')):g}" for k in COLUMNS)
            + f" | {c.engagement_deg:.1f} | {c.contact_ratio:.3f} | {c.ends_by[0]} / {c.ends_by[1]} | "
            f"{100 * c.ellipse_cut_mean:.1f} / {100 * c.ellipse_cut_max:.1f} | {c.tip_pinion_mm:.3f} | "
            f"{c.tip_gear_mm:.3f} | {c.min_clearance_mm:+.4f} | {v.get('fillet_radius_factor', float('nan')):g} | {c.status}")


def table(cands, n=12) -> str:
    head = ("S deg | b1 deg | b2 deg | ha2/m_p | l_K/rho1 | offset1 mm | offset2 mm | window deg | eps | "
            "ends by (in / out) | ellipse cut mean / max % | tip1 mm | tip2 mm | clearance mm | fillet/m_n | status")
    return "\n".join([head, "-" * len(head)] + [_row(c) for c in cands[:n]])


_REASONS = {
    "shaft_angle_deg": "layout search: the climb of the contact on the cylindrical gear tip grows slower "
                       "with S farther from 90 deg (docs/geometry.md)",
    "helix_angle_pinion_deg": "layout search",
    "helix_angle_gear_deg": "layout search: S = b1 + b2",
    "addendum_gear_factor": "layout search: lifts the gear tip that ends the engagement",
    "contact_height_factor": "layout search: the contact height trades the pinion-tip cut of the ellipse "
                             "against the gear-tip end of the window",
    "face_offset_pinion_mm": "layout search: face placement for the target window",
    "face_offset_gear_mm": "layout search: face placement for the target window",
    "fillet_radius_factor": "layout search: the largest fillet free of interference (the gear spaces "
                            "close in a V above the root circle where the pinion tip passes)",
}


def write_design(base_path, best: Candidate, cands, out_path, target_deg, name=None):
    """The base design with the winner's [gear] values (each commented) and the search table."""
    text = Path(base_path).read_text()
    for k, v in best.values.items():
        text = edit_toml(text, "gear", k, f"{v:g}", comment=_REASONS.get(k, "layout search"))
    if name:
        text = edit_toml(text, "design", "name", f'"{name}"')
    head = [f"# Layout found by `python -m geometry.circular_arc.layout_search {base_path} --target-engagement-deg "
            f"{target_deg:g}`:", f"# window {best.engagement_deg:.2f} deg, contact ratio {best.contact_ratio:.3f}, "
            f"ends by {best.ends_by[0]} / {best.ends_by[1]}, Hertz ellipse cut off by the tooth edges "
            f"{100 * best.ellipse_cut_mean:.1f} % on average ({100 * best.ellipse_cut_max:.1f} % at worst), "
            f"minimum clearance {best.min_clearance_mm:+.4f} mm.", "# Candidates (best first):"]
    head += ["#   " + ln for ln in table(cands).splitlines()]
    Path(out_path).write_text("\n".join(head) + "\n" + text)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m geometry.circular_arc.layout_search", description=__doc__.split("\n\n")[0])
    p.add_argument("design", help="base design file (its [gear] values not searched are kept)")
    p.add_argument("--target-engagement-deg", type=float, default=160.0)
    p.add_argument("--tolerance-deg", type=float, default=4.0, help="accepted |window - target| [deg]")
    p.add_argument("--out", help="design file to write the best layout to")
    p.add_argument("--name", help="[design] name of the written file")
    p.add_argument("--jobs", type=int, default=len(os.sched_getaffinity(0)),
                   help="worker processes (default: the cores this process may use)")
    a = p.parse_args(argv)
    if not (1.0 <= a.target_engagement_deg <= 330.0) or not (0.0 < a.tolerance_deg <= 60.0):
        print("error: --target-engagement-deg must be in [1, 330] and --tolerance-deg in (0, 60]", file=sys.stderr)
        return 2
    if not 1 <= a.jobs <= 256:
        print(f"error: --jobs {a.jobs}: allowed 1 to 256", file=sys.stderr)
        return 2
    try:
        load_design(a.design)
    except DesignError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if "extends" in tomllib.loads(Path(a.design).read_text()):
        print(f"error: {a.design}: the layout search edits a complete design file; this one 'extends' "
              "another (give the base file instead)", file=sys.stderr)
        return 2
    t0 = time.perf_counter()
    cands = search(a.design, a.target_engagement_deg, a.tolerance_deg, jobs=a.jobs)
    print(table(cands))
    checked = sum(c.status == "ok" or c.status.startswith(("solids", "interferes", "coast side")) for c in cands)
    print(f"layout search: {len(cands)} layouts, {checked} with solids and interference checked "
          f"(best first, until {SOLID_CHECKS} pass or {MAX_SOLID_CHECKS} are checked; the others, "
          f"status 'window ok', have their solids deferred), "
          f"wall time {time.perf_counter() - t0:.1f} s")
    best = next((c for c in cands if c.status == "ok"), None)
    if best is None:
        print("no layout meets every constraint; see the table", file=sys.stderr)
        return 1
    if a.out:
        write_design(a.design, best, cands, a.out, a.target_engagement_deg, a.name)
        print(f"written: {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
