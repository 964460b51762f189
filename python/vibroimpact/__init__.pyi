# SPDX-License-Identifier: MIT
# Type stubs of the vibroimpact package (the extension vibroimpact._core and the Python
# helpers). SI units throughout; an OptionValue is an SI number, a boolean, None (unset) or a
# text with units ("5 mm"). The keyword options are generated from the library's field lists:
# python/tests/test_studies.py checks that every one is listed here.
from typing import Any, Callable, Mapping, Sequence, TypedDict

import numpy as np
import numpy.typing as npt

from . import plotting as plotting
from ._errors import (CaseFileError as CaseFileError, InputError as InputError, InvalidCase as InvalidCase,
                      InvalidOption as InvalidOption, OutputError as OutputError, UserError as UserError)

__version__: str
OptionValue = float | int | bool | str | None
FloatArray = npt.NDArray[np.float64]

class Case:
    def __init__(self) -> None: ...
    @staticmethod
    def from_file(path: str) -> Case: ...
    @staticmethod
    def from_toml(text: str, source: str = "<string>") -> Case: ...
    @staticmethod
    def from_dict(document: Mapping[str, Any], source: str = "<dict>") -> Case: ...
    def to_toml(self) -> str: ...
    def to_dict(self) -> dict[str, Any]: ...
    def get(self, key: str) -> float: ...
    def set(self, key: str, value: float | str) -> None: ...
    def update(self, values: Mapping[str, float | str]) -> None: ...
    def numeric_keys(self) -> list[str]: ...
    def copy(self) -> Case: ...
    def __getitem__(self, key: str) -> float: ...
    def __setitem__(self, key: str, value: float | str) -> None: ...
    @property
    def name(self) -> str: ...
    @property
    def duration_s(self) -> float: ...
    @property
    def excitation_frequency_hz(self) -> float: ...

class MachineState:
    def __init__(self, t_s: float, x: npt.ArrayLike, mode: str = "separated", mass_at_floor: bool = False) -> None: ...
    t_s: float
    x: FloatArray  # w1 (m), v1 (m/s), w2 (m), v2 (m/s), m2 (kg), dissipated energy (J)
    mode: str  # "separated" | "pressing" | "sticking"
    mass_at_floor: bool

class Simulation:
    status: str
    status_message: str
    finished: bool
    time_series: dict[str, FloatArray]  # read-only views
    impacts: np.ndarray  # structured, read-only view
    summary: dict[str, Any]
    max_contact_force_n: float
    max_support_force_n: float
    frame_amplitude_m: float
    load_amplitude_m: float
    final_mass_kg: float
    wall_time_s: float
    final_state: MachineState
    stroboscope: FloatArray
    case: Case
    def __len__(self) -> int: ...
    def to_pandas(self) -> Any: ...
    def impacts_frame(self) -> Any: ...

class RegimeReport:
    regime: str
    multiplicity: int
    excitation_frequency_hz: float
    method: str
    detail: str
    transient_periods: int
    settled: bool
    period_residual: float
    zero_one_k: float
    window_periods: int
    impacts_in_window: int
    impacts_per_cycle: float
    max_impact_force_n: float
    max_support_force_n: float
    frame_amplitude_m: float
    load_amplitude_m: float
    mean_impact_velocity_mps: float
    captured_by: int
    extrapolations: int
    end_state: MachineState
    portrait: dict[str, FloatArray]
    stroboscope: FloatArray

class SweepPointCoverage(TypedDict):
    """The point's attractor-search coverage: sweep.csv's point_* coverage columns."""
    random_starts: int  # n, random starts of the search
    coverage_share: float  # p, the basin share the coverage speaks of
    miss_probability: float  # (1 - p)^n: a basin of share p missed by every start
    share_found_at_95: float  # 1 - 0.05^(1/n): the smallest basin found with 95 % confidence
    unseen_share_good_turing: float  # N1 / n: basins reached by one start only (Good-Turing)

class SweepPoint(TypedDict):
    index: int
    values: list[float]
    attractors: list[dict[str, Any]]
    dominant: int | None
    harmonic_force_n: float | None
    note: str
    coverage: SweepPointCoverage

class SweepResult:
    axes: list[tuple[str, FloatArray]]
    points: list[SweepPoint | None]
    up: list[dict[str, Any]]
    down: list[dict[str, Any]]
    cancelled: bool
    complete: bool
    points_done: int
    point_count: int
    def dominant(self, what: str = "code") -> FloatArray: ...
    def sweep_csv(self) -> str: ...
    def bifurcation_csv(self) -> str: ...
    def table(self) -> dict[str, Any]: ...
    def to_pandas(self) -> Any: ...

def simulate(case: Case, *, start: MachineState | None = None, progress: Callable[[float], Any] | None = None,
             timeseries: bool | None = None, sample_rate_hz: float | None = None, record_impacts: bool = True,
             steady_fraction: float = 0.2, stroboscope_period_s: float | None = None,
             stroboscope_offset_s: float | None = None) -> Simulation: ...
def initial_state(case: Case) -> MachineState: ...
def next_stroboscopic_instant(case: Case, t_s: float, phase_rad: float = 0.0) -> float: ...
def flow_map(case: Case, start: MachineState, periods: int = 1) -> tuple[MachineState, FloatArray] | None: ...
def find_periodic_orbit(case: Case, guess: MachineState, k: int = 1, *, length_m: float = 1e-3,
                        velocity_mps: float = 0.1, max_iterations: int = 6, tolerance: float = 1e-5,
                        relative_perturbation: float = 1e-3, max_step: float = 0.1) -> dict[str, Any]: ...
def analyse_regime(case: Case, start: MachineState | None = None, *,
    max_multiplicity: OptionValue = ...,
    min_transient_periods: OptionValue = ...,
    max_transient_periods: OptionValue = ...,
    settle_window: OptionValue = ...,
    tolerance: OptionValue = ...,
    loose_tolerance: OptionValue = ...,
    analysis_periods: OptionValue = ...,
    chaos_test_periods: OptionValue = ...,
    chaos_threshold: OptionValue = ...,
    capture_tolerance: OptionValue = ...,
    extrapolate: OptionValue = ...,
    extrapolation_trigger: OptionValue = ...,
    max_extrapolation_jump: OptionValue = ...,
    max_extrapolated_multiplier: OptionValue = ...,
    stroboscope_phase: OptionValue = ...,
    mass_handling: OptionValue = ...,
    frozen_mass: OptionValue = ...,
    portrait_samples_per_period: OptionValue = ...,
    record_portrait: OptionValue = ...,
    lyapunov_periods: OptionValue = ...,
) -> RegimeReport: ...
def find_attractors(case: Case, *, starts: int | None = None,
    max_multiplicity: OptionValue = ...,
    min_transient_periods: OptionValue = ...,
    max_transient_periods: OptionValue = ...,
    settle_window: OptionValue = ...,
    tolerance: OptionValue = ...,
    loose_tolerance: OptionValue = ...,
    analysis_periods: OptionValue = ...,
    chaos_test_periods: OptionValue = ...,
    chaos_threshold: OptionValue = ...,
    capture_tolerance: OptionValue = ...,
    extrapolate: OptionValue = ...,
    extrapolation_trigger: OptionValue = ...,
    max_extrapolation_jump: OptionValue = ...,
    max_extrapolated_multiplier: OptionValue = ...,
    stroboscope_phase: OptionValue = ...,
    mass_handling: OptionValue = ...,
    frozen_mass: OptionValue = ...,
    portrait_samples_per_period: OptionValue = ...,
    record_portrait: OptionValue = ...,
    zero: OptionValue = ...,
    static_equilibrium: OptionValue = ...,
    random: OptionValue = ...,
    seed: OptionValue = ...,
    displacement_box: OptionValue = ...,
    velocity_box: OptionValue = ...,
    identity_tolerance: OptionValue = ...,
    reference_force: OptionValue = ...,
    threads: OptionValue = ...,
    sequential_starts: OptionValue = ...,
    lyapunov_periods: OptionValue = ...,
    continuation_step: OptionValue = ...,
    coverage_share: OptionValue = ...,
    harmonic_orbit_reference: OptionValue = ...,
    neighbour_sigma_reference: OptionValue = ...,
    neighbour_seeds: OptionValue = ...,
    irregular_capture: OptionValue = ...,
) -> dict[str, Any]: ...
def sweep(case: Case, vary: Sequence[str], *, bifurcation: bool = False,
          progress: Callable[[int, int], Any] | None = None, threads: int = 0, starts: int | None = None,
    max_multiplicity: OptionValue = ...,
    min_transient_periods: OptionValue = ...,
    max_transient_periods: OptionValue = ...,
    settle_window: OptionValue = ...,
    tolerance: OptionValue = ...,
    loose_tolerance: OptionValue = ...,
    analysis_periods: OptionValue = ...,
    chaos_test_periods: OptionValue = ...,
    chaos_threshold: OptionValue = ...,
    capture_tolerance: OptionValue = ...,
    extrapolate: OptionValue = ...,
    extrapolation_trigger: OptionValue = ...,
    max_extrapolation_jump: OptionValue = ...,
    max_extrapolated_multiplier: OptionValue = ...,
    stroboscope_phase: OptionValue = ...,
    mass_handling: OptionValue = ...,
    frozen_mass: OptionValue = ...,
    portrait_samples_per_period: OptionValue = ...,
    record_portrait: OptionValue = ...,
    zero: OptionValue = ...,
    static_equilibrium: OptionValue = ...,
    random: OptionValue = ...,
    seed: OptionValue = ...,
    displacement_box: OptionValue = ...,
    velocity_box: OptionValue = ...,
    identity_tolerance: OptionValue = ...,
    reference_force: OptionValue = ...,
    sequential_starts: OptionValue = ...,
    sample_periods: OptionValue = ...,
    lyapunov_periods: OptionValue = ...,
    continuation_step: OptionValue = ...,
    coverage_share: OptionValue = ...,
    harmonic_orbit_reference: OptionValue = ...,
    neighbour_sigma_reference: OptionValue = ...,
    neighbour_seeds: OptionValue = ...,
    irregular_capture: OptionValue = ...,
) -> SweepResult: ...
def identify(case: Case, measured: Mapping[str, npt.ArrayLike], fit: Sequence[str | Mapping[str, Any]], *,
             noise_std: Mapping[str, float] | None = None, channels: Sequence[str] | None = None,
             progress: Callable[[str], Any] | None = None,
    starts: OptionValue = ...,
    seed: OptionValue = ...,
    start_spread: OptionValue = ...,
    starts_within_bounds: OptionValue = ...,
    simulation_relative_tolerance: OptionValue = ...,
    simulation_absolute_tolerance: OptionValue = ...,
    method: OptionValue = ...,
    oversampling: OptionValue = ...,
    finite_difference: OptionValue = ...,
    relative_step: OptionValue = ...,
    max_iterations: OptionValue = ...,
    cost_tolerance: OptionValue = ...,
    parameter_tolerance: OptionValue = ...,
    gradient_tolerance: OptionValue = ...,
    velocity_estimate: OptionValue = ...,
    flat_direction_tolerance: OptionValue = ...,
    max_relative_standard_error: OptionValue = ...,
    max_correlation: OptionValue = ...,
    bound_tolerance: OptionValue = ...,
    threads: OptionValue = ...,
    max_reduced_chi_square: OptionValue = ...,
) -> dict[str, Any]: ...
def design(case: Case, spec: str, *, recommend: bool = True, threads: int = 0,
    min_mass: OptionValue = ...,
    max_mass: OptionValue = ...,
    mass_points: OptionValue = ...,
    frequency_tolerance: OptionValue = ...,
    frequency_points: OptionValue = ...,
    contact_stiffness_spread: OptionValue = ...,
    contact_stiffness_points: OptionValue = ...,
    contact_damping_spread: OptionValue = ...,
    contact_damping_points: OptionValue = ...,
    zero: OptionValue = ...,
    static_equilibrium: OptionValue = ...,
    random: OptionValue = ...,
    seed: OptionValue = ...,
    displacement_box: OptionValue = ...,
    velocity_box: OptionValue = ...,
    max_multiplicity: OptionValue = ...,
    min_transient_periods: OptionValue = ...,
    max_transient_periods: OptionValue = ...,
    settle_window: OptionValue = ...,
    tolerance: OptionValue = ...,
    loose_tolerance: OptionValue = ...,
    analysis_periods: OptionValue = ...,
    chaos_test_periods: OptionValue = ...,
    chaos_threshold: OptionValue = ...,
    capture_tolerance: OptionValue = ...,
    extrapolate: OptionValue = ...,
    extrapolation_trigger: OptionValue = ...,
    max_extrapolation_jump: OptionValue = ...,
    max_extrapolated_multiplier: OptionValue = ...,
    stroboscope_phase: OptionValue = ...,
    mass_handling: OptionValue = ...,
    frozen_mass: OptionValue = ...,
    portrait_samples_per_period: OptionValue = ...,
    record_portrait: OptionValue = ...,
    single_spring_sigma_reference: OptionValue = ...,
    require_harmonic: OptionValue = ...,
    allow_no_impacts: OptionValue = ...,
    max_impact_force: OptionValue = ...,
    max_support_force: OptionValue = ...,
    max_sigma: OptionValue = ...,
    max_frame_amplitude: OptionValue = ...,
    max_startup_support_force: OptionValue = ...,
    max_startup_displacement: OptionValue = ...,
    max_damage_per_hour: OptionValue = ...,
    min_grid_acceleration: OptionValue = ...,
    startup_enabled: OptionValue = ...,
    start: OptionValue = ...,
    rate: OptionValue = ...,
    settle: OptionValue = ...,
    run_down: OptionValue = ...,
    run_down_end: OptionValue = ...,
    force_scales_with_frequency: OptionValue = ...,
    run_up_mass: OptionValue = ...,
    run_down_mass: OptionValue = ...,
    startup_samples_per_period: OptionValue = ...,
    resonance_window: OptionValue = ...,
    loads_enabled: OptionValue = ...,
    cycle_duration: OptionValue = ...,
    loads_samples_per_period: OptionValue = ...,
    histogram_bins: OptionValue = ...,
    hysteresis: OptionValue = ...,
    continuation_step: OptionValue = ...,
    lyapunov_periods: OptionValue = ...,
) -> dict[str, Any]: ...
