"""Result of the 'tca' stage for an involute pair: :class:`geometry.results.TcaResult` and the
closed-form checks of the pair (ISO 21771). SI units."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..results import TcaResult


@dataclass(frozen=True, kw_only=True, eq=False)
class InvoluteTca(TcaResult):
    """The involute pair's tca result.

    Parameters
    ----------
    contact_half_length_m : ndarray, shape (n,)
        Half length of the contact line at each path sample [m] (NaN without contact).
    eps_alpha, eps_beta : float
        Transverse contact ratio and overlap ratio (closed form).
    path_of_contact_m : dict of float
        Points T1, A, B, C, D, E, T2 of the path of contact as distances from T1 along the
        line of action [m] (``geometry.involute.contact.path_of_contact``).
    base_pitch_m : float
        Transverse base pitch [m].
    working_pressure_angle_rad : float
        Transverse working pressure angle [rad].
    centre_distance_m : float
        Working centre distance [m].
    base_helix_rad : float
        Base helix angle [rad].
    lever_arm_transverse_m : float
        Pinion base radius, the transverse lever arm [m].
    radii_m : dict
        Per member (``pinion``, ``gear``): base, reference, tip, root and form radius [m].
    tip_thickness_m : dict
        Per member: normal tooth thickness at the tip [m].
    undercut_margin_m : dict
        Per member: margin against undercut [m].
    """

    gear_type: str = "involute"
    contact_half_length_m: np.ndarray
    eps_alpha: float
    eps_beta: float
    path_of_contact_m: dict
    base_pitch_m: float
    working_pressure_angle_rad: float
    centre_distance_m: float
    base_helix_rad: float
    lever_arm_transverse_m: float
    radii_m: dict
    tip_thickness_m: dict
    undercut_margin_m: dict
