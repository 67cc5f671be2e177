"""The full-pair interference check's closest place, measured again on the tooth solids' B-rep.

    python -m validation.brep_distance designs/paper.toml [--summary results/paper/tca/summary.json]

:func:`geometry.circular_arc.interference.pair_clearance` samples the exact sections and
interpolates between them; its smallest clearance between surfaces that should not touch
(``min_clearance_mm``, the tca stage's summary) names the place: the pinion angle, both teeth and
both surfaces. This command builds the two tooth solids the FE meshes (the OpenCASCADE lofts of
:func:`geometry.circular_arc.occ.tooth_occ`, in millimetres), places those two teeth at that angle
and asks OCC for the exact distance between those two surfaces (``gmsh.model.occ.getDistance``:
BRepExtrema over the B-spline faces, no sampling). It prints one JSON line with both values and
their difference. The lofts themselves deviate from the analytic flanks between their stations
(:func:`geometry.circular_arc.occ.flank_deviation`; 0.3 / 2.9 um on the default gear): that is
the resolution of either number as a statement about the analytic teeth.

Without ``--summary`` the sampling check is run here (the tca stage's, coast cut-back included).
This is one place, the check's own worst one, not a search of its own (issue 23, item 1, asks for
that; not built yet).
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

from design.errors import DesignError
from design.loader import load_design
from geometry.circular_arc import feasibility, interference, placement, solids
from geometry.circular_arc import occ as gocc
from geometry.circular_arc.from_design import pair_geometry
from geometry.circular_arc.surfaces import rot_z

#: OCC model units per metre (the solids in millimetres, as the tca stage exports them)
SCALE = 1e3


def region_faces(built: dict, sections: dict, region: str) -> list:
    """Face tags of a loft (:func:`geometry.circular_arc.occ.tooth_occ`) that form one region of
    the interference check ("drive flank", "coast flank", "tip", "tip chamfer", "root fillet",
    "root")."""
    drive = "flank_" + sections["drive_side"]
    coast = "flank_" + ("lo" if sections["drive_side"] == "hi" else "hi")
    names = {"drive flank": [drive], "coast flank": [coast], "tip": ["tip"],
             "tip chamfer": ["chamfer_lo", "chamfer_hi"], "root fillet": ["fillet_lo", "fillet_hi"],
             "root": ["root_lo", "root_hi"]}
    if region not in names:
        raise ValueError(f"region {region!r}: one of {', '.join(names)}")
    return [int(t) for nm in names[region] for t in built["segments"].get(nm, [])]


def circular_arc_design(design_path):
    """The design of a circular-arc pair; DesignError naming ``[gear] type`` otherwise."""
    design = load_design(design_path)
    if design.gear.type != "circular-arc":
        raise DesignError(design.path, [f"[gear] type = {design.gear.type!r}: this check is of the circular-arc "
                                        "pair's solids; allowed: 'circular-arc'"])
    return design


def checked_pair(gp):
    """The tca stage's full-pair sampling check of ``gp`` (its coast cut-back included where it
    applies): (clearance, the pair it leaves, the FE's sections of that pair)."""
    a, b = feasibility.check_feasible(gp)["engagement_rad"]
    fine = {w: solids.tooth_sections(gp, w, interference.N_SECTIONS, interference.N_PROFILE) for w in ("pinion", "gear")}
    c, gp, _ = interference.clearance_after_coast_cut_back(gp, 0.5 * (a + b), fine)
    return c, gp, {w: solids.tooth_sections(gp, w) for w in ("pinion", "gear")}


def tooth_placement(gp, which, tooth, phi1, delta2=0.0):
    """(R, t) placing tooth ``tooth`` of ``which`` at pinion angle ``phi1`` [rad] (gear offset
    ``delta2``): fixed X = R x + t [m]."""
    R, t = placement.body_transform(gp, which, phi1, delta2)
    pitch = 2 * math.pi / (gp.z1 if which == "pinion" else gp.z2)
    return np.asarray(R) @ rot_z(tooth * pitch), np.asarray(t, float)


def place(occ, dim_tags, R, t):
    """Move OCC entities (mm) by the rigid motion x -> R x + t (t in m): a rotation about an axis
    through the origin and a translation (``occ.affineTransform`` would do it too, but converts
    the faces to NURBS on the way: 0.3 s a call against milliseconds)."""
    angle = math.acos(max(-1.0, min(1.0, 0.5 * (np.trace(R) - 1.0))))
    if angle > 1e-12:
        axis = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
        if np.linalg.norm(axis) < 1e-9:                 # a half turn: the axis from R + I
            w, v = np.linalg.eigh(0.5 * (R + R.T))
            axis = v[:, int(np.argmax(w))]
        occ.rotate(dim_tags, 0.0, 0.0, 0.0, *(axis / np.linalg.norm(axis)), angle)
    occ.translate(dim_tags, *(np.asarray(t, float) * SCALE))


def surface_distance(gp, phi1: float, teeth: dict, regions: dict, sections: dict) -> dict:
    """Exact distance [m] between a region of one pinion tooth and a region of one gear tooth at
    pinion angle ``phi1`` [rad], on the B-rep of the lofts of ``sections``.

    ``teeth``: {"pinion": tooth number, "gear": tooth number}; ``regions``: {"pinion": region,
    "gear": region} (:func:`region_faces`). Returns distance_m and the two closest points (fixed
    frame, m)."""
    import gmsh  # heavy (the OCC kernel): imported by what builds a solid
    own = not gmsh.isInitialized()
    if own:
        gmsh.initialize(["-noenv"], readConfigFiles=False)
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.add("brep_distance")
    occ = gmsh.model.occ
    try:
        placed = {}
        for which in ("pinion", "gear"):
            built = gocc.tooth_occ(gp, which, sections=sections[which], scale=SCALE)
            faces = region_faces(built, sections[which], regions[which])
            copies = occ.copy([(2, f) for f in faces])
            place(occ, copies, *tooth_placement(gp, which, teeth[which], phi1))
            placed[which] = [tag for _, tag in copies]
        occ.synchronize()
        best = None
        for a in placed["pinion"]:
            for b in placed["gear"]:
                d = occ.getDistance(2, a, 2, b)
                if best is None or d[0] < best[0]:
                    best = d
        return dict(distance_m=best[0] / SCALE, pinion_point_m=[x / SCALE for x in best[1:4]],
                    gear_point_m=[x / SCALE for x in best[4:7]])
    finally:
        gmsh.model.remove()
        if own:
            gmsh.finalize()


def check(design_path, summary_path=None) -> dict:
    """The sampling check's closest place (from ``summary_path``, the tca stage's summary.json, or
    computed) against the exact B-rep distance there; the dict printed as the JSON line."""
    t0 = time.perf_counter()
    gp = pair_geometry(circular_arc_design(design_path))
    if summary_path:
        s = json.loads(Path(summary_path).read_text())
        clearance_mm, where = s["min_clearance_mm"], s["min_clearance_where"]
        sections = {w: solids.tooth_sections(gp, w) for w in ("pinion", "gear")}
    else:
        c, gp, sections = checked_pair(gp)
        clearance_mm, where = c.min_clearance_m * 1e3, c.where
    clearance = clearance_mm * 1e-3      # the summary's figure printed as read (no mm -> m -> mm round trip)
    teeth = {"pinion": int(where["pinion_tooth"]), "gear": int(where["gear_tooth"])}
    regions = {"pinion": where["pinion_region"], "gear": where["gear_region"]}
    d = surface_distance(gp, float(where["phi1_rad"]), teeth, regions, sections)
    return dict(design=str(design_path), sampling_check_min_clearance_mm=clearance_mm,
                brep_distance_mm=d["distance_m"] * 1e3, difference_um=(clearance - d["distance_m"]) * 1e6,
                angle_deg=math.degrees(float(where["phi1_rad"])), teeth=teeth, regions=regions,
                pinion_point_mm=[x * 1e3 for x in d["pinion_point_m"]],
                gear_point_mm=[x * 1e3 for x in d["gear_point_m"]], seconds=time.perf_counter() - t0)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m validation.brep_distance", description=__doc__.split("\n\n")[0])
    p.add_argument("design", help="design file (TOML) of a circular-arc pair")
    p.add_argument("--summary", help="the tca stage's summary.json (its min_clearance_where); default: run the check")
    args = p.parse_args(argv)
    try:
        out = check(args.design, args.summary)
    except DesignError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except (OSError, ValueError, KeyError) as exc:
        print(f"error: --summary {args.summary}: {exc!r}; allowed: the summary.json a tca stage of this design wrote",
              file=sys.stderr)
        return 2
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
