"""CalculiX's whole-mesh pinion rotation (validation.calculix_ltca) on a sequence of contact-path
element sizes, extrapolated to zero size (Richardson, Roache's GCI: validation.convergence) and
set against our LTCA (issue 19, item 6: within 2 %).

    python -m validation.calculix_ltca_convergence designs/spur-iso.toml

reads the records of ``python -m validation.calculix_ltca`` runs of the design (default: every
``results/validation/calculix_ltca*/<design>*.json``), groups them by LTCA angle index and writes
results/validation/calculix_ltca_convergence.md: per angle the meshes (size on the contact paths,
its multiple of the Hertz half-width, the ``--factor`` of the run, DOFs, CalculiX's rotation, wall
and CPU time), the observed order and extrapolated rotation from the three finest sizes (two sizes:
the order observed at another angle of the design, stated, with the extrapolation at p = 1 and 2
beside it), the GCI, and ours coupled and independent against the extrapolation. An observed order
below :data:`MIN_ORDER` is not in the asymptotic range: no extrapolation and no verdict; beside it
CalculiX's rise per unit ln(1/h) is set against that of a Hertz line contact narrower than the
elements (:func:`unresolved_contact_slope`), the likely cause of a slow approach. Runs of one angle
must share every CalculiX setting but the size on the paths (pairs, torque, band, far field,
growth, start, gear body); a record of a size already given is listed and left out of the
extrapolation (the earlier one counts). Ratios are of the elastic rotation, the rotation less the
kinematic TE of the design's modification, as in calculix_ltca.md.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from design.loader import load_design
from geometry import gear_types
from runner.atomic import write_text
from validation.calculix_ltca import TOLERANCE, sizes_for
from validation.convergence import observed_order, richardson

ROOT = Path(__file__).resolve().parent.parent
#: CalculiX settings that must agree between the runs of one angle (record keys; sizes apart)
#: (records written before a key existed hold its default)
SAME = {"labels": None, "torque_N_m": None, "rotation_unloaded_rad": 0.0, "gear_teeth_independent": False}
SAME_SIZES = ("band_m", "h_max_m", "growth")
#: the orders beside the assumed one for an angle of two sizes
ORDER_BAND = (1.0, 2.0)
#: an observed order below this is taken as not in the asymptotic range (validation.convergence):
#: the rotation under a given torque is the compliance, an energy quantity, which a converging FE
#: method in its asymptotic range approaches at least at first order; slower is the logarithmic
#: approach of a contact zone narrower than the elements, and the extrapolation would lie more
#: than 1 / (r - 1) (2.3 at r = 1.43) times the last change beyond the finest value
MIN_ORDER = 1.0
#: a finest refinement whose rise per unit ln(1/h) is at least this fraction of
#: :func:`unresolved_contact_slope` has not resolved the contact: the rotation goes on rising at
#: that rate until the elements resolve the Hertz width, which no fit of the coarser sizes sees,
#: so an extrapolation gets no verdict
UNRESOLVED_FRACTION = 0.5


def default_sizes(design):
    """:func:`validation.calculix_ltca.sizes_for` at factor 1 and no size options: ``h_contact`` the
    size [m] that ``--factor`` multiplies (the smallest Hertz half-width at the design load), and the
    default band, far-field size and growth."""
    pair = gear_types.from_design(design)
    ns = argparse.Namespace(factor=1.0, band_mm=None, size_max_mm=None, growth=None)
    return sizes_for(design, pair, ns)


def unresolved_contact_slope(design, rec) -> float:
    """The rise [rad] of the pinion rotation per unit of ``ln(1/h)`` while the elements on the
    contact paths are wider than the Hertz contact: a half-plane's approach under a line load
    ``F/L`` spread over a width ``w`` changes by ``2 (1 - nu^2) F / (pi E L)`` per unit ``ln(1/w)``
    (Johnson, Contact Mechanics, 1985, sec. 2.2 and 5.6), and a mesh that cannot resolve the contact
    spreads it over ``w ~ h``; both members, the pairs in parallel (pair compliance ``c_j``, load
    share ``s_j``: ``d(1 / sum 1/c_j) = sum s_j^2 dc_j``), the lever arm ``r = T / sum F_j``:
    ``4 (1 - nu^2) T sum s_j^2 / (pi E L r^2)``. ``rec``: an angle record (our coupled shares and
    forces)."""
    E, nu = design.material.youngs_modulus_Pa, design.material.poisson_ratio
    width = min(design.gear.face_width_pinion_m, design.gear.face_width_gear_m)
    torque, forces = rec["torque_N_m"], rec["force_ours_N"]
    lever = torque / sum(forces)
    shares = [f / sum(forces) for f in forces]
    return 4.0 * (1.0 - nu ** 2) * torque * sum(x * x for x in shares) / (math.pi * E * width * lever ** 2)


def load_runs(paths, design_name: str) -> dict:
    """{angle index: [run, ...]} of the records files ``paths`` of design ``design_name``, each run
    its angle record with ``file`` (the records file) added, in the order of ``paths``."""
    runs = {}
    for path in paths:
        data = json.loads(Path(path).read_text())
        if data["design"] != design_name:
            continue
        for rec in data["angles"]:
            runs.setdefault(int(rec["index"]), []).append(
                dict(rec, file=str(path), design_hash=data.get("design_hash"), overrides=data.get("overrides", [])))
    return runs


def check_same_model(runs) -> None:
    """Raise ValueError unless ``runs`` (one angle) differ in the size on the contact paths alone."""
    a = runs[0]
    for r in runs[1:]:
        bad = [k for k, v in SAME.items() if r.get(k, v) != a.get(k, v)] + [k for k in SAME_SIZES if r["sizes"][k] != a["sizes"][k]]
        bad += ["overrides"] if list(r["overrides"]) != list(a["overrides"]) else []
        bad += ["phi_deg"] if not math.isclose(r["phi_deg"], a["phi_deg"], abs_tol=1e-9) else []
        if bad:
            raise ValueError(f"angle {a['index']}: {r['file']} and {a['file']} differ in {', '.join(bad)}")


#: record size key, its MeshSizes field, ``validation.calculix_ltca`` option, option value per record value
SIZE_OPTIONS = (("band_m", "band", "--band-mm", 1e3), ("h_max_m", "h_max", "--size-max-mm", 1e3),
                ("growth", "growth", "--growth", 1.0))


def command(design_path, r, factor: float, defaults) -> str:
    """The ``validation.calculix_ltca`` options that give run ``r``'s CalculiX model at its angle;
    ``defaults``: :func:`default_sizes` of the design, whose band, far-field size and growth need no
    option."""
    sets = "".join(f" --set '{s}'" for s in r["overrides"])
    sizes = "".join(f" {opt} {scale * r['sizes'][key]:.6g}" for key, field, opt, scale in SIZE_OPTIONS
                    if not math.isclose(r["sizes"][key], getattr(defaults, field), rel_tol=1e-9))
    return (f"python -m validation.calculix_ltca {design_path}{sets} --index {r['index']} --factor {factor:g}"
            f"{sizes} --no-single --threads 1")


def angle_section(design_path, runs, defaults, assumed_order: float | None, slope: float) -> tuple[list, dict]:
    """Markdown lines of one angle and its summary (the extrapolation and the ratios); ``defaults``:
    :func:`default_sizes` of the design (its ``h_contact`` is the Hertz half-width b); ``slope``:
    :func:`unresolved_contact_slope` [rad] of the angle."""
    check_same_model(runs)
    b_m = defaults.h_contact
    theta0 = runs[0]["rotation_unloaded_rad"]
    used, seen = [], set()
    for r in runs:
        h = round(r["sizes"]["h_contact_m"], 12)
        if h not in seen:
            seen.add(h)
            used.append(r)
    distinct = sorted(used, key=lambda r: r["sizes"]["h_contact_m"])
    used = distinct[:3]
    latest = runs[-1]
    ours, indep = latest["rotation_ours_rad"], latest["rotation_ours_independent_rad"]
    spread = max(abs(r["rotation_ours_rad"] / ours - 1.0) for r in runs)
    a = runs[0]
    lines = [f"## Angle index {a['index']}: pinion at {a['phi_deg']:.3f} deg, pairs {a['labels']}, "
             f"{a['torque_N_m']:g} N m", "",
             "| h on the paths [mm] | h / Hertz half-width (`--factor`) | DOFs | CalculiX rotation [urad] "
             "| CalculiX / ours coupled | wall (CPU) [s] | in the extrapolation | records |",
             "|---|---|---|---|---|---|---|---|"]
    for r in sorted(runs, key=lambda r: -r["sizes"]["h_contact_m"]):
        h = r["sizes"]["h_contact_m"]
        lines.append(f"| {1e3 * h:.3f} | {h / b_m:.2f} | {r['ccx']['dofs']} | {1e6 * r['rotation_ccx_rad']:.2f} "
                     f"| {(r['rotation_ccx_rad'] - theta0) / (ours - theta0):.4f} "
                     f"| {r['ccx']['ccx_s']:.0f} ({r['ccx']['ccx_cpu_s']:.0f}) | {'yes' if r in used else 'no'} "
                     f"| {Path(r['file']).relative_to(ROOT) if Path(r['file']).is_relative_to(ROOT) else r['file']} |")
    hs = [r["sizes"]["h_contact_m"] for r in used]
    fs = [r["rotation_ccx_rad"] - theta0 for r in used]
    summary = dict(index=a["index"], phi_deg=a["phi_deg"], n=len(used), ours=ours, indep=indep, theta0=theta0)
    lines += ["", "Commands that build each run's CalculiX model (with `--out DIR --stem NAME`, the records copied "
              "to the file listed; a run made by `--angles 2` without `--no-single` has the same all-pairs model):", ""]
    lines += [f"    {command(design_path, r, r['sizes']['h_contact_m'] / b_m, defaults)}"
              for r in sorted(runs, key=lambda r: -r["sizes"]["h_contact_m"])]
    lines.append("")
    sz = a["sizes"]
    lines.append(f"- off the paths, every run: band half-width {1e3 * sz['band_m']:g} mm, far field "
                 f"{1e3 * sz['h_max_m']:g} mm, growth {sz['growth']:g} (the design's: {1e3 * defaults.band:g} mm, "
                 f"{1e3 * defaults.h_max:g} mm, {defaults.growth:g}); the extrapolation is to h -> 0 with these "
                 "fixed, and carries their error")
    if len(used) < 2:
        lines.append(f"One size only: no extrapolation. Ours coupled {1e6 * ours:.2f} urad.")
        return lines + [""], summary
    lines.append(f"- CalculiX's last refinement (h {1e3 * hs[1]:.3f} -> {1e3 * hs[0]:.3f} mm) changed its rotation "
                 f"by {1e6 * (fs[0] - fs[1]):+.2f} urad ({100 * (fs[0] / fs[1] - 1):+.2f} %); ours coupled "
                 f"{1e6 * ours:.2f} urad is {(ours - theta0) / fs[0]:.4f} of the finest CalculiX rotation")
    seen_slopes = [(fs[k] - fs[k + 1]) / math.log(hs[k + 1] / hs[k]) for k in range(len(hs) - 1)]
    lines.append(f"- CalculiX's rise per unit ln(1/h), finest first: {_join(seen_slopes)} urad; a contact "
                 f"narrower than the elements gives {1e6 * slope:.2f} urad "
                 "(`unresolved_contact_slope`: the Hertz line contact's logarithm, sizes h > 2b)")
    lines.append(f"- ours coupled {1e6 * ours:.2f} urad, independent teeth {1e6 * indep:.2f} urad"
                 + (f" (the records' ours agree within {100 * spread:.3f} %)" if len(runs) > 1 else ""))
    unresolved = seen_slopes[0] / slope
    room = (ours - theta0) / (1.0 - TOLERANCE) - fs[0]
    h_room = hs[0] * math.exp(-room / slope)
    lines.append(f"- the finest refinement rises at {unresolved:.2f} of the unresolved-contact rate"
                 + (f" (>= {UNRESOLVED_FRACTION:g}: the contact is not resolved, the rotation goes on rising)"
                    if unresolved >= UNRESOLVED_FRACTION else "")
                 + f"; ours coupled stays within {100 * TOLERANCE:.0f} % while CalculiX rises by at most "
                 f"{1e6 * room:.2f} urad more ({100 * room / fs[0]:+.2f} %), which that rate reaches at "
                 f"h = {1e3 * h_room:.3f} mm ({h_room / b_m:.2f} b)")
    summary.update(unresolved=unresolved)
    if len(distinct) > 3:
        triples = [distinct[k:k + 3] for k in range(len(distinct) - 2)]
        lines.append("- observed order of each three consecutive sizes, finest first: " + ", ".join(
            f"{1e3 * t[0]['sizes']['h_contact_m']:.3f}-{1e3 * t[2]['sizes']['h_contact_m']:.3f} mm: "
            f"{observed_order([r['sizes']['h_contact_m'] for r in t], [r['rotation_ccx_rad'] for r in t]):.3f}"
            for t in triples) + " (nan: none positive)")
    if len(used) == 3:
        res = richardson(hs, fs, min_order=MIN_ORDER)
        how = "observed from the three sizes"
    elif assumed_order is not None:
        res = richardson(hs, fs, order=assumed_order)
        how = f"assumed: the order observed at the other angle ({assumed_order:.3f}); GCI safety factor 3"
    else:
        lines += ["- two sizes, and no order observed at another angle to assume: no extrapolation, no verdict", ""]
        return lines, summary
    summary.update(res=res)
    if not res.asymptotic:
        lines += [f"- Richardson: {res.note}; no extrapolated rotation, no verdict", ""]
        return lines, summary
    f0 = res.extrapolated + theta0
    r_c, r_i = (ours - theta0) / res.extrapolated, (indep - theta0) / res.extrapolated
    summary.update(f0=f0, ratio=r_c, ratio_indep=r_i)
    lines += [f"- order p = {res.order:.3f} ({how})",
              f"- extrapolated CalculiX rotation {1e6 * f0:.2f} urad; GCI of the finest mesh "
              f"{100 * res.gci_fine:.2f} % (band {1e6 * (res.error_band[0] + theta0):.2f} .. "
              f"{1e6 * (res.error_band[1] + theta0):.2f} urad)",
              f"- ours coupled / extrapolated CalculiX = {r_c:.4f}, independent / extrapolated = {r_i:.4f}",
              ("- no verdict, the contact not resolved (above); as a fit: " if unresolved >= UNRESOLVED_FRACTION
               else "- verdict: ")
              + f"ours coupled is {'within' if abs(r_c - 1) <= TOLERANCE else 'NOT within'} "
              f"{100 * TOLERANCE:.0f} % of CalculiX's extrapolated rotation ({100 * (r_c - 1):+.2f} %)"
              + f"; of every rotation in the finest mesh's GCI band: "
              f"{'yes' if all(abs((ours - theta0) / x - 1) <= TOLERANCE for x in res.error_band) else 'no'}"]
    if res.order_assumed:
        alt = [richardson(hs, fs, order=p) for p in ORDER_BAND]
        lines.append("- the extrapolation at other assumed orders: "
                     + ", ".join(f"p = {p:g}: {1e6 * (x.extrapolated + theta0):.2f} urad (ours / it "
                                 f"{(ours - theta0) / x.extrapolated:.4f})" for p, x in zip(ORDER_BAND, alt)))
    return lines + [""], summary


def _join(values_rad) -> str:
    return " / ".join(f"{1e6 * v:.2f}" for v in values_rad)


def report(design_path, paths) -> str:
    """results/validation/calculix_ltca_convergence.md of the design file ``design_path`` from the
    records files ``paths``."""
    design = load_design(design_path)
    defaults = default_sizes(design)
    b_m = defaults.h_contact
    runs = load_runs(paths, design.name)
    if not runs:
        raise ValueError(f"no records of {design.name} in {', '.join(map(str, paths))}")
    head = [f"# CalculiX on the whole mesh, mesh convergence: {design.name} (issue 19, item 6)", "",
            "CalculiX's pinion rotation under the design torque (validation.calculix_ltca: every pair at the "
            "angle in contact in one CalculiX 2.20 model of the multi-tooth bodies) on a sequence of element "
            "sizes h on the contact paths (everything else the same), extrapolated to h -> 0 by Richardson "
            "(observed order from three sizes, refinement ratios not constant) with Roache's grid convergence "
            "index (safety factor 1.25; 3 with an assumed order), validation/convergence.py; against our LTCA "
            "at the same angle, coupled (the design as it is) and with independent teeth. "
            f"The Hertz half-width b that `--factor` multiplies: {1e3 * b_m:.4f} mm (contact width 2b = "
            f"{2e3 * b_m:.3f} mm). Wall and CPU times as each run "
            "recorded them, on the machine it ran on (shared; the wall time is what the run waited). Generated "
            f"by `python -m validation.calculix_ltca_convergence {design_path}` from the records listed.", ""]
    sections, order = {}, None
    three = [i for i in sorted(runs) if len({round(r["sizes"]["h_contact_m"], 12) for r in runs[i]}) >= 3]
    for i in three + [i for i in sorted(runs) if i not in three]:
        sections[i] = angle_section(design_path, runs[i], defaults, order if i not in three else None,
                                    unresolved_contact_slope(design, runs[i][-1]))
        res = sections[i][1].get("res")
        if order is None and res is not None and res.asymptotic and not res.order_assumed:
            order = res.order
    body = [line for i in sorted(sections) for line in sections[i][0]]
    summaries = [sections[i][1] for i in sorted(sections)]
    verdict = ["## Summary", "",
               "| angle index | pinion angle [deg] | sizes | order | extrapolated CalculiX [urad] | GCI "
               "| ours coupled [urad] | ours independent [urad] | coupled / extrapolated | independent / extrapolated "
               "| within 2 % |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for s in summaries:
        res = s.get("res")
        if res is None or not res.asymptotic:
            verdict.append(f"| {s['index']} | {s['phi_deg']:.3f} | {s['n']} | "
                           f"{res.note if res else 'no extrapolation'} | | | {1e6 * s['ours']:.2f} "
                           f"| {1e6 * s['indep']:.2f} | | | no verdict |")
            continue
        if s["unresolved"] >= UNRESOLVED_FRACTION:
            within = f"no verdict: the finest step rises at {s['unresolved']:.2f} of the unresolved-contact rate"
        else:
            within = "yes" if abs(s["ratio"] - 1) <= TOLERANCE else "no"
        verdict.append(f"| {s['index']} | {s['phi_deg']:.3f} | {s['n']} | {res.order:.3f}"
                       f"{' (assumed)' if res.order_assumed else ''} | {1e6 * s['f0']:.2f} "
                       f"| {100 * res.gci_fine:.2f} % | {1e6 * s['ours']:.2f} | {1e6 * s['indep']:.2f} "
                       f"| {s['ratio']:.4f} | {s['ratio_indep']:.4f} "
                       f"| {within} |")
    return "\n".join(head + body + verdict) + "\n"


def default_records(design_name: str) -> list:
    """Every stored records file of the design's ``validation.calculix_ltca`` runs with the gear
    body as shipped (results/validation/calculix_ltca*/<design>*.json, the gear-independent
    diagnostic left out), sorted by path."""
    found = sorted((ROOT / "results" / "validation").glob(f"calculix_ltca*/{design_name}*.json"))
    return [p for p in found if "gear_independent" not in p.parent.name]


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m validation.calculix_ltca_convergence",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("design", help="design file (TOML)")
    p.add_argument("--records", nargs="*", help="records files of validation.calculix_ltca runs (default: "
                   "results/validation/calculix_ltca*/<design>*.json but the gear-independent ones)")
    p.add_argument("--out", default=str(ROOT / "results" / "validation" / "calculix_ltca_convergence.md"))
    args = p.parse_args(sys.argv[1:] if argv is None else argv)
    name = load_design(args.design).name
    paths = args.records if args.records else default_records(name)
    write_text(Path(args.out), report(args.design, paths))
    print(f"written: {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
