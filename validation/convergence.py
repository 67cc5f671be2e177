"""Mesh convergence: Richardson extrapolation and Roache's grid convergence index (GCI).

A quantity ``f`` computed on meshes of characteristic sizes ``h`` behaves, in the asymptotic
range, as ``f(h) = f0 + C h^p``. From three sizes ``h1 < h2 < h3`` (refinement ratios
``r21 = h2/h1`` and ``r32 = h3/h2``, which need not be equal) the observed order ``p`` solves

    (f3 - f2) / (f2 - f1) = r21^p (r32^p - 1) / (r21^p - 1),

the extrapolated value is ``f0 = f1 + (f1 - f2) / (r21^p - 1)`` and the fine-mesh GCI is
``Fs |(f1 - f2) / f1| / (r21^p - 1)`` with the safety factor ``Fs = 1.25`` (three sizes) or
``3`` (two sizes and an assumed order): P. J. Roache, Verification and Validation in
Computational Science and Engineering (1998), ch. 5; I. B. Celik et al., J. Fluids Eng. 130
(2008) 078001. The right-hand side grows monotonically from ``ln r32 / ln r21`` (p -> 0) without
bound, so a positive order exists only for a monotone sequence whose differences shrink by more
than that limit; anything else (a sign change of the differences, equal values, differences
that do not shrink) is reported as not in the asymptotic range, with no order or extrapolation.
So is, when asked for (``min_order``), an observed order below the least the discretisation's
leading error term can have: the differences then shrink too slowly for a power law of the
method (a contact zone narrower than the elements gives a logarithmic, p -> 0 like, approach),
and the extrapolation, ``1 / (r21^p - 1)`` times the last change beyond the finest value, is not
to be trusted. With three sizes the observed order fits them exactly, so Roache's check
``GCI32 = r21^p GCI21`` holds to ``f1 / f2`` by construction and is not given.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from scipy.optimize import brentq

#: Roache's safety factors of the GCI: three sizes (observed order), two sizes (assumed order)
SAFETY_THREE, SAFETY_TWO = 1.25, 3.0
#: the observed order is searched in (0, P_MAX]
P_MAX = 20.0


@dataclass(frozen=True)
class Richardson:
    """The result of :func:`richardson` (the sizes sorted fine to coarse).

    Attributes
    ----------
    h, f : tuple of float
        The mesh sizes (ascending) and the values on them.
    order : float
        The observed order ``p`` (three sizes) or the assumed one (two); NaN when
        not in the asymptotic range.
    order_assumed : bool
        Whether ``order`` was given rather than observed.
    extrapolated : float
        ``f0``, the value at ``h -> 0``; NaN when not in the asymptotic range.
    gci_fine : float
        Roache's GCI of the finest mesh, relative to ``f[0]`` (0.01 = 1 %); NaN when not in the
        asymptotic range.
    asymptotic : bool
        Whether the sequence is in the asymptotic range (an order and extrapolation exist).
    note : str
        Why not, when ``asymptotic`` is false; else empty.
    """

    h: tuple
    f: tuple
    order: float
    order_assumed: bool
    extrapolated: float
    gci_fine: float
    asymptotic: bool
    note: str = ""

    @property
    def error_band(self) -> tuple[float, float]:
        """``f[0] (1 -+ gci_fine)``: the band the GCI puts around the finest value."""
        return self.f[0] * (1.0 - self.gci_fine), self.f[0] * (1.0 + self.gci_fine)


def _not_asymptotic(h, f, order_assumed, why) -> Richardson:
    nan = float("nan")
    return Richardson(tuple(h), tuple(f), nan, order_assumed, nan, nan, False, f"not in the asymptotic range: {why}")


def observed_order(h, f) -> float:
    """The observed order ``p`` of three values ``f`` on sizes ``h`` (any order; the refinement
    ratios need not be equal), or NaN where no ``0 < p <= P_MAX`` solves the equation of the
    module docstring (not in the asymptotic range)."""
    (h1, f1), (h2, f2), (h3, f3) = sorted(zip(map(float, h), map(float, f)))
    r21, r32 = h2 / h1, h3 / h2
    e21, e32 = f2 - f1, f3 - f2
    if e21 == 0.0 or e32 == 0.0 or (e21 > 0) != (e32 > 0):
        return float("nan")
    ratio = e32 / e21

    def g(p):
        return r21 ** p * (r32 ** p - 1.0) / (r21 ** p - 1.0) - ratio

    lo, hi = 1e-9, P_MAX
    if g(lo) >= 0.0 or g(hi) <= 0.0:
        return float("nan")
    return float(brentq(g, lo, hi, xtol=1e-12, rtol=1e-12))


def richardson(h, f, order: float | None = None, min_order: float | None = None) -> Richardson:
    """Richardson extrapolation of ``f`` on mesh sizes ``h`` to ``h -> 0``, with Roache's GCI.

    Parameters
    ----------
    h : sequence of float
        Characteristic mesh sizes, any unit, any order, all different and positive.
    f : sequence of float
        The values on them.
    order : float, optional
        The order ``p`` to assume. Required for two sizes; with three, the observed order is
        used when ``order`` is None, else ``order`` (GCI safety factor 3 then).
    min_order : float, optional
        An observed order below this is reported as not in the asymptotic range (the least
        order the method's leading error term can have); None: any positive order is taken.

    Returns
    -------
    Richardson
        Order, extrapolated value, GCI; with ``asymptotic`` false and a ``note`` saying why
        when the sequence is not in the asymptotic range (non-monotone, not converging, or
        for two sizes an ``f`` that does not change).

    Raises
    ------
    ValueError
        For other than two or three sizes, sizes not positive and distinct, two sizes without
        ``order``, or ``order <= 0``.
    """
    pairs = sorted(zip(map(float, h), map(float, f)))
    hs, fs = tuple(p[0] for p in pairs), tuple(p[1] for p in pairs)
    if len(hs) not in (2, 3) or len(hs) != len(list(f)):
        raise ValueError(f"{len(hs)} sizes: allowed two or three, each with a value")
    if hs[0] <= 0.0 or any(b <= a for a, b in zip(hs, hs[1:])):
        raise ValueError(f"sizes {hs}: allowed positive and distinct")
    if order is not None and not order > 0.0:
        raise ValueError(f"order {order}: allowed > 0")
    if len(hs) == 2 and order is None:
        raise ValueError("two sizes: give the order to assume")
    assumed = order is not None
    r21 = hs[1] / hs[0]
    if len(hs) == 3 and not assumed:
        p = observed_order(hs, fs)
        if math.isnan(p):
            e21, e32 = fs[1] - fs[0], fs[2] - fs[1]
            why = ("the differences change sign (non-monotone)" if e21 * e32 < 0 else
                   "two values are equal" if e21 * e32 == 0 else
                   "the differences do not shrink fast enough for a positive order "
                   f"(f3 - f2 = {e32:.6g}, f2 - f1 = {e21:.6g})")
            return _not_asymptotic(hs, fs, False, why)
        if min_order is not None and p < min_order:
            return _not_asymptotic(hs, fs, False, f"observed order {p:.3f} below {min_order:g} (the extrapolation "
                                   f"would lie {1.0 / (r21 ** p - 1.0):.1f} times the last change beyond the finest "
                                   "value)")
        safety = SAFETY_THREE
    else:
        p = float(order)
        if fs[1] == fs[0]:
            return _not_asymptotic(hs, fs, True, "the two finest values are equal")
        if len(hs) == 3 and (fs[1] - fs[0]) * (fs[2] - fs[1]) <= 0:
            return _not_asymptotic(hs, fs, True, "the differences change sign (non-monotone)")
        safety = SAFETY_TWO
    f0 = fs[0] + (fs[0] - fs[1]) / (r21 ** p - 1.0)
    gci = safety * abs((fs[0] - fs[1]) / fs[0]) / (r21 ** p - 1.0)
    return Richardson(hs, fs, p, assumed, f0, gci, True)
