"""An exact arbiter of the full-pair interference check, on the tooth solids' B-rep (issue 23, item 1).

    python -m validation.cad_interference designs/paper.toml [--angles 40] [--jobs 2]

:func:`geometry.circular_arc.interference.pair_clearance` (the tca stage's check) samples the exact
sections and interpolates between them. This command asks the solids the FE meshes instead: the
OpenCASCADE lofts of the tca's sections (:func:`geometry.circular_arc.occ.tooth_occ`, 33 stations,
25 profile points, in millimetres), through OCC's own geometry (gmsh's API over the kernel):

1. at each of ``--angles`` pinion angles over one mesh period (from the middle of the engagement
   window, as the tca stage's check), every pinion tooth against every gear tooth within
   ``NEAR_TEETH`` pitches of the mesh;
2. a screen on samples of every face (``SPACING_M`` apart on its parameter grid): the pairs of
   faces, one of each tooth, whose samples come within ``SCREEN_M`` of each other;
3. for each such pair of surfaces that should not touch (every pair but drive flank on drive
   flank), OCC's exact distance between the two faces placed (``gmsh.model.occ.getDistance``:
   BRepExtrema over the B-spline faces): ``min_distance_mm`` and where it is;
4. the drive flanks on each other touch by construction (distance 0); whether they also cross is
   asked by turning the gear back by ``SEPARATION_M`` of arc at its pitch radius: touching flanks
   come apart (a positive distance), flanks that cross deeper than about that stay at 0;
5. a pair of surfaces that should not touch but reads 0 is turned back the same way: where they
   come apart, the working contact has reached an edge the two faces share (a tip edge: edge
   contact, counted in ``edge_touches``); a common volume (``occ.intersect`` and ``getMass``) is
   computed for every pair of teeth whose surfaces do not come apart; 0 where none does;
6. the lofts' own deviation from the exact flanks midway between their stations
   (:func:`geometry.circular_arc.occ.flank_deviation`): the resolution of all the above as a
   statement about the analytic teeth; and the sampling check on the same pair, with the
   difference of the two smallest clearances.

Prints progress on stderr and one JSON line on stdout: ``common_volume_mm3_max``,
``min_distance_mm``, ``angle_deg``, ``where`` (both surfaces and teeth, the closest points' radius
and axial position in each member's frame), ``working_flanks_separated`` (every working pair came
apart), ``working_separation_min_um``, ``loft_deviation_um``, ``sampling_check_min_clearance_mm``,
``difference_um``, counts and ``seconds``.

Units: SI inside (metres, radians); the OCC model in millimetres (the tca's export unit).
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from design.errors import DesignError
from geometry.circular_arc import feasibility
from geometry.circular_arc import occ as gocc
from geometry.circular_arc.from_design import pair_geometry
from validation.brep_distance import SCALE, checked_pair, circular_arc_design, place, region_faces, tooth_placement

#: spacing of the face samples of the screen [m]
SPACING_M = 0.1e-3
#: face pairs whose samples come this close are candidates [m]
SCREEN_M = 0.3e-3
#: a candidate pair of faces is measured exactly unless its samples are farther apart than the
#: smallest exact distance found at that angle plus this [m]: the samples of a face lie within
#: about SPACING_M / sqrt(2) of every point of it, so two faces are no nearer than their samples
#: less twice that
PRUNE_M = 1.5 * SPACING_M
#: the gear turned back by this arc at its pitch radius to see whether the drive flanks come apart [m]
SEPARATION_M = 2e-6
#: gear teeth within this many pitches of its reference tooth are placed against the pinion's
NEAR_TEETH = 9
#: a distance below this counts as touching [m]
TOUCH_M = 1e-9
#: the regions of a tooth's surface (the sector sides, the inner arc and the face ends are left out:
#: cuts, or planes the other member's teeth never reach past the faces)
REGIONS = ("drive flank", "coast flank", "tip", "tip chamfer", "root fillet", "root")


def _grid_points(gmsh, tag, spacing_mm):
    """Points (n, 3) [mm] of a face on its parameter grid, about ``spacing_mm`` apart."""
    (u0, v0), (u1, v1) = gmsh.model.getParametrizationBounds(2, tag)
    k = 9
    U, V = np.meshgrid(np.linspace(u0, u1, k), np.linspace(v0, v1, k), indexing="ij")
    P = np.asarray(gmsh.model.getValue(2, tag, np.column_stack([U.ravel(), V.ravel()]).ravel())).reshape(k, k, 3)
    lu = np.linalg.norm(np.diff(P, axis=0), axis=2).sum(axis=0).max()
    lv = np.linalg.norm(np.diff(P, axis=1), axis=2).sum(axis=1).max()
    nu, nv = (max(3, int(math.ceil(L / spacing_mm)) + 1) for L in (lu, lv))
    U, V = np.meshgrid(np.linspace(u0, u1, nu), np.linspace(v0, v1, nv), indexing="ij")
    return np.asarray(gmsh.model.getValue(2, tag, np.column_stack([U.ravel(), V.ravel()]).ravel())).reshape(-1, 3)


class Tooth:
    """One member's loft in the current gmsh model: its faces by region and their samples
    (tooth frame, m), one KD tree per face."""

    def __init__(self, gmsh, gp, which, sections):
        self.which, self.gp = which, gp
        self.built = gocc.tooth_occ(gp, which, sections=sections, scale=SCALE)
        self.region = {f: r for r in REGIONS for f in region_faces(self.built, sections, r)}
        self.points = {f: _grid_points(gmsh, f, SPACING_M * SCALE) / SCALE for f in self.region}
        self.trees = {f: cKDTree(P) for f, P in self.points.items()}
        self.all = np.vstack(list(self.points.values()))
        self.tree = cKDTree(self.all)

    def placement(self, tooth, phi, delta2=0.0):
        """(R, t) of this member's tooth ``tooth`` at pinion angle ``phi`` (gear offset ``delta2``)."""
        return tooth_placement(self.gp, self.which, tooth, phi, delta2)


_STATE = {}


def _init(gp, sections):
    import gmsh
    if not gmsh.isInitialized():
        gmsh.initialize(["-noenv"], readConfigFiles=False)
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.add("cad_interference")
    _STATE.update(gmsh=gmsh, gp=gp, teeth={w: Tooth(gmsh, gp, w, sections[w]) for w in ("pinion", "gear")})


def _placed_faces(which, tooth, faces, phi, delta2=0.0):
    """Copies of ``faces`` of a member's tooth placed at pinion angle phi (fixed frame, mm)."""
    occ = _STATE["gmsh"].model.occ
    R, t = _STATE["teeth"][which].placement(tooth, phi, delta2)
    c = occ.copy([(2, int(f)) for f in faces])
    place(occ, c, R, t)
    return [tag for _, tag in c]


def _distance(a, b):
    """OCC's exact distance [m] between two placed faces and the closest points (m)."""
    d = _STATE["gmsh"].model.occ.getDistance(2, a, 2, b)
    return d[0] / SCALE, np.asarray(d[1:4]) / SCALE, np.asarray(d[4:7]) / SCALE


def _common_volume(i, j, phi):
    """Common volume [m^3] of pinion tooth i and gear tooth j at pinion angle phi (OCC boolean)."""
    occ = _STATE["gmsh"].model.occ
    vols = []
    for which, k in (("pinion", i), ("gear", j)):
        tooth = _STATE["teeth"][which]
        R, t = tooth.placement(k, phi)
        c = occ.copy([(3, tooth.built["volume"])])
        place(occ, c, R, t)
        vols.append(c)
    out, _ = occ.intersect(vols[0], vols[1], removeObject=True, removeTool=True)
    occ.synchronize()
    v = sum(occ.getMass(d, t) for d, t in out if d == 3)
    occ.remove(out, recursive=True)
    occ.synchronize()
    return v / SCALE ** 3


def _near_face_pairs(i, j, phi):
    """Pairs (pinion face, gear face, sample distance [m]) of pinion tooth i and gear tooth j at
    pinion angle phi whose samples come within SCREEN_M (gear tooth j's frame)."""
    p, g = _STATE["teeth"]["pinion"], _STATE["teeth"]["gear"]
    Rp, tp = p.placement(i, phi)
    Rg, tg = g.placement(j, phi)
    out = []
    for fp, P in p.points.items():
        Y = (P @ Rp.T + tp - tg) @ Rg
        d_all, _ = g.tree.query(Y, distance_upper_bound=SCREEN_M)
        if not np.isfinite(d_all).any():
            continue
        Y = Y[np.isfinite(d_all)]
        for fg, tree in g.trees.items():
            d, _ = tree.query(Y, distance_upper_bound=SCREEN_M)
            if np.isfinite(d).any():
                out.append((fp, fg, float(d.min())))
    return out


def _tooth_pairs(phi):
    """(pinion tooth, gear tooth) pairs whose samples come within SCREEN_M at pinion angle phi."""
    p, g = _STATE["teeth"]["pinion"], _STATE["teeth"]["gear"]
    gp = _STATE["gp"]
    sub = p.all[::7]
    pairs = []
    for i in range(-(gp.z1 // 2), gp.z1 - gp.z1 // 2):
        Rp, tp = p.placement(i, phi)
        X = sub @ Rp.T + tp
        for j in range(-NEAR_TEETH, NEAR_TEETH + 1):
            Rg, tg = g.placement(j, phi)
            d, _ = g.tree.query((X - tg) @ Rg, distance_upper_bound=SCREEN_M + 7 * SPACING_M)
            if np.isfinite(d).any():
                pairs.append((i, j))
    return pairs


def _opening(pinion_face, j, gear_face, phi, delta):
    """Distance [m] between a placed pinion face and gear tooth j's face ``gear_face`` with the gear
    turned by +-delta from its place at pinion angle phi: the larger of the two (one sense opens a
    contact, the other closes it)."""
    occ = _STATE["gmsh"].model.occ
    out = []
    for sign in (1.0, -1.0):
        back = _placed_faces("gear", j, [gear_face], phi, sign * delta)
        occ.synchronize()
        out.append(_distance(pinion_face, back[0])[0])
        occ.remove([(2, t) for t in back])
    return max(out)


def angle_item(phi: float) -> dict:
    """The exact distances of every near pair of surfaces at pinion angle ``phi``, the working
    flanks' separation test and the common volumes where teeth touch off the working flanks."""
    gmsh, gp = _STATE["gmsh"], _STATE["gp"]
    occ = gmsh.model.occ
    p, g = _STATE["teeth"]["pinion"], _STATE["teeth"]["gear"]
    r2 = gp.tip_radius2 - (gp.tip_radius2 - gp.root_radius2) / 2
    delta = SEPARATION_M / r2
    best, sep_min, n_faces, touching, edge_touch = None, math.inf, 0, set(), 0
    pairs = _tooth_pairs(phi)
    for i, j in pairs:
        near = _near_face_pairs(i, j, phi)
        if not near:
            continue
        fp_all = sorted({fp for fp, _, _ in near})
        fg_all = sorted({fg for _, fg, _ in near})
        cp = dict(zip(fp_all, _placed_faces("pinion", i, fp_all, phi)))
        cg = dict(zip(fg_all, _placed_faces("gear", j, fg_all, phi)))
        occ.synchronize()
        for fp, fg, d_sampled in sorted(near, key=lambda x: x[2]):
            working = p.region[fp] == "drive flank" and g.region[fg] == "drive flank"
            if working or (best is not None and d_sampled > best["d"] + PRUNE_M):
                continue
            d, xp, xg = _distance(cp[fp], cg[fg])
            n_faces += 1
            if d < TOUCH_M:
                # touching: the working contact on an edge the two faces share (a tip edge), or a
                # crossing? turned back, touching faces come apart
                if _opening(cp[fp], j, fg, phi, delta) < TOUCH_M:
                    touching.add((i, j))
                else:
                    edge_touch += 1
            if best is None or d < best["d"]:
                Rp, tp = p.placement(i, phi)
                Rg, tg = g.placement(j, phi)
                yp, yg = (xp - tp) @ Rp, (xg - tg) @ Rg        # the teeth's own frames
                best = dict(d=d, pinion_region=p.region[fp], gear_region=g.region[fg], pinion_tooth=i, gear_tooth=j,
                            pinion_radius_mm=float(np.hypot(*yp[:2]) * 1e3), pinion_axial_mm=float(yp[2] * 1e3),
                            gear_radius_mm=float(np.hypot(*yg[:2]) * 1e3), gear_axial_mm=float(yg[2] * 1e3))
        # the drive flanks: touching, or crossing? turn the gear back and measure again
        wp = [fp for fp, fg, _ in near if p.region[fp] == "drive flank" and g.region[fg] == "drive flank"]
        if wp:
            fgw = [f for f in fg_all if g.region[f] == "drive flank"]
            d_now = min(_distance(cp[a], cg[b])[0] for a in set(wp) for b in fgw)
            if d_now < TOUCH_M:                          # in contact at this angle: do they come apart?
                sep = min(_opening(cp[a], j, b, phi, delta) for a in set(wp) for b in fgw)
                sep_min = min(sep_min, sep)
                if sep < TOUCH_M:
                    touching.add((i, j))
        occ.remove([(2, t) for t in list(cp.values()) + list(cg.values())])
        occ.synchronize()
    volumes = {f"{i}/{j}": _common_volume(i, j, phi) for i, j in sorted(touching)}
    return dict(phi_rad=phi, best=best, working_separation_min_m=sep_min, tooth_pairs=len(pairs),
                face_pairs_measured=n_faces, common_volume_m3=volumes, edge_touches=edge_touch)


def arbiter(design_path, angles: int = 40, jobs: int = 1, log=None) -> dict:
    """Run the arbiter on a circular-arc design; the dict printed as the JSON line."""
    t0 = time.perf_counter()
    log = log or (lambda m: None)
    gp = pair_geometry(circular_arc_design(design_path))
    log("sampling check (geometry.interference, with the tca stage's coast cut-back where it applies)")
    c, gp, sections = checked_pair(gp)
    a, b = feasibility.check_feasible(gp)["engagement_rad"]
    phi_mid = 0.5 * (a + b)
    phis = [float(phi_mid + k * gp.angular_pitch1 / angles) for k in range(angles)]
    log(f"B-rep check at {angles} pinion angles over one mesh period, {jobs} process(es)")
    items = []
    if jobs > 1:
        with ProcessPoolExecutor(jobs, initializer=_init, initargs=(gp, sections)) as pool:
            for k, it in enumerate(pool.map(angle_item, phis)):
                items.append(it)
                log(f"  angle {k + 1}/{angles}: {it['face_pairs_measured']} face pairs")
    _init(gp, sections)
    if jobs <= 1:
        for k, phi in enumerate(phis):
            items.append(angle_item(phi))
            log(f"  angle {k + 1}/{angles}: {items[-1]['face_pairs_measured']} face pairs")
    deviation = {w: {f: gocc.flank_deviation(gp, w, _STATE["teeth"][w].built, f, n_check=300)["max_m"] * 1e6
                     for f in ("drive_flank", "coast_flank")} for w in ("pinion", "gear")}
    _STATE["gmsh"].finalize()
    _STATE.clear()
    top = min((it for it in items if it["best"]), key=lambda it: it["best"]["d"])
    where = {k: v for k, v in top["best"].items() if k != "d"}
    vols = [v for it in items for v in it["common_volume_m3"].values()]
    sep = min(it["working_separation_min_m"] for it in items)
    return dict(design=str(design_path), angles=angles,
                common_volume_mm3_max=float(max(vols, default=0.0) * 1e9),
                min_distance_mm=top["best"]["d"] * 1e3, angle_deg=math.degrees(top["phi_rad"]), where=where,
                working_flanks_separated=bool(sep > TOUCH_M), working_separation_min_um=sep * 1e6,
                separation_turn_um=SEPARATION_M * 1e6,
                loft_deviation_um=deviation,
                sampling_check_min_clearance_mm=c.min_clearance_m * 1e3, sampling_check_where=c.where,
                difference_um=(c.min_clearance_m - top["best"]["d"]) * 1e6,
                tooth_pairs=int(sum(it["tooth_pairs"] for it in items)),
                face_pairs_measured=int(sum(it["face_pairs_measured"] for it in items)),
                edge_touches=int(sum(it["edge_touches"] for it in items)),
                seconds=time.perf_counter() - t0)


def table(results: list) -> str:
    """Markdown table of arbiter results (the dicts of :func:`arbiter`, e.g. the JSON lines)."""
    rows = ["| design | angles | smallest distance, surfaces that should not touch [um] | where (pinion / gear, teeth, "
            "angle) | sampling check [um] | difference [um] | common volume max [mm^3] | drive flanks turned back "
            "2 um of arc: smallest opening [um] | loft deviation, gear drive / coast [um] | face pairs measured | "
            "wall [s] |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in results:
        w, dev = r["where"], r["loft_deviation_um"]["gear"]
        rows.append(f"| {Path(r['design']).stem} | {r['angles']} | {r['min_distance_mm'] * 1e3:.3f} | "
                    f"{w['pinion_region']} / {w['gear_region']}, {w['pinion_tooth']} / {w['gear_tooth']}, "
                    f"{r['angle_deg']:.2f} deg | {r['sampling_check_min_clearance_mm'] * 1e3:+.3f} | "
                    f"{r['difference_um']:+.3f} | {r['common_volume_mm3_max']:.3g} | "
                    f"{r['working_separation_min_um']:.3f} | {dev['drive_flank']:.2f} / {dev['coast_flank']:.2f} | "
                    f"{r['face_pairs_measured']} | {r['seconds']:.0f} |")
    return "\n".join(rows) + "\n"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m validation.cad_interference", description=__doc__.split("\n\n")[0])
    p.add_argument("design", nargs="?", help="design file (TOML) of a circular-arc pair")
    p.add_argument("--angles", type=int, default=40, help="pinion angles over one mesh period (default 40)")
    p.add_argument("--jobs", type=int, default=1, help="worker processes (default 1)")
    p.add_argument("--table", nargs="+", metavar="JSON", help="print the markdown table of earlier runs' JSON lines "
                   "(files) instead of running")
    args = p.parse_args(argv)
    if args.table:
        try:
            print(table([json.loads(Path(f).read_text()) for f in args.table]), end="")
        except (OSError, ValueError, KeyError) as exc:
            print(f"error: --table: {exc!r}; allowed: files holding the JSON line of a run of this command",
                  file=sys.stderr)
            return 2
        return 0
    if not args.design:
        print("error: a design file, or --table FILES", file=sys.stderr)
        return 2
    try:
        if args.angles < 1 or args.jobs < 1:
            raise DesignError(args.design, [f"--angles = {args.angles}, --jobs = {args.jobs}; allowed: >= 1"])
        out = arbiter(args.design, args.angles, args.jobs, log=lambda m: print(m, file=sys.stderr, flush=True))
    except DesignError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(json.dumps(out, default=float))
    return 0


if __name__ == "__main__":
    sys.exit(main())
