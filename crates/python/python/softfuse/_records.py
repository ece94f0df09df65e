"""Result objects: the CLI's JSON documents with attribute access and numpy series.

Owns the shape of what a call returns, nothing of the physics: a :class:`Record` is one
JSON object of ``softfuse ... --json`` (the same field names, SI units as its ``units``
field states), with nested objects as records, lists of numbers as numpy arrays and lists
of like objects (branch points, time samples, curve points) as a :class:`Table` of column
arrays. ``to_dict()`` gives back the document exactly as the CLI prints it.
"""

from __future__ import annotations

import copy
from typing import Any, Iterator

import numpy as np
import numpy.typing as npt


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _convert(v: Any) -> Any:
    if isinstance(v, dict):
        return Record(v)
    if isinstance(v, list):
        if v and all(_is_number(x) for x in v):
            return np.asarray(v, dtype=np.float64)
        if v and all(isinstance(x, dict) for x in v) and len({tuple(x) for x in v}) == 1:
            return Table(v)
        return [_convert(x) for x in v]
    return v


class Record:
    """One JSON object of the CLI's output, read by attribute (``r.critical_flux.value``)
    or by key (``r["critical_flux"]``)."""

    __slots__ = ("_data", "_fields")

    def __init__(self, data: dict):
        object.__setattr__(self, "_data", data)
        object.__setattr__(self, "_fields", {k: _convert(v) for k, v in data.items()})

    def __getattr__(self, name: str) -> Any:
        fields = object.__getattribute__(self, "_fields")
        try:
            return fields[name]
        except KeyError:
            raise AttributeError(
                f"{type(self).__name__} has no field {name!r}; fields: {', '.join(fields)}"
            ) from None

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"{type(self).__name__} is read-only")

    def __getitem__(self, key: str) -> Any:
        return self._fields[key]

    def __contains__(self, key: object) -> bool:
        return key in self._fields

    def __iter__(self) -> Iterator[str]:
        return iter(self._fields)

    def __dir__(self) -> list[str]:
        return sorted(set(self._fields) | {"to_dict", "keys"})

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Record) and self._data == other._data

    __hash__ = None  # type: ignore[assignment]

    def keys(self) -> list[str]:
        """The field names, in the CLI's order."""
        return list(self._fields)

    def to_dict(self) -> dict:
        """The JSON document as the CLI prints it (a deep copy)."""
        return copy.deepcopy(self._data)

    def __repr__(self) -> str:
        shown = []
        for k, v in self._fields.items():
            if isinstance(v, (Record, Table, np.ndarray, list)):
                kind = (
                    f"array[{len(v)}]"
                    if isinstance(v, np.ndarray)
                    else f"Table[{len(v)}]"
                    if isinstance(v, Table)
                    else "{...}"
                    if isinstance(v, Record)
                    else f"list[{len(v)}]"
                )
                shown.append(f"{k}={kind}")
            else:
                shown.append(f"{k}={v!r}")
        return f"{type(self).__name__}({', '.join(shown)})"


class Table:
    """A list of like JSON objects (branch points, time samples, curve points) as columns:
    ``t.time`` is a numpy array (``NaN`` where the CLI printed ``null``), ``t[3]`` the fourth
    row as a :class:`Record`, ``len(t)`` the number of rows."""

    __slots__ = ("_rows", "_columns")

    def __init__(self, rows: list[dict]):
        self._rows = rows
        columns: dict[str, Any] = {}
        for key in rows[0]:
            values = [r[key] for r in rows]
            if all(_is_number(x) or x is None for x in values) and any(
                _is_number(x) for x in values
            ):
                columns[key] = np.asarray(
                    [np.nan if x is None else x for x in values], dtype=np.float64
                )
            else:
                columns[key] = [_convert(x) for x in values]
        self._columns = columns

    def __len__(self) -> int:
        return len(self._rows)

    def __getattr__(self, name: str) -> Any:
        try:
            return self._columns[name]
        except KeyError:
            raise AttributeError(
                f"Table has no column {name!r}; columns: {', '.join(self._columns)}"
            ) from None

    def __getitem__(self, key: int | str) -> Any:
        if isinstance(key, str):
            return self._columns[key]
        return Record(self._rows[key])

    def __iter__(self) -> Iterator[Record]:
        return (Record(r) for r in self._rows)

    def __dir__(self) -> list[str]:
        return sorted(set(self._columns) | {"columns", "to_dict", "to_pandas"})

    @property
    def columns(self) -> list[str]:
        """The column names (the JSON keys of each row)."""
        return list(self._columns)

    def to_dict(self) -> list[dict]:
        """The rows as the CLI prints them (a deep copy)."""
        return copy.deepcopy(self._rows)

    def to_pandas(self):  # pragma: no cover - pandas is optional
        """The table as a pandas DataFrame (needs pandas)."""
        import pandas as pd

        return pd.DataFrame(self.to_dict())

    def __repr__(self) -> str:
        return f"Table({len(self)} rows: {', '.join(self._columns)})"


class DesignResult(Record):
    """``qc``, ``size`` and ``verify``: the design report (``softfuse qc --json``)."""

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
    """``C(A, kappa)`` from the surrogate with its band (the ``critical_constant`` object of
    ``softfuse qc --json``) and the aspect ratio and compressibility it is for."""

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
    """``fold``: the critical constant from the full solver (``softfuse fold --json``)."""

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
    """``branch``: the steady branch up to the fold (``softfuse branch --json``)."""

    aspect: float | str
    points: Table
    fold: Record | None


class TimeRun(Record):
    """``simulate``: a time run (``softfuse simulate --json``)."""


class FuseLaw(Record):
    """``law``: the inlet pressure against the flux through the trip (``softfuse law
    --json``); ``points`` a :class:`Table`."""


class TimeFluxCurve(Record):
    """``characteristic``: time to choke against overload (``softfuse characteristic --json``)."""


class Profile(Record):
    """``profile``: the steady deflection profile (``softfuse profile --json``)."""

    profile: Record
    radius_m: float
    gap_m: float
    flux_ratio: float


class RimBulge(Record):
    """``profile`` with an inlet offset: the off-centre cell's rim bulge and rim flux by
    angle from the inlet's side (``softfuse profile --inlet-offset ... --json``)."""

    rim_bulge: Record
    gap_m: float
    flux_ratio: float


class _Arrays:
    """Named numpy arrays of one shape (the results of a vectorised call)."""

    __slots__: tuple[str, ...] = ()

    def __init__(self, *arrays):
        for name, a in zip(self.__slots__, arrays):
            object.__setattr__(self, name, a)

    def to_dict(self) -> dict:
        """The arrays by name."""
        return {k: getattr(self, k) for k in self.__slots__}

    def __repr__(self) -> str:
        first = getattr(self, self.__slots__[0])
        return f"{type(self).__name__}(shape={np.shape(first)}: {', '.join(self.__slots__)})"


class Cutoffs(_Arrays):
    """Vectorised ``qc``: Eq. 5 over arrays of designs, each field an array of the broadcast
    shape of the inputs (SI): the cutoff flux ``critical_flux`` (m^3/s), its error bar
    ``critical_flux_error`` (the band of C(A) times the flux scale), the aspect ratio
    ``aspect_ratio`` and ``critical_constant`` C(A, kappa)."""

    critical_flux: npt.NDArray[np.float64]
    critical_flux_error: npt.NDArray[np.float64]
    aspect_ratio: npt.NDArray[np.float64]
    critical_constant: npt.NDArray[np.float64]

    __slots__ = ("critical_flux", "critical_flux_error", "aspect_ratio", "critical_constant")


class CriticalConstants(_Arrays):
    """Vectorised ``critical_constant``: C(A, kappa) and its band over an array of A."""

    aspect_ratio: npt.NDArray[np.float64]
    value: npt.NDArray[np.float64]
    error: npt.NDArray[np.float64]
    fit_error: npt.NDArray[np.float64]
    table_error: npt.NDArray[np.float64]

    __slots__ = ("aspect_ratio", "value", "error", "fit_error", "table_error")
