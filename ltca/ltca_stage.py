"""Stage 'ltca': the loaded tooth contact analysis of the whole mesh.

At every pinion angle of one mesh period (of one pinion revolution when [errors] are set) and
every torque of ``[ltca] torque_factors``, all tooth pairs that can touch are solved together
(:mod:`ltca.mesh_contact`): loaded transmission error, load of each pair, contact pressure,
contact area, and the secant and tangent mesh stiffness.

Items: the contact cells of the reference pair at every angle of one lattice over the engagement
(:mod:`ltca.lattice`, :mod:`ltca.cells`), on the stiffness stage's bodies (their candidate flank
surfaces and influence solves: nothing is meshed or factorised again), cached by content so that
a change of the modifications, errors or torques reuses them; the coupling of neighbouring
teeth through the bodies (:mod:`ltca.coupling`).
"""
from __future__ import annotations

import math
import time

import numpy as np

from design.errors import DesignError
from excitation import comprehensive_stiffness
from fem.problem import reach
from geometry import gear_types
from geometry.tooth_pair import normal_force, rows
from ltca import cells as C
from ltca import coupling, lattice, mesh_contact, modifications, spectrum, tooth_errors
from ltca import output
from ltca.results import LtcaResult

#: samples per pitch of the superposed single-pair curve (as the excitation stage's)
SUPERPOSITION_SAMPLES = 720
#: Hertz maximum pressure against the normal load: p0 ~ F^(1/3) for a point contact, F^(1/2) for a line
HERTZ_EXPONENT = {"point": 1.0 / 3.0, "line": 0.5}


def preflight(design):
    """Refuse [errors] whose per-tooth lists do not match the tooth counts."""
    g, e = design.gear, design.errors
    for key, vals, z in (("pitch_deviation_pinion_um", e.pitch_deviation_pinion_m, g.teeth_pinion),
                         ("pitch_deviation_gear_um", e.pitch_deviation_gear_m, g.teeth_gear)):
        if len(vals) not in (0, z):
            raise DesignError(design.path, [f"[errors] {key}: {len(vals)} values; allowed: none (an empty list) "
                                            f"or one per tooth ({z})"])


def _chunks(n: int, parts: int):
    edges = np.linspace(0, n, parts + 1).round().astype(int)
    return [np.arange(a, b) for a, b in zip(edges[:-1], edges[1:]) if b > a]


def _cell_sets(design, pair, tca_r, st, lat, force, ctx):
    """The contact cells of the reference pair at every lattice angle (content-keyed items)."""
    E, nu = design.material.youngs_modulus_Pa, design.material.poisson_ratio
    states = pair.contact_states(lat.psi_rad)
    beyond = reach(pair, states, force, E, nu)
    digest = C.surfaces_digest(st.surfaces)
    items = [dict(pair=pair, psi=lat.psi_rad[idx], states=[rows(states, [i]) for i in idx], reach=beyond[idx],
                  surfaces=st.surfaces, candidate_radius=st.candidate_radius_m, force=force, E=E, nu=nu,
                  spacing=st.grid_spacing_m, near_field=design.fe.near_field)
             for idx in _chunks(len(lat.psi_rad), max(2 * max(ctx.jobs, 1), 4))]
    keys = [C.content_key(it, digest) for it in items]
    out = ctx.map_items(C.cell_sets, items, keys, desc="contact cells", content_keyed=True)
    return [cs for part in out for cs in part]


def _superposition(st, phi, pitch):
    """The single-pair curve of the stiffness stage superposed over the pitch, at ``phi`` and its
    mean over one pitch (the excitation stage's k(t))."""
    phi_s, K_s = np.asarray(st.phi_rad), np.where(st.in_contact, st.K_N_per_m, 0.0)
    k_at, _ = comprehensive_stiffness.comprehensive(phi, phi_s, K_s, pitch)
    grid = phi_s[0] + np.linspace(0.0, pitch, SUPERPOSITION_SAMPLES, endpoint=False)
    k_grid, _ = comprehensive_stiffness.comprehensive(grid, phi_s, K_s, pitch)
    return k_at, float(np.mean(k_grid))


def compute(design, inputs, ctx) -> LtcaResult:
    tca_r, st = inputs["tca"], inputs["stiffness"]
    pair = gear_types.from_record(tca_r.gear_type, dict(tca_r.geometry))
    L, mod, err = design.ltca, design.modification, design.errors
    z1, z2 = design.gear.teeth_pinion, design.gear.teeth_gear
    pitch, n = float(tca_r.pitch_rad), int(L.angles_per_pitch)
    factors = np.asarray(L.torque_factors, float)
    T = design.load.torque_pinion_N_m
    R1 = float(np.nanmean(np.abs(tca_r.lever_arm_m)))
    force = normal_force(T * factors.max(), R1)
    lat = lattice.lattice(tca_r.engagement_rad, pitch, n, L.margin_rad)
    ctx.log(f"{len(lat.psi_rad)} reference-pair angles over the engagement, {n} per pitch")
    t0 = time.perf_counter()
    sets = _cell_sets(design, pair, tca_r, st, lat, force, ctx)
    t_cells = time.perf_counter() - t0
    with_errors = tooth_errors.is_set(err)
    phi = lattice.pinion_angles(lat, n, z1 if with_errors else 1)
    mod_gap = [modifications.cell_gap(pair, cs, mod) for cs in sets]
    point_gap = [modifications.contact_point_gap(pair, cs, mod) for cs in sets]
    slots = [lattice.pairs_at(lat, i, n) for i in range(len(phi))]
    P = max(int(np.sum(pos >= 0)) for _, pos in slots)
    loaded = max(sum(1 for p in pos if p >= 0 and sets[p].n > 0) for _, pos in slots)
    model = coupling.model(design, pair, st, sets, pitch, loaded, ctx, getattr(tca_r, "sections", None))
    t_coupling = time.perf_counter() - t0 - t_cells
    nF, nA = len(factors), len(phi)
    out = {k: np.full((nF, nA), np.nan) for k in ("lte", "unloaded", "compliance", "pmax", "area", "edge", "p_hertz")}
    hertz_exp = HERTZ_EXPONENT[pair.contact_kind]
    grid_edge = np.zeros((nF, nA), bool)
    iters = np.zeros((nF, nA), int)
    pair_force, pair_share = np.full((nF, nA, P), np.nan), np.full((nF, nA, P), np.nan)
    labels, teeth = np.full((nA, P), -999), np.full((nA, P, 2), -1)
    psi, p0 = np.full((nA, P), np.nan), np.full((nA, P), np.nan)
    cells_per_angle = np.zeros(nA, int)
    variants = {k: np.full(nA, np.nan) for k in ("independent", "coupled")}
    maps = {m: dict(profile_m=[], face_m=[], pressure_Pa=[], force_N=[], edge=[], angle=[]) for m in ("pinion", "gear")}
    bar = ctx.progress(total=nA * nF, desc="loaded contact")
    for i, ph in enumerate(phi):
        j_all, pos_all = slots[i]
        keep = [(j, p) for j, p in zip(j_all, pos_all) if p >= 0 and sets[p].n > 0]
        if not keep:
            raise DesignError(design.path, [f"[ltca]: no pair in contact at pinion angle {math.degrees(ph):.3f} deg"])
        t1, t2 = lattice.teeth([j for j, _ in keep], z1, z2)
        tr = pair.transforms(float(ph))
        gaps, arms, owner, blocks, kinematic = [], [], [], {}, []
        for a, (j, p) in enumerate(keep):
            cs = sets[p]
            extra = tooth_errors.pair_gap(err, int(t1[a]), int(t2[a]), tr, cs.normal) if with_errors else 0.0
            gaps.append(cs.gap_m + mod_gap[p] + extra)
            kinematic.append((point_gap[p] + extra) / abs(cs.lever_arm_contact_m))
            arms.append(cs.lever_arm_m)
            owner.append(np.full(cs.n, a))
            blocks[(a, a)] = cs.compliance_m_per_N
            labels[i, a], teeth[i, a], psi[i, a], p0[i, a] = j, (t1[a], t2[a]), cs.psi_rad, cs.hertz_p0_Pa
        sizes = [sets[p].n for _, p in keep]
        where, labs = [p for _, p in keep], [j for j, _ in keep]
        C_own = mesh_contact.assemble(blocks, sizes)
        C_coup = mesh_contact.assemble(model.blocks(where, labs, ("coupling",)), sizes)
        Cm = C_own + C_coup + mesh_contact.assemble(model.blocks(where, labs, ("support",)), sizes)
        g, m, own = np.concatenate(gaps), np.concatenate(arms), np.concatenate(owner)
        area = np.concatenate([sets[p].area_m2 for _, p in keep])
        cut = np.concatenate([sets[p].coverage < 1.0 - 1e-9 for _, p in keep])
        outline = np.concatenate([sets[p].reach >= 1.0 for _, p in keep])
        cells_per_angle[i] = g.size
        start = None                     # each solve starts from the last one's active set
        for f, fac in enumerate(factors):
            sol = mesh_contact.solve_mesh(Cm, g, m, own, T * fac, min(kinematic), active0=start)
            start = sol.active
            out["lte"][f, i], out["unloaded"][f, i] = sol.rotation_rad, sol.unloaded_rotation_rad
            out["compliance"][f, i], iters[f, i] = sol.compliance_rad_per_N_m, sol.iterations
            lam = sol.force_N
            pres = np.where(sol.active, lam / area, 0.0)
            out["pmax"][f, i], out["area"][f, i] = float(pres.max()), float(area[sol.active].sum())
            out["edge"][f, i] = float(lam[cut].sum() / max(lam.sum(), 1e-300))
            grid_edge[f, i] = bool(np.any(sol.active & outline & ~cut))
            pf = sol.pair_force_N(len(keep))
            pair_force[f, i, :len(keep)] = pf
            pair_pmax = np.zeros(len(keep))
            np.maximum.at(pair_pmax, own, pres)
            p0_at_load = np.array([sets[p].hertz_p0_Pa for _, p in keep]) * (np.maximum(pf, 0.0) / force) ** hertz_exp
            carrying = pf > 1e-6 * max(pf.max(), 1e-300)
            out["p_hertz"][f, i] = float(np.max(pair_pmax[carrying] / p0_at_load[carrying]))
            pair_share[f, i, :len(keep)] = np.bincount(own, weights=m * lam, minlength=len(keep)) / (T * fac)
            if abs(fac - 1.0) < 1e-12:
                _add_to_map(maps, pair, [sets[p] for _, p in keep], own, pres, lam, cut, i)
                for name, Cv in (("independent", C_own), ("coupled", C_own + C_coup)):
                    variants[name][i] = mesh_contact.solve_mesh(Cv, g, m, own, T * fac, min(kinematic),
                                                                active0=sol.active).rotation_rad
            bar.update(1)
    bar.close()
    timing = dict(cells_s=t_cells, coupling_s=t_coupling, solve_s=time.perf_counter() - t0 - t_cells - t_coupling)
    ctx.log("contact cells {cells_s:.1f} s, coupling {coupling_s:.1f} s, solves {solve_s:.1f} s".format(**timing))
    R2 = R1 * R1
    theta = out["lte"] - out["unloaded"]
    secant = np.asarray(T * factors)[:, None] / (R2 * theta)
    tangent = 1.0 / (R2 * out["compliance"])
    k_sup, k_sup_mean = _superposition(st, phi, pitch)
    window = z1 * pitch if with_errors else pitch
    d = int(np.argmin(np.abs(factors - 1.0)))
    orders, amp = spectrum.lte_spectrum(out["lte"][d], window)
    body_model = {name: dict(loaded_te_mean_rad=float(np.mean(v)), loaded_te_peak_to_peak_rad=float(np.ptp(v)),
                             mesh_stiffness_secant_mean_N_per_m=float(np.mean(T / (R2 * (v - out["unloaded"][d])))))
                  for name, v in variants.items()}
    for mem in maps.values():
        for k in list(mem):
            mem[k] = np.concatenate(mem[k]) if mem[k] else np.zeros(0)
    for w in ("pinion", "gear"):
        maps[w]["extent"] = pair.flank_extent(w)
    return LtcaResult(
        gear_type=tca_r.gear_type, phi_rad=phi, window_rad=float(window), pitch_rad=pitch,
        torque_factors=factors, torque_N_m=T * factors, lever_arm_m=R1,
        loaded_te_rad=out["lte"], unloaded_te_rad=out["unloaded"][d], compliance_rad_per_N_m=out["compliance"],
        stiffness_secant_N_per_m=secant, stiffness_tangent_N_per_m=tangent,
        pair_label=labels, pair_teeth=teeth, pair_psi_rad=psi, pair_force_N=pair_force, pair_torque_share=pair_share,
        max_pressure_Pa=out["pmax"], max_pressure_over_hertz=out["p_hertz"], contact_area_m2=out["area"],
        edge_force_share=out["edge"],
        grid_edge_reached=grid_edge, iterations=iters, hertz_p0_Pa=p0, pressure_map=maps,
        superposed_mean_N_per_m=k_sup_mean, superposed_phi_rad=phi, superposed_N_per_m=k_sup,
        coupling=dict(model.summary(), design_torque_by_body_model=body_model), timing=timing, spectrum_orders=orders, spectrum_amplitude_rad=amp, cells_per_angle=cells_per_angle)


def _add_to_map(maps, pair, sets, owner, pressure, force, cut, angle):
    """Append the loaded cells of the pinion angle of index ``angle`` to the pressure maps of both
    members (the same cells in the same order in both)."""
    start = 0
    for a, cs in enumerate(sets):
        sel = slice(start, start + cs.n)
        start += cs.n
        on = pressure[sel] > 0
        if not on.any():
            continue
        for member, pts in (("pinion", cs.points_pinion_m), ("gear", cs.points_gear_m)):
            prof, face = pair.flank_coordinates(member, pts)
            mp = maps[member]
            mp["profile_m"].append(cs.cell_mean(prof)[on])
            mp["face_m"].append(cs.cell_mean(face)[on])
            mp["pressure_Pa"].append(pressure[sel][on])
            mp["force_N"].append(force[sel][on])
            mp["edge"].append(cut[sel][on])
            mp["angle"].append(np.full(int(on.sum()), angle))


summary = output.summary
write = output.write
