"""Result of the 'excitation' stage: k(t) as a Fourier series, the static transmission error
and the backlash, on the line of action of the lever arms it carries. SI units; ``m`` samples of
one mesh period, Fourier orders 0..N."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True, kw_only=True, eq=False)
class ExcitationResult:
    """The excitation stage's result (what the dynamics, sensitivity and sweep stages build their model from).

    Parameters
    ----------
    stiffness_source : str
        ``"fe"`` (the FE single-pair curve superposed) or ``"paper-table2"``.
    a_N_per_m, b_N_per_m : ndarray, shape (N + 1,)
        Fourier coefficients of k(t) in the mesh phase, k = a_0 + sum a_j cos(j phase) + b_j sin(j phase)
        [N/m] (b_0 = 0).
    phase_rad : ndarray, shape (m,)
        Mesh phase of the samples over one mesh period [rad].
    k_fit_N_per_m : ndarray, shape (m,)
        The Fourier series at the samples [N/m].
    k_superposed_N_per_m : ndarray, shape (m,), or None
        The single-pair curves superposed over the pitch (FE source only) [N/m].
    pairs_in_contact : ndarray of int, shape (m,), or None
        Tooth pairs in contact at the samples (FE source only).
    fit_residual_rms_N_per_m, fit_residual_max_N_per_m : float
        RMS and largest residual of the fit [N/m] (0 for Table 2).
    pitch_rad : float or None
        Angular pitch of the pinion [rad] (FE source only).
    raw_phase_rad : ndarray, shape (p,), or None
        The FE positions folded into one mesh period [rad].
    raw_k_N_per_m : ndarray, shape (p,), or None
        The superposed stiffness at the FE positions [N/m].
    single_phi_rad : ndarray, shape (p,), or None
        Pinion angles of the FE positions [rad].
    single_K_N_per_m : ndarray, shape (p,), or None
        The FE single-pair stiffness there [N/m].
    contact_ratio : float or None
        Contact ratio of the tca stage (FE source only).
    references : dict
        The stiffness stage's analytic references (``analytic.references.for_pair``; {} if none).
    table2_a_N_per_m, table2_b_N_per_m : ndarray
        The paper's Table 2 coefficients [N/m].
    omega_mesh_rad_per_s : float
        Mesh angular frequency z1 n1 [rad/s].
    ste_amplitude_m : float
        Amplitude of the manufacturing transmission error e_m [m].
    ste_omega_rad_per_s : float
        Its angular frequency [rad/s].
    ste_phase_rad : float
        Its phase [rad].
    ste_repeats : str
        What e_m repeats with: ``"mesh"`` or ``"pinion-revolution"``.
    load_deformation_m : ndarray, shape (m,)
        Loaded deformation F0 / k at the samples [m].
    load_deformation_a_m, load_deformation_b_m : ndarray
        Its Fourier series in the mesh phase [m] (zeros(1) when not included).
    ste_harmonics_cos_m, ste_harmonics_sin_m : ndarray
        The design's extra mesh harmonics of e(t), orders 1.. [m].
    half_backlash_m : float
        Half the backlash along the line of action [m].
    static_force_N : float
        Static mesh force F0 = T1 / R1 [N].
    lever_arm_pinion_m, lever_arm_gear_m : float
        Lever arms R1, R2 the stiffness is defined with [m].
    lever_arm_source : str
        Where they come from.
    table2_lever_arm_pinion_m : float
        The lever arm R1 of the paper's Table 2 ([dynamics] base_radius_pinion_mm) [m].
    """

    stiffness_source: str
    a_N_per_m: np.ndarray
    b_N_per_m: np.ndarray
    phase_rad: np.ndarray
    k_fit_N_per_m: np.ndarray
    k_superposed_N_per_m: np.ndarray | None = None
    pairs_in_contact: np.ndarray | None = None
    fit_residual_rms_N_per_m: float = 0.0
    fit_residual_max_N_per_m: float = 0.0
    pitch_rad: float | None = None
    raw_phase_rad: np.ndarray | None = None
    raw_k_N_per_m: np.ndarray | None = None
    single_phi_rad: np.ndarray | None = None
    single_K_N_per_m: np.ndarray | None = None
    contact_ratio: float | None = None
    references: dict = field(default_factory=dict)
    table2_a_N_per_m: np.ndarray
    table2_b_N_per_m: np.ndarray
    omega_mesh_rad_per_s: float
    ste_amplitude_m: float
    ste_omega_rad_per_s: float
    ste_phase_rad: float
    ste_repeats: str
    load_deformation_m: np.ndarray
    load_deformation_a_m: np.ndarray
    load_deformation_b_m: np.ndarray
    ste_harmonics_cos_m: np.ndarray
    ste_harmonics_sin_m: np.ndarray
    half_backlash_m: float
    static_force_N: float
    lever_arm_pinion_m: float
    lever_arm_gear_m: float
    lever_arm_source: str
    table2_lever_arm_pinion_m: float
