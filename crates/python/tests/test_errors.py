"""Errors are Python exceptions with the CLI's one-line messages; long solves release the
GIL and stop on Ctrl-C."""

import os
import signal
import threading
import time

import numpy as np
import pytest

import softfuse
from conftest import cli_error


@pytest.mark.parametrize(
    "call,argv",
    [
        (lambda: softfuse.qc(preset="pnas-small", gap="-3um"),
         ["qc", "--preset", "pnas-small", "--gap", "-3um"]),
        (lambda: softfuse.qc(preset="pnas-small", gap="100"),
         ["qc", "--preset", "pnas-small", "--gap", "100"]),
        (lambda: softfuse.qc(preset="no-such-preset"), ["qc", "--preset", "no-such-preset"]),
        (lambda: softfuse.qc(radius="30mm"), ["qc", "--radius", "30mm"]),
        (lambda: softfuse.size("gap", "-1mL/min", preset="pnas-small"),
         ["size", "gap", "--target", "-1mL/min", "--preset", "pnas-small"]),
        (lambda: softfuse.fold("-2"), ["fold", "--aspect", "-2"]),
        (lambda: softfuse.fold(8.57, mesh="huge"), ["fold", "--aspect", "8.57", "--mesh", "huge"]),
        (lambda: softfuse.simulate(aspect=8.57, flux_ratio=1.2, choke_gap=0.9),
         ["simulate", "--aspect", "8.57", "--flux-ratio", "1.2", "--choke-gap", "0.9"]),
        (lambda: softfuse.simulate(aspect=8.57, flux_ratio=1.2, tolerance=0.5),
         ["simulate", "--aspect", "8.57", "--flux-ratio", "1.2", "--tolerance", "0.5"]),
        (lambda: softfuse.characteristic(preset="pnas-small", ratios=[0.5]),
         ["characteristic", "--preset", "pnas-small", "--ratios", "0.5"]),
        (lambda: softfuse.qc(preset="pnas-small", tol="gap=lots"),
         ["qc", "--preset", "pnas-small", "--tol", "gap=lots"]),
    ],
)
def test_bad_input_is_an_input_error_with_the_clis_line(call, argv):
    code, line = cli_error(*argv)
    assert code == 2
    with pytest.raises(softfuse.InputError) as e:
        call()
    assert isinstance(e.value, ValueError)
    assert "error: " + str(e.value) == line
    assert "\n" not in str(e.value)


def test_a_failed_solve_is_a_solver_error_with_the_clis_line():
    argv = ["fold", "--aspect", "8.57", "--compressibility", "0.1", "--no-error"]
    code, line = cli_error(*argv)
    assert code == 1
    with pytest.raises(softfuse.SolverError) as e:
        softfuse.fold(8.57, compressibility=0.1, error=False)
    assert isinstance(e.value, RuntimeError)
    assert "error: " + str(e.value) == line


def test_python_only_mistakes_are_caught_before_the_cli():
    with pytest.raises(softfuse.InputError, match="gap: nan is not a value"):
        softfuse.qc(preset="pnas-small", gap=float("nan"))
    with pytest.raises(TypeError, match="gap: expected a number or a string"):
        softfuse.qc(preset="pnas-small", gap=object())
    with pytest.raises(TypeError):
        softfuse.qc(preset="pnas-small", not_a_field=1)  # type: ignore[call-arg]


def test_the_memory_budget_of_the_environment_applies(monkeypatch):
    monkeypatch.setenv("SOFTFUSE_MEMORY_BUDGET", "1MB")
    with pytest.raises(softfuse.InputError, match="over the memory budget of 1 MB"):
        softfuse.fold(8.57)


def _long_solve():
    # The time-flux curve on the fine mesh at 40 overloads just above the fold (A = 8.57,
    # Q/Q_c from 1.001 to 1.0205): about 0.3 s of set-up (factorisation and compliance,
    # which do not see a cancel), then the runs two at a time on the pool's threads, each
    # step (~3 ms) a progress report; about 10 s in all on the 2-core reference machine,
    # so a call that is not cancelled cannot end in time. (The BDF4 integrator made the
    # single fine-mesh run this test used before end within the second.)
    return softfuse.characteristic(
        aspect=8.57, mesh="fine", ratios=[1.001 + 0.0005 * k for k in range(40)]
    )


def test_ctrl_c_cancels_a_long_solve():
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            _long_solve()
    finally:
        timer.cancel()
    elapsed = time.monotonic() - start
    # Stopped within a few steps of the interrupt (4 s leaves room for a loaded machine),
    # long before the call's ~10 s.
    assert elapsed < 4.0, f"the solve ran {elapsed:.1f} s after Ctrl-C at 1 s"
    # The module still works after a cancelled call.
    assert softfuse.qc(preset="pnas-small").critical_flux.value > 0


def test_a_solve_releases_the_gil():
    done = threading.Event()
    ticks = 0
    results = []

    def solve():
        try:
            results.append(softfuse.fold(30.0, error=False))
        except BaseException as e:  # reported below, on the test's thread
            results.append(e)
        finally:
            done.set()

    worker = threading.Thread(target=solve)
    worker.start()
    while not done.is_set():
        ticks += 1
        np.sqrt(np.arange(100.0))  # Python work that needs the GIL
        time.sleep(0.001)
    worker.join()
    assert isinstance(results[0], softfuse.FoldResult), results[0]
    # The main thread kept running while the solve was in progress.
    assert ticks > 10


def test_two_calls_at_once_each_keep_their_own_budget():
    # Both calls start together; with one process-wide budget the later setting would
    # apply to both, so the tight call would pass or the loose one be refused.
    import threading

    barrier = threading.Barrier(2)
    outcomes = {}

    def call(name, budget):
        barrier.wait()
        try:
            softfuse.verify(preset="pnas-small", memory_budget=budget)
            outcomes[name] = "solved"
        except softfuse.InputError as e:
            outcomes[name] = str(e)

    for _ in range(3):
        runs = [
            threading.Thread(target=call, args=("tight", "1MB")),
            threading.Thread(target=call, args=("loose", "8GB")),
        ]
        for t in runs:
            t.start()
        for t in runs:
            t.join()
        assert outcomes["loose"] == "solved"
        assert "over the memory budget of 1 MB" in outcomes["tight"]
