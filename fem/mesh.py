"""gmsh meshing helpers: graded quadratic tetrahedral meshes for contact.

A geometry is built by a caller-supplied function ``build(gmsh)`` that creates
OCC entities and physical groups in the current gmsh model. This module sets a
size field (small near a contact point or path, graded away), meshes headless,
elevates to second order (gmsh places mid-side nodes on the CAD surfaces),
optionally projects the nodes of named surfaces onto their analytic surface,
and returns a scikit-fem ``MeshTet2`` with the physical groups as facet and
node sets, plus mesh-quality figures.

All lengths in metres.
"""
from __future__ import annotations

import logging
import threading
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
from scipy.spatial import cKDTree
from skfem import MeshTet1, MeshTet2

from fem.p2_validity import element_nodes, straighten_folded

logging.getLogger("skfem").setLevel(logging.ERROR)

# gmsh tet10 mid-side node k (k = 4..9) lies on the edge between these vertices
_GMSH_TET10_EDGES = np.array([[0, 1], [1, 2], [2, 0], [3, 0], [3, 2], [3, 1]])
# gmsh tet10 node k is node _SKFEM_TO_GMSH_TET10[k] of fem.p2_validity.element_nodes (corners, then
# mid-side nodes on the skfem edges (0,1), (1,2), (0,2), (0,3), (1,3), (2,3))
_SKFEM_TO_GMSH_TET10 = np.array([0, 1, 2, 3, 4, 5, 6, 7, 9, 8])


@dataclass
class VolumeMesh:
    """A quadratic tetrahedral mesh with named boundary sets.

    Attributes
    ----------
    mesh : skfem.MeshTet2
        Curved P2 mesh [m]; node (P2 DOF) i is at ``mesh.doflocs[:, i]``.
    facets : dict[str, ndarray]
        Physical surface name -> skfem facet indices.
    nodes : dict[str, ndarray]
        Physical surface name -> P2 node indices (vertices and mid-side nodes)
        of those facets.
    quality : dict[str, float]
        min/mean gamma and min/mean SICN of the tetrahedra, element count.
    """

    mesh: MeshTet2
    facets: dict = field(default_factory=dict)
    nodes: dict = field(default_factory=dict)
    quality: dict = field(default_factory=dict)

    @property
    def n_nodes(self) -> int:
        return self.mesh.doflocs.shape[1]

    @property
    def n_dofs(self) -> int:
        return 3 * self.n_nodes


def point_size_field(centre, h_contact: float, h_max: float,
                     r_inner: float, grading: float = 0.3) -> Callable:
    """Size h(x) = h_contact within r_inner of a point, growing linearly.

    ``h = min(h_max, h_contact + grading * max(0, d - r_inner))``, d the
    distance to ``centre`` [m].
    """
    c = np.asarray(centre, float)

    def size(x, y, z):
        d = np.sqrt((x - c[0]) ** 2 + (y - c[1]) ** 2 + (z - c[2]) ** 2)
        return min(h_max, h_contact + grading * max(0.0, d - r_inner))

    return size


class PathSize:
    """Size field refined along a polyline (a contact path).

    ``h = min(h_max, h_contact + grading * max(0, d - r_inner))``, d the distance to the
    densely resampled polyline ``path_points`` (n, 3) [m]. Callable (Python evaluation); in
    :func:`mesh_volume` it becomes gmsh Distance + Threshold fields (evaluated in C++, the
    Python callback costs ~25 us per query).
    """

    def __init__(self, path_points, h_contact, h_max, r_inner, grading=0.3):
        P = np.asarray(path_points, float)
        seg = np.linalg.norm(np.diff(P, axis=0), axis=1)
        n_sub = np.maximum(1, np.ceil(seg / (0.25 * h_contact)).astype(int))
        dense = [P[:1]]
        for i, n in enumerate(n_sub):
            t = np.linspace(0.0, 1.0, n + 1)[1:, None]
            dense.append(P[i] + t * (P[i + 1] - P[i]))
        self.points = np.vstack(dense)
        self.h_contact, self.h_max, self.r_inner, self.grading = h_contact, h_max, r_inner, grading
        self._tree = cKDTree(self.points)

    def __call__(self, x, y, z):
        d, _ = self._tree.query((x, y, z))
        return min(self.h_max, self.h_contact + self.grading * max(0.0, d - self.r_inner))

    def add_gmsh_fields(self, gmsh) -> int:
        """Distance (to points on the path) + linear Threshold; returns the field tag."""
        return distance_threshold_fields(gmsh, [(self.points, self.h_contact, self.h_max, self.r_inner,
                                                 max(self.grading, 1e-12))])


def distance_threshold_fields(gmsh, parts) -> int:
    """gmsh's background size field of one or more point clouds: per part ``(points (n, 3) [m],
    size at them h0, size far away h1, radius r of the size h0, grading g)`` a Distance to the
    points and a linear Threshold (h0 within r, growing at g up to h1), the smallest of them
    (Min) where there are several; returns the background field's tag."""
    occ, f = gmsh.model.occ, gmsh.model.mesh.field
    tags = []
    for points, h0, h1, r, g in parts:
        pts = [occ.addPoint(*p) for p in points]
        occ.synchronize()
        dist = f.add("Distance")
        f.setNumbers(dist, "PointsList", pts)
        thr = f.add("Threshold")
        f.setNumber(thr, "InField", dist)
        for key, value in (("SizeMin", h0), ("SizeMax", h1), ("DistMin", r), ("DistMax", r + (h1 - h0) / g)):
            f.setNumber(thr, key, value)
        tags.append(thr)
    tag = tags[0]
    if len(tags) > 1:
        tag = f.add("Min")
        f.setNumbers(tag, "FieldsList", tags)
    f.setAsBackgroundMesh(tag)
    return tag


def path_size_field(path_points, h_contact: float, h_max: float,
                    r_inner: float, grading: float = 0.3) -> PathSize:
    """Size field refined along a polyline (see :class:`PathSize`)."""
    return PathSize(path_points, h_contact, h_max, r_inner, grading)


def _init_gmsh(gmsh):
    main = threading.current_thread() is threading.main_thread()
    gmsh.initialize(["-noenv"], interruptible=main)
    gmsh.option.setNumber("General.Terminal", 0)


class MeshingError(RuntimeError):
    """gmsh could not mesh a body, or its curved elements could not be made valid.

    ``stage`` names the step ("build", "generate", "order", "repair"); the message carries
    gmsh's own error text. Raised instead of letting the failure end the process.
    """

    def __init__(self, stage: str, message: str):
        super().__init__(f"{stage}: {message}")
        self.stage = stage
        self.detail = message

    def __reduce__(self):       # picklable across worker processes
        return (MeshingError, (self.stage, self.detail))


#: gmsh's messages for a surface mesh that crosses itself (a narrow face at a coarse size): the
#: 3D mesher reports it as a PLC error or as overlapping boundary facets, depending on where it trips
SELF_CROSSING = ("PLC", "overlapping facets")


def is_self_crossing(exc: MeshingError) -> bool:
    """Whether gmsh's failure ``exc`` is its surface mesh crossing itself (:data:`SELF_CROSSING`)."""
    return any(msg in str(exc) for msg in SELF_CROSSING)


def mesh_finer_while_self_crossing(mesh_at, h: float, retries: int, refine: float):
    """``mesh_at(h)`` (a :class:`VolumeMesh`), meshed again at ``h * refine`` while gmsh's surface
    mesh crosses itself (:data:`SELF_CROSSING`), at most ``retries`` times; any other
    :class:`MeshingError` is raised.  Returns ``(mesh, h)``, with ``mesh`` None (and ``h`` the size
    after the last refinement) when every try crossed itself."""
    for _ in range(retries):
        try:
            return mesh_at(h), h
        except MeshingError as exc:               # gmsh's own message inside
            if not is_self_crossing(exc):
                raise
            h *= refine
    return None, h


def mesh_volume(build: Callable, size: Callable, order: int = 2,
                projectors: dict | None = None, optimize: bool = True,
                seed: int = 0, post: Callable | None = None) -> VolumeMesh:
    """Mesh the geometry made by ``build(gmsh)`` with the size field ``size``.

    The result is the same in every process (node coordinates bit for bit, for one gmsh
    version): gmsh runs single-threaded (General.NumThreads = 1) with a fixed Mesh.RandomSeed,
    and gmsh's high-order optimiser (``optimize("HighOrder")``) is not used. That optimiser
    orders its patches and unknowns by memory address (``std::set<MElement *>``), so its result
    changed from process to process (up to 58 um on a coarse pinion, 1e-8 in the worst
    element's quality of the default gear), it threw "Failed to reach critical value ...
    ScaledJac" from inside an OpenMP region (std::terminate) and took most of the meshing
    time at coarse sizes (173 of 180 s). Its job, positive Jacobians of the curved elements,
    is done by :func:`fem.p2_validity.straighten_folded`, which is deterministic and
    guarantees a positive lower bound of every element's Jacobian.

    Parameters
    ----------
    build : callable
        ``build(gmsh)`` creates the OCC geometry (synchronised) and physical
        groups: surfaces (dim 2) become facet/node sets by name.
    size : callable
        ``size(x, y, z) -> h`` [m], used through a gmsh size callback
        (size from points, curvature and boundary extension are off).
    order : int
        Element order, 2 (P2 curved tetrahedra). Order 1 is only for tests.
    projectors : dict, optional
        Physical surface name -> ``f(X) -> X_on_surface`` with X (3, n) [m]:
        nodes of that surface (vertices and mid-side) are moved onto the
        analytic surface after meshing.
    post : callable, optional
        ``post(vm) -> dict`` run on the read-back mesh before the validity repair (it may move
        nodes and add node sets, as :func:`fem.tooth_mesh.attach_contact_flank` does); its dict
        joins ``vm.quality``.

    Raises
    ------
    MeshingError
        gmsh failed (its message attached), or the P2 repair could not make every element valid.
    """
    import time

    import gmsh

    T = {}
    _init_gmsh(gmsh)
    try:
        step = "build"
        t = time.perf_counter()
        gmsh.model.add("body")
        build(gmsh)
        gmsh.model.occ.synchronize()
        T["build_s"] = time.perf_counter() - t
        step = "generate"
        for opt in ("Mesh.MeshSizeFromPoints", "Mesh.MeshSizeFromCurvature",
                    "Mesh.MeshSizeExtendFromBoundary"):
            gmsh.option.setNumber(opt, 0)
        # one thread everywhere: gmsh's multithreaded paths do not give the same mesh twice
        for opt in ("General.NumThreads", "Mesh.MaxNumThreads1D", "Mesh.MaxNumThreads2D", "Mesh.MaxNumThreads3D"):
            gmsh.option.setNumber(opt, 1)
        gmsh.option.setNumber("Mesh.RandomSeed", seed)
        gmsh.option.setNumber("Mesh.Algorithm3D", 1)
        if hasattr(size, "add_gmsh_fields"):
            size.add_gmsh_fields(gmsh)
            gmsh.option.setNumber("Mesh.MeshSizeMax", float(size.h_max))
        else:
            gmsh.model.mesh.setSizeCallback(
                lambda dim, tag, x, y, z, lc: float(size(x, y, z)))
        t = time.perf_counter()
        gmsh.model.mesh.generate(3)
        T["generate_s"] = time.perf_counter() - t
        t = time.perf_counter()
        if optimize:
            gmsh.model.mesh.optimize("")
        T["optimize_s"] = time.perf_counter() - t
        if order == 2:
            step = "order"
            # mid-side nodes on the CAD faces; no high-order optimisation (see above)
            t = time.perf_counter()
            gmsh.model.mesh.setOrder(2)
            T["set_order_s"] = time.perf_counter() - t
        step = "read back"
        t = time.perf_counter()
        vm = _read_back(gmsh, order, projectors or {})
        T["read_back_s"] = time.perf_counter() - t
        if post is not None:
            step = "post"
            vm.quality.update(post(vm))
        if order == 2:
            step = "repair"
            t = time.perf_counter()
            doflocs, rep = straighten_folded(vm.mesh)
            vm.mesh = MeshTet2(doflocs, vm.mesh.t)
            vm.quality.update(rep)
            T["repair_s"] = time.perf_counter() - t
        step = "quality"
        t = time.perf_counter()
        vm.quality.update(_gmsh_quality(gmsh, vm.mesh))
        T["quality_s"] = time.perf_counter() - t
        vm.quality.update(T)
        return vm
    except MeshingError:
        raise
    except Exception as exc:      # gmsh raises Exception("...") with its last error message
        raise MeshingError(step, str(exc)) from exc
    finally:
        gmsh.finalize()


def _gmsh_quality(gmsh, mesh) -> dict:
    """gmsh's element qualities (gamma, minSICN) of the FINAL arrays ``mesh`` (after projection
    and repair), read into a discrete gmsh model of their own.

    minSICN is the signed inverse condition number of the Jacobian, minimised over the element
    (gmsh's Bezier estimate): the figure the stiffness summary reports (``min_sicn``).
    """
    nodes = element_nodes(mesh)
    is_p2 = mesh.doflocs.shape[1] > mesh.nvertices
    gmsh.model.add("final")
    vol = gmsh.model.addDiscreteEntity(3)
    n = mesh.doflocs.shape[1]
    gmsh.model.mesh.addNodes(3, vol, np.arange(1, n + 1), mesh.doflocs.T.ravel())
    conn = nodes[_SKFEM_TO_GMSH_TET10] if is_p2 else nodes[:4]
    gmsh.model.mesh.addElementsByType(vol, 11 if is_p2 else 4, [], (conn.T + 1).ravel())
    etags, _ = gmsh.model.mesh.getElementsByType(11 if is_p2 else 4)
    q_gamma = gmsh.model.mesh.getElementQualities(etags, "gamma")
    q_sicn = gmsh.model.mesh.getElementQualities(etags, "minSICN")
    gmsh.model.remove()
    return {"min_gamma": float(np.min(q_gamma)), "mean_gamma": float(np.mean(q_gamma)),
            "min_sicn": float(np.min(q_sicn)), "mean_sicn": float(np.mean(q_sicn)),
            "elements_nonpositive_sicn": int(np.sum(q_sicn <= 0)), "n_tets": int(etags.size)}


def _read_back(gmsh, order: int, projectors: dict) -> VolumeMesh:
    tags, coords, _ = gmsh.model.mesh.getNodes()
    X = np.zeros((int(tags.max()) + 1, 3))
    X[tags] = coords.reshape(-1, 3)
    etype = 11 if order == 2 else 4
    etags, enodes = gmsh.model.mesh.getElementsByType(etype)
    nper = 10 if order == 2 else 4
    enodes = enodes.reshape(-1, nper).astype(np.int64)

    corner_tags = np.unique(enodes[:, :4])
    vmap = -np.ones(X.shape[0], dtype=np.int64)
    vmap[corner_tags] = np.arange(corner_tags.size)
    t = vmap[enodes[:, :4]].T
    p = X[corner_tags].T
    # positive orientation for skfem
    e1, e2, e3 = (p[:, t[k]] - p[:, t[0]] for k in (1, 2, 3))
    neg = np.einsum("ij,ij->j", np.cross(e1.T, e2.T).T, e3) < 0
    t1, t2 = t[1].copy(), t[2].copy()
    t[1, neg], t[2, neg] = t2[neg], t1[neg]
    m1 = MeshTet1(p, t)
    m2 = MeshTet2.from_mesh(m1)
    doflocs = m2.doflocs.copy()
    nv = m1.nvertices
    edges = m1.edges  # (2, ne) sorted vertex pairs
    if order == 2:
        a = vmap[enodes[:, _GMSH_TET10_EDGES[:, 0]]]
        b = vmap[enodes[:, _GMSH_TET10_EDGES[:, 1]]]
        lo, hi = np.minimum(a, b).ravel(), np.maximum(a, b).ravel()
        mids = enodes[:, 4:].ravel()
        key_g = lo * nv + hi
        key_s = edges.min(axis=0).astype(np.int64) * nv + edges.max(axis=0)
        order_g = np.argsort(key_g)
        pos = np.searchsorted(key_g[order_g], key_s)
        mid_of_edge = mids[order_g[pos]]
        assert np.all(key_g[order_g[pos]] == key_s)
        xm = X[mid_of_edge].T
        chord = 0.5 * (p[:, edges[0]] + p[:, edges[1]])
        elen = np.linalg.norm(p[:, edges[0]] - p[:, edges[1]], axis=0)
        # a mid-side node farther than half the edge from its chord is a mis-curved edge
        # (seen at coarse sizes on sharply curved loft faces): straighten it and count it
        bad = np.linalg.norm(xm - chord, axis=0) >= 0.5 * elen
        xm[:, bad] = chord[:, bad]
        doflocs[:, nv:] = xm
    else:
        bad = np.zeros(0, bool)
    mesh = MeshTet2(doflocs, m2.t)

    # physical surface groups -> facets and P2 nodes
    # int64 keys: skfem's int32 indices overflow in nv^3 beyond ~1290 vertices
    f_sorted = np.sort(mesh.facets, axis=0).astype(np.int64)
    key_f = (f_sorted[0] * nv + f_sorted[1]) * nv + f_sorted[2]
    f_order = np.argsort(key_f)
    facets, nodes = {}, {}
    for dim, ptag in gmsh.model.getPhysicalGroups(2):
        name = gmsh.model.getPhysicalName(dim, ptag) or f"surface_{ptag}"
        tris = []
        for ent in gmsh.model.getEntitiesForPhysicalGroup(dim, ptag):
            types, _, ntags = gmsh.model.mesh.getElements(dim, ent)
            for ty, nt in zip(types, ntags):
                npe = gmsh.model.mesh.getElementProperties(ty)[3]
                tris.append(nt.reshape(-1, npe)[:, :3].astype(np.int64))
        if not tris:
            continue
        tri = np.sort(vmap[np.vstack(tris)], axis=1)
        key = (tri[:, 0] * nv + tri[:, 1]) * nv + tri[:, 2]
        pos = np.searchsorted(key_f[f_order], key)
        fidx = f_order[np.clip(pos, 0, key_f.size - 1)]
        fidx = np.unique(fidx[key_f[fidx] == key])
        facets[name] = fidx
        nodes[name] = facet_nodes(mesh, fidx)
    for name, proj in projectors.items():
        idx = nodes[name]
        mesh.doflocs[:, idx] = proj(mesh.doflocs[:, idx])
    mesh = MeshTet2(mesh.doflocs, mesh.t)
    quality = {"n_tets": int(etags.size), "n_edges_straightened": int(bad.sum())}
    return VolumeMesh(mesh=mesh, facets=facets, nodes=nodes, quality=quality)


def facet_nodes(mesh: MeshTet2, facets: np.ndarray) -> np.ndarray:
    """P2 node indices (3 vertices + 3 mid-side per triangle) of ``facets``."""
    nv = mesh.nvertices
    return np.unique(np.concatenate([mesh.facets[:, facets].ravel(),
                                     nv + mesh.f2e[:, facets].ravel()]))


def facet_node_table(mesh: MeshTet2, facets: np.ndarray) -> np.ndarray:
    """(n_facets, 6) P2 nodes of each facet: v0, v1, v2, m01, m12, m02.

    Mid-side nodes are matched to the facet's vertex pairs, so the table can
    be used with the standard quadratic-triangle shape functions.
    """
    nv = mesh.nvertices
    v = mesh.facets[:, facets].T
    e = mesh.f2e[:, facets].T
    ev = mesh.edges[:, e]  # (2, nf, 3)
    out = np.zeros((facets.size, 6), dtype=np.int64)
    out[:, :3] = v
    for col, (i, j) in zip((3, 4, 5), ((0, 1), (1, 2), (0, 2))):
        a, b = np.minimum(v[:, i], v[:, j]), np.maximum(v[:, i], v[:, j])
        lo, hi = ev.min(axis=0), ev.max(axis=0)
        match = (lo == a[:, None]) & (hi == b[:, None])
        assert np.all(match.sum(axis=1) == 1)
        out[:, col] = nv + e[np.arange(facets.size), match.argmax(axis=1)]
    return out


#: skfem P2 tetra local edges (0,1),(1,2),(0,2),(0,3),(1,3),(2,3); C3D10 wants
#: 5:(1,2) 6:(2,3) 7:(3,1) 8:(1,4) 9:(2,4) 10:(3,4) (1-based corners)
_C3D10_EDGES = ((0, 1), (1, 2), (2, 0), (0, 3), (1, 3), (2, 3))

def c3d10_connectivity(doflocs, t, t2e, edges, nv):
    """(ne, 10) node indices in C3D10 order from skfem MeshTet2 arrays."""
    ne = t.shape[1]
    out = np.zeros((ne, 10), dtype=np.int64)
    out[:, :4] = t.T
    ev = edges[:, t2e]  # (2, 6, ne)
    for k, (a, b) in enumerate(_C3D10_EDGES):
        va, vb = t[a], t[b]
        lo, hi = np.minimum(va, vb), np.maximum(va, vb)
        match = (ev.min(axis=0) == lo[None]) & (ev.max(axis=0) == hi[None])  # (6, ne)
        assert np.all(match.sum(axis=0) == 1)
        out[:, 4 + k] = nv + t2e[match.argmax(axis=0), np.arange(ne)]
    return out
