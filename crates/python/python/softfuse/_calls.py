"""How the package calls softfuse-app in-process: a function's keyword arguments turned
into the command's JSON request (a design's quantities as the CLI's text, numbers with
their SI unit attached, the scaled solver's settings as numbers) and the JSON it answers
parsed."""

from __future__ import annotations

import json
import math
from typing import Any, Mapping, Sequence

import numpy as np

from . import _core
from ._core import InputError

#: The SI unit a bare number is given in, by argument (the CLI never guesses units, so
#: a number from Python is sent with its SI unit attached). Arguments not listed take
#: plain numbers (aspect ratios, ratios, Poisson ratios, scaled quantities).
_SI_UNIT = {
    "radius": "m",
    "depth": "m",
    "gap": "m",
    "inlet_radius": "m",
    "inlet_offset": "m",
    "modulus": "Pa",
    "bulk_modulus": "Pa",
    "pressure_drop": "Pa",
    "viscosity": "Pa.s",
    "flux": "m^3/s",
    "target": "m^3/s",
    "density": "kg/m^3",
    "end_time": "s",
}

_PARAMS = ("radius", "depth", "gap", "modulus", "viscosity")

# Options that are counts (passed as integers, not as quantities).
_COUNTS = ("samples", "seed", "steps")


def _text(name: str, value: Any) -> str:
    """One argument's value as the CLI's text: strings as given, numbers with their SI
    unit (``repr`` round-trips a float exactly)."""
    if isinstance(value, str):
        return value
    if isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name}: expected a number or a string, got a bool")
    if isinstance(value, (int, float, np.integer, np.floating)):
        x = float(value)
        if math.isnan(x) or (math.isinf(x) and name in _SI_UNIT):
            raise InputError(
                f"{name}: {x!r} is not a value; expected a finite number in "
                f"{_SI_UNIT.get(name, 'its units')} or a string with units"
            )
        return repr(x) + _SI_UNIT.get(name, "")
    raise TypeError(
        f"{name}: expected a number or a string with units, got {type(value).__name__}"
    )


def _tolerances(tol: Any) -> list[str]:
    """``tol=`` as the CLI's ``--tol`` items: a string (``"gap=5um,modulus=10%"``), a list
    of them, or a mapping ``{"gap": "5um", "modulus": "10%"}`` (numbers in SI)."""
    if isinstance(tol, str):
        return [tol]
    if isinstance(tol, Mapping):
        return [f"{k.replace('_', '-')}={_text(k, v)}" for k, v in tol.items()]
    if isinstance(tol, Sequence):
        return [str(t) for t in tol]
    raise TypeError(f"tol: expected a string, a list or a mapping, got {type(tol).__name__}")


# Which options go as numbers; the others (a design's quantities, names, meshes) as the
# CLI's text. The scaled slab's commands take numbers but for the aspect ratio ("inf");
# the time runs take numbers for their scaled and solver settings.
_SCALED = ("fold", "branch")
_TIME_RUNS = ("simulate", "characteristic")
_TIME_NUMBERS = (
    "far_field", "compressibility", "choke_gap", "tolerance", "flux_ratio", "fsi_parameter",
    "scaled_pressure_drop", "scaled_inlet_radius", "scaled_end_time",
)


_LAW_NUMBERS = ("max_ratio",)


def _as_number(command: str, key: str) -> bool:
    if command in _SCALED:
        return key != "aspect"
    if command == "law":
        return key in _LAW_NUMBERS
    return command in _TIME_RUNS and key in _TIME_NUMBERS

# Options that are the run's, not the request's.
_RUN_OPTIONS = ("memory_budget", "time_budget")


def _call(command: Sequence[str], options: Mapping[str, Any]) -> dict:
    """Runs softfuse-app's command on these options in-process; its JSON document. The
    options become the command's request, a JSON object (a design's quantities as the
    CLI's text, the scaled solver's as numbers), run with this call's own budget."""
    name = command[0]
    request: dict[str, Any] = {}
    if name == "size":
        request["parameter"] = command[1]
    if name == "plot":
        request["kind"] = command[1]
    run = {k: options.get(k) for k in _RUN_OPTIONS}
    for key, value in options.items():
        if value is None or key in _RUN_OPTIONS:
            continue
        if isinstance(value, (bool, np.bool_)):
            request[key] = bool(value)
        elif key == "tol":
            request[key] = _tolerances(value)
        elif key == "vary":
            request[key] = [value] if isinstance(value, str) else [str(v) for v in value]
        elif isinstance(value, (list, tuple, np.ndarray)):
            request[key] = [float(v) for v in np.ravel(value).tolist()]
        elif key in _COUNTS:
            if not isinstance(value, (int, np.integer)):
                raise TypeError(f"{key}: expected an integer, got {type(value).__name__}")
            request[key] = int(value)
        elif isinstance(value, str) or not _as_number(name, key):
            request[key] = _text(key, value)
        elif isinstance(value, (int, float, np.integer, np.floating)):
            request[key] = float(value)
        else:
            raise TypeError(f"{key}: expected a number, got {type(value).__name__}")
    return json.loads(_core.run_command(name, json.dumps(request), **run))


def _options(scope: Mapping[str, Any], *skip: str) -> dict:
    """A function's keyword arguments (its `locals()` on entry, in the order of its
    signature) as the CLI's options, without the names in `skip`."""
    return {k: v for k, v in scope.items() if k not in skip}


def _is_array(v: Any) -> bool:
    return isinstance(v, (np.ndarray, list, tuple)) and np.ndim(v) > 0
