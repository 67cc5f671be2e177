"""Fourier series in the mesh phase: k(t) = sum_j a_j cos(j w t) + b_j sin(j w t)."""
from __future__ import annotations

import numpy as np


def evaluate(a, b, phase):
    """Series value at mesh phase ``phase`` (rad; one mesh period is 2 pi)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if a.shape != b.shape:
        raise ValueError(f"a and b must have the same length, got {a.size} and {b.size}")
    j = np.arange(a.size)
    ph = np.asarray(phase, float)[..., None] * j
    return (np.cos(ph) * a + np.sin(ph) * b).sum(axis=-1)


def fit(phase, values, order):
    """Least-squares Fourier coefficients of ``values`` sampled at mesh phases ``phase``.

    Returns
    -------
    a, b : ndarray, length order + 1
        Cosine and sine coefficients (b[0] = 0).
    residual_rms, residual_max : float
        Of values - fit, in the unit of ``values``.
    """
    phase, values = np.asarray(phase, float), np.asarray(values, float)
    if values.size < 2 * order + 1:
        raise ValueError(f"a Fourier fit of order {order} needs at least {2 * order + 1} samples, got {values.size}")
    j = np.arange(order + 1)
    A = np.hstack([np.cos(phase[:, None] * j), np.sin(phase[:, None] * j[1:])])
    coef, *_ = np.linalg.lstsq(A, values, rcond=None)
    a = coef[: order + 1]
    b = np.concatenate([[0.0], coef[order + 1:]])
    r = values - evaluate(a, b, phase)
    return a, b, float(np.sqrt(np.mean(r ** 2))), float(np.max(np.abs(r)))
