"""[fe]: the contact solve that gives the single-pair mesh stiffness."""
from .fields import Field, Section

SECTION = Section("fe", "Frictionless contact of one tooth pair at a set of pinion angles.", (
    Field("positions", "positions", int, "Number of pinion angles over the engagement (paper: 32).", "", 2, 400, default=32),
    Field("engagement_deg", "engagement_rad", float,
          "Pinion rotation from meshing-in to meshing-out covered by the positions (paper: 160 deg); "
          "0 takes the window from the contact analysis.", "deg", 0.0, 720.0, default=160.0),
    Field("solver", "solver", str, "Sparse direct solver.", choices=("pardiso", "scipy"), default="pardiso"),
    Field("near_field", "near_field", str,
          "Compliance under the contact: 'fe', the elements alone (they must resolve the contact, as on "
          "the circular-arc ellipses); 'half-space', the elastic half-space for the near field plus the FE "
          "read at 2 elements' depth (Vijayakar 1991), for line contacts narrower than the elements "
          "(fem/near_field.py, docs/fem.md).", choices=("fe", "half-space"), default="fe"),
    Field("max_active_set_iterations", "max_active_set_iterations", int, "Active-set iteration limit.", "", 1, 1000, default=50),
    Field("max_dofs", "max_dofs", int, "Refuse meshes larger than this (memory guard).", "", 1000, 20_000_000, default=1_500_000),
))
