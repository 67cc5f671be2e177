"""[sensitivity]: the paper's 80-120 % studies (Tables 3-5)."""
from .fields import Field, Section

SECTION = Section("sensitivity", "Scale one excitation at a time and compare RMS responses.", (
    Field("factors", "factors", list, "Scale factors (paper: 0.8, 0.9, 1.0, 1.1, 1.2).", "", 0.0, 10.0, low_open=True,
          default=[0.8, 0.9, 1.0, 1.1, 1.2]),
    Field("parameters", "parameters", list, "Excitations to scale.", item=str, default=["stiffness", "transmission_error", "backlash"]),
))

PARAMETERS = ("stiffness", "transmission_error", "backlash")


def check(values, fail):
    for p in values["parameters"]:
        if p not in PARAMETERS:
            fail("parameters", f"{p!r} is not one of {', '.join(map(repr, PARAMETERS))}")
    if 1.0 not in values["factors"]:
        fail("factors", "must contain 1.0 (the reference case of the change rates)")
