"""Richardson extrapolation and Roache's GCI (validation.convergence) against sequences whose limit
and order are known: f(h) = f0 + C h^p on sizes with unequal refinement ratios, and sequences that
are not in the asymptotic range (non-monotone, not converging), which must say so."""
import math

import pytest

from validation.convergence import SAFETY_THREE, SAFETY_TWO, observed_order, richardson

H = (1.146, 0.637, 0.446)  # mm: ratios 1.80 and 1.43, as CalculiX's contact-path sizes


def _power_law(f0, c, p, h=H):
    return [f0 + c * x ** p for x in h]


@pytest.mark.parametrize("f0, c, p", [(270.0, -20.0, 1.0), (270.0, -20.0, 2.0), (1.0, 0.3, 1.37),
                                      (-5.0, 2.0, 3.2)])
def test_the_order_and_limit_of_a_power_law_are_recovered(f0, c, p):
    f = _power_law(f0, c, p)
    r = richardson(H, f)
    assert r.asymptotic and not r.order_assumed and r.note == ""
    assert r.order == pytest.approx(p, rel=1e-9)
    assert r.extrapolated == pytest.approx(f0, rel=1e-9, abs=1e-12)
    f1 = f0 + c * min(H) ** p
    # the GCI of an exact power law is the safety factor times the finest value's true relative error
    assert r.gci_fine == pytest.approx(SAFETY_THREE * abs(f1 - f0) / abs(f1), rel=1e-9)
    assert richardson(H, f, min_order=0.9 * p).asymptotic


def test_the_order_of_the_three_sizes_does_not_matter():
    f = _power_law(270.0, -20.0, 1.5)
    a, b = richardson(H, f), richardson(H[::-1], f[::-1])
    assert a.order == pytest.approx(b.order, rel=1e-12) and a.h == b.h == tuple(sorted(H))


def test_two_sizes_with_the_true_order_assumed_give_the_limit():
    f = _power_law(270.0, -20.0, 2.0, H[1:])
    r = richardson(H[1:], f, order=2.0)
    assert r.asymptotic and r.order_assumed and r.order == 2.0
    assert r.extrapolated == pytest.approx(270.0, rel=1e-12)
    assert r.gci_fine == pytest.approx(SAFETY_TWO * abs(f[1] - 270.0) / f[1], rel=1e-9)


def test_a_wrongly_assumed_order_misses_the_limit_by_the_richardson_formula():
    h, f = H[1:], _power_law(270.0, -20.0, 2.0, H[1:])
    r = richardson(h, f, order=1.0)
    assert r.extrapolated == pytest.approx(f[1] + (f[1] - f[0]) / (h[0] / h[1] - 1.0), rel=1e-12)
    assert r.extrapolated > 270.0


@pytest.mark.parametrize("f, why", [((248.33, 261.59, 258.0), "non-monotone"),
                                    ((248.33, 261.59, 261.59), "equal"),
                                    ((248.33, 250.0, 262.0), "do not shrink")])
def test_a_sequence_out_of_the_asymptotic_range_says_so(f, why):
    r = richardson(H, f)
    assert not r.asymptotic
    assert r.note.startswith("not in the asymptotic range") and why in r.note
    assert all(math.isnan(x) for x in (r.order, r.extrapolated, r.gci_fine))
    assert math.isnan(observed_order(H, f))


def test_an_order_below_the_least_the_method_can_have_is_not_taken():
    f = _power_law(331.6, -73.0, 0.3)  # the slow approach of a contact narrower than the elements
    loose, strict = richardson(H, f), richardson(H, f, min_order=1.0)
    assert loose.asymptotic and loose.order == pytest.approx(0.3, rel=1e-9)
    assert not strict.asymptotic and "observed order 0.300 below 1" in strict.note
    assert math.isnan(strict.extrapolated)


def test_a_non_monotone_sequence_is_not_extrapolated_with_an_assumed_order_either():
    r = richardson(H, (248.33, 261.59, 258.0), order=2.0)
    assert not r.asymptotic and "non-monotone" in r.note and math.isnan(r.extrapolated)


@pytest.mark.parametrize("h, f, order", [((1.0,), (1.0,), 1.0), ((1.0, 2.0), (1.0, 2.0), None),
                                         ((1.0, 1.0, 2.0), (1.0, 2.0, 3.0), None),
                                         ((1.0, 2.0), (1.0, 2.0), 0.0), ((-1.0, 2.0), (1.0, 2.0), 1.0)])
def test_bad_input_is_refused(h, f, order):
    with pytest.raises(ValueError):
        richardson(h, f, order)
