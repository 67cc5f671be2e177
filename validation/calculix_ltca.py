"""CalculiX 2.20 against the loaded tooth contact analysis (stage ``ltca``): the whole mesh at one
pinion angle, every pair that can touch in contact at once, the design torque applied to the
pinion hub and its rotation measured (issue 19, item 6, third bullet).

    python -m validation.calculix_ltca designs/paper.toml --angles 2
    python -m validation.calculix_ltca designs/spur-iso.toml --angles 2

The model, independent of the LTCA's condensed compliance (ltca/):

* each member one body carrying every loaded tooth of the pairs on the lattice at that angle and
  one unloaded tooth beyond the outer ones (:data:`SPARE_TEETH`: an outer loaded tooth then has
  its neighbour, as in the gear; circular-arc: :func:`geometry.circular_arc.multi_tooth.multi_tooth_solid`,
  the whole member when the offsets cover it; involute: the ring sector of
  :class:`geometry.involute.fe_pair.InvoluteToothPair`, symmetric about the modelled tooth); the
  body frame is turned so that the middle pair's teeth are the modelled ones (the bodies are
  rotationally symmetric, so pair ``j`` at pinion angle ``phi`` is the tooth ``j - j_c`` of bodies
  placed at ``phi + j_c p``);
* curved quadratic tetrahedra (C3D10) at the stiffness stage's sizes (``[mesh]``, the options
  change them), refined along every loaded tooth's contact path near its contact at that angle
  (the reference pair's path turned onto the tooth; the stiffness stage refines the whole
  engagement of one tooth, which for four or five teeth would be several times the DOFs); every
  drive-flank node of a loaded tooth projected onto the analytic flank
  (:func:`fem.tooth_mesh.attach_contact_flank`, tooth by tooth in the tooth's own frame):
  straight-sided C3D10 are about 20 % off (/work/shared/design/fe-contact-notes.md); where gmsh's
  surface mesh crosses itself (the circular-arc gear's multi-tooth loft) the size on the paths is
  cut by 0.85 and the body meshed again;
* the design's ``[modification]`` cut into those flank nodes (moved along the inward normal by
  :func:`ltca.modifications.removal`, the removal the LTCA adds to its gaps);
* placed at the rigid-ratio angle (:meth:`ToothPair.transforms` with no transmission error), as the
  LTCA measures its rotation from there; with relieved flanks the pinion starts at the LTCA's
  kinematic TE plus 0.5 um along the line of action (:func:`start_rotation`: no pair would touch
  otherwise), added to the rotation read; the pinion bore tied to a rigid hub (``*RIGID BODY``)
  whose rotation node carries the torque (``*CLOAD``), the gear rim (circular-arc) or bore
  (involute) clamped, as in the stiffness stage;
* one surface-to-surface contact pair per tooth pair (pinion flank slave, gear flank master,
  the facets within 2.5 Hertz semi-major axes of that pair's contact), frictionless, linear
  penalty 1e8 MPa/mm (the single-pair check's: 1e6 gave 0.7 % less torque, validation/calculix_check.py);
  one load increment (``*STATIC`` 1.0: 7-14 Newton iterations; the four increments of 0.25 took 20
  for the same answer within 0.1 %);
* read: the hub rotation and each pair's contact force and moment about the pinion axis.

For the split of any difference, the pair the LTCA loads most at that angle is also run alone, at
the torque it carries there, on the stiffness stage's bodies (one-tooth sector, or the involute
ring of ``teeth_in_model``) meshed by the same rules, against the LTCA's own block for that pair
(the stiffness stage's FE, no coupling): that ratio is CalculiX's mesh and formulation error at
that load; what the all-pairs ratio adds to it is how CalculiX's tooth-to-tooth interaction
differs from ours. Both our LTCA runs are reported: the design as it is (coupling and neighbour
support, ltca/coupling.py) and with ``[ltca] coupling_teeth = 0``, ``neighbour_support = false``.

Units: SI here, mm N MPa in the deck.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree
from skfem import MeshTet2

from design.errors import DesignError
from design.loader import load_design
from fem import problem
from fem.mesh import (MeshingError, VolumeMesh, c3d10_connectivity, distance_threshold_fields,
                      mesh_finer_while_self_crossing, mesh_volume)
from fem.tooth_mesh import attach_contact_flank, densify, project_to_flank
from geometry import gear_types
from geometry.circular_arc import multi_tooth
from geometry.involute.fe_pair import InvoluteToothPair
from geometry.tooth_pair import normal_force
from ltca import cells, coupling, mesh_contact, modifications, tooth_errors
from runner import registry
from runner import run as runner_run
from runner.atomic import write_text
from runner.cache import Cache
from validation.calculix import _faces as element_faces

ROOT = Path(__file__).resolve().parent.parent
#: flank facets within this many Hertz semi-major axes (full design load) of a pair's contact
#: point form its contact surfaces (the single-pair check: 2.5)
SURFACE_RADIUS_FACTOR = 2.5
#: element size along the narrow tooth-space bottoms as a multiple of the far-field size, and its
#: growth away from them (ltca/coupling.py refines its bodies there for the same reason)
NARROW_FACTOR, NARROW_GRADING = 0.3, 0.5
#: unloaded teeth beyond the outer loaded ones in the all-pairs bodies (:func:`widened`)
SPARE_TEETH = 1
#: the overlap [m] of the first pair to close at CalculiX's start with relieved flanks (:func:`start_rotation`)
START_OVERCLOSURE_M = 0.5e-6
#: gmsh's surface mesh crossing itself (fem.mesh.SELF_CROSSING; on the circular-arc gear's multi-tooth loft, where the
#: refined contact paths meet its narrow faces): the size on the paths is cut by MESH_REFINE and
#: the body meshed again, up to MESH_RETRIES times (ltca/coupling.py does the same with its size)
MESH_RETRIES, MESH_REFINE = 4, 0.85
#: loft sections of the circular-arc multi-tooth solid (the stiffness stage's one-tooth solid: 33)
N_SECTIONS = 33


def rz(angle: float) -> np.ndarray:
    """Rotation by ``angle`` [rad] about z."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@dataclass(frozen=True)
class MemberMesh:
    """One member's C3D10 mesh in its body frame [m], with the drive-flank facets of each loaded
    tooth (``flank_facets[d]``, d the tooth offset) and the clamped nodes (bore or rim)."""

    which: str
    mesh: MeshTet2
    flank_facets: dict
    clamped_nodes: np.ndarray
    n_dofs: int
    quality: dict


class PointsSize:
    """Element size [m] about clouds of points: ``h_contact`` within ``r_inner`` of the contact
    paths of several teeth (each already densified), growing at ``grading`` to ``h_max``, as
    :class:`fem.mesh.PathSize` but without the segments a single polyline through all of them
    would add between the teeth; and, once :meth:`refine` has them, ``NARROW_FACTOR h_max`` along
    the body's narrow features (the circular-arc tooth spaces closing in a V), where gmsh's
    surface mesh crosses itself at a coarse size (as the LTCA's coupling bodies, ltca/coupling.py)."""

    def __init__(self, points, h_contact, h_max, r_inner, grading):
        self.h_contact, self.h_max, self.r_inner, self.grading = h_contact, h_max, r_inner, grading
        self.parts = [(np.asarray(points, float), h_contact, r_inner, grading)]

    def refine(self, lines):
        """Add the narrow features' polylines (body frame [m])."""
        h = NARROW_FACTOR * self.h_max
        lines = [np.asarray(L, float) for L in lines if len(L) > 1]
        if lines:
            self.parts.append((np.vstack([densify(L, 0.5 * h) for L in lines]), h, h, NARROW_GRADING))

    def __call__(self, x, y, z):
        sizes = []
        for P, h0, r, g in self.parts:
            d, _ = cKDTree(P).query((x, y, z))
            sizes.append(min(self.h_max, h0 + g * max(0.0, d - r)))
        return min(sizes)

    def add_gmsh_fields(self, gmsh) -> int:
        """Distance + Threshold per part, their Min as the background field (read by mesh_volume)."""
        return distance_threshold_fields(gmsh, [(P, h0, self.h_max, r, g) for P, h0, r, g in self.parts])


def local_path(pair, which: str, psi: float, path_points, reach: float) -> np.ndarray:
    """The points of the reference pair's contact path ``path_points`` (body frame) within
    ``reach`` [m] of its contact at pinion angle ``psi`` (a point, or a contact line)."""
    here = np.asarray(pair.contact_path(which, np.array([psi])), float)
    if len(here) == 0:
        return here
    d, _ = cKDTree(here).query(path_points)
    return np.vstack([here, path_points[d < reach]])


def _solid_builder(pair, which, offsets, size: PointsSize):
    """``build(gmsh)`` of the member with the teeth at ``offsets`` (pitches); the circular-arc
    member's narrow tooth-space bottoms go to ``size`` (read by mesh_volume after the build)."""
    if pair.gear_type == "circular-arc":
        def build(gmsh):
            vol, narrow = multi_tooth.multi_tooth_solid(pair.gp, which, offsets, n_sections=N_SECTIONS)
            size.refine(narrow)
            gmsh.model.addPhysicalGroup(3, [vol], name="body")
        return build
    k = max(abs(int(d)) for d in offsets)
    wider = InvoluteToothPair(pair.pair, pair.bore_radius[1], pair.bore_radius[2], max(2 * k + 1, 1))

    def build(gmsh):
        vol = wider.tooth_solid(which).volume_tag
        gmsh.model.addPhysicalGroup(3, [vol], name="body")
    return build


def member_mesh(pair, which: str, body_offsets, teeth: dict, h_contact: float, band: float, h_max: float,
                growth: float, mod=None) -> MemberMesh:
    """Mesh one member carrying the teeth at ``body_offsets`` (pitches), of which ``teeth`` =
    {offset d: (body-frame angle [rad], local contact path of the reference tooth (n, 3))} are
    loaded: refined along every such path turned onto its tooth, each loaded tooth's drive flank
    projected onto the analytic flank in the tooth's own frame and, with the design's
    [modification] ``mod`` set, moved into the tooth by the material it removes there
    (:func:`ltca.modifications.removal`, the LTCA's own gap of a modification)."""
    clouds = [densify(P, 0.25 * h_contact) @ rz(a).T for a, P in teeth.values() if len(P)]
    flank = {}

    def post(vm):
        """Each loaded tooth's drive flank onto the analytic flank, in the tooth's own frame (run by
        mesh_volume before its P2 validity repair, which keeps the facet numbering)."""
        for d, (a, P) in teeth.items():
            if not len(P):
                continue
            turned = VolumeMesh(mesh=MeshTet2(rz(-a) @ vm.mesh.doflocs, vm.mesh.t))
            attach_contact_flank(pair, which, turned, P, band + 2 * h_max)
            if mod is not None and modifications.is_set(mod):
                relieve(pair, which, turned, mod)
            vm.mesh = MeshTet2(rz(a) @ turned.mesh.doflocs, vm.mesh.t)
            flank[d] = turned.facets["contact_flank"]
        return {f"contact_flank_facets_{d}": int(f.size) for d, f in flank.items()}

    def mesh_at(h_path):
        size = PointsSize(np.vstack(clouds), h_path, h_max, band, growth)
        return mesh_volume(_solid_builder(pair, which, sorted(body_offsets), size), size, order=2, post=post)

    vm, h_contact = mesh_finer_while_self_crossing(mesh_at, h_contact, MESH_RETRIES, MESH_REFINE)
    if vm is None:
        raise MeshingError("generate", f"{which}: the surface mesh crossed itself down to {h_contact:.3g} m on the "
                                       "contact paths")
    X = vm.mesh.doflocs
    r_in = pair.member_size(which)[0]
    clamped = np.flatnonzero(np.abs(np.hypot(X[0], X[1]) - r_in) < 1e-3 * h_contact + 1e-7)
    if clamped.size == 0:
        raise RuntimeError(f"{which}: no node on the clamped radius {r_in:.6g} m")
    return MemberMesh(which=which, mesh=vm.mesh, flank_facets=flank, clamped_nodes=clamped, n_dofs=vm.n_dofs,
                      quality=dict(vm.quality, h_contact_m=h_contact))


def relieve(pair, which: str, vm: VolumeMesh, mod) -> float:
    """Move the nodes of ``vm.nodes['contact_flank']`` (on the analytic flank, tooth frame) along the
    inward normal by the modification's removal at their flank coordinates; returns the largest
    move [m]."""
    nodes = vm.nodes["contact_flank"]
    X = vm.mesh.doflocs.copy()
    _, normal, _, _, _ = project_to_flank(pair, which, X[:, nodes])
    prof, face = pair.flank_coordinates(which, X[:, nodes].T)
    depth = modifications.removal(prof, face, pair.flank_extent(which), mod, which)
    X[:, nodes] -= depth * normal
    vm.mesh = MeshTet2(X, vm.mesh.t)
    return float(np.max(depth, initial=0.0))


def tooth_offsets(pair, labels, centre: int, pitch: float, teeth: dict) -> dict:
    """{member: {label j: (tooth offset d, body-frame angle [rad])}} of the pairs ``labels`` in
    bodies placed at ``phi + centre p`` (the pair ``centre`` on the modelled teeth); ``teeth``:
    {member: tooth count}."""
    out = {}
    for which in ("pinion", "gear"):
        z = teeth[which]
        ang = coupling.tooth_angles(pair, which, pitch, [int(j) - centre for j in labels])
        out[which] = {}
        for j in labels:
            a = ang[int(j) - centre]
            d = a * z / (2 * math.pi)
            if abs(d - round(d)) > 1e-6:
                raise RuntimeError(f"{which}: tooth of pair {j} at {math.degrees(a):.4f} deg is not a whole pitch")
            out[which][int(j)] = (int(round(d)), a)
    return out


# ------------------------------------------------------------------ the CalculiX deck
@dataclass(frozen=True)
class ContactSpec:
    """One tooth pair's contact surfaces: the pair label, the tooth offsets in both bodies, its
    unloaded contact point in the body frames [m] and the radius [m] of its surfaces about it."""

    label: int
    offset_pinion: int
    offset_gear: int
    point_pinion_m: np.ndarray
    point_gear_m: np.ndarray
    radius_m: float


def _lines_of(ids, per_line=12):
    ids = np.asarray(ids)
    return [", ".join(map(str, ids[i:i + per_line])) for i in range(0, ids.size, per_line)]


def write_deck(path, members, placements, contacts, torque_N_m, E, nu, penalty_MPa_per_mm=1e8):
    """Write the CalculiX deck of the whole mesh under torque.

    Parameters
    ----------
    path : output ``.inp``.
    members : [pinion, gear, ...] :class:`MemberMesh`, body frames [m]: the pinion first, then one
        gear body, or (``--gear-teeth-independent``) one per loaded gear tooth.
    placements : [(R1, t1), (R2, t2), ...] fixed frame X = R x + t, one per member.
    contacts : list of :class:`ContactSpec`.
    torque_N_m : moment about +z on the pinion hub [N m] (its sign closes the contacts).
    Returns the surface names per pair, ``[(slave, master)]``.
    """
    path = Path(path)
    lines = ["*HEADING", "all tooth pairs at one pinion angle under torque (gearpair validation.calculix_ltca), "
             "units mm N MPa", "*NODE, NSET=NALL"]
    node_off, elem_off, conns = [], [], []
    n_total = e_total = 0
    for m, (R, t) in zip(members, placements):
        X = (m.mesh.doflocs.T @ np.asarray(R).T + np.asarray(t)) * 1e3
        mesh = m.mesh
        conn = c3d10_connectivity(mesh.doflocs, mesh.t, mesh.t2e, mesh.edges, mesh.nvertices)
        node_off.append(n_total)
        elem_off.append(e_total)
        conns.append(conn)
        lines += [f"{n_total + i + 1}, {x[0]:.10e}, {x[1]:.10e}, {x[2]:.10e}" for i, x in enumerate(X)]
        n_total += X.shape[0]
        e_total += conn.shape[0]
    R1, t1 = placements[0]
    if np.linalg.norm(np.asarray(R1)[:, 2] - [0, 0, 1]) > 1e-12 or np.linalg.norm(np.asarray(t1)[:2]) > 1e-12:
        raise RuntimeError("the deck assumes the pinion axis is the fixed z axis through the origin")
    ref, rot = n_total + 1, n_total + 2
    lines += [f"{ref}, 0.0, 0.0, 0.0", f"{rot}, 0.0, 0.0, 0.0"]
    elsets = ["EPINION"] + [f"EGEAR{k}" for k in range(1, len(members))]
    for k, (name, conn) in enumerate(zip(elsets, conns)):
        lines.append(f"*ELEMENT, TYPE=C3D10, ELSET={name}")
        lines += [f"{elem_off[k] + j + 1}, " + ", ".join(str(node_off[k] + v + 1) for v in c) for j, c in enumerate(conn)]
    lines += ["*MATERIAL, NAME=STEEL", "*ELASTIC", f"{E / 1e6:.6e}, {nu}"]
    lines += [f"*SOLID SECTION, ELSET={name}, MATERIAL=STEEL" for name in elsets]
    lines.append("*NSET, NSET=NBORE")
    lines += _lines_of(np.asarray(members[0].clamped_nodes) + node_off[0] + 1)
    lines.append("*NSET, NSET=NCLAMP")
    lines += _lines_of(np.concatenate([np.asarray(m.clamped_nodes) + node_off[k] + 1
                                       for k, m in enumerate(members) if k > 0]))
    lines += ["*NSET, NSET=NROT", str(rot)]
    names = []
    for c in contacts:
        pair_names = []
        gear_k = next(k for k in range(1, len(members)) if c.offset_gear in members[k].flank_facets)
        for k, d, centre, tag in ((0, c.offset_pinion, c.point_pinion_m, "SP"),
                                  (gear_k, c.offset_gear, c.point_gear_m, "SG")):
            m = members[k]
            f = np.asarray(m.flank_facets[d])
            cen = m.mesh.doflocs[:, m.mesh.facets[:, f]].mean(axis=1)
            f = f[np.linalg.norm(cen.T - centre, axis=1) < c.radius_m]
            if f.size == 0:
                raise RuntimeError(f"pair {c.label}: no {m.which} flank facet within {c.radius_m:.4g} m of its contact")
            name = f"{tag}{c.label - min(x.label for x in contacts) + 1}"
            lines.append(f"*SURFACE, NAME={name}, TYPE=ELEMENT")
            lines += [f"{elem_off[k] + e + 1}, {s}" for e, s in element_faces(m.mesh, f)]
            pair_names.append(name)
        names.append(tuple(pair_names))
    lines += ["*SURFACE INTERACTION, NAME=FRICTIONLESS", "*SURFACE BEHAVIOR, PRESSURE-OVERCLOSURE=LINEAR",
              f"{penalty_MPa_per_mm:.3e}"]
    for slave, master in names:
        lines += ["*CONTACT PAIR, INTERACTION=FRICTIONLESS, TYPE=SURFACE TO SURFACE", f"{slave}, {master}"]
    lines += [f"*RIGID BODY, NSET=NBORE, REF NODE={ref}, ROT NODE={rot}",
              "*STEP, NLGEOM=NO, INC=200", "*STATIC", "1.0, 1.0, 1e-5, 1.0",
              "*BOUNDARY", "NCLAMP, 1, 3, 0.0", f"{ref}, 1, 3, 0.0", f"{rot}, 1, 2, 0.0",
              "*CLOAD", f"{rot}, 3, {torque_N_m * 1e3:.9e}",
              "*NODE PRINT, NSET=NROT", "U"]
    for slave, master in names:
        lines += [f"*CONTACT PRINT, SLAVE={slave}, MASTER={master}", "CF"]
    lines.append("*END STEP")
    path.write_text("\n".join(lines) + "\n")
    return names


# ------------------------------------------------------------------ reading the results
def _numbers(line):
    try:
        return [float(v) for v in line.split()]
    except ValueError:
        return None


def read_rotation(dat_path) -> float:
    """Rotation about z [rad] of the hub's rotation node at the end of the step (``.dat``)."""
    txt = Path(dat_path).read_text().splitlines()
    val = None
    for k, ln in enumerate(txt):
        if ln.strip().startswith("displacements (vx,vy,vz) for set NROT"):
            for nxt in txt[k + 1:]:
                v = _numbers(nxt)
                if v and len(v) == 4:
                    val = v[3]
                    break
    if val is None:
        raise ValueError(f"no rotation of the hub node in {dat_path}")
    return val


def read_pair_forces(dat_path) -> dict:
    """{slave surface: (force (3,) [N] on it, moment about the origin (3,) [N m], contact area [m^2],
    normal force [N])} at the end of the step, from ``*CONTACT PRINT ... CF``."""
    txt = Path(dat_path).read_text().splitlines()
    out = {}
    for k, ln in enumerate(txt):
        s = ln.strip()
        if not s.startswith("statistics for slave set"):
            continue
        slave = s.split("slave set")[1].split(",")[0].strip()
        rows, j = [], k + 1
        while j < len(txt) and len(rows) < 4 and not txt[j].strip().startswith("statistics for"):
            v = _numbers(txt[j])
            if v:
                rows.append(v)
            j += 1
        if rows and len(rows[0]) == 6:
            force, moment = np.array(rows[0][:3]), np.array(rows[0][3:]) * 1e-3
            area = normal = float("nan")
            if len(rows) >= 4 and len(rows[3]) >= 2:
                area, normal = rows[3][0] * 1e-6, rows[3][1]
            out[slave.upper()] = (force, moment, area, normal)
    return out


# ------------------------------------------------------------------ one CalculiX case
@dataclass(frozen=True)
class MeshSizes:
    """Element size on the contact paths, the refined band's half-width, the far-field size and
    the growth between them [m, m, m, -]."""

    h_contact: float
    band: float
    h_max: float
    growth: float


def widened(teeth, gear_type: str) -> list:
    """The tooth offsets a member's body carries in the all-pairs model: the loaded ones and
    :data:`SPARE_TEETH` unloaded teeth beyond each outer one (an outer loaded tooth is then not
    on the sector's free side, which our LTCA's bodies do not have: neighbour support,
    ltca/coupling.py); an involute ring sector is symmetric about the modelled tooth."""
    lo, hi = min(teeth) - SPARE_TEETH, max(teeth) + SPARE_TEETH
    if gear_type != "circular-arc":
        k = max(-lo, hi)
        lo, hi = -k, k
    return list(range(lo, hi + 1))


def build_case(pair, teeth_count: dict, pitch: float, phi: float, labels, psis, sizes: MeshSizes,
               extent_a, body_offsets=None, mod=None, start_rad: float = 0.0, gear_teeth_independent=False):
    """Meshes, placements and contact surfaces of the pairs ``labels`` (their reference-pair
    angles ``psis``) with the pinion at ``phi`` [rad], in bodies placed at ``phi + j_c p``
    (``j_c`` the middle label). ``body_offsets``: {member: tooth offsets the bodies carry}
    (default: the loaded teeth; the involute ring gets the odd count that covers them).
    ``extent_a``: each pair's Hertz semi-major axis (line half-length) at the full design load [m].
    ``mod``: the design's [modification], cut into the loaded flanks. ``start_rad``: the pinion is
    placed this much beyond the rigid-ratio angle in the closing sense (relieved flanks leave every
    pair open there, and CalculiX's pinion would have no stiffness at the start).
    ``gear_teeth_independent``: the gear as one one-tooth body per loaded tooth (the stiffness
    stage's gear body, each clamped on its own), a diagnostic with the body model of an LTCA
    whose ``coupling_members`` leave the gear out."""
    labels = [int(j) for j in labels]
    centre = labels[len(labels) // 2]
    offsets = tooth_offsets(pair, labels, centre, pitch, teeth_count)
    placements = pair.transforms(float(phi + centre * pitch))
    states = pair.contact_states(np.asarray(psis, float))
    paths = {w: pair.contact_path(w, np.linspace(min(psis) - pitch, max(psis) + pitch, 4 * 65)) for w in
             ("pinion", "gear")}
    members = []
    for k, which in enumerate(("pinion", "gear")):
        pts = states.point_pinion if which == "pinion" else states.point_gear
        teeth = {}
        for a_pair, (j, psi) in enumerate(zip(labels, psis)):
            d, a = offsets[which][j]
            teeth[d] = (a, local_path(pair, which, float(psi), paths[which], sizes.band))
            R, t = placements[k]
            moved = R @ (rz(a) @ pts[a_pair]) + t
            if np.linalg.norm(moved - states.point[a_pair]) > 1e-7:
                raise RuntimeError(f"pair {j}: the {which} tooth placed at offset {d} misses the pair's contact point "
                                   f"by {np.linalg.norm(moved - states.point[a_pair]):.3g} m")
        if which == "gear" and gear_teeth_independent:
            for d in sorted(teeth):
                members.append(member_mesh(pair, which, [d], {d: teeth[d]}, sizes.h_contact, sizes.band, sizes.h_max,
                                           sizes.growth, mod))
            continue
        body = (body_offsets or {}).get(which, widened(teeth, pair.gear_type))
        members.append(member_mesh(pair, which, body, teeth, sizes.h_contact, sizes.band, sizes.h_max, sizes.growth,
                                   mod))
    contacts = [ContactSpec(label=j, offset_pinion=offsets["pinion"][j][0], offset_gear=offsets["gear"][j][0],
                            point_pinion_m=rz(offsets["pinion"][j][1]) @ states.point_pinion[a],
                            point_gear_m=rz(offsets["gear"][j][1]) @ states.point_gear[a],
                            radius_m=SURFACE_RADIUS_FACTOR * float(extent_a[a]))
                for a, j in enumerate(labels)]
    sign = float(np.sign(np.nanmean(states.lever_arm1)))
    (R1, t1), gear_place = placements
    placements = [(rz(sign * start_rad) @ R1, t1)] + [gear_place] * (len(members) - 1)
    return members, placements, contacts, sign


def run_ccx(workdir, stem: str, timeout_s: float, threads: int = 1) -> tuple[float, float]:
    """Run ``ccx -i stem`` in ``workdir``; returns (wall time, CPU time) [s]. Raises on failure or
    timeout. The CPU time is what the run costs; on a shared machine the wall time can be many
    times it."""
    ccx = shutil.which("ccx")
    if ccx is None:
        raise RuntimeError("ccx not found: install CalculiX (apt-get install calculix-ccx)")
    env = {**os.environ, "OMP_NUM_THREADS": str(threads), "CCX_NPROC_EQUATION_SOLVER": str(threads)}
    t0, c0 = time.perf_counter(), resource.getrusage(resource.RUSAGE_CHILDREN)
    with open(Path(workdir) / f"{stem}.log", "w") as log:
        proc = subprocess.run(["nice", "-n", "10", ccx, "-i", stem], cwd=workdir, timeout=timeout_s,
                              stdout=log, stderr=subprocess.STDOUT, env=env)
    dt = time.perf_counter() - t0
    c1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (c1.ru_utime - c0.ru_utime) + (c1.ru_stime - c0.ru_stime)
    tail = (Path(workdir) / f"{stem}.log").read_text()[-2000:]
    if proc.returncode != 0 or "*ERROR" in tail or "Job finished" not in tail:
        raise RuntimeError(f"ccx failed on {Path(workdir) / stem}.inp (exit {proc.returncode}):\n{tail}")
    return dt, cpu


def solve_case(pair, teeth_count, pitch, phi, labels, psis, sizes, extent_a, torque_N_m, E, nu, workdir, stem,
               timeout_s, threads=1, body_offsets=None, penalty=1e8, mod=None, start_rad=0.0,
               gear_teeth_independent=False) -> dict:
    """Mesh, write, run and read one CalculiX case: the rotation [rad] from the rigid-ratio angle
    (``start_rad`` + CalculiX's; positive closing the contacts, as the LTCA's), each pair's
    contact force and torque, DOFs and times."""
    t0 = time.perf_counter()
    members, placements, contacts, sign = build_case(pair, teeth_count, pitch, phi, labels, psis, sizes, extent_a,
                                                     body_offsets, mod, start_rad, gear_teeth_independent)
    t_mesh = time.perf_counter() - t0
    Path(workdir).mkdir(parents=True, exist_ok=True)
    names = write_deck(Path(workdir) / f"{stem}.inp", members, placements, contacts, sign * torque_N_m, E, nu,
                       penalty)
    dt, cpu = run_ccx(workdir, stem, timeout_s, threads)
    dat = Path(workdir) / f"{stem}.dat"
    forces = read_pair_forces(dat)
    pair_torque = [sign * -forces[s][1][2] if s in forces else float("nan") for s, _ in names]
    pair_normal = [abs(forces[s][3]) if s in forces else float("nan") for s, _ in names]
    return dict(rotation_rad=start_rad + sign * read_rotation(dat), start_rad=start_rad,
                labels=[c.label for c in contacts],
                pair_torque_N_m=pair_torque, pair_normal_force_N=pair_normal,
                dofs=int(sum(m.n_dofs for m in members)), dofs_pinion=int(members[0].n_dofs),
                dofs_gear=int(sum(m.n_dofs for m in members[1:])), ccx_s=dt, ccx_cpu_s=cpu, mesh_s=t_mesh,
                teeth=dict(pinion=sorted(members[0].flank_facets),
                           gear=sorted(d for m in members[1:] for d in m.flank_facets)),
                min_sicn=float(min(m.quality.get("min_sicn", float("nan")) for m in members)))


# ------------------------------------------------------------------ ours, and the check per angle
def stage_results(design, cache_dir, results_dir, jobs: int = 1) -> dict:
    """The results of the stages up to ``ltca`` (computed, or from the cache), {stage: result}."""
    stages = registry.plan(design, "ltca")
    cache = Cache(cache_dir)
    runner_run.run(design, stages, cache, results_dir, jobs=jobs, quiet=True)
    keys, _ = runner_run.plan_keys(design, stages, cache)
    return {st.name: cache.load(st.name, keys[st.name]) for st in stages}


def ours_single(design, pair, st, lt, psi: float, torque_N_m: float) -> tuple[float, float]:
    """The LTCA's rotation [rad] with the pair at reference angle ``psi`` alone under ``torque_N_m``:
    its own block (the stiffness stage's bodies, cells and near field, ltca.cells, as the stage
    builds them) without coupling or support, the design's modification in its gaps as the stage
    has it; and the pair's unloaded rotation (its kinematic TE) [rad]."""
    E, nu = design.material.youngs_modulus_Pa, design.material.poisson_ratio
    force = normal_force(float(np.max(lt.torque_N_m)), lt.lever_arm_m)
    states = pair.contact_states(np.array([psi]))
    beyond = problem.reach(pair, states, force, E, nu)
    cs = cells.cell_set(pair, float(psi), states, st.surfaces, st.candidate_radius_m, float(beyond[0]), force, E, nu,
                        st.grid_spacing_m, design.fe.near_field)
    mod = design.modification
    theta0 = modifications.contact_point_gap(pair, cs, mod) / abs(cs.lever_arm_contact_m)
    sol = mesh_contact.solve_mesh(cs.compliance_m_per_N, cs.gap_m + modifications.cell_gap(pair, cs, mod),
                                  cs.lever_arm_m, np.zeros(cs.n, int), torque_N_m, theta0)
    return float(sol.rotation_rad), float(theta0)


def start_rotation(theta0: float, lever_arm_m: float) -> float:
    """Where CalculiX's pinion starts [rad] beyond the rigid-ratio angle: 0 for conjugate flanks
    (every pair touches there), else the LTCA's kinematic TE ``theta0`` and
    :data:`START_OVERCLOSURE_M` more along the line of action, so that a pair overlaps at the
    start (its rotation is otherwise a zero-stiffness mode); the overlap is part of the rotation
    read, not an error."""
    return 0.0 if theta0 <= 0.0 else theta0 + START_OVERCLOSURE_M / lever_arm_m


def spread_indices(n: int, k: int) -> list:
    """``k`` of ``n`` angle indices spread over the mesh period (the middles of k equal parts)."""
    return sorted({int(math.floor((m + 0.5) * n / k)) for m in range(k)})


def single_body_offsets(pair) -> dict:
    """The stiffness stage's bodies as tooth offsets: one tooth (circular-arc), the design's
    ``teeth_in_model`` (involute ring)."""
    k = getattr(pair, "teeth_in_model", 1) // 2
    return {w: list(range(-k, k + 1)) for w in ("pinion", "gear")}


def same_case(stored: dict | None, phi: float, labels, torque_N_m: float, sizes: MeshSizes, theta0: float,
              gear_teeth_independent: bool) -> bool:
    """Whether an earlier run's record ``stored`` of one angle has the CalculiX model of this one:
    the same angle, pairs, torque, mesh sizes, start (the kinematic TE) and gear body model. Our
    LTCA's settings ([ltca] coupling and support) are not in the CalculiX model."""
    if not stored:
        return False
    z = stored["sizes"]
    return (list(stored["labels"]) == list(labels) and math.isclose(stored["phi_deg"], math.degrees(phi), abs_tol=1e-9)
            and math.isclose(stored["torque_N_m"], torque_N_m, rel_tol=1e-12)
            and math.isclose(stored["rotation_unloaded_rad"], theta0, rel_tol=1e-9, abs_tol=1e-15)
            and bool(stored.get("gear_teeth_independent", False)) == bool(gear_teeth_independent)
            and all(math.isclose(z[k], v, rel_tol=1e-12) for k, v in (
                ("h_contact_m", sizes.h_contact), ("band_m", sizes.band), ("h_max_m", sizes.h_max),
                ("growth", sizes.growth))))


def check_angle(design, res, res_indep, i: int, sizes: MeshSizes, workdir, timeout_s, threads, single=True,
                gear_teeth_independent=False, stored=None) -> dict:
    """CalculiX against the LTCA at the pinion angle ``phi_rad[i]`` (design torque): all pairs, and
    (``single``) the most loaded pair alone. ``stored``: an earlier run's record of this angle,
    whose CalculiX results are taken instead of running CalculiX again where its model is the
    same (:func:`same_case`; the pair alone also at the same pair and torque)."""
    tca_r, st, lt = res["tca"], res["stiffness"], res["ltca"]
    pair = gear_types.from_record(tca_r.gear_type, dict(tca_r.geometry))
    d = lt.design_index
    n = int(np.sum(lt.pair_label[i] != -999))
    labels, psis = [int(j) for j in lt.pair_label[i, :n]], lt.pair_psi_rad[i, :n]
    share, T = lt.pair_torque_share[d, i, :n], float(lt.torque_N_m[d])
    E, nu = design.material.youngs_modulus_Pa, design.material.poisson_ratio
    z = {"pinion": design.gear.teeth_pinion, "gear": design.gear.teeth_gear}
    pitch = float(lt.pitch_rad)
    ext = pair.contact_extent(pair.contact_states(psis), normal_force(T, lt.lever_arm_m), E, nu).a_m
    phi = float(lt.phi_rad[i])
    tag = f"{design.name}_{i:03d}"
    mod = design.modification if modifications.is_set(design.modification) else None
    theta0 = float(lt.unloaded_te_rad[i])
    reuse = same_case(stored, phi, labels, T, sizes, theta0, gear_teeth_independent)
    if reuse:
        ccx_all = stored["ccx"]
    else:
        ccx_all = solve_case(pair, z, pitch, phi, labels, psis, sizes, ext, T, E, nu, workdir, f"{tag}_all",
                             timeout_s, threads, mod=mod, start_rad=start_rotation(theta0, lt.lever_arm_m),
                             gear_teeth_independent=gear_teeth_independent)
    ours = float(lt.loaded_te_rad[d, i])
    li = res_indep["ltca"]
    if [int(j) for j in li.pair_label[i, :n]] != labels:
        raise RuntimeError(f"angle {i}: the LTCA with and without coupling has other pairs in contact")
    indep = float(li.loaded_te_rad[d, i])
    rec = dict(design=design.name, index=i, phi_deg=math.degrees(phi), torque_N_m=T, labels=labels,
               gear_teeth_independent=bool(gear_teeth_independent),
               pairs_loaded_ours=int(np.sum(share > 1e-6)), share_ours=[float(s) for s in share],
               share_ours_independent=[float(s) for s in li.pair_torque_share[d, i, :n]],
               force_ours_N=[float(f) for f in lt.pair_force_N[d, i, :n]],
               force_ours_independent_N=[float(f) for f in li.pair_force_N[d, i, :n]],
               rotation_ours_rad=ours, rotation_ours_independent_rad=indep,
               rotation_ccx_rad=ccx_all["rotation_rad"], ccx=ccx_all, rotation_unloaded_rad=theta0,
               ccx_reused=bool(reuse),
               difference=(ccx_all["rotation_rad"] - theta0) / (ours - theta0) - 1.0,
               difference_independent=(ccx_all["rotation_rad"] - theta0) / (indep - theta0) - 1.0,
               sizes=dict(h_contact_m=sizes.h_contact, band_m=sizes.band, h_max_m=sizes.h_max, growth=sizes.growth))
    tq = np.asarray(ccx_all["pair_torque_N_m"])
    rec["share_ccx"] = [float(v) for v in tq / np.nansum(tq)]
    rec["pairs_loaded_ccx"] = int(np.sum(tq > 1e-3 * np.nanmax(tq)))
    if single:
        a = int(np.argmax(share))
        Tj = float(share[a]) * T
        ours_one, theta0_one = ours_single(design, pair, st, lt, float(psis[a]), Tj)
        old = (stored or {}).get("single")
        if reuse and old and old["label"] == labels[a] and math.isclose(old["torque_N_m"], Tj, rel_tol=1e-12):
            alone = old["ccx"]
        else:
            alone = solve_case(pair, z, pitch, float(psis[a]) - labels[a] * pitch, [labels[a]], psis[a:a + 1], sizes,
                               ext[a:a + 1], Tj, E, nu, workdir, f"{tag}_single", timeout_s, threads,
                               body_offsets=single_body_offsets(pair), mod=mod,
                               start_rad=start_rotation(theta0_one, lt.lever_arm_m))
        rec["single"] = dict(label=labels[a], torque_N_m=Tj, rotation_ours_rad=ours_one,
                             rotation_unloaded_rad=theta0_one, rotation_ccx_rad=alone["rotation_rad"], ccx=alone,
                             difference=(alone["rotation_rad"] - theta0_one) / (ours_one - theta0_one) - 1.0)
    return rec


# ------------------------------------------------------------------ report and command line
def _pct(x) -> str:
    return f"{100 * x:+.2f} %"


def _list(values, fmt="{:.0f}") -> str:
    return " / ".join(fmt.format(v) for v in values)


#: the criterion of issue 19, item 6: CalculiX's pinion rotation within this of ours
TOLERANCE = 0.02


def _verdict(recs, key) -> str:
    worst = max(recs, key=lambda r: abs(r[key]))
    ok = all(abs(r[key]) <= TOLERANCE for r in recs)
    return (f"{'within' if ok else 'NOT within'} {100 * TOLERANCE:.0f} % at every angle (largest difference "
            f"{_pct(worst[key])} at {worst['phi_deg']:.3f} deg)")


def report(records_dir) -> str:
    """results/validation/calculix_ltca.md from every design's records (``<design>.json``)."""
    recs, overrides = [], {}
    for f in sorted(Path(records_dir).glob("*.json")):
        data = json.loads(f.read_text())
        recs += data["angles"]
        overrides[data["design"]] = data.get("overrides", [])
    head = ["# CalculiX against the loaded tooth contact analysis (issue 19, item 6)", "",
            "Each row: the whole mesh at one pinion angle under the design torque, every pair on the LTCA's "
            "lattice at that angle in contact at once in one CalculiX 2.20 model (curved C3D10, multi-tooth "
            "bodies, frictionless surface-to-surface penalty contact, torque on the pinion hub, pinion rotation "
            "read), against the LTCA's loaded transmission error at the same angle (`ltca` stage, "
            "`LtcaResult.loaded_te_rad`): 'coupled' is the design as it is (tooth-to-tooth coupling and "
            "neighbour support, ltca/coupling.py), 'independent' the same design with `[ltca] coupling_teeth = 0`, "
            "`neighbour_support = false`. Forces: each pair's normal force, in the order of the pair labels "
            "(the pair that entered the mesh first is the lowest label). Rotations are from the rigid-ratio angle; "
            "the ratios are of the elastic part, the rotation less the kinematic TE of the design's modification "
            "(the LTCA's `unloaded_te_rad`, 0 for unmodified flanks), which both models share. Model and method: the docstring of "
            "validation/calculix_ltca.py. Command: `python -m validation.calculix_ltca designs/<design>.toml "
            "--angles 2` (records in results/validation/calculix_ltca/); a row marked 'stored run' took "
            "CalculiX's results from an earlier run of the same CalculiX model (`--ccx-records`).", "",
            "| design | pinion angle [deg] | pairs | CalculiX rotation [urad] | ours coupled [urad] "
            "| ours independent [urad] | kinematic TE [urad] | CalculiX / coupled | CalculiX / independent "
            "| pair forces CalculiX [N] | pair forces coupled [N] | pair forces independent [N] | CalculiX DOFs "
            "| CalculiX wall (CPU) [s] |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    rows = [f"| {r['design']} | {r['phi_deg']:.3f} | {_list(r['labels'], '{:d}')} "
            f"| {1e6 * r['rotation_ccx_rad']:.3f} | {1e6 * r['rotation_ours_rad']:.3f} "
            f"| {1e6 * r['rotation_ours_independent_rad']:.3f} | {1e6 * r.get('rotation_unloaded_rad', 0.0):.3f} "
            f"| {1 + r['difference']:.4f} "
            f"| {1 + r['difference_independent']:.4f} | {_list(r['ccx']['pair_normal_force_N'])} "
            f"| {_list(r['force_ours_N'])} | {_list(r['force_ours_independent_N'])} | {r['ccx']['dofs']} "
            f"| {r['ccx']['ccx_s']:.0f} ({r['ccx']['ccx_cpu_s']:.0f}){' stored run' if r.get('ccx_reused') else ''} |"
            for r in recs]
    verdict = ["", "## Against the criterion (CalculiX rotation within 2 % of ours)", ""]
    for name in dict.fromkeys(r["design"] for r in recs):
        sub = [r for r in recs if r["design"] == name]
        changed = f" (with `--set {' '.join(overrides[name])}`)" if overrides.get(name) else ""
        verdict.append(f"- {name}{changed}, {len(sub)} angles: coupled {_verdict(sub, 'difference')}; independent "
                       f"teeth {_verdict(sub, 'difference_independent')}.")
    split = ["", "## Where a difference comes from", "",
             "One pair alone (the one the LTCA loads most at that angle, at the torque it carries there) on the "
             "stiffness stage's bodies (one-tooth sector / the involute ring of `teeth_in_model`), meshed by the "
             "same rules, against the LTCA's own block for that pair (the stiffness stage's FE, no coupling): "
             "CalculiX's mesh and formulation error at that load. 'All pairs over pair alone' divides it out of "
             "the all-pairs ratio: what is left is how CalculiX's tooth-to-tooth interaction differs from ours.", "",
             "| design | pinion angle [deg] | pair alone: label, torque [N m] | ours [urad] | CalculiX [urad] "
             "| CalculiX / ours, pair alone | all pairs over pair alone: coupled | all pairs over pair alone: "
             "independent | coupled / independent in ours | torque shares CalculiX | shares coupled "
             "| shares independent |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in recs:
        s = r.get("single")
        if not s:
            continue
        split.append(f"| {r['design']} | {r['phi_deg']:.3f} | {s['label']}, {s['torque_N_m']:.2f} | "
                     f"{1e6 * s['rotation_ours_rad']:.3f} | {1e6 * s['rotation_ccx_rad']:.3f} | "
                     f"{1 + s['difference']:.4f} | {(1 + r['difference']) / (1 + s['difference']):.4f} | "
                     f"{(1 + r['difference_independent']) / (1 + s['difference']):.4f} | "
                     f"{r['rotation_ours_rad'] / r['rotation_ours_independent_rad']:.4f} | "
                     f"{_list(r['share_ccx'], '{:.3f}')} | {_list(r['share_ours'], '{:.3f}')} | "
                     f"{_list(r['share_ours_independent'], '{:.3f}')} |")
    sizes = ["", "## Meshes", "",
             "| design | pinion angle [deg] | h on the paths [mm] | band [mm] | far field [mm] | growth | DOFs "
             "pinion + gear (all pairs) | min SICN | DOFs (pair alone) | wall (CPU) pair alone [s] |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in recs:
        z, c, s = r["sizes"], r["ccx"], r.get("single", {}).get("ccx", {})
        times = f"{s['ccx_s']:.0f} ({s['ccx_cpu_s']:.0f})" if s else ""
        sizes.append(f"| {r['design']} | {r['phi_deg']:.3f} | {1e3 * z['h_contact_m']:.3f} | {1e3 * z['band_m']:.2f} "
                     f"| {1e3 * z['h_max_m']:.2f} | {z['growth']} | {c['dofs_pinion']} + {c['dofs_gear']} | "
                     f"{c['min_sicn']:.3f} | {s.get('dofs', '')} | {times} |")
    return "\n".join(head + rows + verdict + split + sizes) + "\n"


def parse_args(argv):
    p = argparse.ArgumentParser(prog="python -m validation.calculix_ltca", description=__doc__.split("\n\n")[0])
    p.add_argument("design", help="design file (TOML)")
    p.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                   help="change one design value (repeatable), for our LTCA and the CalculiX model alike")
    p.add_argument("--angles", type=int, default=2, help="angles spread over the mesh period (default 2)")
    p.add_argument("--index", type=int, nargs="*", help="LTCA angle indices instead of --angles")
    p.add_argument("--factor", type=float, help="element size on the contact paths as a multiple of the smallest "
                   "Hertz semi-minor axis (half-width) at the design load (default: the design's [mesh])")
    p.add_argument("--size-max-mm", type=float, help="far-field element size (default: the design's [mesh])")
    p.add_argument("--growth", type=float, help="size growth away from the band (default: the design's [mesh])")
    p.add_argument("--band-mm", type=float, help="refined band half-width (default: the stiffness stage's)")
    p.add_argument("--no-single", action="store_true", help="skip the one-pair-alone runs")
    p.add_argument("--gear-teeth-independent", action="store_true",
                   help="diagnostic: the CalculiX gear as one one-tooth body per loaded tooth (the body model of an "
                   "LTCA without the gear in [ltca] coupling_members); records go to calculix_ltca_gear_independent/")
    p.add_argument("--ccx-records", metavar="FILE", help="an earlier run's records (calculix_ltca/<design>.json): "
                   "CalculiX's results taken from there where its model is the same (angle, pairs, torque, mesh "
                   "sizes), so that a change of our LTCA alone ([ltca] coupling) is scored without running CalculiX")
    p.add_argument("--stem", help="name of the report and records folder (default calculix_ltca, or "
                   "calculix_ltca_gear_independent with --gear-teeth-independent)")
    p.add_argument("--timeout", type=float, default=1800.0, help="per CalculiX run [s]")
    p.add_argument("--threads", type=int, default=1, help="CalculiX solver threads")
    p.add_argument("--jobs", type=int, default=1, help="worker processes of the pipeline stages")
    p.add_argument("--cache-dir", default=str(ROOT / ".cache"))
    p.add_argument("--results-dir", default=str(ROOT / "results"))
    p.add_argument("--workdir", default=None, help="where the decks go (default: a temporary folder)")
    p.add_argument("--out", default=str(ROOT / "results" / "validation"), help="where calculix_ltca.md goes")
    return p.parse_args(argv)


def sizes_for(design, pair, args) -> MeshSizes:
    """The CalculiX mesh sizes: the stiffness stage's (fem.problem) unless the options change them."""
    phi_fe = problem.fe_positions(design, pair)
    _, _, spec, ext, _ = problem.path_and_spec(design, pair, phi_fe)
    factor = design.mesh.contact_size_factor if args.factor is None else args.factor
    return MeshSizes(h_contact=factor * float(np.min(ext.b_m)),
                     band=spec.band if args.band_mm is None else 1e-3 * args.band_mm,
                     h_max=spec.h_max if args.size_max_mm is None else 1e-3 * args.size_max_mm,
                     growth=spec.growth if args.growth is None else args.growth)


def stored_records(path) -> dict:
    """{angle index: record} of an earlier run's records file (``--ccx-records``), {} for None."""
    if path is None:
        return {}
    recs = json.loads(Path(path).read_text())["angles"]
    return {int(r["index"]): r for r in recs}


def main(argv=None) -> int:
    args = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        design = load_design(args.design, args.set)
        indep = load_design(args.design, [*args.set, "ltca.coupling_teeth=0", "ltca.neighbour_support=false"])
        if tooth_errors.is_set(design.errors):
            raise DesignError(design.path, ["[errors]: the CalculiX model has every tooth nominal; allowed: none "
                                            "set"])
        for name, v in (("--angles", args.angles), ("--threads", args.threads), ("--jobs", args.jobs)):
            if v < 1:
                raise DesignError(design.path, [f"{name} = {v}; allowed: >= 1"])
    except DesignError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    try:
        stored = stored_records(args.ccx_records)
    except (OSError, ValueError, KeyError, TypeError) as exc:
        print(f"error: --ccx-records {args.ccx_records}: {exc}; allowed: the <design>.json a run of this command "
              "wrote", file=sys.stderr)
        return 2
    res = stage_results(design, args.cache_dir, args.results_dir, args.jobs)
    res_indep = stage_results(indep, args.cache_dir, args.results_dir, args.jobs)
    lt = res["ltca"]
    if not np.allclose(lt.phi_rad, res_indep["ltca"].phi_rad):
        raise RuntimeError("the LTCA with and without coupling solved different angles")
    idx = args.index if args.index else spread_indices(len(lt.phi_rad), args.angles)
    bad = [i for i in idx if not 0 <= i < len(lt.phi_rad)]
    if bad:
        print(f"error: --index {bad}: allowed 0 .. {len(lt.phi_rad) - 1}", file=sys.stderr)
        return 2
    pair = gear_types.from_record(res["tca"].gear_type, dict(res["tca"].geometry))
    sizes = sizes_for(design, pair, args)
    workdir = Path(args.workdir or tempfile.mkdtemp(prefix="ccx_ltca_"))
    recs = []
    for i in idx:
        print(f"{design.name}: angle {i} ({math.degrees(lt.phi_rad[i]):.3f} deg), decks in {workdir}", flush=True)
        r = check_angle(design, res, res_indep, i, sizes, workdir, args.timeout, args.threads, not args.no_single,
                        args.gear_teeth_independent, stored.get(i))
        print(f"  ours {r['rotation_ours_rad']:.6e} rad, CalculiX {r['rotation_ccx_rad']:.6e} rad "
              f"({_pct(r['difference'])}; {r['ccx']['dofs']} DOFs, {r['ccx']['ccx_s']:.0f} s)"
              + (f"; pair alone {_pct(r['single']['difference'])}" if "single" in r else ""), flush=True)
        recs.append(r)
    out = Path(args.out)
    stem = args.stem or ("calculix_ltca_gear_independent" if args.gear_teeth_independent else "calculix_ltca")
    records = out / stem
    records.mkdir(parents=True, exist_ok=True)
    write_text(records / f"{design.name}.json", json.dumps(dict(design=design.name, design_hash=design.digest(),
                                                                overrides=list(args.set), angles=recs),
                                                           indent=1, default=_plain))
    write_text(out / f"{stem}.md", report(records))
    print(f"written: {out / f'{stem}.md'}")
    return 0


def _plain(x):
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, np.generic):
        return x.item()
    raise TypeError(type(x))


if __name__ == "__main__":
    sys.exit(main())
