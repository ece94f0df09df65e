"""Type stubs of softfuse: size soft fluidic fuses and run the solver behind them.

Every value argument takes a number in SI units or a string with units as the CLI takes
it ("100um", "880Pa", "sylgard527", "glycerol:85%@22C", "20mL/min"). Results carry the
fields of the CLI's --json output (SI)."""

from typing import Any, Iterator, Mapping, Sequence, Union, overload

import numpy as np
import numpy.typing as npt

from ._core import InputError as InputError, SolverError as SolverError

__version__: str

Value = Union[float, int, str]
Tolerances = Union[str, Sequence[str], Mapping[str, Value], None]
ArrayLike = npt.ArrayLike

class Record:
    """One JSON object of the CLI's output: fields by attribute or key; nested objects are
    Records, lists of numbers numpy arrays, lists of like objects Tables."""
    def __getattr__(self, name: str) -> Any: ...
    def __getitem__(self, key: str) -> Any: ...
    def __contains__(self, key: object) -> bool: ...
    def __iter__(self) -> Iterator[str]: ...
    def keys(self) -> list[str]: ...
    def to_dict(self) -> dict[str, Any]:
        """The JSON document exactly as the CLI prints it."""

class Table:
    """Rows of like objects as columns: `t.time` is a float64 array, `t[3]` a Record."""
    def __len__(self) -> int: ...
    def __getattr__(self, name: str) -> npt.NDArray[np.float64]: ...
    @overload
    def __getitem__(self, key: int) -> Record: ...
    @overload
    def __getitem__(self, key: str) -> Any: ...
    def __iter__(self) -> Iterator[Record]: ...
    @property
    def columns(self) -> list[str]: ...
    def to_dict(self) -> list[dict[str, Any]]: ...
    def to_pandas(self) -> Any: ...

class DesignResult(Record):
    """qc, size, verify: the design report (`softfuse qc --json`)."""
    softfuse_version: str
    units: str
    inputs: Record
    solved_for: Record | None
    aspect_ratio: float
    critical_constant: Record
    flux_scale: Record
    critical_flux: Record
    critical_flux_error: Record
    dlnc_dlna: float
    sensitivities: Record
    time_scale: Record
    operating_point: Record | None
    tolerance: Record | None
    verification: Record | None
    transient: Record | None
    compressibility: Record | None
    warnings: Table | list[Any]
    notes: list[str]

class CriticalConstant(Record):
    """C(A, kappa) from the surrogate with its band."""
    aspect_ratio: float | str
    compressibility: float
    value: float
    error: float
    fit_error: float
    table_error: float
    valid_aspect_min: float
    tabulated_aspect_min: float
    valid_aspect_max: float | str

class FoldResult(Record):
    """fold: the critical constant from the full solver (`softfuse fold --json`)."""
    aspect: float | str
    f_crit: float
    c_crit: float
    c_err: float | None
    beta_crit: float
    l_bl: float
    w0: float | None
    w0_over_f: float | None
    min_gap: float
    fold_slope: float
    compressibility: float
    mesh: Record
    solver_version: str

class BranchResult(Record):
    """branch: `points` (F, Lambda, beta, w0, L_BL, min_gap) and the `fold`."""
    aspect: float | str
    points: Table
    fold: Record | None

class Profile(Record):
    """profile: the steady deflection profile at the operating flux."""
    profile: Record
    radius_m: float
    gap_m: float
    flux_ratio: float

class RimBulge(Record):
    """profile with an inlet offset: the rim bulge and rim flux by angle."""
    rim_bulge: Record
    gap_m: float
    flux_ratio: float

class TimeRun(Record):
    """simulate: the run's outcome and `run.samples` (SI) or, scaled, `samples` (t*)."""

class TimeFluxCurve(Record):
    """characteristic: `curve.points` (flux_ratio, flux, choke_time, ...)."""

class Cutoffs:
    """Vectorised qc: arrays of the inputs' broadcast shape (SI)."""
    critical_flux: npt.NDArray[np.float64]
    critical_flux_error: npt.NDArray[np.float64]
    aspect_ratio: npt.NDArray[np.float64]
    critical_constant: npt.NDArray[np.float64]
    def to_dict(self) -> dict[str, npt.NDArray[np.float64]]: ...

class CriticalConstants:
    """Vectorised critical_constant: arrays over the aspect ratios."""
    aspect_ratio: npt.NDArray[np.float64]
    value: npt.NDArray[np.float64]
    error: npt.NDArray[np.float64]
    fit_error: npt.NDArray[np.float64]
    table_error: npt.NDArray[np.float64]
    def to_dict(self) -> dict[str, npt.NDArray[np.float64]]: ...

@overload
def qc(
    *,
    preset: str | None = None,
    radius: Value | None = None,
    depth: Value | None = None,
    gap: Value | None = None,
    modulus: Value | None = None,
    viscosity: Value | None = None,
    flux: Value | None = None,
    tol: Tolerances = None,
    inlet_radius: Value | None = None,
    inlet_offset: Value | None = None,
    density: Value | None = None,
    bulk_modulus: Value | None = None,
    poisson: Value | None = None,
    samples: int | None = None,
    seed: int | None = None,
) -> DesignResult:
    """Cutoff flux Q_c of a design (Eq. 5), with flux= the operating point, tol= the
    worst-case band and samples= the sampled tolerance analysis."""

@overload
def qc(
    *,
    preset: str | None = None,
    radius: Value | ArrayLike | None = None,
    depth: Value | ArrayLike | None = None,
    gap: Value | ArrayLike | None = None,
    modulus: Value | ArrayLike | None = None,
    viscosity: Value | ArrayLike | None = None,
    bulk_modulus: Value | None = None,
    poisson: Value | None = None,
) -> Cutoffs:
    """Vectorised: any of radius, depth, gap, modulus, viscosity as numpy arrays (SI)."""

def sweep(
    vary: str | Sequence[str],
    *,
    steps: int = 31,
    log: bool = False,
    solve: str | None = None,
    target: Value | None = None,
    preset: str | None = None,
    radius: Value | None = None,
    depth: Value | None = None,
    gap: Value | None = None,
    modulus: Value | None = None,
    viscosity: Value | None = None,
    flux: Value | None = None,
    tol: Tolerances = None,
    inlet_radius: Value | None = None,
    inlet_offset: Value | None = None,
    density: Value | None = None,
    bulk_modulus: Value | None = None,
    poisson: Value | None = None,
) -> Record:
    """Q_c and the design outputs over a grid of one or two inputs (softfuse sweep)."""

def plot(
    kind: str,
    out: str,
    *,
    size: str | None = None,
    vary: str | Sequence[str] | None = None,
    steps: int | None = None,
    log: bool = False,
    solve: str | None = None,
    target: Value | None = None,
    output: str | None = None,
    aspects: Sequence[float] | None = None,
    mesh: str | None = None,
    preset: str | None = None,
    radius: Value | None = None,
    depth: Value | None = None,
    gap: Value | None = None,
    modulus: Value | None = None,
    viscosity: Value | None = None,
    flux: Value | None = None,
    tol: Tolerances = None,
    samples: int | None = None,
    seed: int | None = None,
    inlet_radius: Value | None = None,
    inlet_offset: Value | None = None,
    density: Value | None = None,
    bulk_modulus: Value | None = None,
    poisson: Value | None = None,
) -> Record:
    """A figure to an SVG or PNG file (softfuse plot KIND)."""

def report(
    out: str,
    *,
    verify: bool = False,
    mesh: str | None = None,
    preset: str | None = None,
    radius: Value | None = None,
    depth: Value | None = None,
    gap: Value | None = None,
    modulus: Value | None = None,
    viscosity: Value | None = None,
    flux: Value | None = None,
    tol: Tolerances = None,
    samples: int | None = None,
    seed: int | None = None,
    inlet_radius: Value | None = None,
    inlet_offset: Value | None = None,
    density: Value | None = None,
    bulk_modulus: Value | None = None,
    poisson: Value | None = None,
) -> DesignResult:
    """A design report in the folder out (softfuse report)."""

def size(
    parameter: str,
    target: Value,
    *,
    preset: str | None = None,
    radius: Value | None = None,
    depth: Value | None = None,
    gap: Value | None = None,
    modulus: Value | None = None,
    viscosity: Value | None = None,
    flux: Value | None = None,
    tol: Tolerances = None,
    inlet_radius: Value | None = None,
    inlet_offset: Value | None = None,
    density: Value | None = None,
    bulk_modulus: Value | None = None,
    poisson: Value | None = None,
) -> DesignResult:
    """Sizes parameter (gap, modulus, viscosity, depth, radius) for the target cutoff."""

def verify(
    *,
    preset: str | None = None,
    radius: Value | None = None,
    depth: Value | None = None,
    gap: Value | None = None,
    modulus: Value | None = None,
    viscosity: Value | None = None,
    flux: Value | None = None,
    tol: Tolerances = None,
    inlet_radius: Value | None = None,
    inlet_offset: Value | None = None,
    density: Value | None = None,
    bulk_modulus: Value | None = None,
    poisson: Value | None = None,
    mesh: str = "default",
    transient: bool = False,
    memory_budget: str | None = None,
    time_budget: str | None = None,
) -> DesignResult:
    """The design report with the full solver's check (and a time run if transient)."""

@overload
def critical_constant(aspect: float | str, *, compressibility: float | None = None) -> CriticalConstant:
    """C(A, kappa) from the surrogate with its band."""

@overload
def critical_constant(
    aspect: ArrayLike, *, compressibility: float | ArrayLike | None = None
) -> CriticalConstants:
    """Vectorised over arrays of A (and kappa)."""

def fold(
    aspect: Value,
    *,
    mesh: str | None = None,
    error: bool = True,
    far_field: float | None = None,
    compressibility: float | None = None,
    poisson: float | None = None,
    timing: bool = False,
    memory_budget: str | None = None,
    time_budget: str | None = None,
) -> FoldResult:
    """The fold from the full solver: c_crit with its error bar c_err."""

def channel_cutoff(
    *,
    channel_length: Value,
    channel_width: Value,
    depth: Value,
    gap: Value,
    modulus: Value,
    viscosity: Value,
    tol: Any = None,
    samples: int | None = None,
    seed: int | None = None,
) -> Record:
    """The channel fuse's cutoff from the channel surrogate (bonded side walls)."""

def channel_fold(
    channel_length: float,
    channel_width: float,
    *,
    side_walls: str = "bonded",
    compressibility: float | None = None,
    mesh: str | None = None,
    error: bool = True,
    limiting_flux: bool = False,
) -> Record:
    """The channel fuse's fold from the full 3D solver."""

def channel_size(
    parameter: str,
    target: Value,
    *,
    channel_length: Value | None = None,
    channel_width: Value | None = None,
    depth: Value | None = None,
    gap: Value | None = None,
    modulus: Value | None = None,
    viscosity: Value | None = None,
) -> Record:
    """Sizes the channel fuse's ``parameter`` for the cutoff ``target``."""

def channel_simulate(
    channel_length: float,
    channel_width: float,
    *,
    flux_ratio: float | None = None,
    fsi_parameter: float | None = None,
    side_walls: str = "bonded",
    mesh: str | None = None,
    error_bar: bool = False,
) -> Record:
    """The channel fuse in time from rest, scaled."""

def branch(
    aspect: Value,
    *,
    mesh: str | None = None,
    max_bulge: float | None = None,
    far_field: float | None = None,
    compressibility: float | None = None,
    poisson: float | None = None,
) -> BranchResult:
    """The steady branch through the fold."""

def profile(
    *,
    preset: str | None = None,
    radius: Value | None = None,
    depth: Value | None = None,
    gap: Value | None = None,
    modulus: Value | None = None,
    viscosity: Value | None = None,
    flux: Value | None = None,
    bulk_modulus: Value | None = None,
    poisson: Value | None = None,
    inlet_offset: Value | None = None,
    mesh: str = "default",
) -> Profile | RimBulge:
    """The steady deflection profile at the operating flux (with `inlet_offset`, the
    off-centre rim bulge by angle)."""

def simulate(
    *,
    preset: str | None = None,
    radius: Value | None = None,
    depth: Value | None = None,
    gap: Value | None = None,
    modulus: Value | None = None,
    viscosity: Value | None = None,
    flux: Value | None = None,
    bulk_modulus: Value | None = None,
    poisson: Value | None = None,
    inlet_radius: Value | None = None,
    inlet_offset: Value | None = None,
    flux_ratio: float | None = None,
    pressure_drop: Value | None = None,
    end_time: Value | None = None,
    aspect: Value | None = None,
    fsi_parameter: float | None = None,
    scaled_pressure_drop: float | None = None,
    scaled_inlet_radius: float | None = None,
    scaled_end_time: float | None = None,
    compressibility: float | None = None,
    far_field: float | None = None,
    mesh: str | None = None,
    choke_gap: float | None = None,
    tolerance: float | None = None,
) -> TimeRun:
    """A time run from the undeformed cell to choking or a steady state."""

def characteristic(
    *,
    preset: str | None = None,
    radius: Value | None = None,
    depth: Value | None = None,
    gap: Value | None = None,
    modulus: Value | None = None,
    viscosity: Value | None = None,
    flux: Value | None = None,
    bulk_modulus: Value | None = None,
    poisson: Value | None = None,
    ratios: Sequence[float] | None = None,
    aspect: Value | None = None,
    compressibility: float | None = None,
    far_field: float | None = None,
    mesh: str | None = None,
    choke_gap: float | None = None,
    tolerance: float | None = None,
) -> TimeFluxCurve:
    """Time to choke against the overload Q/Q_c (the fuse's time-flux curve)."""
