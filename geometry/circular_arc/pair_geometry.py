"""Design parameters of a normal circular-arc gear pair on crossed (or parallel) axes.

All quantities are SI (m, rad).  The model and its frames are described in
``docs/geometry.md`` (derived from ``../shared/design/geometry-model.md``, beside the repository).

A design is a frozen dataclass :class:`GearPairGeometry`; invalid values raise
:class:`GeometryError` (a ``ValueError``) naming the parameter and the allowed range.
Feasibility checks that need the surfaces (pointed teeth, contact outside the faces,
envelope without a solution) are run by :func:`geometry.circular_arc.feasibility.check_feasible`.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
import math

import numpy as np

from geometry.circular_arc import limits as L
from geometry.errors import GeometryError, check_range


@dataclass(frozen=True)
class GearPairGeometry:
    """Geometry of one pinion (convex drive flank) / gear (concave drive flank) pair.

    Parameters (SI)
    ----------
    normal_module : float
        Normal module m_n [m].
    z1, z2 : int
        Tooth numbers of pinion and gear.
    face_width1, face_width2 : float
        Face widths [m] of pinion (along its axis z) and gear (along its axis k2).
    pressure_angle : float
        Normal pressure angle a_n at the contact point [rad].
    rho1, rho2 : float
        Convex (pinion) and concave (gear) normal profile radii [m], rho2 > rho1.
    shaft_angle : float
        Shaft angle S [rad]; 0 for parallel axes.
    helix1, helix2 : float
        Helix angles b1, b2 at the pitch cylinders [rad]; S = b1 + b2.
    centre_distance : float
        Shortest distance E between the axes [m]; must equal r1 + r2 (pitch cylinders touch at P).
    l_K : float
        Distance from the pitch point P to the design contact point K0 along the normal n0 [m].
    addendum1, dedendum1, addendum2, dedendum2 : float
        Radial addendum / dedendum of pinion and gear [m] (measured from the pitch cylinders).
    thickness1 : float
        Pinion normal tooth thickness at the pitch cylinder as a fraction of the normal pitch
        pi m_n (0.5 = half the pitch).
    backlash : float
        Normal backlash [m], taken off the gear tooth (its coast flank).
    fillet1, fillet2 : float
        Root fillet radii [m].
    tip_chamfer1, tip_chamfer2 : float
        Radial height of the 45-degree tip chamfers [m] (0 = sharp tip edge).
    bore_radius1 : float
        Pinion bore radius [m] (the clamped face of the pinion sector).
    rim_thickness2 : float
        Gear rim thickness below the root cylinder [m] (its inner face is clamped).
    face_centre1, face_centre2 : float
        Axial position of each face mid-plane, measured from the common perpendicular [m].
    coast_cutback2 : tuple of (z, angle)
        The gear's coast flank turned into its tooth by ``angle`` [rad] at the axial positions
        ``z`` [m] of its body frame, linearly between them (constant beyond): where the pinion's
        coast flank sweeps into the gear's carried coast profile
        (:func:`geometry.circular_arc.interference.coast_cutback`, applied by the tca stage);
        () for none.
    """

    normal_module: float
    z1: int
    z2: int
    face_width1: float
    face_width2: float
    pressure_angle: float
    rho1: float
    rho2: float
    shaft_angle: float
    helix1: float
    helix2: float
    centre_distance: float
    l_K: float
    addendum1: float
    dedendum1: float
    addendum2: float
    dedendum2: float
    thickness1: float = 0.5
    backlash: float = 0.0
    fillet1: float = 0.0
    fillet2: float = 0.0
    tip_chamfer1: float = 0.0
    tip_chamfer2: float = 0.0
    bore_radius1: float = 0.0
    rim_thickness2: float = 0.0
    face_centre1: float = 0.0
    face_centre2: float = 0.0
    coast_cutback2: tuple = ()
    name: str = field(default="custom", compare=False)

    def __post_init__(self):
        mn = self.normal_module
        cut = tuple((float(z), float(a)) for z, a in self.coast_cutback2)   # hashable, from lists too
        object.__setattr__(self, "coast_cutback2", cut)
        for _, a in cut:
            check_range("coast_cutback2", a, 0.0, 0.1, unit=" rad")
        check_range("normal_module", mn, 1e-4, 0.1, unit=" m")
        for nm, (lo, hi) in (("z1", L.TEETH_PINION), ("z2", L.TEETH_GEAR)):
            v = getattr(self, nm)
            if not isinstance(v, (int, np.integer)) or v < lo or v > hi:
                raise GeometryError(f"{nm} = {v!r} must be an integer in [{lo}, {hi}]")
        if self.z2 < self.z1:
            raise GeometryError(f"z2 = {self.z2} must be >= z1 = {self.z1} (pinion is the smaller member)")
        check_range("face_width1", self.face_width1, 0.5 * mn, 100 * mn, unit=" m")
        check_range("face_width2", self.face_width2, 0.5 * mn, 100 * mn, unit=" m")
        check_range("pressure_angle", self.pressure_angle, math.radians(10), math.radians(40), unit=" rad")
        check_range("rho1", self.rho1, 0.5 * mn, 10 * mn, unit=" m")
        check_range("rho2", self.rho2, self.rho1, 10 * mn, lo_open=True, unit=" m")
        check_range("shaft_angle", self.shaft_angle, *map(math.radians, L.SHAFT_ANGLE_DEG), unit=" rad")
        check_range("helix1", self.helix1, *map(math.radians, L.HELIX_DEG), unit=" rad")
        if self.shaft_angle == 0.0:
            if abs(self.helix2 + self.helix1) > 1e-12:
                raise GeometryError(
                    f"helix2 = {self.helix2!r} rad must equal -helix1 = {-self.helix1!r} rad for parallel axes")
        else:
            check_range("helix2", self.helix2, *map(math.radians, L.HELIX_DEG), unit=" rad")
            if abs(self.helix1 + self.helix2 - self.shaft_angle) > 1e-9:
                raise GeometryError(
                    f"shaft_angle = {self.shaft_angle!r} rad must equal helix1 + helix2 = "
                    f"{self.helix1 + self.helix2!r} rad (crossed helical convention, same hand)")
        r1, r2 = self.r1, self.r2
        if abs(self.centre_distance - (r1 + r2)) > 1e-9:
            raise GeometryError(
                f"centre_distance = {self.centre_distance!r} m must equal r1 + r2 = {r1 + r2!r} m "
                "(the pitch cylinders touch at the pitch point P)")
        check_range("l_K", self.l_K, 0.0, 2 * self.rho1, unit=" m")
        check_range("addendum1", self.addendum1, 0.0, 3 * mn + self.rho1, unit=" m")
        check_range("dedendum1", self.dedendum1, 0.0, 3 * mn + self.rho1, unit=" m")
        check_range("addendum2", self.addendum2, -2 * mn, 3 * mn + self.rho1, unit=" m")
        check_range("dedendum2", self.dedendum2, 0.0, 3 * mn + self.rho1, unit=" m")
        check_range("thickness1", self.thickness1, 0.2, 0.8, unit=" (fraction of pi m_n)")
        check_range("backlash", self.backlash, 0.0, 0.3 * mn, unit=" m")
        check_range("fillet1", self.fillet1, 0.0, 0.6 * mn, unit=" m")
        check_range("fillet2", self.fillet2, 0.0, 0.6 * mn, unit=" m")
        check_range("tip_chamfer1", self.tip_chamfer1, 0.0, 0.5 * mn, unit=" m")
        check_range("tip_chamfer2", self.tip_chamfer2, 0.0, 0.5 * mn, unit=" m")
        if self.bore_radius1 != 0.0:
            check_range("bore_radius1", self.bore_radius1, 0.05 * r1, self.root_radius1 - 1.0 * mn, unit=" m")
        if self.rim_thickness2 != 0.0:
            check_range("rim_thickness2", self.rim_thickness2, 0.5 * mn, self.root_radius2 - 0.05 * r2, unit=" m")
        if self.addendum1 + self.dedendum1 <= 0 or self.addendum2 + self.dedendum2 <= 0:
            raise GeometryError("tooth depth (addendum + dedendum) must be positive for both members")
        clearance1 = self.dedendum2 - self.addendum1
        clearance2 = self.dedendum1 - self.addendum2
        if clearance1 < 0.05 * mn or clearance2 < 0.05 * mn:
            raise GeometryError(
                f"tip clearance too small: dedendum2 - addendum1 = {clearance1:.3e} m, dedendum1 - addendum2 = "
                f"{clearance2:.3e} m; each must be >= 0.05 m_n = {0.05 * mn:.3e} m")

    # ---- derived quantities -------------------------------------------------
    @property
    def parallel(self) -> bool:
        return self.shaft_angle == 0.0

    @property
    def ratio(self) -> float:
        """q = z1 / z2 = phi2 / phi1."""
        return self.z1 / self.z2

    @property
    def r1(self) -> float:
        """Pinion pitch radius m_n z1 / (2 cos b1) [m]."""
        return self.normal_module * self.z1 / (2 * math.cos(self.helix1))

    @property
    def r2(self) -> float:
        """Gear pitch radius m_n z2 / (2 cos b2) [m]."""
        return self.normal_module * self.z2 / (2 * math.cos(self.helix2))

    @property
    def lead_param1(self) -> float:
        """Pinion screw parameter p = r1 / tan b1 [m/rad] (axial advance per radian)."""
        return self.r1 / math.tan(self.helix1)

    @property
    def tip_radius1(self) -> float:
        return self.r1 + self.addendum1

    @property
    def root_radius1(self) -> float:
        return self.r1 - self.dedendum1

    @property
    def tip_radius2(self) -> float:
        return self.r2 + self.addendum2

    @property
    def root_radius2(self) -> float:
        return self.r2 - self.dedendum2

    @property
    def rim_radius2(self) -> float:
        """Inner (clamped) radius of the gear rim [m]."""
        return self.root_radius2 - self.rim_thickness2

    @property
    def normal_pitch(self) -> float:
        return math.pi * self.normal_module

    @property
    def angular_pitch1(self) -> float:
        return 2 * math.pi / self.z1

    @property
    def angular_pitch2(self) -> float:
        return 2 * math.pi / self.z2

    @property
    def lever_arm1_design(self) -> float:
        """Design value (m_n z1 / 2) cos a_n of the lever arm k . (K x n) [m] (a check, not used by the TCA)."""
        return 0.5 * self.normal_module * self.z1 * math.cos(self.pressure_angle)

    @property
    def lever_arm2_design(self) -> float:
        return 0.5 * self.normal_module * self.z2 * math.cos(self.pressure_angle)

    def with_(self, **kw) -> "GearPairGeometry":
        """Copy with some fields changed (validated again)."""
        return replace(self, **kw)


def design_point_face_coordinates(mn, z1, z2, a_n, S, b1, b2, l_K):
    """Axial coordinates (pinion along z, gear along k2) of the design contact point K0 [m].

    K0 = P + l_K n0 with P = (r1, 0, 0), n0 = sin(a_n) e_r + cos(a_n) (0, cos b1, -sin b1)
    (docs/geometry.md).  ASSUMED face placement (the paper gives none): both face mid-planes
    pass through K0, i.e. the design contact point is at mid-face on both members.
    """
    r1 = mn * z1 / (2 * math.cos(b1))
    r2 = mn * z2 / (2 * math.cos(b2))
    K0 = np.array([r1 + l_K * math.sin(a_n), l_K * math.cos(a_n) * math.cos(b1),
                   -l_K * math.cos(a_n) * math.sin(b1)])
    k2 = np.array([0.0, math.sin(S), math.cos(S)])
    return float(K0[2]), float((K0 - np.array([r1 + r2, 0.0, 0.0])) @ k2)


def _make(name, mn, z1, z2, b1w, b2w, an_deg, rho1, rho2, S_deg, h1_deg, h2_deg, *,
          l_K=None, ha1=None, hf1=None, ha2=None, hf2=None, thickness1=0.5,
          backlash=None, fillet=None, chamfer=None, bore=None, rim=None,
          face_centre1=None, face_centre2=None, profile_module=None):
    """Design with single-arc (JB 929-67-like) proportions scaled by the profile module.

    profile_module m_p = rho1 / 1.5 is the module the profile radii were chosen for
    (rho1 = 1.5 m_p, rho2 = 1.65 m_p); depths and fillets scale with it, so that the contact
    height l_K sin(a_n) (= 0.75 m_p for l_K = rho1) sits inside the pinion addendum.
    """
    mp = rho1 / 1.5 if profile_module is None else profile_module
    h1, h2 = math.radians(h1_deg), math.radians(h2_deg)
    r1 = mn * z1 / (2 * math.cos(h1))
    r2 = mn * z2 / (2 * math.cos(h2))
    if face_centre1 is None or face_centre2 is None:
        fc1, fc2 = design_point_face_coordinates(mn, z1, z2, math.radians(an_deg), math.radians(S_deg), h1, h2,
                                                 rho1 if l_K is None else l_K)
        face_centre1 = fc1 if face_centre1 is None else face_centre1
        face_centre2 = fc2 if face_centre2 is None else face_centre2
    ha1 = 1.2 * mp if ha1 is None else ha1
    hf1 = 0.3 * mp if hf1 is None else hf1
    ha2 = 0.0 if ha2 is None else ha2
    hf2 = 1.36 * mp if hf2 is None else hf2
    return GearPairGeometry(
        normal_module=mn, z1=z1, z2=z2, face_width1=b1w, face_width2=b2w,
        pressure_angle=math.radians(an_deg), rho1=rho1, rho2=rho2,
        shaft_angle=math.radians(S_deg), helix1=h1, helix2=h2, centre_distance=r1 + r2,
        l_K=rho1 if l_K is None else l_K,
        addendum1=ha1, dedendum1=hf1, addendum2=ha2, dedendum2=hf2, thickness1=thickness1,
        backlash=0.06 * mp if backlash is None else backlash,
        fillet1=0.3 * mn if fillet is None else fillet, fillet2=0.3 * mn if fillet is None else fillet,
        tip_chamfer1=0.15 * mn if chamfer is None else chamfer,
        tip_chamfer2=0.15 * mn if chamfer is None else chamfer,
        bore_radius1=(r1 - hf1 - 1.2 * (ha1 + hf1)) if bore is None else bore,
        rim_thickness2=1.2 * (ha2 + hf2) if rim is None else rim,
        face_centre1=face_centre1, face_centre2=face_centre2, name=name)
