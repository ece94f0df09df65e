"""Type stubs of the extension module softfuse._core (the bridge; use the softfuse API)."""

import numpy as np
from numpy.typing import NDArray

__version__: str

class InputError(ValueError):
    """Bad input: a value, unit, name or combination softfuse refuses (CLI exit code 2)."""

class SolverError(RuntimeError):
    """A computation that failed: a solve that did not converge, a budget (CLI exit 1)."""

def run_command(
    command: str,
    request: str,
    memory_budget: str | None = None,
    time_budget: str | None = None,
) -> str:
    """Runs softfuse-app's COMMAND on its request (a JSON object) and returns its output."""

def critical_constant_json(aspect: float, compressibility: float | None = None) -> str:
    """C(A, kappa) with its band as the JSON object qc reports."""

def critical_constant_many(
    aspect: NDArray[np.float64], compressibility: NDArray[np.float64] | None = None
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """C(A, kappa) over one-dimensional float64 arrays: value, error, fit error, table error."""

def cutoff_many(
    radius: NDArray[np.float64],
    depth: NDArray[np.float64],
    gap: NDArray[np.float64],
    modulus: NDArray[np.float64],
    viscosity: NDArray[np.float64],
    bulk_modulus: str | None = None,
    poisson: str | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Eq. 5 over one-dimensional float64 arrays (SI): Q_c, its error, A, C."""
