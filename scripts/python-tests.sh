#!/usr/bin/env bash
# The Python package's tests, as CI runs them: a fresh virtual environment, maturin, numpy
# and pytest from PyPI, the wheel built from crates/python and installed into it, then
# pytest (which compares every function with the `softfuse` CLI of the same checkout).
# Needs python3 with the venv module; nothing else by hand.
#
#   scripts/python-tests.sh            # a new environment under a temporary directory
#   SOFTFUSE_PY_VENV=.venv scripts/python-tests.sh   # or one you keep
set -euo pipefail
cd "$(dirname "$0")/.."

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
venv="${SOFTFUSE_PY_VENV:-$work/venv}"

echo "== python: fresh virtual environment at $venv"
python3 -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
    "maturin>=1.5,<2" "numpy>=1.21" "pytest>=7"

echo "== python: the CLI the tests compare against"
cargo build --release --locked -p softfuse-cli

echo "== python: building and installing the wheel"
"$venv/bin/maturin" build --release --locked --manifest-path crates/python/Cargo.toml \
    --interpreter "$venv/bin/python" --out "$work/wheels"
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check --force-reinstall \
    --no-deps "$work"/wheels/softfuse-*.whl

echo "== python: pytest"
# From the tests' own directory, so `import softfuse` is the installed wheel.
cd crates/python/tests
SOFTFUSE_CLI="$OLDPWD/target/release/softfuse" "$venv/bin/python" -m pytest -q -p no:cacheprovider .
