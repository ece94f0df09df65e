"""Shared helpers of the Python tests: the `softfuse` CLI they compare against, and the
comparison of two JSON documents to 1e-12 relative."""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]

#: Fields that are wall-clock times of the run, not results: they differ between any two
#: runs and are not compared.
WALL_TIME_KEYS = {"seconds", "timing", "reference_seconds"}


def cli_path() -> str:
    """The `softfuse` binary: $SOFTFUSE_CLI, else the workspace's release build, else PATH."""
    for candidate in (os.environ.get("SOFTFUSE_CLI"), ROOT / "target" / "release" / "softfuse"):
        if candidate and Path(candidate).is_file():
            return str(candidate)
    found = shutil.which("softfuse")
    if found is None:
        pytest.fail("no softfuse binary: run `cargo build --release -p softfuse-cli` first")
    return found


def cli(*args: str) -> dict:
    """`softfuse ARGS --json` as a dict (the command must succeed)."""
    done = subprocess.run(
        [cli_path(), *args, "--json"], capture_output=True, text=True, check=False
    )
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def cli_error(*args: str) -> tuple[int, str]:
    """Exit code and stderr of a `softfuse ARGS --json` that must fail."""
    done = subprocess.run(
        [cli_path(), *args, "--json"], capture_output=True, text=True, check=False
    )
    assert done.returncode != 0, "the CLI accepted it"
    return done.returncode, done.stderr.strip()


def differences(a, b, path="", rel=1e-12) -> list[str]:
    """Where two JSON documents differ: numbers beyond `rel` relative, anything else not
    equal, keys on one side only. Wall times are skipped."""
    out: list[str] = []
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k in WALL_TIME_KEYS:
                continue
            if k not in a or k not in b:
                out.append(f"{path}.{k}: only on one side")
            else:
                out += differences(a[k], b[k], f"{path}.{k}", rel)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append(f"{path}: lengths {len(a)} and {len(b)}")
        else:
            for i, (x, y) in enumerate(zip(a, b)):
                out += differences(x, y, f"{path}[{i}]", rel)
    elif (
        isinstance(a, (int, float))
        and isinstance(b, (int, float))
        and not isinstance(a, bool)
        and not isinstance(b, bool)
    ):
        if not (a == b or math.isclose(a, b, rel_tol=rel, abs_tol=0.0)):
            out.append(f"{path}: {a!r} != {b!r}")
    elif a != b:
        out.append(f"{path}: {a!r} != {b!r}")
    return out


def assert_same(python_doc: dict, cli_doc: dict) -> None:
    diff = differences(python_doc, cli_doc)
    assert not diff, "\n".join(diff[:20])
