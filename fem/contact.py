"""Frictionless unilateral contact between two clamped elastic bodies.

Formulation (condensed, influence coefficients)
-----------------------------------------------
Each body b is clamped on part of its boundary and factorised once. On its
candidate contact surface (curved P2 facets) the normal compliance between
surface nodes is computed with one solve per node::

    G_b[i, j] = n_i . u(x_i)  for a unit load along n_j at node j   [m/N]

Contact is sampled by M points x_j (a grid on the analytic surface of body 1,
cell area A_j) paired with their closest points y_j on the analytic surface
of body 2; the initial gap g0_j and the pair normal come from the analytic
surfaces. A force lambda_j >= 0 acts at x_j on body 1 and at y_j on body 2,
spread on the facet nodes by the quadratic-triangle shape functions
(interpolation matrix W_b, which also carries n_pair . n_node). The condensed
contact compliance is ``C = W1 G1 W1^T + W2 G2 W2^T``.

The bodies approach by a rigid motion of amplitude theta (a translation along
the load, or a rigid-hub rotation of the pinion), which closes gap j by
m_j theta (m_j: lever arm, or the normal component of the translation
direction). The load condition sum_j m_j lambda_j = T fixes theta. The
contact zone is unknown; the complementarity problem

    w = g0 - m theta + C lambda >= 0,  lambda >= 0,  w . lambda = 0,
    m . lambda = T

is solved exactly by a primal-dual active set method (semismooth Newton on
lambda = max(0, lambda - c w)), with a finite primal active-set fallback.
Units: metres, newtons (T in N for a translation, N m for a rotation).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.linalg import cho_factor, cho_solve
from scipy.spatial import cKDTree

from . import near_field
from .elasticity import ClampedBody, normal_displacements, normal_unit_loads
from .mesh import facet_node_table


# ---------------------------------------------------------------- surfaces
@dataclass
class ContactSurface:
    """Candidate contact surface of a clamped body, with nodal compliance.

    Attributes
    ----------
    body : ClampedBody
    table : (nf, 6) int
        Local node indices (into ``nodes``) of each P2 facet.
    nodes : (n,) int
        P2 node indices of the surface in the body mesh.
    X : (3, n) float
        Node positions [m] (body frame).
    normals : (3, n) float
        Unit outward normals at the nodes (body frame).
    G : (n, n) float
        Normal compliance [m/N].
    G_far : (n, n) float or None
        The finite body's departure from a half-space, read by the FE at depth
        (fem.near_field); None when the FE carries the whole compliance.
    """

    body: ClampedBody
    table: np.ndarray
    nodes: np.ndarray
    X: np.ndarray
    normals: np.ndarray
    G: np.ndarray
    G_far: np.ndarray | None = None

    def __post_init__(self):
        Xf = self.X[:, self.table]  # (3, nf, 6)
        self._centroids = Xf[:, :, :3].mean(axis=2).T
        self._tree = cKDTree(self._centroids)


def mesh_normals(mesh, facets: np.ndarray, table: np.ndarray,
                 nodes: np.ndarray) -> np.ndarray:
    """Area-weighted outward unit normals at the P2 nodes of ``facets``."""
    X = mesh.doflocs
    v = mesh.facets[:, facets]
    n = np.cross((X[:, v[1]] - X[:, v[0]]).T, (X[:, v[2]] - X[:, v[0]]).T).T
    # orient outward: away from the centroid of the owning element
    elem = mesh.f2t[0, facets]
    cen = X[:, mesh.t[:, elem]].mean(axis=1)
    sgn = np.sign(np.einsum("ij,ij->j", n, X[:, v[0]] - cen))
    n = n * sgn
    acc = np.zeros((3, nodes.size))
    for k in range(6):
        np.add.at(acc.T, table[:, k], n.T)
    return acc / np.linalg.norm(acc, axis=0)


def prepare_surface(body: ClampedBody, facets: np.ndarray,
                    normal_fn=None, chunk: int = 256, depth: float | None = None) -> ContactSurface:
    """Compute the normal compliance of ``body`` on the surface ``facets``.

    Parameters
    ----------
    body : ClampedBody
    facets : array of int
        Candidate contact facets (skfem facet indices) of the body mesh.
    normal_fn : callable, optional
        ``normal_fn(X) -> (3, n)`` analytic outward unit normals at points X
        (3, n) [m]; the mesh normals are used if omitted.
    chunk : int
        Right-hand sides per block solve.
    depth : float or sequence of float, optional
        Also read each solve at this depth [m] below the nodes, or at these depths and
        extrapolated to the surface (fem.near_field.SurfaceCorrection): the surface's ``G_far``.

    Without ``depth`` the compliance comes from :meth:`ClampedBody.normal_compliance` (PARDISO's
    partial solve on the normal DOFs; a body made with ``factorise=False`` is then never factorised
    in full); with it, from full solves, which the depth readings need.
    """
    mesh = body.mesh
    full = facet_node_table(mesh, np.asarray(facets))
    nodes, inv = np.unique(full, return_inverse=True)
    table = inv.reshape(full.shape)
    X = mesh.doflocs[:, nodes]
    normals = normal_fn(X) if normal_fn is not None else \
        mesh_normals(mesh, np.asarray(facets), table, nodes)
    dofs = body.node_dofs[nodes]  # (n, 3)
    n = nodes.size
    if depth is None:
        return _surface_of(body, table, nodes, X, normals, body.normal_compliance(nodes, normals, chunk), None)
    if body.solver is None:
        body.factorise()
    G = np.zeros((n, n))
    reader = near_field.SurfaceCorrection(body, X, normals, np.atleast_1d(depth))
    G_far = np.zeros((n, n))
    for s in range(0, n, chunk):
        cols = np.arange(s, min(n, s + chunk))
        U = body.solve_loads(normal_unit_loads(body.n_dofs, dofs, normals, cols))
        G[:, cols] = normal_displacements(U, dofs, normals)
        G_far[:, cols] = reader(U, cols)
    return _surface_of(body, table, nodes, X, normals, G, G_far)


def _surface_of(body, table, nodes, X, normals, G, G_far) -> ContactSurface:
    """The surface with its compliance symmetrised (the solves are exact to round-off)."""
    G = 0.5 * (G + G.T)
    if G_far is not None:
        G_far = 0.5 * (G_far + G_far.T)
    return ContactSurface(body=body, table=table, nodes=nodes, X=X,
                          normals=normals, G=G, G_far=G_far)


def _p2_tri(xi, eta):
    """Quadratic-triangle shape functions and derivatives, (6, ...) arrays."""
    l0, l1, l2 = 1.0 - xi - eta, xi, eta
    N = np.stack([l0 * (2 * l0 - 1), l1 * (2 * l1 - 1), l2 * (2 * l2 - 1),
                  4 * l0 * l1, 4 * l1 * l2, 4 * l0 * l2])
    dxi = np.stack([-(4 * l0 - 1), 4 * l1 - 1, 0 * xi,
                    4 * (l0 - l1), 4 * l2, -4 * l2])
    deta = np.stack([-(4 * l0 - 1), 0 * xi, 4 * l2 - 1,
                     -4 * l1, 4 * l1, 4 * (l0 - l2)])
    return N, dxi, deta


def locate_on_surface(surface: ContactSurface, points: np.ndarray,
                      k: int = 8, iters: int = 8):
    """Closest points on the curved P2 surface.

    Among the ``k`` facets with the nearest centroids, the one whose closest point (``iters``
    projected Gauss-Newton steps) is nearest. A point whose closest point on the facet with the
    nearest centroid lies inside that facet (not on its edge) is settled by that facet alone: a
    point within micrometres of a smooth surface has no nearer point on another facet.

    Returns
    -------
    facet : (M,) int local facet index; xi, eta : (M,) local coordinates;
    dist : (M,) distance [m] from the point to the surface.
    """
    P = np.asarray(points, float).T  # (M, 3)
    k = min(k, surface.table.shape[0])
    _, cand = surface._tree.query(P, k=k)
    cand = cand.reshape(P.shape[0], k)
    xi, eta, d = _closest_on_facets(surface, P, cand[:, :1], iters)
    facet, xi, eta, d = cand[:, 0], xi[:, 0], eta[:, 0], d[:, 0]
    edge = np.flatnonzero(~((xi > EDGE_TOL) & (eta > EDGE_TOL) & (xi + eta < 1.0 - EDGE_TOL)))
    if edge.size and k > 1:
        xi_e, eta_e, d_e = _closest_on_facets(surface, P[edge], cand[edge], iters)
        best = np.argmin(d_e, axis=1)
        r = np.arange(edge.size)
        facet[edge], xi[edge], eta[edge], d[edge] = cand[edge, best], xi_e[r, best], eta_e[r, best], d_e[r, best]
    return facet, xi, eta, d


#: local coordinates closer than this to a facet edge ask the other candidate facets
EDGE_TOL = 1e-9


def _closest_on_facets(surface: ContactSurface, P: np.ndarray, cand: np.ndarray, iters: int):
    """(xi, eta, distance), each (M, c), of the closest points of P (M, 3) on the candidate facets
    ``cand`` (M, c): projected Gauss-Newton from the facet centre."""
    Xf = surface.X[:, surface.table[cand]]  # (3, M, c, 6)
    xi = np.full(cand.shape, 1.0 / 3.0)
    eta = np.full(cand.shape, 1.0 / 3.0)
    q = P.T[:, :, None]
    for _ in range(iters):
        N, dxi, deta = _p2_tri(xi, eta)
        x = np.einsum("imkl,lmk->imk", Xf, N)
        a = np.einsum("imkl,lmk->imk", Xf, dxi)
        b = np.einsum("imkl,lmk->imk", Xf, deta)
        r = q - x
        aa, ab, bb = (a * a).sum(0), (a * b).sum(0), (b * b).sum(0)
        ra, rb = (r * a).sum(0), (r * b).sum(0)
        det = aa * bb - ab ** 2
        xi = xi + (bb * ra - ab * rb) / det
        eta = eta + (aa * rb - ab * ra) / det
        xi, eta = np.clip(xi, 0, 1), np.clip(eta, 0, 1)
        s = np.maximum(xi + eta, 1.0)
        xi, eta = xi / s, eta / s
    N, _, _ = _p2_tri(xi, eta)
    x = np.einsum("imkl,lmk->imk", Xf, N)
    return xi, eta, np.linalg.norm(q - x, axis=0)


def interpolation_matrix(surface: ContactSurface, points: np.ndarray,
                         pair_normals: np.ndarray, located=None) -> sp.csr_matrix:
    """(M, n) weights W[j, a] = N_a(x_j) (n_pair_j . n_a) spreading a unit
    normal point force at x_j onto the surface nodes.

    ``located``: the points' (facet, xi, eta[, dist]) from :func:`locate_on_surface`, if
    already known."""
    f, xi, eta = (located if located is not None else locate_on_surface(surface, points))[:3]
    N, _, _ = _p2_tri(xi, eta)  # (6, M)
    cols = surface.table[f]  # (M, 6)
    dots = np.einsum("im,imk->mk", pair_normals, surface.normals[:, cols])
    rows = np.repeat(np.arange(points.shape[1]), 6)
    return sp.csr_matrix(((N.T * dots).ravel(), (rows, cols.ravel())),
                         shape=(points.shape[1], surface.nodes.size))


def cell_average_matrix(n_cells: int, n_sub, weights: np.ndarray | None = None) -> sp.csr_matrix:
    """(n_cells, total sub-points) averaging over the sub-points of each cell.

    Sub-points are stored cell by cell. ``n_sub`` is the number of sub-points per cell: one
    int for all cells, or an array (n_cells,) where cells cut by a tooth edge keep only their
    covered sub-points. ``weights`` (total,) are sub-areas; uniform if omitted.
    """
    counts = np.broadcast_to(np.asarray(n_sub, int), (n_cells,))
    total = int(counts.sum())
    rows = np.repeat(np.arange(n_cells), counts)
    w = np.ones(total) if weights is None else np.asarray(weights, float)
    w = w / np.bincount(rows, weights=w, minlength=n_cells)[rows]
    return sp.csr_matrix((w, (rows, np.arange(total))), shape=(n_cells, total))


# ------------------------------------------------------ complementarity
def solve_active_set(C, g0, m, T, A):
    """Forces lambda on the active set A and the approach theta: C_AA lambda_A = m_A theta - g0_A
    with m_A . lambda_A = T.  C is a compliance (symmetric positive definite), so C_AA is
    factorised once by Cholesky and theta follows from two solves with it (half the work of an
    LU of the bordered system, which is the fallback should C_AA not be positive definite)."""
    nA = A.size
    lam = np.zeros(g0.size)
    try:
        f = cho_factor(C[np.ix_(A, A)], check_finite=False)
        x = cho_solve(f, np.column_stack([-g0[A], m[A]]), check_finite=False)
        theta = (T - m[A] @ x[:, 0]) / (m[A] @ x[:, 1])
        lam[A] = x[:, 0] + theta * x[:, 1]
        return lam, float(theta)
    except np.linalg.LinAlgError:
        pass
    M = np.zeros((nA + 1, nA + 1))
    M[:nA, :nA] = C[np.ix_(A, A)]
    M[:nA, nA] = -m[A]
    M[nA, :nA] = m[A]
    rhs = np.concatenate([-g0[A], [T]])
    sol = np.linalg.solve(M, rhs)
    lam[A] = sol[:nA]
    return lam, sol[nA]


def solve_complementarity(C: np.ndarray, g0: np.ndarray, m: np.ndarray,
                          T: float, max_iter: int = 60, tol: float | None = None, active0=None):
    """Solve the unilateral contact problem with a load condition.

    Finds lambda >= 0 and theta with w = g0 - m theta + C lambda >= 0,
    lambda . w = 0 and m . lambda = T (m > 0 on the candidates).  ``active0`` (bool, optional):
    the active set to start from (e.g. the solution at a nearby load), else the first touching
    point; the solution is the same (it is unique for a positive definite C), the iterations fewer.

    Returns
    -------
    lam : (M,) contact forces [N]; theta : rigid approach (m or rad);
    active : (M,) bool; iterations : int (primal-dual active-set steps);
    method : str ('pdas' or 'primal' fallback).
    """
    g0 = np.asarray(g0, float)
    m = np.asarray(m, float)
    if tol is None:
        tol = 1e-9 * max(np.abs(g0).max(), 1e-12) + 1e-16
    # first touching point
    ok = m > 0
    first = np.flatnonzero(ok)[np.argmin(g0[ok] / m[ok])]
    A = np.array([first])
    start = np.flatnonzero(np.asarray(active0, bool) & ok) if active0 is not None else A[:0]
    if start.size:
        A = start
    seen = set()
    for it in range(1, max_iter + 1):
        lam, theta = solve_active_set(C, g0, m, T, A)
        w = g0 - m * theta + C[:, A] @ lam[A]
        inA = np.zeros(g0.size, bool)
        inA[A] = True
        act = np.where(inA, lam > 0, w < -tol)
        newA = np.flatnonzero(act)
        if np.array_equal(newA, A):
            return lam, theta, act, it, "pdas"
        key = newA.tobytes()
        if key in seen or newA.size == 0:
            break
        seen.add(key)
        A = newA
    lam, theta, act, it2 = _primal_active_set(C, g0, m, T, tol)
    return lam, theta, act, it + it2, "primal"


def _primal_active_set(C, g0, m, T, tol, max_iter=10000):
    """Finite primal active-set method (one constraint at a time)."""
    ok = m > 0
    first = np.flatnonzero(ok)[np.argmin(g0[ok] / m[ok])]
    A = [first]
    lam, theta = solve_active_set(C, g0, m, T, np.array(A))
    for it in range(1, max_iter):
        w = g0 - m * theta + C[:, A] @ lam[A]
        w[A] = np.inf
        j = int(np.argmin(w))
        if w[j] >= -tol:
            act = np.zeros(g0.size, bool)
            act[A] = True
            return lam, theta, act, it
        A.append(j)
        while True:
            lam_new, th_new = solve_active_set(C, g0, m, T, np.array(A))
            neg = [a for a in A if lam_new[a] < 0]
            if not neg:
                lam, theta = lam_new, th_new
                break
            # step from the old feasible lam towards lam_new, drop blocking
            ratios = [(lam[a] / (lam[a] - lam_new[a]), a) for a in neg]
            t, a_out = min(ratios)
            lam = lam + t * (lam_new - lam)
            A.remove(a_out)
            lam[a_out] = 0.0
    raise RuntimeError("contact active set did not converge")


# ------------------------------------------------------ post-processing
def ellipse_from_moments(uv: np.ndarray, area: np.ndarray,
                         cell: tuple[float, float]) -> dict:
    """Ellipse with the same area moments as the union of active cells.

    Parameters
    ----------
    uv : (2, n) cell centres in a tangent-plane frame [m]; area : (n,) cell
    areas [m^2]; cell : cell sizes (du, dv) [m] (adds du^2/12, dv^2/12).
    """
    if uv.shape[1] == 0:
        return {"a_m": 0.0, "b_m": 0.0, "angle_rad": 0.0,
                "centre_m": np.zeros(2)}
    wsum = area.sum()
    c = (uv * area).sum(axis=1) / wsum
    d = uv - c[:, None]
    S = (d * area) @ d.T / wsum + np.diag(np.asarray(cell) ** 2 / 12.0)
    ev, evec = np.linalg.eigh(S)
    return {"a_m": float(2 * np.sqrt(ev[1])), "b_m": float(2 * np.sqrt(ev[0])),
            "angle_rad": float(np.arctan2(evec[1, 1], evec[0, 1])),
            "centre_m": c}


def ellipse_from_pressure(uv: np.ndarray, p: np.ndarray, area: np.ndarray) -> dict:
    """Least-squares fit p^2 = quadratic(u, v) over the active cells.

    A semi-ellipsoidal pressure has p^2 = p0^2 (1 - (x/a)^2 - (y/b)^2): the
    fit gives the ellipse where p^2 = 0 and the peak p0.
    """
    if uv.shape[1] < 6:
        return {"a_m": 0.0, "b_m": 0.0, "p0_Pa": float(p.max(initial=0.0))}
    u, v = uv
    A = np.stack([np.ones_like(u), u, v, u * u, u * v, v * v], axis=1)
    sw = np.sqrt(area / area.mean())
    coef, *_ = np.linalg.lstsq(A * sw[:, None], p ** 2 * sw, rcond=None)
    c0, cu, cv, cuu, cuv, cvv = coef
    Q = -np.array([[cuu, cuv / 2], [cuv / 2, cvv]])
    try:
        x0 = np.linalg.solve(2 * Q, np.array([cu, cv]))
    except np.linalg.LinAlgError:
        return {"a_m": 0.0, "b_m": 0.0, "p0_Pa": float(p.max())}
    peak2 = c0 + 0.5 * np.array([cu, cv]) @ x0
    ev = np.linalg.eigvalsh(Q)
    if peak2 <= 0 or np.any(ev <= 0):
        return {"a_m": 0.0, "b_m": 0.0, "p0_Pa": float(p.max())}
    return {"a_m": float(np.sqrt(peak2 / ev[0])),
            "b_m": float(np.sqrt(peak2 / ev[1])),
            "p0_Pa": float(np.sqrt(peak2)), "centre_m": x0}


@dataclass
class ContactSolution:
    """Result of one contact solve (SI units)."""

    force_N: float              # sum of normal contact forces
    load: float                 # m . lambda (N, or N m for a rotation)
    approach: float             # rigid approach theta (m or rad)
    lam_N: np.ndarray           # contact forces at the points
    pressure_Pa: np.ndarray     # lam / cell area
    active: np.ndarray          # bool, points in contact
    iterations: int
    method: str
    area_m2: float              # sum of active cell areas
    max_pressure_Pa: float
    ellipse: dict               # from area moments of the active zone
    ellipse_pressure_fit: dict  # from the p^2 quadratic fit
    gap_m: np.ndarray           # final gaps w


def solve_contact(C, g0, m, T, area, uv, cell, max_iter: int = 60) -> ContactSolution:
    """Solve the contact problem and post-process the contact zone.

    Parameters
    ----------
    C : (M, M) contact compliance [m/N]; g0 : (M,) initial gaps [m];
    m : (M,) lever arms / direction factors; T : load (N or N m);
    area : (M,) cell areas [m^2]; uv : (2, M) tangent-plane coordinates of
    the points [m]; cell : (du, dv) grid spacing [m]; max_iter : primal-dual
    active-set iterations before the (finite) primal active-set fallback.
    """
    lam, theta, act, it, method = solve_complementarity(C, g0, m, T, max_iter=max_iter)
    w = g0 - m * theta + C @ lam
    p = lam / area
    ell = ellipse_from_moments(uv[:, act], area[act], cell)
    fit = ellipse_from_pressure(uv[:, act], p[act], area[act])
    return ContactSolution(
        force_N=float(lam.sum()), load=float(m @ lam), approach=float(theta),
        lam_N=lam, pressure_Pa=p, active=act, iterations=it, method=method,
        area_m2=float(area[act].sum()), max_pressure_Pa=float(p.max()),
        ellipse=ell, ellipse_pressure_fit=fit, gap_m=w)
