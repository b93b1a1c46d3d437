"""Type stub of the Rust extension module (crates/pcspark-py)."""

import numpy as np
import numpy.typing as npt

__version__: str
LIMITS: dict[str, float]

def spot_temperature(
    current_a: npt.NDArray[np.float64],
    force_n: npt.NDArray[np.float64],
    n_spots: npt.NDArray[np.float64],
    hardness_pa: npt.NDArray[np.float64],
    rho_strip_ohm_m: npt.NDArray[np.float64],
    rho_wire_ohm_m: npt.NDArray[np.float64],
    mu: float,
    lorenz: float,
    theta0_k: float,
    model: str,
) -> npt.NDArray[np.float64]: ...
def contact_resistance(
    force_n: npt.NDArray[np.float64],
    n_spots: npt.NDArray[np.float64],
    hardness_pa: npt.NDArray[np.float64],
    rho_strip_ohm_m: npt.NDArray[np.float64],
    rho_wire_ohm_m: npt.NDArray[np.float64],
    mu: float,
) -> npt.NDArray[np.float64]: ...
def voltage_margin(amplitude_v: float, omega_rad_s: float, detachment_s: float, n_points: int) -> dict: ...
def kohlrausch_voltage(theta0_k: float, theta_m_k: float) -> float: ...
def gw_spot_count(n_summits: float, separation_m: float, sigma_m: float) -> float: ...
def eta_interval(sparks: npt.NDArray[np.uint64], steps: int, level: float) -> tuple[float, float]: ...
def wire_materials(hardness_basis: str) -> list[dict]: ...
def strip_materials() -> list[dict]: ...
def wire_material(name: str, hardness_basis: str) -> dict: ...
def hardness_bases() -> list[str]: ...
def strip_resistivity(name: str) -> float: ...

class SparkModel:
    def __init__(
        self,
        *,
        hardness_pa: float,
        rho_strip_ohm_m: float,
        rho_wire_ohm_m: float,
        boiling_k: float,
        mu: float,
        lorenz: float,
        theta0_k: float,
        spot_mean: float,
        spot_std: float,
        spot_min: int,
        spot_max: int,
    ) -> None: ...
    def run(
        self,
        force_n: npt.NDArray[np.float64],
        current_a: npt.NDArray[np.float64],
        *,
        seed: int,
        first: int,
        count: int,
        n_threads: int | None = None,
    ) -> dict: ...
    def probabilities(self, force_n: npt.NDArray[np.float64], current_a: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
    def trace(self, force_n: npt.NDArray[np.float64], current_a: npt.NDArray[np.float64], seed: int, repetition: int) -> dict: ...

def arc_defaults() -> dict: ...

class ArcModel:
    def __init__(
        self,
        *,
        contact_width_m: float,
        renewal_length_m: float | None,
        step_s: float,
        frequency_hz: float,
        phase_rad: float | None,
        power_factor_angle_rad: float,
        supply_amplitude_v: float,
        reignition_window_s: float | None,
        breakdown_v: float,
        breakdown_field_v_m: float,
        micro_gap_m: float,
        min_current_a: float,
        falls_v: float,
        gradient_v_m: float,
        power_w: float,
        power_w_m: float,
        cassie_tau_s: float | None = None,
        mayr_tau_s: float | None = None,
    ) -> None: ...
    def run(
        self,
        spark: SparkModel,
        force_n: npt.NDArray[np.float64],
        current_a: npt.NDArray[np.float64],
        gap_m: npt.NDArray[np.float64] | None,
        position_m: npt.NDArray[np.float64] | None,
        *,
        start_s: float,
        dt_s: float,
        speed_m_s: float,
        seed: int,
        first: int,
        count: int,
        min_arc_s: float,
        n_threads: int | None = None,
    ) -> dict: ...

def wind_field(
    positions_m: npt.NDArray[np.float64],
    *,
    mean_speed_m_s: float,
    attack_angle_rad: float,
    height_m: float,
    roughness_m: float,
    coherence_decay: float,
    frequencies: int,
    cutoff_hz: float,
    dt_s: float,
    steps: int,
    seed: int,
) -> dict: ...
def wind_spectra(
    frequency_hz: npt.NDArray[np.float64], *, mean_speed_m_s: float, height_m: float, roughness_m: float
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
def buffeting_force(
    u_m_s: float,
    w_m_s: float,
    *,
    mean_speed_m_s: float,
    attack_angle_rad: float,
    diameter_m: float,
    drag_coefficient: float,
    lift_coefficient: float,
) -> tuple[float, float]: ...

def wear_defaults() -> dict: ...
def wear_energies(
    spark: SparkModel,
    arc: ArcModel,
    force_n: npt.NDArray[np.float64],
    current_a: npt.NDArray[np.float64],
    gap_m: npt.NDArray[np.float64] | None,
    position_m: npt.NDArray[np.float64] | None,
    arc_repetition: npt.NDArray[np.uint64],
    arc_start_s: npt.NDArray[np.float64],
    arc_duration_s: npt.NDArray[np.float64],
    *,
    start_s: float,
    dt_s: float,
    speed_m_s: float,
    seed: int,
    first: int,
    count: int,
    friction_coefficient: float,
    n_threads: int | None = None,
) -> dict: ...
