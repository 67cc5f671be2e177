"""Static transmission error e(t) = delta(t) + e_m(t) (paper Section 3.2)."""
from __future__ import annotations

import numpy as np


def manufacturing_amplitude(pitch_error_pinion, pitch_error_gear):
    """Amplitude (m) of e_m(t) = (e1 + e2) sin(w t + gamma): the sum of the cumulative pitch tolerances."""
    if pitch_error_pinion < 0 or pitch_error_gear < 0:
        raise ValueError("pitch tolerances must be >= 0")
    return float(pitch_error_pinion + pitch_error_gear)


def frequency(speed_pinion, teeth_pinion, repeats):
    """Angular frequency (rad/s) of e_m: mesh frequency (paper) or pinion rotation."""
    if repeats == "mesh":
        return float(speed_pinion * teeth_pinion)
    if repeats == "pinion-revolution":
        return float(speed_pinion)
    raise ValueError(f"repeats must be 'mesh' or 'pinion-revolution', got {repeats!r}")


def load_deformation(k_of_phase, static_force):
    """Loaded deformation delta = F0 / k (m) at each mesh phase: the pairs' common approach."""
    k = np.asarray(k_of_phase, float)
    if np.any(k <= 0):
        raise ValueError("mesh stiffness must be > 0 everywhere to define the loaded deformation")
    return static_force / k


def evaluate(t, amplitude, omega, phase):
    """e_m(t) (m)."""
    return amplitude * np.sin(omega * np.asarray(t, float) + phase)
