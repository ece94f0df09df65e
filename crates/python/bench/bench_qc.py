"""Benchmark of the Python package's calculator calls: medians over repeated runs.

    python crates/python/bench/bench_qc.py [--repeats 7]

Times one `softfuse.qc` call (a whole in-process `softfuse qc --json`: parsing, the
surrogate, the checks, the JSON report and its conversion to a Record), a vectorised qc
over 10^6 designs, and `critical_constant` scalar and over 10^6 aspect ratios.
"""

import argparse
import statistics
import time

import numpy as np

import softfuse


def median_seconds(f, repeats: int, inner: int = 1) -> float:
    runs = []
    for _ in range(repeats):
        t = time.perf_counter()
        for _ in range(inner):
            f()
        runs.append((time.perf_counter() - t) / inner)
    return statistics.median(runs)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=7)
    n = 1_000_000
    repeats = p.parse_args().repeats
    rng = np.random.default_rng(1)
    gaps = rng.uniform(50e-6, 200e-6, n)
    depths = rng.uniform(1e-3, 4e-3, n)
    aspects = rng.uniform(0.5, 1000.0, n)
    rows = [
        ("qc, one call (preset + flux)",
         median_seconds(lambda: softfuse.qc(preset="pnas-small", flux="20mL/min"), repeats, 200), 1),
        ("qc, one call (five SI numbers)",
         median_seconds(lambda: softfuse.qc(radius=0.03, depth=0.002, gap=1e-4, modulus=880.0,
                                            viscosity=1e-3), repeats, 200), 1),
        ("qc, vectorised over 10^6 designs",
         median_seconds(lambda: softfuse.qc(preset="pnas-small", gap=gaps, depth=depths), repeats), n),
        ("critical_constant, one call",
         median_seconds(lambda: softfuse.critical_constant(15.0), repeats, 2000), 1),
        ("critical_constant, vectorised over 10^6 A",
         median_seconds(lambda: softfuse.critical_constant(aspects), repeats), n),
    ]
    print(f"softfuse {softfuse.__version__}, medians of {repeats} runs")
    for name, seconds, count in rows:
        per = seconds / count
        print(f"  {name:45s} {seconds * 1e3:10.3f} ms   ({per * 1e9:9.1f} ns per design)")


if __name__ == "__main__":
    main()
