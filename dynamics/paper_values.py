"""Numbers reported in the paper (source-paper.txt, Sections 4.3 and 5), typed from its text.

Displacements in m, forces in N (the paper prints mm and 1e5 N). Relative change rates in %
(the paper's own column: |value / value at 100 % - 1| x 100, as printed, not recomputed).
"""

HEADLINE = {"x_rms_m": 0.11989e-3, "F_rms_N": 1.3091e5}

FACTORS = (0.8, 0.9, 1.0, 1.1, 1.2)

# parameter -> rows (factor, x_rms_m, x_change_rate_percent, F_rms_N, F_change_rate_percent)
SENSITIVITY = {
    "stiffness": (
        (0.8, 0.12024e-3, 0.29193, 1.05e5, 19.777),
        (0.9, 0.12007e-3, 0.15014, 1.18e5, 9.869),
        (1.0, 0.11989e-3, 0.0, 1.31e5, 0.0),
        (1.1, 0.11976e-3, 0.10843, 1.44e5, 9.877),
        (1.2, 0.11965e-3, 0.20018, 1.57e5, 19.762),
    ),
    "ste": (
        (0.8, 0.12e-3, 0.00834, 1.31e5, 0.00764),
        (0.9, 0.12e-3, 0.01670, 1.31e5, 0.01530),
        (1.0, 0.12e-3, 0.0, 1.31e5, 0.0),
        (1.1, 0.12e-3, 0.0, 1.31e5, 0.00764),
        (1.2, 0.12e-3, 0.00834, 1.31e5, 0.0),
    ),
    "backlash": (
        (0.8, 0.09620e-3, 19.740, 1.05e5, 19.746),
        (0.9, 0.10807e-3, 9.859, 1.18e5, 9.862),
        (1.0, 0.11989e-3, 0.0, 1.31e5, 0.0),
        (1.1, 0.13171e-3, 9.859, 1.44e5, 9.862),
        (1.2, 0.14353e-3, 19.718, 1.57e5, 19.716),
    ),
}

# significant figures the paper prints, per table and column (used to state agreement honestly)
PRINTED_DIGITS = {"stiffness": (5, 3), "ste": (2, 3), "backlash": (5, 3)}
