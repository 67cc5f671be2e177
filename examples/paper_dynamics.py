"""The paper's dynamic response (Section 4.3) in its three readings, from Table 2 alone.

Run: ``python examples/paper_dynamics.py``. Reading (c) reproduces the paper's
x_rms = 0.11989 mm and F_rms = 1.3091e5 N; (b) is the physically consistent one.
"""
from dynamics import readings
from dynamics.response import run_case

for name in readings.READING_NAMES:
    out = run_case(readings.reading(name))
    print(f"{name:16s} x_rms = {out.x_rms_m * 1e3:.5f} mm   F_rms = {out.F_rms_N:.4e} N   "
          f"contact loss {100 * out.contact_loss_fraction:.1f} %")
