"""Hertz point contact: closed-form reference solutions (SI units).

Used to size contact meshes (the semi-minor axis sets the element size at the
contact) and as the independent reference of the FE contact validation.
"""
from __future__ import annotations

import numpy as np
from scipy.special import ellipe, ellipk
from scipy.optimize import brentq


def effective_modulus(E1: float, nu1: float, E2: float | None = None,
                      nu2: float | None = None) -> float:
    """Contact modulus E* [Pa]: 1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2."""
    E2 = E1 if E2 is None else E2
    nu2 = nu1 if nu2 is None else nu2
    return 1.0 / ((1.0 - nu1 ** 2) / E1 + (1.0 - nu2 ** 2) / E2)


def hertz_circular(F: float, R_eff: float, E_star: float) -> dict:
    """Hertz contact of two bodies of revolution with effective radius R_eff [m].

    Returns
    -------
    dict with a_m (contact radius), p0_Pa (peak pressure), approach_m
    (half-space approach of distant points), area_m2.
    """
    a = (3.0 * F * R_eff / (4.0 * E_star)) ** (1.0 / 3.0)
    p0 = 3.0 * F / (2.0 * np.pi * a ** 2)
    delta = a ** 2 / R_eff
    return {"a_m": a, "b_m": a, "p0_Pa": p0, "approach_m": delta,
            "area_m2": np.pi * a ** 2}


def hertz_elliptic(F: float, A: float, B: float, E_star: float) -> dict:
    """Hertz contact for a gap g = A x^2 + B y^2 (A, B [1/m], B >= A > 0).

    Half the relative principal curvatures are A and B. Classical solution
    with complete elliptic integrals (Johnson, Contact Mechanics, ch. 4).

    Returns
    -------
    dict with a_m (semi-major), b_m (semi-minor), p0_Pa, approach_m, area_m2.
    """
    A, B = sorted((float(A), float(B)))
    if np.isclose(A, B, rtol=1e-9):
        return hertz_circular(F, 1.0 / (2.0 * A), E_star)

    def ratio_eq(e2):  # e2 = 1 - (b/a)^2 ; B/A as function of e
        K, E = ellipk(e2), ellipe(e2)
        return (E / (1.0 - e2) - K) / (K - E) - B / A

    e2 = brentq(ratio_eq, 1e-12, 1.0 - 1e-14)
    K, E = ellipk(e2), ellipe(e2)
    b_over_a = np.sqrt(1.0 - e2)
    # A = p0 b (K - E) / (E* e^2 a^2) with p0 = 3F / (2 pi a b)
    # => a^3 = 3F (K - E) / (2 pi E* e^2 A)
    a = (3.0 * F * (K - E) / (2.0 * np.pi * E_star * e2 * A)) ** (1.0 / 3.0)
    b = a * b_over_a
    p0 = 3.0 * F / (2.0 * np.pi * a * b)
    delta = p0 * b * K / E_star
    return {"a_m": a, "b_m": b, "p0_Pa": p0, "approach_m": delta,
            "area_m2": np.pi * a * b}
