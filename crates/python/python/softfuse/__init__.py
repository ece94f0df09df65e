"""softfuse from Python: size soft fluidic fuses and run the solver behind them.

A soft fluidic fuse is a compliant Hele-Shaw cell that chokes above a critical flux
``Q_c = C(A) 2 pi G b^4 R_o / (12 mu d^2)`` (Eq. 5 of the paper). This package gives the
same answers as the ``softfuse`` command line, from the same Rust code (not a
re-implementation):

* the design calculator: :func:`qc`, :func:`size`, :func:`verify` (with the tolerance band
  of ``tol=``, sampled with ``samples=``, and the full-solver check), :func:`sweep`,
  :func:`critical_constant`; figures and reports: :func:`plot`, :func:`report`;
* the solver: :func:`fold`, :func:`branch`, :func:`profile`, :func:`simulate`,
  :func:`characteristic`; the fuse's law through the trip: :func:`law`.

Inputs are numbers in SI units (``gap=100e-6``) or strings with units exactly as the CLI
takes them (``gap="100um"``, ``modulus="sylgard527"``, ``viscosity="glycerol:85%@22C"``),
and ``preset="pnas-small"`` fills what is not given. Results are :class:`Record` objects
with the fields of the CLI's ``--json`` output (SI; ``to_dict()`` gives the document),
series as numpy arrays. :func:`qc` and :func:`critical_constant` also take numpy arrays
and evaluate every element. Bad input raises :class:`InputError` (a ``ValueError``), a
failed computation :class:`SolverError` (a ``RuntimeError``), each with the CLI's one-line
message; long solves release the GIL and stop on Ctrl-C (``KeyboardInterrupt``).
"""

from __future__ import annotations

import json
from typing import Any, Mapping, Sequence, Union, overload

import numpy as np
import numpy.typing as npt

from . import _core
from ._calls import _PARAMS, _call, _is_array, _options, _text
from ._core import InputError, SolverError
from ._records import (
    BranchResult,
    CriticalConstant,
    CriticalConstants,
    Cutoffs,
    DesignResult,
    FoldResult,
    Profile,
    Record,
    RimBulge,
    Table,
    FuseLaw,
    TimeFluxCurve,
    TimeRun,
)

__version__: str = _core.__version__

__all__ = [
    "qc",
    "size",
    "verify",
    "critical_constant",
    "sweep",
    "plot",
    "report",
    "fold",
    "branch",
    "profile",
    "simulate",
    "characteristic",
    "law",
    "channel_cutoff",
    "channel_size",
    "channel_fold",
    "channel_simulate",
    "InputError",
    "SolverError",
    "Record",
    "Table",
    "DesignResult",
    "CriticalConstant",
    "CriticalConstants",
    "Cutoffs",
    "FoldResult",
    "BranchResult",
    "Profile",
    "RimBulge",
    "TimeRun",
    "TimeFluxCurve",
    "FuseLaw",
]

#: A value argument: a number in SI units or a string with units as the CLI takes it.
Value = Union[float, int, str]
#: Tolerances: ``"gap=5um,modulus=10%"``, a list of such items, or a mapping.
Tolerances = Union[str, Sequence[str], Mapping[str, Value], None]
ArrayLike = npt.ArrayLike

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
) -> DesignResult: ...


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
) -> Cutoffs: ...


def qc(
    *,
    preset: str | None = None,
    radius: Value | ArrayLike | None = None,
    depth: Value | ArrayLike | None = None,
    gap: Value | ArrayLike | None = None,
    modulus: Value | ArrayLike | None = None,
    viscosity: Value | ArrayLike | None = None,
    flux: Value | None = None,
    tol: Tolerances = None,
    inlet_radius: Value | None = None,
    inlet_offset: Value | None = None,
    density: Value | None = None,
    bulk_modulus: Value | None = None,
    poisson: Value | None = None,
    samples: int | None = None,
    seed: int | None = None,
) -> DesignResult | Cutoffs:
    """The cutoff flux ``Q_c`` of a design (``softfuse qc``): Eq. 5 with the surrogate's
    ``C(A)``, its band, sensitivities and validity checks; ``flux=`` adds the operating
    point, ``tol=`` the worst-case band (``"gap=5um,modulus=10%"`` or a mapping;
    ``"gap=normal:2um"`` a normal tolerance, truncated at 3 sigma), and ``samples=N``
    (with ``seed=``) the sampled analysis in ``sampled``: mean, standard deviation and
    percentiles of ``Q_c``, the probability of choking at ``flux`` and the first-order
    sensitivity indices.

    With numpy arrays for any of radius, depth, gap, modulus and viscosity (SI numbers,
    broadcast together; the others as scalars, strings or a preset), returns
    :class:`Cutoffs`: ``Q_c`` and its error, ``A`` and ``C`` for every design, equal to the
    scalar calls. ``flux``, ``tol``, ``inlet_radius``, ``inlet_offset`` (the inlet's
    distance from the centre: C(A) times the off-centre ratio) and ``density`` are
    scalar-only.
    """
    options = _options(locals())
    if any(_is_array(options[p]) for p in _PARAMS):
        for name in ("flux", "tol", "inlet_radius", "inlet_offset", "density", "samples", "seed"):
            if options[name] is not None:
                raise InputError(
                    f"{name}: not taken by a vectorised qc (arrays of radius, depth, gap, "
                    "modulus or viscosity); call qc once per design for it"
                )
        return _qc_many(options)
    return DesignResult(_call(["qc"], options))


def _qc_many(options: dict) -> Cutoffs:
    arrays = {p: np.asarray(options[p], dtype=np.float64) for p in _PARAMS if _is_array(options[p])}
    shape = np.broadcast_shapes(*(a.shape for a in arrays.values()))
    # The scalar inputs (numbers, strings, named materials, the preset) resolve to SI the
    # one way the CLI does: one scalar call at the first element of each array.
    scalar = dict(options)
    for p, a in arrays.items():
        scalar[p] = float(np.broadcast_to(a, shape).flat[0])
    resolved = _call(["qc"], scalar)
    columns = []
    for p in _PARAMS:
        if p in arrays:
            a = np.broadcast_to(arrays[p], shape)
        else:
            a = np.full(shape, resolved["inputs"][p]["value"], dtype=np.float64)
        columns.append(np.ravel(a).astype(np.float64, copy=False))
    slab = {k: None if options[k] is None else _text(k, options[k]) for k in ("bulk_modulus", "poisson")}
    out = _core.cutoff_many(*columns, **slab)
    q, e, a, c = (column.reshape(shape) for column in out)
    return Cutoffs(q, e, a, c)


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
    """Q_c and the other design outputs over a grid (``softfuse sweep``): ``vary`` is one
    or two ``"NAME=LOW..HIGH"`` (``"gap=50um..200um"``; ``flux``; ``target`` with
    ``solve="gap"``), ``steps`` points per axis, ``log`` spacing. ``points`` lists each
    grid point's ``inputs`` (SI, the first axis fastest) and ``outputs`` (or ``error``),
    equal to the single :func:`qc` (or :func:`size`) at those inputs."""
    return Record(_call(["sweep"], _options(locals())))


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
    """Draws a figure to ``out`` (``.svg`` or ``.png``; ``softfuse plot KIND``): ``kind`` is
    profile, branch, constant, time-current, sweep or tolerance. Returns the file written
    (``figure``) and its ``format``."""
    return Record(_call(["plot", kind], _options(locals(), "kind")))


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
    """Writes a design report to the folder ``out`` (``softfuse report``: report.md, its
    figures as SVG, report.json) and returns the design's result (report.json's
    document)."""
    return DesignResult(_call(["report"], _options(locals())))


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
    """Sizes ``parameter`` (gap, modulus, viscosity, depth or radius) so that the cutoff
    flux is ``target`` (``softfuse size``); the solved value is ``solved_for.value`` (SI)."""
    return DesignResult(_call(["size", parameter], _options(locals(), "parameter")))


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
    """The design report with the full solver's check (``softfuse verify``): the solver's
    ``C(A)`` with its error bar against the surrogate's (``verification``), and with
    ``transient=True`` a time run at 1.05 ``Q_c`` (``transient``). ``memory_budget``
    (``"8GB"``) and ``time_budget`` (``"30min"``) bound this call's solves alone."""
    return DesignResult(_call(["verify"], _options(locals())))


@overload
def critical_constant(aspect: float | str, *, compressibility: float | None = None) -> CriticalConstant: ...


@overload
def critical_constant(
    aspect: ArrayLike, *, compressibility: float | ArrayLike | None = None
) -> CriticalConstants: ...


def critical_constant(
    aspect: float | str | ArrayLike, *, compressibility: float | ArrayLike | None = None
) -> CriticalConstant | CriticalConstants:
    """``C(A, kappa)`` from the surrogate with its band (the ``critical_constant`` of
    ``softfuse qc --json`` for a design of that ``A = R_o/d``); ``aspect`` may be
    ``float('inf')`` (the 2D limit), ``compressibility`` is ``kappa = G/K`` (default:
    incompressible).

    With an array of ``aspect`` (and optionally of ``compressibility``, broadcast), returns
    :class:`CriticalConstants` with arrays of the value and its error parts."""
    if _is_array(aspect) or _is_array(compressibility):
        a = np.asarray(aspect, dtype=np.float64)
        if compressibility is None:
            shape = a.shape
            k = None
        else:
            kk = np.asarray(compressibility, dtype=np.float64)
            shape = np.broadcast_shapes(a.shape, kk.shape)
            k = np.ravel(np.broadcast_to(kk, shape))
        a = np.ascontiguousarray(np.broadcast_to(a, shape))
        out = _core.critical_constant_many(np.ravel(a), k)
        v, e, f, t = (column.reshape(shape) for column in out)
        return CriticalConstants(a, v, e, f, t)
    k = None if compressibility is None else float(compressibility)
    return CriticalConstant(json.loads(_core.critical_constant_json(float(aspect), k)))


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
    """The fold of the steady branch from the full solver (``softfuse fold``): the
    critical constant ``c_crit = F_c/A`` with its error bar ``c_err``, for ``A = aspect``
    (``"inf"``: the 2D boundary layer). With the error bar the value is the next finer
    mesh's and ``c_err`` its difference to the requested mesh's (``error_mesh``,
    ``error_mesh_c_crit``), as in the table; ``error=False`` skips the finer solve and
    gives the requested mesh's value alone. ``memory_budget`` and ``time_budget`` bound
    this call's solves alone."""
    options = _options(locals(), "error")
    options["no_error"] = not error
    return FoldResult(_call(["fold"], options))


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
    """The channel fuse's cutoff (``softfuse qc --channel-length ... --channel-width
    ...``): ``cutoff.cutoff`` is ``Q_c = C_ch G b^4 W/(12 mu d^2)`` with its band
    ``cutoff.cutoff_error`` (SI) and ``cutoff.constant`` the channel surrogate's ``C_ch``
    (bonded side walls); with ``tol`` the worst case over the tolerance box
    (``tolerance``) and with ``samples`` its sampled spread (``sampled``). Raises
    :class:`InputError` with the reason where the channel has no steady fold (it throttles,
    then chokes above a limiting flux), where the fold's return is undecided, or outside
    the table."""
    return Record(_call(["qc"], _options(locals())))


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
    """The channel fuse's fold from the full 3D solver (``softfuse fold --channel-length
    L/d --channel-width W/d``): ``folds``, ``c_crit`` (``Lambda_c``, the finer mesh's) with
    ``c_err``, each mesh's result in ``meshes``, and ``verdict`` in words (a narrow bonded
    channel has no steady fold; ``c_crit`` is then None, and ``limiting_flux`` brackets
    the flux above which its runs from rest choke: ``limiting_flux`` with
    ``limiting_flux_err``). ``compressibility`` is the slab's ``G/K`` (default 0)."""
    options = _options(locals(), "error")
    options["no_error"] = not error
    return Record(_call(["fold"], options))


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
    """Sizes the channel fuse's ``parameter`` (gap, modulus, viscosity, depth,
    channel-width or channel-length) for the cutoff ``target`` (``softfuse size PARAM
    --channel-length ...``): ``sizing.solutions``, each with ``value`` and ``band`` (SI)
    and the ``cutoff`` there, the first the closest to the given value."""
    return Record(_call(["size", parameter], _options(locals(), "parameter")))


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
    """The channel fuse in time from rest (``softfuse simulate --channel-length L/d
    --channel-width W/d``), scaled: at ``flux_ratio`` times the fold's ``Lambda_c`` or at
    ``fsi_parameter`` ``Lambda``. ``verdict`` says whether it chokes (``time`` in ``t*``
    with ``error`` when ``error_bar``) or settles (``min_gap``, ``inlet_pressure``);
    ``runs`` holds every run's steps."""
    return Record(_call(["simulate"], _options(locals())))


def branch(
    aspect: Value,
    *,
    mesh: str | None = None,
    max_bulge: float | None = None,
    far_field: float | None = None,
    compressibility: float | None = None,
    poisson: float | None = None,
) -> BranchResult:
    """The steady branch from ``F = 0`` through the fold (``softfuse branch``):
    ``points`` is a :class:`Table` (``F``, ``Lambda``, ``beta``, ``w0``, ``L_BL``,
    ``min_gap`` as arrays), ``fold`` the fold when reached."""
    return BranchResult(_call(["branch"], _options(locals())))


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
    """The steady deflection profile of a design at its operating flux ``flux`` from the
    full solver (``softfuse profile``); with ``inlet_offset`` (a length; a bare number is
    metres) the off-centre cell's rim bulge by angle (a ``RimBulge``)."""
    out = _call(["profile"], _options(locals()))
    return RimBulge(out) if "rim_bulge" in out else Profile(out)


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
    from_flux: Value | None = None,
    supply: str | None = None,
    compliance: Value | None = None,
    stall_pressure: Value | None = None,
    resistance: Value | None = None,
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
    """The time evolution from the undeformed cell (``softfuse simulate``) at a constant
    flux (``flux=``, or ``flux_ratio=`` Q/Q_c) or pressure drop (``pressure_drop=``): the
    outcome (choke time or steady state) and the time series ``run.samples`` as a
    :class:`Table` (SI, with the inlet pressure); ``from_flux=`` starts from the steady
    state at that flux instead; ``supply="syringe"`` (with ``compliance=``,
    ``stall_pressure=``) or ``"source"`` (with ``resistance=``) puts a real supply behind
    the cell. Scaled mode: ``aspect=`` with ``fsi_parameter=`` or
    ``flux_ratio=`` (times in t*)."""
    return TimeRun(_call(["simulate"], _options(locals())))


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
    """The fuse's time-flux curve (``softfuse characteristic``): the time to choke at each
    overload Q/Q_c of ``ratios`` (default 1.02 ... 3), with the operating ``flux`` added
    when it lies above the cutoff."""
    return TimeFluxCurve(_call(["characteristic"], _options(locals())))


def law(
    *,
    preset: str | None = None,
    radius: Value | None = None,
    depth: Value | None = None,
    gap: Value | None = None,
    modulus: Value | None = None,
    viscosity: Value | None = None,
    bulk_modulus: Value | None = None,
    poisson: Value | None = None,
    inlet_radius: Value | None = None,
    max_ratio: float | None = None,
    full: bool | None = None,
    mesh: str | None = None,
) -> FuseLaw:
    """The fuse's law (``softfuse law``): the inlet pressure at the port ``inlet_radius``
    against the flux through the trip, ``law.points`` a :class:`Table` (``part`` open,
    unstable or throttled, ``flux``, ``flux_ratio``, ``pressure``, ``min_gap`` and their
    bands, SI), with ``critical_flux`` and ``reset_flux``; served by the surrogates, or
    traced with a full solve on ``mesh`` with ``full=True``; up to ``max_ratio`` Q_c on the
    throttled branch."""
    return FuseLaw(_call(["law"], _options(locals())))
