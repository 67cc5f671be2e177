"""The backlash dead zone f(x) of the mesh (paper Section 3.3)."""
from __future__ import annotations

import numpy as np


def half_backlash(backlash):
    """b (m): the paper's dead zone is |x| <= b with b half of the full backlash."""
    if backlash < 0:
        raise ValueError(f"backlash must be >= 0, got {backlash} m")
    return 0.5 * float(backlash)


def dead_zone(x, b):
    """f(x) = x - b for x > b, 0 for |x| <= b, x + b for x < -b (m)."""
    x = np.asarray(x, float)
    return np.where(x > b, x - b, np.where(x < -b, x + b, 0.0))
