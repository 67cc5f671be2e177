"""Single-pair mesh stiffness K = F / delta by frictionless 3D contact of one tooth pair.

Each member keeps one mesh, refined along its whole contact path, factorised once; the
normal compliance G of its candidate drive-flank nodes (the band around the path) comes
from one solve per node (:func:`prepare_body`). A position (pinion angle phi1) then only
places both bodies rigidly at the TCA configuration and solves a small contact problem
(:func:`solve_position`):

* contact grid: square cells in the tangent plane at the TCA contact point K, axes along
  the principal relative-curvature directions, covering 1.5 x the Hertz ellipse; each cell
  has n_sub^2 sub-points;
* gaps from the ANALYTIC flanks (:func:`point_pairs`): the line through a sub-point along
  the common normal N meets the pinion flank at x1, the line from x1 along the pinion's
  normal meets the gear flank at x2 (Newton on the surface equations); g0 >= 0 (0 at K)
  is the gap along the gear's local normal nu(x2). Displacements close a gap by their
  component along nu, and the contact force of a cell acts along nu (frictionless);
* the pinion bore sits on a rigid hub whose rotation theta is the extra unknown: a point
  x closes its gap by theta (e_z x x) . nu = theta m(x); the gear rim is clamped;
* the torque condition m . lambda = T (T = [load] torque_pinion) fixes theta;
  complementarity solved by the primal-dual active set (fem.contact).

Results per position: rotation theta (from the zero-load first-contact position, which is
the TCA configuration), delta = R theta with R the TCA lever arm k . (K x N), the normal
load F = T / R, K = F / delta = T / (R^2 theta), contact area, ellipse, max pressure,
iterations; also the contact forces' resultant along N and their sum.

SI units throughout.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree
from skfem import MeshTet2

from geometry.tooth_pair import normal_force

from fem.contact import (ContactSurface, cell_average_matrix, interpolation_matrix, locate_on_surface, prepare_surface, solve_contact)
from fem.elasticity import ClampedBody, von_mises
from fem.mesh import MeshingError
from fem.near_field import get as near_field_model
from fem.position import PositionSolution
from fem.tooth_mesh import MeshSpec, densify, mesh_tooth, project_to_flank

EZ = np.array([0.0, 0.0, 1.0])
#: line-flank intersections: full Newton steps while the residual exceeds this [m], then chord
#: steps with the last Jacobian (one flank evaluation each instead of five for the gear's
#: envelope, whose derivatives are central differences), at most CHORD_ITERS more
CHORD_FROM_M = 1e-7
CHORD_ITERS = 12
#: a point's line-flank intersection is converged below this residual [m]: round-off of the
#: coordinates (0.1 m x 1e-16), so that the result is the root itself, not a step short of it
POINT_TOL_M = 1e-15
#: step of the forward differences that give the line-flank Newton its Jacobian: the flank
#: parameters are angles of order 1, and r_theta dtheta ~ 5 nm against 1e-17 m of round-off
#: leaves the Jacobian 5e-8 off, which only slows the last step (two flank evaluations instead
#: of the four of central differences)
DERIVATIVE_STEP = 1e-7


# ------------------------------------------------------------------ bodies
def candidate_facets(vm, path_points, radius):
    """Drive-flank facets whose centroid lies within ``radius`` of the contact path.

    The contact flank is found geometrically (fem.tooth_mesh.attach_contact_flank).
    """
    f = vm.facets["contact_flank"]
    cen = vm.mesh.doflocs[:, vm.mesh.facets[:, f]].mean(axis=1)
    d, _ = cKDTree(densify(path_points, 0.1 * radius)).query(cen.T)
    return f[d < radius]


def prepare_body(pair, which: str, path_points, spec: MeshSpec, E: float, nu: float,
                 candidate_radius: float, solver: str = "pardiso", near_field: str = "fe",
                 sections=None) -> dict:
    """Mesh, clamp, factorise one member and compute its flank compliance (picklable dict).

    ``near_field`` names the compliance model (fem.near_field): "half-space" also reads every
    influence solve at depth below the flank (the surface's ``G_far``). ``sections``: the member's
    tooth sections from the tca stage, if its gear type keeps them (``TcaResult.sections``), for
    the solid (:func:`fem.tooth_mesh.mesh_tooth`). The factorisation computes only the
    displacements the influence solves read (a partial solve, :class:`fem.elasticity.ClampedBody`).

    Returns
    -------
    dict with ``which``, ``doflocs`` (3, n), ``t`` (10, ne) (skfem MeshTet2 arrays),
    ``groups`` {name: P2 node indices}, ``fixed_nodes``, ``surface`` (table, nodes, X,
    normals, G of the candidate nodes), ``quality`` and ``timing`` (s), ``n_dofs``.
    """
    t0 = time.perf_counter()
    try:
        vm, quality = mesh_tooth(pair, which, path_points, spec, sections=sections)
    except MeshingError as exc:
        raise MeshingError(exc.stage, f"the {which}: {exc.detail}") from None
    t_mesh = time.perf_counter() - t0
    fixed = vm.nodes[pair.clamped_group[which]]
    body = ClampedBody(vm.mesh, fixed, E, nu, solver=solver, factorise=False)   # prepare_surface factorises
    t_assemble = time.perf_counter() - t0 - t_mesh
    facets = candidate_facets(vm, path_points, candidate_radius)

    projected = {}

    def normal_fn(X):     # the analytic normals at the candidate nodes, keeping their distance from it
        _, n, _, _, projected["distance"] = project_to_flank(pair, which, X)
        return n

    surf = prepare_surface(body, facets, normal_fn=normal_fn,
                           depth=near_field_model(near_field).depth(spec.h_contact))
    # a candidate node's distance from the analytic flank: 0 where projected, the chord's sag at
    # the mid-side nodes of an edge the P2 repair straightened (fem.p2_validity)
    offset = projected["distance"]
    quality["contact_flank_offset_max_m"] = float(offset.max(initial=0.0))
    t_fact = t_assemble + body.factorise_s
    t_infl = time.perf_counter() - t0 - t_mesh - t_fact
    body.free_memory()
    d = np.diag(surf.G)
    if not np.all(d > 0):
        raise RuntimeError(f"{which}: {int((d <= 0).sum())} candidate nodes with non-positive compliance: "
                           "the stiffness matrix is not positive definite (inverted or degenerate elements)")
    quality["compliance_diag_min_m_per_N"] = float(d.min())
    quality["compliance_diag_max_m_per_N"] = float(d.max())
    return dict(which=which, doflocs=vm.mesh.doflocs, t=vm.mesh.t, groups=vm.nodes, facets=vm.facets,
                fixed_nodes=fixed, n_dofs=vm.n_dofs, quality=quality,
                surface=dict(table=surf.table, nodes=surf.nodes, X=surf.X, normals=surf.normals, G=surf.G,
                             G_far=surf.G_far, offset=offset),
                timing=dict(mesh_s=t_mesh, assemble_factorise_s=t_fact, influence_s=t_infl,
                            n_influence_solves=int(surf.nodes.size)))


def restrict_surface(surface: dict, centre, radius) -> dict:
    """The part of a candidate surface within ``radius`` of ``centre`` (body frame), G sliced."""
    X, table = surface["X"], surface["table"]
    cen = X[:, table[:, :3]].mean(axis=2)
    keep = np.linalg.norm(cen - np.asarray(centre)[:, None], axis=0) < radius
    sub = table[keep]
    loc, inv = np.unique(sub, return_inverse=True)
    G_far = surface.get("G_far")
    return dict(table=inv.reshape(sub.shape), nodes=surface["nodes"][loc], X=X[:, loc],
                normals=surface["normals"][:, loc], G=surface["G"][np.ix_(loc, loc)],
                G_far=None if G_far is None else G_far[np.ix_(loc, loc)], offset=surface["offset"][loc], local=loc)


def _on_meshed_flank(surface: dict, loc, tol):
    """Whether located points (``loc``: facet, xi, eta, distance) lie on the meshed flank: within
    ``tol`` of it, more by the facet's own distance from the analytic flank (the surface's ``offset``
    per node: a straightened facet is a chord, off the flank by its sag)."""
    facet, d = loc[0], loc[3]
    return d <= tol + surface["offset"][surface["table"][facet]].max(axis=1)


def _surface(d: dict) -> ContactSurface:
    return ContactSurface(body=None, table=d["table"], nodes=d["nodes"], X=d["X"],
                          normals=d["normals"], G=d["G"], G_far=d.get("G_far"))


# ------------------------------------------------------------------ analytic gaps
def _flank_stencil(pair, which, th, u, need_J):
    """r, n at (th, u) (M,), and for the points ``need_J`` (indices) the tangents r_theta, r_u by
    forward differences of step :data:`DERIVATIVE_STEP`: one flank evaluation for all of it."""
    h, m, k = DERIVATIVE_STEP, th.size, need_J.size
    tk, uk = th[need_J], u[need_J]
    r, n = pair.flank(which, np.concatenate([th, tk + h, tk]), np.concatenate([u, uk, uk + h]))
    return r[:m], n[:m], (r[m:m + k] - r[need_J]) / h, (r[m + k:] - r[need_J]) / h


def _newton_lines(pair, which, q, nb, th, u, s, J, iters):
    """Per-point Newton on r(theta, u) - s nb = q from (th, u, s) (updated in place), Jacobians
    ``J`` (M, 3, 3) (in place; the third column -nb); returns r, n at the roots."""
    M = q.shape[0]
    r_out, n_out = np.full((M, 3), np.nan), np.full((M, 3), np.nan)
    res_now = np.full(M, np.inf)          # each point's last residual (max norm)
    live = np.arange(M)
    for _ in range(iters + CHORD_ITERS):
        if not live.size:
            break
        newton = np.flatnonzero(res_now[live] > CHORD_FROM_M)      # positions in live; the rest: chord steps
        r, n, rt, ru = _flank_stencil(pair, which, th[live], u[live], newton)
        J[live[newton], :, 0], J[live[newton], :, 1] = rt, ru
        res = r - s[live, None] * nb[live] - q[live]
        a = np.abs(res).max(axis=1)
        bad = ~np.isfinite(a)              # no flank point there (e.g. the envelope has no root)
        done = (a < POINT_TOL_M) | bad
        r_out[live[done]], n_out[live[done]] = r[done], n[done]
        s[live[bad]] = np.nan
        res_now[live] = a
        live, res = live[~done], res[~done]
        if not live.size:
            break
        step = np.linalg.solve(J[live], res[..., None])[..., 0]
        step[:, :2] = np.clip(step[:, :2], -0.2, 0.2)
        th[live], u[live], s[live] = th[live] - step[:, 0], u[live] - step[:, 1], s[live] - step[:, 2]
    if live.size:                          # not converged: the flank where the iterations ended
        r_out[live], n_out[live] = pair.flank(which, th[live], u[live])
    return r_out, n_out


def _line_surface(pair, which, R, t, Q, N, th0, u0, iters=12):
    """Intersections of the lines Q + s N (fixed frame, Q (M, 3), N (3,) or (M, 3)) with the drive
    flank of ``which`` in body (R, t).

    Newton on r(theta, u) - s n_b = q_b; returns body-frame points (M, 3), s (M,), outward
    normals (M, 3), and theta, u (M,) (from the starting values th0, u0); see :func:`_intersect`.
    """
    return _intersect(pair, which, R, t, Q, N, th0, u0, iters)[:5]


def _intersect(pair, which, R, t, Q, N, th0, u0, iters=12, seeds=None):
    """:func:`_line_surface`, also returning the Jacobians (M, 3, 3) at the roots.

    Each point iterates until its own residual is below :data:`POINT_TOL_M` (full Newton steps
    while it exceeds :data:`CHORD_FROM_M`, then chord steps with its last Jacobian), at most
    ``iters + CHORD_ITERS`` times; only the points still iterating are evaluated, all in one
    flank evaluation per iteration (the Jacobian's stencil stacked with the points). The first
    step is the linearisation at the start: from a common start (scalar th0, u0) one point.

    ``seeds`` = (theta, u, s, J, r, index) of lines solved already near these (the grid's cell
    centres: roots, Jacobians and flank points there): a point starts from the linearisation at
    its seed's root (``index`` (M,) into the seeds; no evaluation), a few micrometres from its
    own, instead of from the common start (which a point keeps where its seed has no root).
    """
    q = (Q - t) @ R            # body frame: R^T (Q - t)
    M = Q.shape[0]
    nb = np.broadcast_to(np.asarray(N, float) @ R, (M, 3))
    th = np.broadcast_to(np.asarray(th0, float), (M,)).copy()
    u = np.broadcast_to(np.asarray(u0, float), (M,)).copy()
    s = np.zeros(M)
    J = np.zeros((M, 3, 3))
    J[:, :, 2] = -nb
    if np.ndim(th0) == 0 and np.ndim(u0) == 0:
        r0, _, rt0, ru0 = _flank_stencil(pair, which, th[:1], u[:1], np.zeros(1, int))
        r_start = np.repeat(r0, M, axis=0)
        J[:, :, 0], J[:, :, 1] = rt0, ru0
    else:
        r_start, _, J[:, :, 0], J[:, :, 1] = _flank_stencil(pair, which, th, u, np.arange(M))
    if seeds is not None:
        sth, su, ss, sJ, sr, idx = seeds
        ok = np.all(np.isfinite(sr[idx]), axis=1) & np.isfinite(ss[idx])
        k = idx[ok]
        th[ok], u[ok], s[ok], r_start[ok] = sth[k], su[k], ss[k], sr[k]
        J[ok, :, :2] = sJ[k, :, :2]
    step = np.linalg.solve(J, (r_start - s[:, None] * nb - q)[..., None])[..., 0]
    step[:, :2] = np.clip(step[:, :2], -0.2, 0.2)
    th, u, s = th - step[:, 0], u - step[:, 1], s - step[:, 2]
    r, n = _newton_lines(pair, which, q, nb, th, u, s, J, iters)
    return r, s, n, th, u, J


def _solve_lines(pair, which, R, t, Q, N, th0, u0, seed_of=None):
    """:func:`_intersect` of the lines (Q, N); given ``seed_of`` (an index per line), the lines it
    names are solved first and start the others."""
    if seed_of is None:
        return _intersect(pair, which, R, t, Q, N, th0, u0)
    first, idx = np.unique(seed_of, return_inverse=True)
    Ns = N if np.ndim(N) == 1 else np.asarray(N)[first]
    rs, ss, _, ths, us, Js = _intersect(pair, which, R, t, Q[first], Ns, th0, u0)
    return _intersect(pair, which, R, t, Q, N, th0, u0, seeds=(ths, us, ss, Js, rs, idx))


def point_pairs(pair, phi1, Q, N, params, delta2=0.0, seed_of=None):
    """Pinion / gear point pairs of the contact grid at pinion angle ``phi1``.

    The line Q + s N meets the pinion flank at x1 (body frame; s1, outward normal n1); the
    line from there along n1 meets the gear flank at x2 (body frame). The pair's direction
    nu is the gear's inward normal at x2 (fixed frame) and g >= 0 the gap along it (the
    distance along n1 times nu . n1): a displacement w of x1 relative to x2 closes g by
    w . nu to first order, exactly. Using the common normal N instead is right only at the
    contact point: over a +-2 mm patch on the 6 mm profile arc the normals turn by ~0.3 rad,
    the hub rotation slides the flank ~0.2 mm along itself, and w . N misses a gap tilt of
    ~10 um/mm, which moved the contact ~0.6 mm and put K 11 % below CalculiX (docs/fem.md).

    ``params`` are the TCA surface parameters (theta1, u1, theta2, u2) at the contact point
    (Newton start values), ``delta2`` the gear's transmission error [rad]. ``seed_of`` (M,): for
    each line the index of the line whose intersections start its Newton (its cell's centre; the
    seed lines are solved first), or None.
    Returns x1, s1, n1 (body frame), x2 (body frame), nu (fixed frame), g.
    """
    (R1, t1), (R2, t2) = pair.transforms(phi1, float(delta2))
    th1, u1, th2, u2 = params
    x1, s1, n1, _, _, _ = _solve_lines(pair, "pinion", R1, t1, Q, N, th1, u1, seed_of)
    d = n1 @ R1.T
    x2, g_d, n2, _, _, _ = _solve_lines(pair, "gear", R2, t2, x1 @ R1.T + t1, d, th2, u2, seed_of)
    nu = -(n2 @ R2.T)
    return x1, s1, n1, x2, nu, g_d * np.einsum("ij,ij->i", nu, d)


@dataclass
class Grid:
    uv: np.ndarray        # (2, M) cell centres in the tangent plane [m]
    cell: tuple           # (du, dv)
    sub: np.ndarray       # (2, M * n_sub^2) sub-point coordinates
    n_sub: int


#: grid outline per contact kind (ToothPair.contact_kind): an ellipse around a Hertz ellipse,
#: a rectangle along a contact line (an ellipse would pinch the strip at the line's ends, where
#: the edge pressure widens the contact)
GRID_SHAPES = {"point": "ellipse", "line": "rectangle"}


def grid_reach(u, v, half_a, half_b, shape="ellipse"):
    """Where (u, v) [m] lies in the grid outline: < 1 inside, 1 on it."""
    if shape == "rectangle":
        return np.maximum(np.abs(u) / half_a, np.abs(v) / half_b)
    return (u / half_a) ** 2 + (v / half_b) ** 2


def tangent_grid(half_a, half_b, spacing, n_sub=3, spacing_b=None, shape="ellipse") -> Grid:
    """Cells covering the ellipse (u/half_a)^2 + (v/half_b)^2 <= 1, or the rectangle
    |u| <= half_a, |v| <= half_b (``shape``), plus one cell.

    Cells are ``spacing`` along u and ``spacing_b`` (default: ``spacing``) along v.
    """
    du, dv = spacing, spacing if spacing_b is None else spacing_b
    na, nb = int(np.ceil(half_a / du)), int(np.ceil(half_b / dv))
    U, V = np.meshgrid(du * np.arange(-na, na + 1), dv * np.arange(-nb, nb + 1), indexing="ij")
    U, V = U.ravel(), V.ravel()
    keep = grid_reach(np.maximum(np.abs(U) - 0.5 * du, 0), np.maximum(np.abs(V) - 0.5 * dv, 0),
                      half_a, half_b, shape) <= 1.0
    U, V = U[keep], V[keep]
    o = (np.arange(n_sub) + 0.5) / n_sub - 0.5
    ou, ov = np.meshgrid(du * o, dv * o, indexing="ij")
    su = (U[:, None] + ou.ravel()[None]).ravel()
    sv = (V[:, None] + ov.ravel()[None]).ravel()
    return Grid(uv=np.stack([U, V]), cell=(du, dv), sub=np.stack([su, sv]), n_sub=n_sub)


# ------------------------------------------------------------------ one position
def contact_data(pair, phi1, surf1: dict, surf2: dict, torque, E, nu, spacing, grid_scale=1.5,
                 n_sub=3, force_hint=None, locate_tol=None, partial_cells=True, state=None,
                 near_field="fe", memo=None):
    """Contact problem (C, g0, m, areas, grid, loads maps) of one position.

    ``near_field`` names the compliance model (fem.near_field), which also sets the cells.
    ``memo``: a dict kept between calls for the same position and surfaces with growing
    ``grid_scale`` (:func:`solve_position`): the cells of a smaller grid are the same cells of
    the larger one, and their point pairs are taken from it instead of computed again.

    ``state``: the unloaded contact state at ``phi1`` (one row of a ContactState, from the
    contact analysis); computed from the pair if None.
    """
    locate_tol = max(20e-6, 0.05 * spacing) if locate_tol is None else locate_tol
    cs = pair.contact_states(np.array([phi1]), strict=False) if state is None else state
    K, N = cs.point[0], cs.normal[0]
    if not np.all(np.isfinite(K)):     # the modelled pair is not in contact here (an end of the engagement)
        nan = float("nan")
        return dict(n_cells=0, n_cells_dropped=0, R_lever=nan, K=K, N=N,
                    hertz=dict(a_m=0.0, b_m=0.0, p0_Pa=0.0, approach_m=0.0, F_N=0.0))
    R_lever = float(cs.lever_arm1[0])
    F_nom = normal_force(torque, R_lever) if force_hint is None else force_hint
    hz = pair.contact_extent(cs, F_nom, E, nu)
    a_h, b_h = float(hz.a_m[0]), float(hz.b_m[0])
    e1, e2 = cs.directions[0, 0], cs.directions[0, 1]      # k_min (major axis a), k_max
    e1 = e1 - (e1 @ N) * N
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(N, e1)
    model = near_field_model(near_field)
    poisson = nu                                 # (nu is the pair directions below)
    du, dv = model.cell(spacing, b_h)
    shape = GRID_SHAPES[pair.contact_kind]
    grid = tangent_grid(grid_scale * a_h, grid_scale * b_h, du, n_sub, dv, shape)
    Q = K + grid.sub[0][:, None] * e1 + grid.sub[1][:, None] * e2
    (R1, t1), (R2, t2) = pair.transforms(phi1, float(cs.transmission_error[0]))
    nsub2 = n_sub ** 2
    S1, S2 = _surface(surf1), _surface(surf2)
    pts = _grid_points(pair, phi1, cs, Q, N, grid, S1, S2, memo)
    x1, s1, n1, x2, nu, g_nu = (pts[k] for k in ("x1", "s1", "n1", "x2", "nu", "g"))
    loc1 = tuple(pts[k] for k in ("facet1", "xi1", "eta1", "d1"))
    loc2 = tuple(pts[k] for k in ("facet2", "xi2", "eta2", "d2"))
    # the analytic point must lie on the meshed flank (not beyond the candidate band, nor on a
    # flank extension where the envelope is not the built face)
    ok = pts["ok"] & _on_meshed_flank(surf1, loc1, locate_tol) & _on_meshed_flank(surf2, loc2, locate_tol)
    okc = ok.reshape(-1, nsub2)
    if partial_cells:
        # a cell cut by a face or tip edge keeps its sub-points on both members (its area and
        # force are those of the covered part); it is kept if its centre is covered
        cell_ok = okc[:, nsub2 // 2] if n_sub % 2 else okc.any(axis=1)
        sel = ok & np.repeat(cell_ok, nsub2)
    else:
        # a cell is kept only if all its sub-points lie on both members
        cell_ok = okc.all(axis=1)
        sel = np.repeat(cell_ok, nsub2)
    counts = okc[cell_ok].sum(axis=1) if partial_cells else np.full(int(cell_ok.sum()), nsub2)
    x1, x2, n1, nu, g_nu = x1[sel], x2[sel], n1[sel], nu[sel], g_nu[sel]
    loc1, loc2 = tuple(v[sel] for v in loc1), tuple(v[sel] for v in loc2)
    uv = grid.uv[:, cell_ok]
    M = uv.shape[1]
    hz_d = dict(a_m=a_h, b_m=b_h, p0_Pa=float(hz.p0_Pa[0]), approach_m=float(hz.approach_m[0]), F_N=F_nom)
    if M == 0:
        return dict(n_cells=0, n_cells_dropped=int((~cell_ok).sum()), R_lever=R_lever, hertz=hz_d, K=K, N=N)
    Avg = cell_average_matrix(M, counts)
    g0 = Avg @ g_nu
    # cell area on the pinion flank: covered fraction x projected area / cos(N, n1)
    cosang = np.abs(n1 @ (R1.T @ N))
    area = (counts / nsub2) * (Avg @ (du * dv / cosang))
    X1f = x1 @ R1.T + t1
    m = Avg @ (np.cross(X1f, nu) @ EZ)          # lever arm of each point for the pinion rotation
    along_N = Avg @ (nu @ N)                     # a cell's force component along the common normal
    np1 = (nu @ R1).T                            # contact force along nu, body frames
    np2 = -(nu @ R2).T
    W1s = interpolation_matrix(S1, x1.T, np1, loc1)
    W2s = interpolation_matrix(S2, x2.T, np2, loc2)
    W1, W2 = Avg @ W1s, Avg @ W2s
    C = model.compliance(W1, S1, W2, S2, uv, grid.cell, E, poisson)
    border = _border_cells(grid, cell_ok)
    d1, d2 = loc1[3], loc2[3]
    return dict(half_extent=(grid_scale * a_h, grid_scale * b_h), grid_shape=shape,
                locate_max_m=float(max(d1.max(initial=0.0), d2.max(initial=0.0))), locate_d=(d1, d2), x_body=(x1, x2), C=C, g0=g0, m=m, area=area, uv=uv, cell=grid.cell, W=(W1, W2), border=border,
                K=K, N=N, e=(e1, e2), R_lever=R_lever, hertz=hz_d, along_N=along_N,
                n_cells=M, n_cells_dropped=int((~cell_ok).sum()), kappa=cs.kappa[0], lever_arm_cells=m,
                cell_average=Avg, coverage=counts / nsub2)


#: what :func:`_grid_points` returns per sub-point
_POINT_FIELDS = ("x1", "s1", "n1", "x2", "nu", "g", "ok", "facet1", "xi1", "eta1", "d1", "facet2", "xi2", "eta2", "d2")


def _sub_point_keys(grid) -> np.ndarray:
    """An integer per sub-point, the same for the same sub-point of the same cell in any grid of
    these cell sides: (cell indices along u, v; sub-point)."""
    ij = np.round(grid.uv / np.asarray(grid.cell, float)[:, None]).astype(np.int64) + 2 ** 20
    nsub2 = grid.n_sub ** 2
    cell = ij[0] * 2 ** 21 + ij[1]
    return (np.repeat(cell, nsub2) * nsub2 + np.tile(np.arange(nsub2), cell.size))


def _grid_points(pair, phi1, cs, Q, N, grid, S1, S2, memo=None) -> dict:
    """The point pairs of the sub-points Q (:func:`point_pairs`), whether both lie inside their
    teeth, and where they lie on the meshed surfaces (:func:`locate_on_surface`): arrays by
    :data:`_POINT_FIELDS`. Sub-points that ``memo`` holds (by :func:`_sub_point_keys`) are taken
    from it; the others are computed and added to it."""
    nsub2 = grid.n_sub ** 2
    keys = _sub_point_keys(grid)
    new = np.ones(keys.size, bool)
    if memo:
        at = np.searchsorted(memo["keys"], keys)
        new = memo["keys"][np.minimum(at, memo["keys"].size - 1)] != keys
    # each cell's middle sub-point (its first, for an even n_sub) is solved first and starts the others
    seed_of = np.repeat(np.arange(grid.uv.shape[1]) * nsub2 + nsub2 // 2, nsub2)
    renumber = np.cumsum(new) - 1                     # cells are new or known as a whole
    computed = {}
    if new.any():
        x1, s1, n1, x2, nu, g = point_pairs(pair, phi1, Q[new], N, cs.params[0, :4], cs.transmission_error[0],
                                            renumber[seed_of[new]])
        ok = pair.inside("pinion", x1) & pair.inside("gear", x2) & np.isfinite(s1 + g)
        computed = dict(zip(_POINT_FIELDS, (x1, s1, n1, x2, nu, g, ok, *_locate_where(S1, x1, ok),
                                            *_locate_where(S2, x2, ok))))
    if not memo:
        out = computed
    else:
        out = {}
        for k in _POINT_FIELDS:
            known = memo[k]
            full = np.empty((keys.size,) + known.shape[1:], known.dtype)
            full[~new] = known[at[~new]]
            if k in computed:
                full[new] = computed[k]
            out[k] = full
    if memo is not None:
        order = np.argsort(keys)
        memo.update(keys=keys[order], **{k: v[order] for k, v in out.items()})
    return out


def _locate_where(S, x, mask):
    """:func:`locate_on_surface` of the points ``x[mask]`` (M, 3); other points get facet 0 and
    an infinite distance."""
    facet, xi, eta, dist = np.zeros(len(x), int), np.zeros(len(x)), np.zeros(len(x)), np.full(len(x), np.inf)
    if mask.any():
        facet[mask], xi[mask], eta[mask], dist[mask] = locate_on_surface(S, x[mask].T)
    return facet, xi, eta, dist


def _border_cells(grid, cell_ok):
    """Cells of the kept grid with a missing 4-neighbour (the grid edge, or a face edge)."""
    uv = grid.uv
    ij = np.round(uv / np.asarray(grid.cell, float)[:, None]).astype(int)
    keyset = set(map(tuple, ij[:, cell_ok].T))
    out = []
    for (i, j) in ij[:, cell_ok].T:
        out.append(any((i + di, j + dj) not in keyset for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1))))
    return np.array(out, bool)


def solve_position(pair, phi1, surf1, surf2, torque, E, nu, spacing, n_sub=3, max_grow=3,
                   scale0=1.5, max_iter=60, state=None, near_field="fe") -> PositionSolution:
    """Solve one position; grows the grid while the contact touches its border (not a face edge).

    Returns a :class:`fem.position.PositionSolution` (picklable); see module docstring.
    """
    t0 = time.perf_counter()
    scale = scale0
    memo = {}                        # the point pairs of the cells already computed, for a grown grid
    for attempt in range(max_grow + 1):
        cd = contact_data(pair, phi1, surf1, surf2, torque, E, nu, spacing, scale, n_sub, state=state,
                          near_field=near_field, memo=memo)
        if cd["n_cells"] == 0:
            return _no_contact(phi1, cd, t0)
        sol = solve_contact(cd["C"], cd["g0"], cd["m"], torque, cd["area"], cd["uv"], cd["cell"], max_iter)
        touching = bool(np.any(sol.active & cd["border"]))
        # border cells at a face or tip edge are legitimate; grow only when the contact reaches
        # the outer ellipse of the grid itself
        uv = cd["uv"][:, sol.active]
        ha, hb = cd["half_extent"]
        du, dv = cd["cell"]
        reach = np.max(grid_reach(np.abs(uv[0]) + du, np.abs(uv[1]) + dv, ha, hb, cd["grid_shape"]))
        if reach < 1.0 or attempt == max_grow:
            break
        scale *= 1.4
    theta = sol.approach
    R = cd["R_lever"]
    delta = R * theta
    F = normal_force(torque, R)                  # the normal load the torque transmits at the TCA lever arm
    W1, W2 = cd["W"]
    return PositionSolution(
        **_located(phi1, cd), rotation_rad=float(theta), delta_m=float(delta), F_N=float(F),
        K_N_per_m=float(F / delta), torque_N_m=float(sol.load),
        F_along_N_N=float(cd["along_N"] @ sol.lam_N), F_sum_N=float(sol.force_N),
        contact_area_m2=sol.area_m2, max_pressure_Pa=sol.max_pressure_Pa,
        ellipse_a_m=sol.ellipse["a_m"], ellipse_b_m=sol.ellipse["b_m"],
        pfit_a_m=sol.ellipse_pressure_fit["a_m"], pfit_b_m=sol.ellipse_pressure_fit["b_m"],
        pfit_p0_Pa=sol.ellipse_pressure_fit["p0_Pa"],
        iterations=int(sol.iterations), method=sol.method, n_active=int(sol.active.sum()),
        n_cells=int(cd["n_cells"]), contact_on_border=touching, grid_scale=scale,
        uv_m=cd["uv"], pressure_Pa=sol.pressure_Pa, active=sol.active,
        # nodal normal loads on the candidate nodes (global node ids) for the field solves
        loads_pinion=(surf1["nodes"], W1.T @ sol.lam_N, surf1["normals"]),
        loads_gear=(surf2["nodes"], W2.T @ sol.lam_N, surf2["normals"]),
        pressure_nodes_pinion=_nodal_pressure(W1, sol.lam_N, cd["area"], surf1["nodes"]),
        pressure_nodes_gear=_nodal_pressure(W2, sol.lam_N, cd["area"], surf2["nodes"]),
        locate_max_m=cd["locate_max_m"], solve_s=time.perf_counter() - t0)


def _located(phi1, cd) -> dict:
    """The fields a position has with or without contact: where it is and what the TCA and Hertz predict."""
    hz = cd["hertz"]
    return dict(phi_rad=float(phi1), lever_arm_m=float(cd["R_lever"]), n_cells_dropped=cd["n_cells_dropped"],
                hertz_a_m=hz["a_m"], hertz_b_m=hz["b_m"], hertz_p0_Pa=hz["p0_Pa"], hertz_F_N=hz["F_N"],
                contact_point_m=cd["K"], normal=cd["N"])


def _no_contact(phi1, cd, t0) -> PositionSolution:
    """A position without load-carrying contact: the type's defaults (NaN stiffness, no loads)."""
    return PositionSolution(**_located(phi1, cd), solve_s=time.perf_counter() - t0)


def _nodal_pressure(W, lam, area, nodes):
    Wa = abs(W)
    num = Wa.T @ lam
    den = Wa.T @ area
    p = np.where(den > 0, num / np.where(den > 0, den, 1.0), 0.0)
    return nodes, p


# ------------------------------------------------------------------ fields (VTU)
def body_fields(body: dict, loads: list, E: float, nu: float, solver: str = "pardiso") -> dict:
    """Displacement (n_pos, n_nodes, 3) and element von Mises (n_pos, ne) for nodal loads.

    ``loads``: per position (node ids, normal load magnitudes [N] pushing into the body,
    outward node normals (3, n)). Refactorises the body once (the mesh arrays are cached).
    """
    mesh = MeshTet2(body["doflocs"], body["t"])
    b = ClampedBody(mesh, body["fixed_nodes"], E, nu, solver=solver)
    F = np.zeros((b.n_dofs, len(loads)))
    for k, (nodes, f, normals) in enumerate(loads):
        dofs = b.node_dofs[nodes]
        for c in range(3):
            np.add.at(F[:, k], dofs[:, c], -f * normals[c])
    U = b.solve_loads(F)
    disp = np.moveaxis(U[b.node_dofs], 2, 0).astype(np.float32)          # (positions, nodes, 3)
    vm = von_mises(b.basis, U, E, nu).astype(np.float32)
    b.free_memory()
    return dict(displacement_m=disp, von_mises_Pa=vm)
