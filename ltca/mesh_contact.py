"""The whole mesh at one pinion angle under torque: every pair's contact cells in one
complementarity problem with the pinion rotation as the unknown.

For cell i (of any pair in contact) the gap under load is

    w_i = g0_i + dg_i - m_i theta + sum_k C_ik lambda_k >= 0,   lambda_i >= 0,   lambda_i w_i = 0,

with g0 the unloaded gap of the pair's cells at the rigid-ratio placement, dg the flank
modifications and errors, m the lever arm of the cell's normal about the pinion axis, theta the
pinion rotation against the gear (whose body is held), C the normal compliance of both bodies
(each pair's own block from the FE of the stiffness stage, the blocks between pairs from the
bodies' tooth-to-tooth coupling, :mod:`ltca.coupling`), and the torque balance
``sum_i m_i lambda_i = T``. It is the single-pair problem of :func:`fem.contact.solve_complementarity`
with more cells; the active set it returns also gives the tangent stiffness: with the active
set held, ``d theta / d T`` is one more solve of the same linear system.

SI units: lambda in N, theta in rad, T in N m.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fem.contact import solve_active_set, solve_complementarity


@dataclass(frozen=True)
class MeshContact:
    """The solved mesh at one pinion angle and torque.

    Parameters
    ----------
    rotation_rad : float
        Pinion rotation theta against the held gear: the loaded transmission error [rad].
    unloaded_rotation_rad : float
        The kinematic transmission error of modifications and errors: the rotation at which the
        first pair closes with no load, at the pairs' unloaded contact points (0 for conjugate
        flanks) [rad].
    compliance_rad_per_N_m : float
        d theta / d T with the active set held (the tangent torsional compliance) [rad/(N m)].
    force_N : ndarray, shape (c,)
        Normal force of every cell [N] (pairs' cells concatenated in the order given).
    pair_of_cell : ndarray of int, shape (c,)
        Index of each cell's pair.
    active : ndarray of bool, shape (c,)
        Cells in contact.
    torque_N_m : float
        sum m lambda (equals the applied torque to round-off) [N m].
    iterations : int
        Active-set iterations.
    """

    rotation_rad: float
    unloaded_rotation_rad: float
    compliance_rad_per_N_m: float
    force_N: np.ndarray
    pair_of_cell: np.ndarray
    active: np.ndarray
    torque_N_m: float
    iterations: int

    def pair_force_N(self, n_pairs: int) -> np.ndarray:
        """Normal force carried by each pair [N]."""
        return np.bincount(self.pair_of_cell, weights=self.force_N, minlength=n_pairs)


def assemble(blocks: dict, sizes) -> np.ndarray:
    """The dense compliance of all cells from ``{(a, b): C_ab}`` blocks between pairs a and b
    (missing blocks are zero; ``(b, a)`` is taken as the transpose of ``(a, b)``)."""
    off = np.concatenate([[0], np.cumsum(sizes)])
    C = np.zeros((off[-1], off[-1]))
    for (a, b), blk in blocks.items():
        C[off[a]:off[a + 1], off[b]:off[b + 1]] = blk
        if a != b:
            C[off[b]:off[b + 1], off[a]:off[a + 1]] = blk.T
    return C


def tangent_compliance(C, m, active) -> float:
    """d theta / d T [rad/(N m)] of the contact problem with its active set held: the approach of
    that set under a unit torque and no gap, 1 / (m_A . C_AA^-1 m_A) (:func:`fem.contact.solve_active_set`)."""
    m = np.asarray(m, float)
    return float(solve_active_set(C, np.zeros(m.size), m, 1.0, np.flatnonzero(active))[1])


def solve_mesh(C, gap, lever_arm, pair_of_cell, torque: float, unloaded_rotation: float = 0.0,
               max_iter: int = 200, active0=None) -> MeshContact:
    """Solve the mesh at one pinion angle: cells of all pairs, compliance ``C`` (c, c) [m/N], total
    unloaded gaps ``gap`` [m] (modifications and errors included), lever arms [m], torque [N m];
    ``unloaded_rotation`` [rad] is reported with the solution (the caller's kinematic TE);
    ``active0`` the cells to start the active set from (a solution at another torque or body model
    of the same angle: same result, fewer iterations)."""
    gap = np.asarray(gap, float)
    m = np.asarray(lever_arm, float)
    theta0 = float(unloaded_rotation)
    lam, theta, active, it, _ = solve_complementarity(C, gap, m, torque, max_iter=max_iter, active0=active0)
    return MeshContact(rotation_rad=float(theta), unloaded_rotation_rad=theta0,
                       compliance_rad_per_N_m=tangent_compliance(C, m, active), force_N=lam,
                       pair_of_cell=np.asarray(pair_of_cell, int), active=np.asarray(active, bool),
                       torque_N_m=float(m @ lam), iterations=int(it))
