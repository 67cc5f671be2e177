"""Stage 'stiffness': single-pair mesh stiffness K = F / delta at the FE positions.

Items (each cached on its own, so an interrupted run resumes):
1-2. ``body-pinion``, ``body-gear``: mesh, clamp (pinion bore on the rigid hub, gear rim),
     factorise, influence solves for the candidate flank nodes along the whole path;
3.   ``pos-NNN``: one contact solve per position (rigid placement, analytic gaps, torque);
4-5. ``fields-pinion``, ``fields-gear``: displacement / von Mises of every position (VTU).

See fem/single_pair.py for the formulation and docs/fem.md for its validation; fem/problem.py for the
sizes, fem/sizing.py for the input guard, fem/output.py for the files.
"""
from __future__ import annotations

import numpy as np

from analytic.fe_references import transverse_per_face_width
from analytic.references import for_pair, zone_ratios
from geometry.tooth_pair import EDGE_CONTACT_FRACTION
from geometry.tooth_pair import rows
from runner.atomic import write_json

from fem import single_pair as MS
from fem import output, sizing
from fem.mesh import MeshingError
from fem.position import PositionSolution
from fem.results import MeshSizes, StiffnessResult
from fem.problem import (GRID_SPACING_FACTOR, N_SUB, candidate_radius, fe_positions, pair_of, path_and_spec, position_surfaces, reach)


def preflight(design):
    """Refuse [mesh] / [fe] input that cannot work, before any meshing (fem/sizing.py)."""
    sizing.check(design)


# ------------------------------------------------------------------ items (top-level, picklable)


def body_item(args: dict) -> dict:
    """Item 'body-<member>': mesh + factorisation + flank influence solves."""
    return MS.prepare_body(args["pair"], args["which"], args["path"], args["spec"], args["E"], args["nu"],
                           args["candidate_radius"], solver=args.get("solver", "pardiso"),
                           near_field=args.get("near_field", "fe"), sections=args.get("sections"))


def position_item(args: dict) -> PositionSolution:
    """Item 'pos-NNN': one contact solve."""
    return MS.solve_position(args["pair"], args["phi"], args["s1"], args["s2"], args["torque"], args["E"],
                             args["nu"], args["spacing"], n_sub=N_SUB, max_iter=args.get("max_iter", 60),
                             state=args.get("state"), near_field=args.get("near_field", "fe"))


def fields_item(args: dict) -> dict:
    """Item 'fields-<member>': displacement and von Mises of every position."""
    return MS.body_fields(args["body"], args["loads"], args["E"], args["nu"], solver=args.get("solver", "pardiso"))


def compute(design, inputs, ctx) -> StiffnessResult:
    tca_r = inputs.get("tca")
    pair = pair_of(design, tca_r)
    phi_fe = fe_positions(design, pair, tca_r)
    E, nu = design.material.youngs_modulus_Pa, design.material.poisson_ratio
    T = design.load.torque_pinion_N_m
    _, paths, spec, ext, F_nom = path_and_spec(design, pair, phi_fe)
    cand = candidate_radius(ext, spec)
    ctx.log(f"h on the path {spec.h_contact * 1e3:.3f} mm, band {spec.band * 1e3:.2f} mm, "
            f"{len(phi_fe)} positions, nominal force {F_nom:.0f} N")
    solver = design.fe.solver
    # the solids from the tca stage's own tooth sections, where its gear type keeps them (the same
    # numbers: the gear's take 8 s to compute)
    sections = (tca_r.sections if tca_r is not None else None) or {}
    try:
        bodies = ctx.map_items(body_item, [dict(pair=pair, which=w, path=paths[w], spec=spec, E=E, nu=nu,
                                                candidate_radius=cand, solver=solver, near_field=design.fe.near_field,
                                                sections=sections.get(w))
                                           for w in ("pinion", "gear")],
                               keys=["body-pinion", "body-gear"], desc="mesh, factorise, influence")
    except MeshingError as exc:
        raise sizing.meshing_failed(design, spec, exc) from None
    # the unloaded contact at the FE positions, as the contact analysis found it
    cs = tca_r.fe_contact_states if tca_r else pair.contact_states(phi_fe)
    beyond = reach(pair, cs, F_nom, E, nu)
    spacing = GRID_SPACING_FACTOR * spec.h_contact
    items = []
    for i, p in enumerate(phi_fe):
        s1, s2 = position_surfaces(bodies, cs, i, cand, beyond[i])
        items.append(dict(pair=pair, phi=float(p), state=rows(cs, [i]), torque=T, E=E, nu=nu, spacing=spacing,
                          max_iter=design.fe.max_active_set_iterations, s1=s1, s2=s2,
                          near_field=design.fe.near_field))
    pos = ctx.map_items(position_item, items, keys=[f"pos-{i:03d}" for i in range(len(items))],
                        desc="contact positions")
    light = [{k: v for k, v in bd.items() if k != "surface"} for bd in bodies]
    fields = ctx.map_items(fields_item, [dict(body=light[0], loads=[r.loads_pinion for r in pos], E=E, nu=nu,
                                              solver=solver),
                                         dict(body=light[1], loads=[r.loads_gear for r in pos], E=E, nu=nu,
                                              solver=solver)],
                           keys=["fields-pinion", "fields-gear"], desc="fields for VTU")
    arr = lambda k, dt=float: np.array([getattr(r, k) for r in pos], dtype=dt)
    in_contact = arr("n_active", int) > 0
    K = np.where(in_contact, arr("K_N_per_m"), 0.0)
    return StiffnessResult(
        phi_rad=np.asarray(phi_fe, float), K_N_per_m=K, delta_m=arr("delta_m"), F_N=arr("F_N"),
        rotation_rad=arr("rotation_rad"), contact_area_m2=arr("contact_area_m2"),
        max_pressure_Pa=arr("max_pressure_Pa"), iterations=arr("iterations", int), in_contact=in_contact,
        ellipse_a_m=arr("ellipse_a_m"), ellipse_b_m=arr("ellipse_b_m"), pfit_p0_Pa=arr("pfit_p0_Pa"),
        hertz_a_m=arr("hertz_a_m"), hertz_b_m=arr("hertz_b_m"), hertz_p0_Pa=arr("hertz_p0_Pa"),
        lever_arm_m=arr("lever_arm_m"), torque_N_m=arr("torque_N_m"), n_active=arr("n_active", int),
        n_cells=arr("n_cells", int), contact_on_border=arr("contact_on_border", bool),
        contact_point_m=np.array([r.contact_point_m for r in pos]), solve_s=arr("solve_s"),
        mesh=MeshSizes(h_contact_m=spec.h_contact, band_m=spec.band, h_max_m=spec.h_max, growth=spec.growth),
        bodies=[dict(which=bd["which"], doflocs=bd["doflocs"], t=bd["t"], quality=bd["quality"],
                     timing=bd["timing"], n_dofs=bd["n_dofs"]) for bd in bodies],
        pressure_nodes=[(r.pressure_nodes_pinion, r.pressure_nodes_gear) for r in pos],
        fields=fields, geometry=dict(tca_r.geometry) if tca_r else None,
        gear_type=tca_r.gear_type if tca_r else pair.gear_type,
        transmission_error_rad=np.asarray(cs.transmission_error, float),
        references=_references(pair, phi_fe, design),
        ellipse_cut_fraction=np.asarray(tca_r.fe_ellipse_cut_fraction, float) if tca_r else None,
        surfaces=tuple(bd["surface"] for bd in bodies), candidate_radius_m=float(cand), grid_spacing_m=float(spacing),
    )


def _references(pair, phi_fe, design):
    """The gear type's analytic references at the FE positions (analytic.references; {} if none)."""
    return for_pair(pair, phi_fe, design.material.youngs_modulus_Pa, design.material.poisson_ratio,
                    design.load.torque_pinion_N_m)


def _reference_summary(r) -> dict:
    """The FE against the references: c' (the maximum single-pair K) on ISO 6336's footing, and the
    potential-energy single-pair curve zone by zone."""
    refs = r.references
    out = {}
    iso = refs.get("iso6336")
    if iso:
        on = r.in_contact
        i = int(np.argmax(np.where(on, r.K_N_per_m, -np.inf)))
        c = transverse_per_face_width(r.K_N_per_m[i], abs(r.lever_arm_m[i]), iso["base_radius_pinion_m"],
                                      iso["face_width_m"])
        out.update(single_stiffness_c_prime_N_per_mm_um=c,
                   single_stiffness_c_prime_iso6336_N_per_mm_um=iso["c_prime_N_per_mm_um"],
                   single_stiffness_c_prime_fe_over_iso6336=c / iso["c_prime_N_per_mm_um"],
                   iso6336_inputs=iso["inputs"])
    pe = refs.get("potential_energy")
    if pe:
        K_fe = np.where(r.in_contact, r.K_N_per_m, np.nan)
        zones = zone_ratios(r.phi_rad, K_fe, pe["K_N_per_m"], pe["zones"])
        wb = pe.get("weber_banaschek")
        if wb:
            out["single_pair_fe_over_potential_energy_weber_banaschek"] = zone_ratios(
                r.phi_rad, K_fe, wb["K_N_per_m"], pe["zones"])
        out.update(single_pair_fe_over_potential_energy=zones,
                   potential_energy_compliance_shares_pitch_point=pe["shares_at_pitch_point"],
                   potential_energy_bore_radius_m=list(pe["bore_radius_m"]))
    return out


# ------------------------------------------------------------------ outputs


def summary(r) -> dict:
    K = r.K_N_per_m[r.in_contact]
    b = r.bodies
    return dict(**_reference_summary(r),
        positions=int(len(r.phi_rad)), positions_in_contact=int(r.in_contact.sum()),
        stiffness_mean_N_per_m=float(np.mean(K)) if K.size else float("nan"),
        stiffness_min_N_per_m=float(np.min(K)) if K.size else float("nan"),
        stiffness_max_N_per_m=float(np.max(K)) if K.size else float("nan"),
        deflection_mean_m=float(np.nanmean(r.delta_m)),
        lever_arm_mean_m=float(np.nanmean(np.abs(r.lever_arm_m))), normal_force_mean_N=float(np.mean(r.F_N[r.in_contact])) if K.size else 0.0,
        max_pressure_Pa=float(np.max(r.max_pressure_Pa)), contact_area_mean_m2=float(np.mean(r.contact_area_m2)),
        active_set_iterations_max=int(np.max(r.iterations)),
        contact_element_size_m=r.mesh.h_contact_m, refined_band_m=r.mesh.band_m,
        dofs_pinion=int(b[0]["n_dofs"]), dofs_gear=int(b[1]["n_dofs"]),
        min_sicn_pinion=b[0]["quality"]["min_sicn"], min_sicn_gear=b[1]["quality"]["min_sicn"],
        # guaranteed lower bound of det J / det J_straight over every element, after the P2 repair
        min_jacobian_ratio_pinion=b[0]["quality"]["jacobian_ratio_min"],
        min_jacobian_ratio_gear=b[1]["quality"]["jacobian_ratio_min"],
        edges_straightened_pinion=b[0]["quality"]["edges_straightened_for_validity"],
        edges_straightened_gear=b[1]["quality"]["edges_straightened_for_validity"],
        # the candidate flank nodes' largest distance from the analytic flank (the sag of the
        # flank facets the repair straightened; contact is located on them within it)
        contact_flank_offset_max_m_pinion=b[0]["quality"]["contact_flank_offset_max_m"],
        contact_flank_offset_max_m_gear=b[1]["quality"]["contact_flank_offset_max_m"],
        mesh_time_s=float(b[0]["timing"]["mesh_s"] + b[1]["timing"]["mesh_s"]),
        factorise_time_s=float(b[0]["timing"]["assemble_factorise_s"] + b[1]["timing"]["assemble_factorise_s"]),
        influence_time_s=float(b[0]["timing"]["influence_s"] + b[1]["timing"]["influence_s"]),
        position_time_mean_s=float(np.mean(r.solve_s)),
        positions_edge_contact=(int(np.sum(r.ellipse_cut_fraction > EDGE_CONTACT_FRACTION))
                                if r.ellipse_cut_fraction is not None else None),
    )


def write(result, outdir, design):
    r = result
    s = summary(r)
    write_json(outdir / "summary.json", s)
    output.write_files(r, s, outdir)
