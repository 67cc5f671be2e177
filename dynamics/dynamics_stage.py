"""Stage 'dynamics': the lumped-mass gear-pair model by RK4, in three readings of the paper.

(a) as-printed, (b) physical (the design's [dynamics] choices; the default and the top level of
summary.json), (c) paper-reporting (the NOTES.md reading that reproduces the paper's numbers).
See docs/dynamics.md.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from design.errors import DesignError
from excitation.fourier import evaluate
from excitation.results import ExcitationResult
from runner.atomic import write_json, write_text

from dynamics import design_model as dm
from dynamics import model as mdl
from dynamics import paper_values
from dynamics import plots
from dynamics import readings as R
from dynamics.case_response import CaseResponse
from dynamics.multi_dof import dynamics_part as multi_dof
from dynamics.response import run_case, run_cases
from dynamics.results import DynamicsResult, SourceComparison

#: scalar headline keys copied into summary.json (SI, unit-suffixed)
HEADLINE_KEYS = (
    "x_rms_m", "F_rms_N", "F_max_N", "F_mean_N", "x_mean_m", "x_max_m", "x_min_m", "elastic_force_rms_N",
    "dynamic_factor", "contact_loss_fraction", "back_side_contact_fraction", "impacts_per_mesh_period",
    "rms_window_t_start_s", "rms_window_t_end_s",
    "x_rms_startup_inclusive_m", "F_rms_startup_inclusive_N", "F_max_startup_inclusive_N",
    "contact_loss_fraction_startup_inclusive", "impacts_per_mesh_period_startup_inclusive",
    "static_load_N", "static_deflection_m", "static_equilibrium_m", "equivalent_mass_kg",
    "natural_frequency_Hz", "mesh_frequency_Hz", "damping_ratio", "damping_N_s_per_m",
    "step_s", "duration_s", "backlash_crossings_located", "reading", "force_definition", "start",
)


def run_reading(reading: R.Reading) -> CaseResponse:
    """run_case with histories and the Poincare section."""
    return run_case(reading, history=True, poincare=True)


def _problem(exc: Exception) -> str:
    return f"[dynamics] the model built from [dynamics], [load] and [excitation] is not usable: {exc}"


def sdof_problems(design) -> list:
    """The SDOF model's step check before any work (paper-table2 k(t); with FE stiffness the same
    check runs in :func:`compute` once k(t) is known)."""
    if design.excitation.stiffness_source == "paper-table2":
        return dm.step_limit_problems(design, float(design.excitation.table2_a_N_per_m[0]))
    return []


def preflight(design) -> None:
    """Reject a time step above a tenth of the natural period before any work: of the SDOF model and,
    when the design asks for it, of the multi-DOF model (its shortest period)."""
    problems = sdof_problems(design) + multi_dof.preflight_problems(design)
    if problems:
        raise DesignError(design.path, problems)


def build_readings(design, excitation: ExcitationResult) -> dict:
    """The three readings for the design; a DesignError names the [dynamics] key if they are unusable."""
    problems = dm.step_limit_problems(design, float(np.asarray(excitation.a_N_per_m)[0]), excitation)
    if problems:
        raise DesignError(design.path, problems)
    try:
        readings = dm.design_readings(design, excitation)
        for r in readings.values():
            mdl.validate_settings(r.settings, r.model)
    except ValueError as exc:
        raise DesignError(design.path, [_problem(exc)]) from exc
    return readings


def source_comparison(design, excitation: ExcitationResult, fe_physical: CaseResponse) -> list[SourceComparison]:
    """FE-derived k(t) against the paper's Table 2, both run in the physical reading.

    Returns one :class:`dynamics.results.SourceComparison` per source: mean stiffness,
    peak-to-peak ripple, x_rms, F_rms (SI).
    """
    dy = design.dynamics
    # Table 2 belongs to the paper's lever arms R1 = 15.59 mm, R2 = 71.01 mm ([dynamics] base_radius_*)
    table2 = dataclasses.replace(excitation, a_N_per_m=np.asarray(excitation.table2_a_N_per_m),
                                 b_N_per_m=np.asarray(excitation.table2_b_N_per_m),
                                 lever_arm_pinion_m=dy.base_radius_pinion_m, lever_arm_gear_m=dy.base_radius_gear_m)
    t2_physical = run_case(build_readings(design, table2)[R.PHYSICAL])
    rows = []
    for source, exc, out in (("fe", excitation, fe_physical), ("paper-table2", table2, t2_physical)):
        k = evaluate(exc.a_N_per_m, exc.b_N_per_m, np.asarray(excitation.phase_rad))
        R1 = float(exc.lever_arm_pinion_m)
        rows.append(SourceComparison(source=source, stiffness_mean_N_per_m=float(np.asarray(exc.a_N_per_m)[0]),
                                     stiffness_ripple_N_per_m=float(k.max() - k.min()), lever_arm_pinion_m=R1,
                                     torsional_stiffness_mean_N_m_per_rad=float(np.asarray(exc.a_N_per_m)[0]) * R1 ** 2,
                                     x_rms_m=out.x_rms_m, F_rms_N=out.F_rms_N, F_max_N=out.F_max_N))
    return rows


def source_comparison_markdown(rows) -> str:
    lines = ["# Dynamics from the FE stiffness against the paper's Table 2 (physical reading)", "",
             "Each source with its own lever arm R1 (x is measured along the line of action the stiffness is "
             "defined on); the torsional stiffness k R1^2 compares the two on the same footing.", "",
             "| stiffness source | R1 (mm) | mean k (N/m) | k R1^2 (N m/rad) | ripple p-p (N/m) | x_rms (mm) | F_rms (N) | F_max (N) |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r.source} | {r.lever_arm_pinion_m * 1e3:.3f} | {r.stiffness_mean_N_per_m:.4e} "
                     f"| {r.torsional_stiffness_mean_N_m_per_rad:.4e} | {r.stiffness_ripple_N_per_m:.4e} "
                     f"| {r.x_rms_m * 1e3:.5f} | {r.F_rms_N:.5g} | {r.F_max_N:.5g} |")
    return "\n".join(lines) + "\n"


def compute(design, inputs, ctx) -> DynamicsResult:
    readings = build_readings(design, inputs["excitation"])
    # the multi-DOF model (if the design asks for it) is built and its step checked before any run
    setup = multi_dof.prepare(design, inputs["excitation"], inputs.get("tca"), readings[R.PHYSICAL])
    names = list(readings)
    # milliseconds each: on threads of this process, not through the run's executor (run_cases)
    outs = run_cases(run_reading, [readings[n] for n in names], getattr(ctx, "jobs", 1))
    md = None
    if setup is not None:
        ctx.log(f"multi-DOF model: {setup.model.n_dofs} coordinates, {setup.geometry.source}")
        md = multi_dof.compute(setup, readings[R.PHYSICAL], design.dynamics.model == "multi-dof",
                               design.canonical("bearings"))
    comparison = None
    if design.excitation.stiffness_source == "fe":
        comparison = source_comparison(design, inputs["excitation"], outs[names.index(R.PHYSICAL)])
    R1, R2 = dm.lever_arms(design, inputs["excitation"])
    return DynamicsResult(
        source_comparison=comparison,
        reading_order=names,
        readings=dict(zip(names, outs)),
        descriptions={n: readings[n].description for n in names},
        force_meaning={n: dm.FORCE_MEANING[readings[n].settings.force_definition] for n in names},
        half_backlash_m={n: readings[n].model.half_backlash_m for n in names},
        paper_x_rms_m=paper_values.HEADLINE["x_rms_m"], paper_F_rms_N=paper_values.HEADLINE["F_rms_N"],
        lever_arm_pinion_m=R1, lever_arm_gear_m=R2,
        # the pinion's static rotation under T1 with the gear held: x0 / R1 = T1 / (k_mean R1^2)
        static_pinion_rotation_rad=mdl.static_deflection_m(readings[R.PHYSICAL].model)
        / readings[R.PHYSICAL].model.radius_pinion_m,
        stiffness_mean_N_per_m=float(np.asarray(inputs["excitation"].a_N_per_m)[0]),
        multi_dof=md,
    )


def _headline(result, name):
    out = result.readings[name]
    h = {k: getattr(out, k) for k in HEADLINE_KEYS}
    h["force_reported"] = result.force_meaning[name]
    h["description"] = result.descriptions[name]
    h["x_rms_vs_paper_relative"] = out.x_rms_m / result.paper_x_rms_m - 1.0
    h["F_rms_vs_paper_relative"] = out.F_rms_N / result.paper_F_rms_N - 1.0
    return h


def nest_readings(result, per_reading) -> dict:
    """``per_reading(result, name)`` of the physical reading at the top level, the other
    readings nested under their names, and the list of readings (the summary.json layout of
    the dynamics and sensitivity stages)."""
    s = per_reading(result, R.PHYSICAL)
    for name in result.reading_order:
        if name != R.PHYSICAL:
            s[name] = per_reading(result, name)
    s["readings"] = list(result.reading_order)
    return s


def summary(result) -> dict:
    """summary.json: the physical reading at the top level, the other readings nested by name; the
    multi-DOF model (if run) nested under "multi_dof", and at the top level instead of the physical
    reading (then nested under "physical") when it is the headline ([dynamics] model = "multi-dof")."""
    s = nest_readings(result, _headline)
    s["paper_reported"] = {"x_rms_m": result.paper_x_rms_m, "F_rms_N": result.paper_F_rms_N}
    R1, R2 = result.lever_arm_pinion_m, result.lever_arm_gear_m
    s.update(lever_arm_pinion_m=R1, lever_arm_gear_m=R2,
             torsional_stiffness_mean_N_m_per_rad=result.stiffness_mean_N_per_m * R1 ** 2,
             static_pinion_rotation_rad=result.static_pinion_rotation_rad)
    md = result.multi_dof
    s["model"] = "multi-dof" if md is not None and md.headline else "sdof"
    if md is not None:
        s["multi_dof"] = multi_dof.summary(md)
        if md.headline:
            physical = _headline(result, R.PHYSICAL)
            for k in physical:
                s.pop(k, None)
            s[R.PHYSICAL] = physical
            s.update(s["multi_dof"])
    return s


def comparison_markdown(result) -> str:
    """paper_comparison.md: each reading's headline numbers against the paper's Section 4.3."""
    px, pF = result.paper_x_rms_m, result.paper_F_rms_N
    lines = [
        "# Dynamic response: the three readings against the paper",
        "",
        f"Paper (Section 4.3, 2000 r/min): x_rms = {px * 1e3:.5f} mm, F_rms = {pF:.4e} N "
        "(window and force definition not stated).",
        "",
        "| reading | x_rms (mm) | vs paper | F_rms (N) | vs paper | F_max (N) | contact loss | impacts / mesh period "
        "| RMS window (s) | reported force |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name in result.reading_order:
        o = result.readings[name]
        lines.append(
            f"| {name} | {o.x_rms_m * 1e3:.5f} | {100 * (o.x_rms_m / px - 1):+.2f} % | {o.F_rms_N:.4e} "
            f"| {100 * (o.F_rms_N / pF - 1):+.2f} % | {o.F_max_N:.4e} | {100 * o.contact_loss_fraction:.1f} % "
            f"| {o.impacts_per_mesh_period:.3g} | {o.rms_window_t_start_s:g}..{o.rms_window_t_end_s:g} "
            f"| {result.force_meaning[name]} |")
    lines += ["", "Start-up included (0 .. end of run):", "",
              "| reading | x_rms (mm) | F_rms (N) | F_max (N) | contact loss |", "|---|---|---|---|---|"]
    for name in result.reading_order:
        o = result.readings[name]
        lines.append(f"| {name} | {o.x_rms_startup_inclusive_m * 1e3:.5f} | {o.F_rms_startup_inclusive_N:.4e} "
                     f"| {o.F_max_startup_inclusive_N:.4e} | {100 * o.contact_loss_fraction_startup_inclusive:.1f} % |")
    lines += ["", "Readings:", ""]
    for name in result.reading_order:
        o = result.readings[name]
        lines.append(f"- **{name}**: {result.descriptions[name]}. Damping ratio {o.damping_ratio:.3g} "
                     f"(c = {o.damping_N_s_per_m:.4g} N s/m), static load {o.static_load_N:.5g} N, "
                     f"static deflection {o.static_deflection_m * 1e6:.4g} um.")
    lines += [
        "",
        "Reference figures of NOTES.md for the paper's own pair: as printed over 1 s from rest "
        "x_rms = 0.0813 mm, F_rms = 16.4 kN, out of contact 81 %; physical (damping ratio 0.02-0.1, F0 = 6414 N) "
        "steady x = b + 5.93 um with about 1.15 um ripple, F_rms about 6.5 kN, F_max about 7.9 kN, no contact loss; "
        "paper-reporting x_rms = 0.11990 mm, F_rms = 1.3100e5 N.",
        "",
        "Only reading (c) reproduces the paper, and only because its reported 'force' is k(t) x(t), which "
        "is mostly k b (about 20 times the real load). Reading (b) is the physically meaningful result.",
        "",
    ]
    return "\n".join(lines)


def _write_history(out, path_stem):
    h, p = out.history, out.poincare
    np.savez_compressed(f"{path_stem}.npz", t_s=h["t_s"], x_m=h["x_m"], v_m_per_s=h["v_m_per_s"], F_N=h["F_N"],
                        elastic_force_N=h["elastic_force_N"], poincare_t_s=p["t_s"], poincare_x_m=p["x_m"],
                        poincare_v_m_per_s=p["v_m_per_s"])
    cols = np.column_stack([h[k] for k in ("t_s", "x_m", "v_m_per_s", "F_N", "elastic_force_N")]).astype(float)
    with open(f"{path_stem}.csv", "w", newline="") as fh:
        fh.write("t_s,x_m,v_m_per_s,F_N,elastic_force_N\r\n")          # csv.writer's line ends, as before
        fh.write(("%.7e,%.9e,%.9e,%.9e,%.9e\r\n" * len(cols)) % tuple(cols.ravel()))


def _figures(result, name, outdir):
    o = result.readings[name]
    h, p = o.history, o.poincare
    t, x, v, F = h["t_s"], h["x_m"], h["v_m_per_s"], h["F_N"]
    T_mesh = 1.0 / o.mesh_frequency_Hz
    w0, w1 = o.rms_window_t_start_s, o.rms_window_t_end_s
    zoom = (w1 - min(10 * T_mesh, 0.5 * (w1 - w0)), w1)   # last 10 mesh periods, at most half the window
    startup_end = w0 if w0 > 0 else None
    flabel = "k x" if o.force_definition == mdl.FORCE_STIFFNESS_TIMES_DISPLACEMENT else "F"
    b = result.half_backlash_m[name]
    sel = (t >= w0) & (t <= w1)
    psel = (p["t_s"] >= w0) & (p["t_s"] <= w1)
    plots.plot_time_history(t, x, F, outdir / f"{name}_time_history.png", steady_window_s=zoom,
                            startup_end_s=startup_end, force_label=flabel)
    plots.plot_phase_portrait(x[sel], v[sel], outdir / f"{name}_phase_portrait.png", p["x_m"][psel],
                              p["v_m_per_s"][psel], b)
    plots.plot_spectrum(t, x, outdir / f"{name}_spectrum_x.png", o.mesh_frequency_Hz, window_s=(w0, w1),
                        natural_frequency_Hz=o.natural_frequency_Hz, n_orders=12, label="x (m)")
    plots.plot_spectrum(t, F, outdir / f"{name}_spectrum_F.png", o.mesh_frequency_Hz, window_s=(w0, w1),
                        natural_frequency_Hz=o.natural_frequency_Hz, n_orders=12, label=f"{flabel} (N)")
    skip = int(math.ceil(w0 / T_mesh - 1e-9))
    plots.plot_poincare(p["x_m"], p["v_m_per_s"], outdir / f"{name}_poincare.png", skip=skip)


def write(result, outdir, design):
    write_json(outdir / "summary.json", summary(result))
    write_text(outdir / "paper_comparison.md", comparison_markdown(result))
    if result.source_comparison:
        write_text(outdir / "source_comparison.md", source_comparison_markdown(result.source_comparison))
    for name in result.reading_order:
        _write_history(result.readings[name], outdir / f"history_{name}")
        _figures(result, name, outdir)
    if result.multi_dof is not None:
        multi_dof.write(result.multi_dof, result.readings[R.PHYSICAL], outdir, result.multi_dof.pinion_speed_rpm)
