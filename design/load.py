"""[load]: operating point (paper: 100 N m on the pinion, 2000 r/min)."""
from .fields import Field, Section

SECTION = Section("load", "Torque and speed of the pinion.", (
    Field("torque_pinion_Nm", "torque_pinion_N_m", float, "Pinion torque T1.", "Nm", 0.0, 1e6, low_open=True),
    Field("speed_pinion_rpm", "speed_pinion_rad_per_s", float, "Pinion speed n1.", "rpm", 0.0, 1e5, low_open=True),
))
