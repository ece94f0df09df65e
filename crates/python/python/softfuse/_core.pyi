"""Type stubs of the extension module softfuse._core (the bridge; use the softfuse API)."""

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
    aspect: bytes, compressibility: bytes | None = None
) -> tuple[bytes, bytes, bytes, bytes]:
    """C(A, kappa) over float64 buffers: value, error, fit error, table error."""

def cutoff_many(
    radius: bytes,
    depth: bytes,
    gap: bytes,
    modulus: bytes,
    viscosity: bytes,
    bulk_modulus: str | None = None,
    poisson: str | None = None,
) -> tuple[bytes, bytes, bytes, bytes]:
    """Eq. 5 over float64 buffers (SI): Q_c, its error, A, C."""
