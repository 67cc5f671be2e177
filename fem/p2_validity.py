"""Validity of curved quadratic tetrahedra: a guaranteed lower bound of the Jacobian, and the repair.

The map of a P2 tetrahedron from its reference element, x(xi) = sum N_i(xi) X_i over its 10
nodes, has a Jacobian determinant det J(xi) that is a cubic polynomial. Written in the cubic
Bernstein basis on the tetrahedron (20 coefficients), det J is a convex combination of its
coefficients at every point, so

* the smallest coefficient is a lower bound of det J over the whole element (exact at the
  corners, where the coefficient equals the value), and
* all coefficients positive guarantees that the element is not inverted anywhere
  (a sufficient condition; Johnen, Remacle and Geuzaine, J. Comput. Phys. 233, 2013).

The bound divided by the Jacobian of the straight-sided tetrahedron on the same corners
(6 x its volume, constant) is the element's scaled Jacobian bound: 1 for a straight element,
<= 0 for an element that may fold.

:func:`straighten_folded` repairs a mesh: the mid-side nodes of every element whose bound is
below a threshold go back to their edge midpoints (that element becomes straight-sided, hence
valid, because its corners are positively oriented), which changes its neighbours sharing
those edges; they are re-checked, until every element passes. Only the elements that need it
lose their curvature. Deterministic: plain array arithmetic on the mesh arrays.

Node order is scikit-fem's MeshTet2: corners ``t[0..3]``, mid-side nodes ``nv + t2e[k]`` on
the local edges (0,1), (1,2), (0,2), (0,3), (1,3), (2,3).
"""
from __future__ import annotations

from itertools import product
from math import factorial

import numpy as np

#: skfem MeshTet2 local edges, in the order of ``t2e``
P2_EDGES = ((0, 1), (1, 2), (0, 2), (0, 3), (1, 3), (2, 3))

#: below this scaled-Jacobian bound an element is straightened (gmsh's high-order optimiser
#: aims at the same ratio: its Mesh.HighOrderThresholdMin, 0.1). A smaller value keeps more
#: curved elements that are valid but badly distorted (their stiffness integrated with the
#: usual 4- or 5-point rules is less accurate); 0 would only remove the inverted ones.
JACOBIAN_RATIO_MIN = 0.1


def _lattice():
    """Barycentric multi-indices alpha (|alpha| = 3) of the cubic Bernstein basis, (20, 4)."""
    return np.array([a for a in product(range(4), repeat=4) if sum(a) == 3])


_ALPHA = _lattice()
_LAMBDA = _ALPHA / 3.0                                          # the 20 lattice points
_MULTI = np.array([factorial(3) / np.prod([factorial(k) for k in a]) for a in _ALPHA])
#: Bernstein basis evaluated at the lattice points: B[p, a] = B_a(lambda_p)
_B = _MULTI[None, :] * np.prod(_LAMBDA[:, None, :] ** _ALPHA[None, :, :], axis=2)
_B_INV = np.linalg.inv(_B)
#: d lambda_i / d xi_k on the reference tetrahedron (lambda_0 = 1 - xi_1 - xi_2 - xi_3)
_DL = np.array([[-1.0, -1.0, -1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])


def _shape_gradients(lam):
    """d N_n / d xi_k of the 10 P2 nodes at barycentric points ``lam`` (P, 4): (P, 10, 3)."""
    P = lam.shape[0]
    dN = np.zeros((P, 10, 3))
    for i in range(4):                       # corners: N_i = lambda_i (2 lambda_i - 1)
        dN[:, i, :] = (4.0 * lam[:, i])[:, None] * _DL[i][None, :] - _DL[i][None, :]
    for k, (i, j) in enumerate(P2_EDGES):    # mid-side: N_ij = 4 lambda_i lambda_j
        dN[:, 4 + k, :] = 4.0 * (lam[:, j][:, None] * _DL[i][None, :] + lam[:, i][:, None] * _DL[j][None, :])
    return dN


_DN = _shape_gradients(_LAMBDA)              # (20, 10, 3)


def element_nodes(mesh) -> np.ndarray:
    """(10, ne) P2 node indices of every element (corners, then mid-side in :data:`P2_EDGES` order)."""
    return np.vstack([mesh.t, mesh.nvertices + mesh.t2e])


def jacobian_ratio_bound(doflocs: np.ndarray, nodes: np.ndarray) -> np.ndarray:
    """Lower bound of det J / det J_straight over each element, (ne,).

    ``doflocs`` (3, n) node coordinates [m], ``nodes`` (10, ne) from :func:`element_nodes`.
    det J_straight is the Jacobian of the straight-sided tetrahedron on the same corners
    (positive for the positively oriented corners of a mesh read back by fem.mesh); the ratio
    is positive where the curved element keeps that orientation.
    """
    X = doflocs[:, nodes]                                   # (3, 10, ne)
    J = np.einsum("dne,pnk->epdk", X, _DN)                  # (ne, 20, 3, 3)
    det = np.linalg.det(J)                                  # (ne, 20)
    coeff = det @ _B_INV.T                                  # Bernstein coefficients
    c = X[:, :4, :]
    J0 = np.linalg.det(np.stack([c[:, 1] - c[:, 0], c[:, 2] - c[:, 0], c[:, 3] - c[:, 0]], axis=1).transpose(2, 0, 1))
    return (coeff / J0[:, None]).min(axis=1)


def straighten_folded(mesh, ratio_min: float = JACOBIAN_RATIO_MIN, max_rounds: int = 50):
    """Mid-side nodes of the elements whose scaled-Jacobian bound is below ``ratio_min`` put back
    on their edge midpoints, repeated until every element passes.

    Returns (doflocs (3, n) repaired, report dict: ``jacobian_ratio_min_before`` and
    ``jacobian_ratio_min`` (after; the guaranteed lower bound), ``elements_below_jacobian_ratio``
    (before), ``edges_straightened_for_validity`` (curved edges made straight),
    ``straightening_rounds``). Raises RuntimeError if a straight-sided element is still below ``ratio_min``
    (a corner orientation problem, not curvature).
    """
    X = np.array(mesh.doflocs, float, copy=True)
    nodes = element_nodes(mesh)
    nv = mesh.nvertices
    edges = mesh.edges
    r = jacobian_ratio_bound(X, nodes)
    before = float(r.min())
    n_below = int((r < ratio_min).sum())
    on_boundary = np.zeros(edges.shape[1], bool)
    on_boundary[np.unique(mesh.f2e[:, mesh.boundary_facets()])] = True
    done = np.zeros(edges.shape[1], bool)       # edges put on their midpoint
    moved = np.zeros(edges.shape[1], bool)      # ... of which were curved
    rounds = 0
    bad = np.flatnonzero(r < ratio_min)
    while bad.size:
        if rounds == max_rounds:
            raise RuntimeError(f"P2 repair: {bad.size} elements still below a scaled Jacobian of {ratio_min} "
                               f"after {max_rounds} rounds")
        e = _edges_to_straighten(mesh.t2e[:, bad], done, on_boundary)
        if e.size == 0:
            raise RuntimeError(f"P2 repair: {bad.size} straight-sided elements with a scaled Jacobian below "
                               f"{ratio_min} (min {r[bad].min():.3g}): inverted or degenerate corners")
        mid = 0.5 * (X[:, edges[0, e]] + X[:, edges[1, e]])
        moved[e] = np.any(X[:, nv + e] != mid, axis=0)
        X[:, nv + e] = mid
        done[e] = True
        rounds += 1
        # only the elements touching a moved node can change
        touched = np.flatnonzero(np.isin(mesh.t2e, e).any(axis=0))
        r[touched] = jacobian_ratio_bound(X, nodes[:, touched])
        bad = np.flatnonzero(r < ratio_min)
    return X, dict(jacobian_ratio_min_before=before, jacobian_ratio_min=float(r.min()),
                   elements_below_jacobian_ratio=n_below, edges_straightened_for_validity=int(moved.sum()),
                   boundary_edges_straightened=int((moved & on_boundary).sum()),
                   straightening_rounds=rounds)


def _edges_to_straighten(t2e_bad, done, on_boundary):
    """The edges of the failing elements (their columns ``t2e_bad`` (6, m)) to put on their
    midpoints this round: an element's interior edges while it has curved ones left, its boundary
    edges only after those (so the boundary keeps the CAD surface wherever straightening the
    inside is enough: a straightened flank facet is off the flank by its sag)."""
    todo = ~done[t2e_bad]
    inner = todo & ~on_boundary[t2e_bad]
    take = np.where(inner.any(axis=0), inner, todo)
    return np.unique(t2e_bad[take])
