"""The Jacobian bound of curved P2 tetrahedra and the repair that straightens folded elements.

The bound (cubic Bernstein coefficients of det J) is checked against det J sampled densely
through scikit-fem's own isoparametric mapping, an independent evaluation of the same map.
"""
import numpy as np
from skfem import MeshTet1, MeshTet2

from fem.p2_validity import JACOBIAN_RATIO_MIN, element_nodes, jacobian_ratio_bound, straighten_folded


def _curved_cube(amplitude, folds=0, seed=1):
    """A 4x4x4-cell tetrahedral cube [m] whose mid-side nodes are displaced at random by
    ``amplitude`` x the cell size, and ``folds`` of them by 0.6 x the cell size."""
    m1 = MeshTet1.init_tensor(*(np.linspace(0.0, 1e-3, 5),) * 3)
    m2 = MeshTet2.from_mesh(m1)
    X = m2.doflocs.copy()
    nv = m2.nvertices
    rng = np.random.default_rng(seed)
    X[:, nv:] += amplitude * 0.25e-3 * rng.standard_normal(X[:, nv:].shape)
    far = nv + rng.choice(X.shape[1] - nv, folds, replace=False)
    X[:, far] += 0.6 * 0.25e-3 * rng.standard_normal((3, folds))
    return MeshTet2(X, m2.t)


def _sampled_ratio(mesh, n=13):
    """min over a lattice of (n + 1)(n + 2)(n + 3)/6 points of det J / det J_straight, per element."""
    g = np.linspace(0.0, 1.0, n)
    P = np.array([(a, b, c) for a in g for b in g for c in g if a + b + c <= 1 + 1e-12]).T
    det = mesh._mapping().detDF(P)
    c = mesh.doflocs[:, mesh.t]
    J0 = np.linalg.det(np.stack([c[:, 1] - c[:, 0], c[:, 2] - c[:, 0], c[:, 3] - c[:, 0]], axis=1).transpose(2, 0, 1))
    return (det / J0[:, None]).min(axis=1), det[:, 0] / J0


def test_bound_is_below_the_sampled_jacobian_and_exact_for_straight_elements():
    straight = _curved_cube(0.0)
    np.testing.assert_allclose(jacobian_ratio_bound(straight.doflocs, element_nodes(straight)), 1.0, rtol=1e-12)
    mesh = _curved_cube(0.12)
    bound = jacobian_ratio_bound(mesh.doflocs, element_nodes(mesh))
    sampled, corner0 = _sampled_ratio(mesh)
    assert (sampled < 0).any() and (sampled > 0.5).any()          # folded and sound elements both present
    assert np.all(bound <= sampled + 1e-12)
    # the bound is the smallest Bernstein coefficient, and a corner coefficient is the corner value
    assert np.all(bound <= corner0 + 1e-12)
    # every element the bound passes is unfolded at every sample
    assert np.all(sampled[bound > 0] > 0)


def test_repair_straightens_only_what_folds_and_leaves_every_element_valid():
    mesh = _curved_cube(0.02, folds=4)
    nodes = element_nodes(mesh)
    before = jacobian_ratio_bound(mesh.doflocs, nodes)
    X, rep = straighten_folded(mesh)
    after = jacobian_ratio_bound(X, nodes)
    assert rep["elements_below_jacobian_ratio"] == int((before < JACOBIAN_RATIO_MIN).sum()) > 0
    assert after.min() >= JACOBIAN_RATIO_MIN and rep["jacobian_ratio_min"] == after.min()
    repaired = MeshTet2(X, mesh.t)
    assert _sampled_ratio(repaired)[0].min() > 0
    # corners never move; a moved mid-side node sits on its edge midpoint
    nv = mesh.nvertices
    np.testing.assert_array_equal(X[:, :nv], mesh.doflocs[:, :nv])
    moved = np.flatnonzero(np.any(X[:, nv:] != mesh.doflocs[:, nv:], axis=0))
    assert moved.size == rep["edges_straightened_for_validity"]
    np.testing.assert_allclose(X[:, nv + moved], 0.5 * (X[:, mesh.edges[0, moved]] + X[:, mesh.edges[1, moved]]),
                               rtol=0, atol=1e-18)
    # elements that touch no moved edge keep their curvature
    untouched = ~np.isin(mesh.t2e, moved).any(axis=0)
    assert untouched.any()
    np.testing.assert_array_equal(after[untouched], before[untouched])


def test_repair_keeps_the_boundary_curved_where_straightening_the_inside_is_enough():
    """An element folded by one of its interior mid-side nodes gets its interior edges straightened,
    and the boundary's curved mid-side nodes (on the CAD surface in a real mesh) stay where they are."""
    mesh = _curved_cube(0.02)
    nv = mesh.nvertices
    boundary = np.zeros(mesh.edges.shape[1], bool)
    boundary[np.unique(mesh.f2e[:, mesh.boundary_facets()])] = True
    inner = np.flatnonzero(~boundary)
    X = mesh.doflocs.copy()
    # an interior edge of elements that have boundary edges too (straightening them whole moves those)
    e = next(k for k in inner if boundary[mesh.t2e[:, np.isin(mesh.t2e, k).any(axis=0)]].any())
    X[:, nv + e] += 0.6 * 0.25e-3 * np.array([1.0, -1.0, 1.0])      # folds the elements around edge e
    folded = MeshTet2(X, mesh.t)
    nodes = element_nodes(folded)
    assert jacobian_ratio_bound(X, nodes).min() < 0
    Y, rep = straighten_folded(folded)
    assert jacobian_ratio_bound(Y, nodes).min() >= JACOBIAN_RATIO_MIN
    assert rep["edges_straightened_for_validity"] > 0 and rep["boundary_edges_straightened"] == 0
    np.testing.assert_array_equal(Y[:, nv + np.flatnonzero(boundary)], X[:, nv + np.flatnonzero(boundary)])
