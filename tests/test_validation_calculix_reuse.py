"""A stored CalculiX run is reused for an angle only when its CalculiX model is the one this run
would build (validation.calculix_ltca.same_case): the same angle, pairs, torque, mesh sizes,
start rotation and gear body model. Scoring a change of our LTCA alone ([ltca] coupling) against
CalculiX then needs no CalculiX run; anything that changes CalculiX's model runs it again."""
import math

import pytest

from validation.calculix_ltca import MeshSizes, same_case

SIZES = MeshSizes(h_contact=0.868e-3, band=2.63e-3, h_max=3.0e-3, growth=0.5)
PHI = math.radians(-86.74936953160669)


def _record(**change):
    rec = dict(labels=[0, 1, 2, 3], phi_deg=-86.74936953160669, torque_N_m=100.0,
               rotation_unloaded_rad=0.0016463230911224573, gear_teeth_independent=False,
               sizes=dict(h_contact_m=0.868e-3, band_m=2.63e-3, h_max_m=3.0e-3, growth=0.5))
    rec.update(change)
    return rec


def _same(rec, **kw):
    args = dict(phi=PHI, labels=[0, 1, 2, 3], torque_N_m=100.0, sizes=SIZES, theta0=0.0016463230911224573,
                gear_teeth_independent=False)
    args.update(kw)
    return same_case(rec, **args)


def test_the_same_calculix_model_is_reused():
    assert _same(_record())


@pytest.mark.parametrize("change", [
    dict(labels=[0, 1, 2]), dict(phi_deg=-86.7), dict(torque_N_m=200.0), dict(rotation_unloaded_rad=0.0),
    dict(gear_teeth_independent=True),
    dict(sizes=dict(h_contact_m=0.637e-3, band_m=2.63e-3, h_max_m=3.0e-3, growth=0.5))])
def test_any_change_of_the_calculix_model_runs_it_again(change):
    assert not _same(_record(**change))


def test_no_record_runs_it():
    assert not _same(None)
