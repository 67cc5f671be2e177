"""Tooth-to-tooth coupling through the bodies: how a load on one tooth deflects its neighbours.

Each pair's own cells see the compliance of the stiffness stage's one-tooth bodies (fine mesh,
near field). A load on one tooth also deflects the teeth beside it, through the rim and the
hub: every tooth of a member is the same tooth rotated, so one set of influence solves on a
multi-tooth body serves every pair of teeth (Vijayakar's and LDP's use of rotational symmetry):

* per member, a body carrying the modelled tooth and ``D`` teeth on each side
  (:meth:`geometry.tooth_pair.ToothPair.multi_tooth_solid`; the whole ring when they cover the
  member), meshed with coarse P2 elements (the coupling is a far field, smooth over a tooth),
  clamped as the one-tooth body is;
* sample points on the modelled tooth's flank along the loaded contact (the cells of every
  lattice angle, thinned to a grid of the element size); a unit normal load at each sample,
  slightly below the flank, and the normal displacement read at the same samples turned onto
  each neighbour ``d``: ``G_d`` (samples x samples) [m/N];
* the block between pairs a and b of one pinion angle, ``P_a G_(ja - jb) P_b^T`` of both members
  (P: linear interpolation from the samples to a pair's cells in the flank coordinates).

What it leaves out is measured (:meth:`Coupled.summary`): the coupling beyond ``D`` teeth (the
last kept neighbour's share against the first), and the difference between the one-tooth body's
own compliance and the same tooth in the multi-tooth body (the free sector sides of the
one-tooth model), both on the coarse mesh.

SI units.
"""
from __future__ import annotations

import hashlib
import json
import math
import time

import numpy as np
from scipy.spatial import Delaunay, cKDTree

from design.errors import DesignError
from fem.elasticity import ClampedBody
from fem.mesh import (MeshingError, PathSize, distance_threshold_fields, is_self_crossing,
                      mesh_finer_while_self_crossing, mesh_volume)
from fem.near_field import depth_points, probes_at
from fem.tooth_mesh import project_to_flank
from runner.sources import source_hashes

#: depth of the coupling loads and readings below the flank, in coarse elements
DEPTH_FACTOR = 0.5
#: the far-field own-tooth comparison uses sample pairs at least this many elements apart
FAR_FACTOR = 3.0
#: a coupling body that gmsh cannot mesh at the element size is retried this often, finer by MESH_REFINE
MESH_RETRIES, MESH_REFINE = 4, 0.7
#: along a narrow feature (a tooth space closing in a V) the elements are NARROW_FACTOR x the size,
#: growing back at NARROW_GRADING
NARROW_FACTOR, NARROW_GRADING = 0.3, 0.5
#: away from the loaded flank regions (beyond NEAR_RADIUS elements) the elements grow at FAR_GRADING
#: to FAR_SIZE x the size: the rim and hub only carry the far field between the teeth
NEAR_RADIUS, FAR_GRADING, FAR_SIZE = 2.0, 0.3, 3.0
#: unit loads solved per call of the factorisation (memory: n_dofs x SOLVE_COLUMNS x 8 B a copy)
SOLVE_COLUMNS = 64


#: the parts of the body model between the teeth: the blocks between pairs, and the own tooth's
#: support by its neighbours (the one-tooth bodies' free sector sides corrected)
PARTS = ("coupling", "support")


class CouplingBodyError(RuntimeError):
    """A member's multi-tooth body could not be meshed at any size tried, or has no clamped node."""


class Independent:
    """No coupling between teeth: each pair's cells see only their own teeth's compliance."""

    def blocks(self, positions, labels, parts=PARTS) -> dict:
        return {}

    def summary(self) -> dict:
        return dict(model="independent teeth", neighbours=0)


def _rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def tooth_angles(pair, which: str, pitch: float, offsets) -> dict:
    """Body-frame rotation angle [rad] of the tooth ``d`` labels away from the modelled one:
    the angle of R(phi)^T R(phi + d p) about the member's axis (ltca.lattice)."""
    k = 0 if which == "pinion" else 1
    R0 = pair.transforms(0.0)[k][0]
    out = {}
    for d in offsets:
        Q = R0.T @ pair.transforms(d * pitch)[k][0]
        out[int(d)] = math.atan2(Q[1, 0], Q[0, 0])
    return out


def samples(pair, which: str, sets, spacing: float):
    """Sample points (3, s) and outward normals (3, s) on the modelled tooth's flank: the cells'
    centres of every lattice angle, one per ``spacing`` x ``spacing`` square of the flank
    coordinates."""
    pts = [cs.points_pinion_m if which == "pinion" else cs.points_gear_m for cs in sets if cs.n]
    P = np.concatenate(pts)
    prof, face = pair.flank_coordinates(which, P)
    key = np.stack([np.floor(prof / spacing), np.floor(face / spacing)], 1).astype(np.int64)
    _, first = np.unique(key, axis=0, return_index=True)
    X = P[np.sort(first)].T
    Y, n, _, _, _ = project_to_flank(pair, which, X)
    return Y, n


def _body(pair, which, neighbours, h, near, E, nu, solver, sections=None):
    """The coarse clamped body with ``neighbours`` teeth each side (0: the one-tooth sector), and
    the element size it was meshed with: ``h`` at the points ``near`` (n, 3) (:class:`_Size`), or
    smaller where gmsh's surface mesh of a narrow face (the gear's tooth-space bottoms) crossed
    itself at ``h`` (:data:`fem.mesh.SELF_CROSSING`). ``sections``: the tca's one-tooth sections
    (33 stations, fine profiles), lofted from when given; where their many narrow patches make the
    surface mesh cross itself, the member's own coarse loft (17 stations) is tried at the same
    ``h`` before a smaller one: the default gear's 9-tooth body crossed itself from the tca's
    sections at every size down to 0.6 mm and meshes from its own at 2.5 mm."""
    r_in = pair.member_size(which)[0]

    def mesh_with(h, secs):
        size = _Size(h, near)

        def build(gmsh):
            vol, lines = pair.multi_tooth_solid(which, neighbours, sections=secs)
            size.refine(lines)                   # read by mesh_volume after build, when it meshes
            gmsh.model.addPhysicalGroup(3, [vol], name="body")
        return mesh_volume(build, size, order=2)

    def mesh_at(h):
        if sections is None:
            return mesh_with(h, None)
        try:
            return mesh_with(h, sections)
        except MeshingError as exc:              # the tca's fine sections (many narrow patches)
            if not is_self_crossing(exc):
                raise
            return mesh_with(h, None)            # the member's own coarse loft, at the same size

    vm, h = mesh_finer_while_self_crossing(mesh_at, h, MESH_RETRIES, MESH_REFINE)
    if vm is None:
        raise CouplingBodyError(f"{which}: the coupling body could not be meshed down to {h:.3g} m (surface mesh crossing itself)")
    X = vm.mesh.doflocs
    fixed = np.flatnonzero(np.abs(np.hypot(X[0], X[1]) - r_in) < 1e-3 * h + 1e-7)
    if fixed.size == 0:
        raise CouplingBodyError(f"{which}: no node of the coupling body on the clamped radius {r_in:.6g} m")
    return ClampedBody(vm.mesh, fixed, E, nu, solver=solver), vm.n_dofs, h


class _Size:
    """Element size of a coupling body [m]: ``h`` within NEAR_RADIUS h of the loaded flank regions
    of the modelled teeth (``near``, (n, 3): the samples turned onto every tooth of the body),
    growing at FAR_GRADING to FAR_SIZE h in the rim and hub away from them, and refined to
    NARROW_FACTOR h along the narrow features' polylines once :meth:`refine` has them. Without
    the growth an involute gear's ring (the rim of the whole disc is in the body) took 7.4e5 P2
    DOFs and 8 GB to factorise at 2.5 mm."""

    def __init__(self, h, near):
        self.h, self.near, self.narrow = h, np.asarray(near, float), None
        self.h_max = FAR_SIZE * h                  # read by fem.mesh.mesh_volume (Mesh.MeshSizeMax)
        self._near_tree, self._narrow_tree = cKDTree(self.near), None

    def refine(self, lines):
        lines = [np.asarray(L, float) for L in lines if len(L) > 1]
        if lines:                                  # PathSize densifies each polyline
            self.narrow = np.vstack([PathSize(L, NARROW_FACTOR * self.h, self.h, self.h).points for L in lines])
            self._narrow_tree = cKDTree(self.narrow)

    def _parts(self):
        h, far = self.h, FAR_SIZE * self.h
        out = [(self._near_tree, self.near, h, far, NEAR_RADIUS * h, FAR_GRADING)]
        if self.narrow is not None:
            out.append((self._narrow_tree, self.narrow, NARROW_FACTOR * h, far, h, NARROW_GRADING))
        return out

    def __call__(self, x, y, z):
        sizes = []
        for tree, _, h0, h1, r, g in self._parts():
            d, _ = tree.query((x, y, z))
            sizes.append(min(h1, h0 + g * max(0.0, d - r)))
        return min(sizes)

    def add_gmsh_fields(self, gmsh) -> int:
        """Distance + Threshold per part, their Min as the background (:func:`fem.mesh.distance_threshold_fields`)."""
        return distance_threshold_fields(gmsh, [(points, h0, h1, r, g) for _, points, h0, h1, r, g in self._parts()])


def _normal_probes(body, X, normals, depth):
    """(n, n_dofs): n_i . u at the points X_i - d n_i inside the body (loads are its transpose)."""
    _, _, cells, ref, src = depth_points(body.mesh, X, normals, depth)
    Pm = probes_at(body.basis, cells, ref)
    n = X.shape[1]
    return sum(Pm[c * n:(c + 1) * n].multiply(normals[c, src][:, None]) for c in range(3)).tocsr()


def _influence(body, loads, readers: dict) -> dict:
    """{d: readers[d] @ U}, U the displacements under the unit loads ``loads.T`` (one column per
    sample), solved SOLVE_COLUMNS columns at a time: the dense (n_dofs, samples) displacements of a
    whole ring (about 3e5 DOFs x 500 samples on an involute gear) would take gigabytes per copy."""
    n = loads.shape[0]
    out = {d: np.empty((R.shape[0], n)) for d, R in readers.items()}
    for j in range(0, n, SOLVE_COLUMNS):
        U = body.solve_loads(loads[j:j + SOLVE_COLUMNS].T.toarray())
        for d, R in readers.items():
            out[d][:, j:j + SOLVE_COLUMNS] = R @ U
    return out


def coupling_item(args: dict) -> dict:
    """Item of the ltca stage: one member's coupling matrices ``G_d`` between its sample points
    (top-level, picklable)."""
    t0 = time.perf_counter()
    pair, which, X, N = args["pair"], args["which"], args["X"], args["normals"]
    h, E, nu, solver = args["h"], args["E"], args["nu"], args["solver"]
    depth = DEPTH_FACTOR * h
    out = dict(which=which, G={}, n_samples=int(X.shape[1]))
    # the loaded flank region of every tooth of the multi-tooth body (the samples turned onto it)
    turned = np.hstack([_rz(a) @ X for a in args["angles"].values()]).T
    for neighbours, tag in ((args["neighbours"], "multi"), (0, "single")):
        near = turned if tag == "multi" else X.T
        body, n_dofs, h_used = _body(pair, which, neighbours, h, near, E, nu, solver, args.get("sections"))
        out[f"element_size_{tag}_m"] = h_used
        P0 = _normal_probes(body, X, N, depth)
        readers = {0: P0}
        if tag == "multi":
            readers.update({d: _normal_probes(body, _rz(a) @ X, _rz(a) @ N, depth)
                            for d, a in args["angles"].items() if d})
        G = _influence(body, P0, readers)
        out[f"G0_{tag}"] = G.pop(0)
        out[f"n_dofs_{tag}"] = int(n_dofs)
        if tag == "multi":
            out["G"].update(G)
        body.free_memory()
    out["seconds"] = time.perf_counter() - t0
    return out


def interpolation(pair, which: str, X, cells_points):
    """(cells, samples) weights of linear interpolation from the samples X (3, s) to points (c, 3)
    in the flank coordinates (nearest sample outside the samples' hull)."""
    ps, fs = pair.flank_coordinates(which, X.T)
    S = np.stack([ps, fs], 1)
    pc, fc = pair.flank_coordinates(which, cells_points)
    Q = np.stack([pc, fc], 1)
    W = np.zeros((len(Q), len(S)))
    tri = Delaunay(S)
    simp = tri.find_simplex(Q)
    inside = simp >= 0
    if inside.any():
        T = tri.transform[simp[inside]]
        b = np.einsum("nij,nj->ni", T[:, :2], Q[inside] - T[:, 2])
        bary = np.concatenate([b, 1 - b.sum(1, keepdims=True)], 1)
        rows = np.flatnonzero(inside)
        for k in range(3):
            np.add.at(W, (rows, tri.simplices[simp[inside], k]), bary[:, k])
    if (~inside).any():
        _, near = cKDTree(S).query(Q[~inside])
        W[np.flatnonzero(~inside), near] = 1.0
    return W


class Coupled:
    """Coupling blocks from both members' ``G_d``, and the own tooth's support correction
    ``P (G0_multi - G0_one) P^T`` (see the module docstring)."""

    def __init__(self, neighbours, members: dict, weights: dict, h: float, support: bool):
        self.neighbours, self.members, self.weights, self.h = neighbours, members, weights, h
        self.support = support
        self.delta = {w: 0.5 * ((m["G0_multi"] - m["G0_single"]) + (m["G0_multi"] - m["G0_single"]).T)
                      for w, m in members.items()}

    def blocks(self, positions, labels, parts=PARTS) -> dict:
        """``{(a, b): C_ab}`` to add to the pairs' compliance: between pairs (``"coupling"``), and on
        each pair's own block (``"support"``, if the model has it)."""
        out = {}
        if "support" in parts and self.support:
            for a, p in enumerate(positions):
                out[(a, a)] = sum(self.weights[w][p] @ self.delta[w] @ self.weights[w][p].T for w in self.members)
        if "coupling" not in parts:
            return out
        for a in range(len(positions)):
            for b in range(a + 1, len(positions)):
                d = int(labels[a] - labels[b])
                if d == 0 or abs(d) > self.neighbours:
                    continue
                blk = 0.0
                for which, m in self.members.items():
                    G = m["G"].get(d)
                    if G is None:
                        continue
                    Wa, Wb = self.weights[which][positions[a]], self.weights[which][positions[b]]
                    blk = blk + Wa @ G @ Wb.T
                if not np.isscalar(blk):
                    out[(a, b)] = blk
        return out

    def summary(self) -> dict:
        out = dict(model="rotational symmetry of one multi-tooth body per member (ltca/coupling.py)",
                   neighbours=int(self.neighbours), element_size_m=self.h, neighbour_support=bool(self.support))
        for which, m in self.members.items():
            G = m["G"]
            ds = sorted(d for d in G if d > 0)
            norm = {d: float(np.abs(G[d]).mean()) for d in sorted(G)}
            out[which] = dict(samples=m["n_samples"], dofs_multi_tooth=m["n_dofs_multi"],
                              element_size_multi_tooth_m=m["element_size_multi_m"],
                              dofs_one_tooth=m["n_dofs_single"], seconds=m["seconds"],
                              mean_abs_G_by_offset_m_per_N={str(d): v for d, v in norm.items()},
                              last_over_first=(norm[ds[-1]] / norm[ds[0]]) if len(ds) > 1 else None,
                              own_tooth_multi_over_one_tooth=m["own_ratio"])
        return out


def _own_ratio(m, X, h):
    """Far-field own-tooth compliance of the tooth in the multi-tooth body over the one-tooth body
    (mean over sample pairs at least FAR_FACTOR elements apart)."""
    D = np.linalg.norm(X[:, :, None] - X[:, None, :], axis=0)
    far = D > FAR_FACTOR * h
    if not far.any():
        return None
    return float(np.mean(m["G0_multi"][far]) / np.mean(m["G0_single"][far]))


def content_key(args: dict) -> str:
    """Cache key of one member's coupling item: the code, the pair, the samples, the mesh size."""
    h = hashlib.sha256(json.dumps({"code": source_hashes("ltca.coupling"), "pair": args["pair"].record(),
                                   "which": args["which"], "neighbours": args["neighbours"], "h": args["h"],
                                   "E": args["E"], "nu": args["nu"], "solver": args["solver"],
                                   "angles": sorted(args["angles"].items())}, sort_keys=True, default=str).encode())
    h.update(np.ascontiguousarray(args["X"]).tobytes())
    return h.hexdigest()[:32]


def neighbours_needed(design, max_pairs: int) -> int:
    """``[ltca] coupling_teeth``, or (-1) every pair that is ever in contact with another."""
    D = design.ltca.coupling_teeth
    return max(max_pairs - 1, 0) if D < 0 else D


def model(design, pair, st, sets, pitch, max_pairs, ctx, sections=None):
    """The coupling model of the design's [ltca] settings (items cached by content)."""
    D = neighbours_needed(design, max_pairs)
    if D == 0 or not design.ltca.coupling_members:
        return Independent()
    h = design.ltca.coupling_element_size_m
    E, nu = design.material.youngs_modulus_Pa, design.material.poisson_ratio
    items, weights = [], {}
    for which in design.ltca.coupling_members:
        X, N = samples(pair, which, sets, 0.5 * h)
        items.append(dict(pair=pair, which=which, X=X, normals=N, h=h, E=E, nu=nu, solver=design.fe.solver,
                          neighbours=D, angles=tooth_angles(pair, which, pitch, range(-D, D + 1)),
                          sections=(sections or {}).get(which)))
        centres = [cs.cell_mean_points(which) for cs in sets]
        weights[which] = [interpolation(pair, which, X, c) if len(c) else np.zeros((0, X.shape[1])) for c in centres]
    try:
        done = ctx.map_items(coupling_item, items, [content_key(it) for it in items], desc="tooth coupling",
                             content_keyed=True)
    except (MeshingError, CouplingBodyError) as exc:
        raise DesignError(design.path, [
            f"[ltca] a coupling body ({', '.join(design.ltca.coupling_members)}) could not be meshed or clamped: "
            f"{exc}; change coupling_element_size_mm (allowed 0.3-20, now {h * 1e3:g}), or leave that member out "
            "of coupling_members, or set coupling_teeth = 0 (teeth independent)"]) from None
    members = {}
    for it, m in zip(items, done):
        m = dict(m)
        m["own_ratio"] = _own_ratio(m, it["X"], h)
        members[it["which"]] = m
    return Coupled(D, members, weights, h, design.ltca.neighbour_support)
