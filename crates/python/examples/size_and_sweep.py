"""Size a soft fluidic fuse, sweep a parameter and plot, with softfuse from Python.

    python crates/python/examples/size_and_sweep.py [--out fuse.png]

1. sizes the gap of the paper's small device for a 25 mL/min cutoff and checks the
   design with the full solver;
2. sweeps the gap over 50-200 um for three elastomers (one vectorised call each) and plots
   the cutoff flux with its error band, the sized design marked;
3. plots the surrogate's C(A) with its band against full-solver folds at a few A.
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import softfuse  # noqa: E402

ML_MIN = 1e-6 / 60.0  # m^3/s per mL/min


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="fuse.png", help="figure file (PNG or SVG)")
    out = parser.parse_args().out

    # 1. Size the gap for a 25 mL/min cutoff, then verify with the full solver.
    sized = softfuse.size("gap", "25mL/min", preset="pnas-small", tol="gap=5um,modulus=10%")
    gap = sized.solved_for.value
    band = sized.tolerance
    print(f"gap for Q_c = 25 mL/min: {gap * 1e6:.2f} um")
    print(
        "cutoff over the tolerances: "
        f"{band.critical_flux_min.value / ML_MIN:.2f} .. {band.critical_flux_max.value / ML_MIN:.2f} mL/min"
    )
    check = softfuse.verify(preset="pnas-small", gap=gap).verification
    print(
        f"full solver: C = {check.solver_c:.6f} +/- {check.solver_c_error:.1e} "
        f"(surrogate {check.surrogate_c:.6f}; agree: {check.agrees})"
    )

    # 2. Sweep the gap for three elastomers: one vectorised call each.
    gaps = np.geomspace(50e-6, 200e-6, 61)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    for modulus in ("440Pa", "880Pa", "1.76kPa"):
        c = softfuse.qc(preset="pnas-small", gap=gaps, modulus=modulus)
        q = c.critical_flux / ML_MIN
        err = c.critical_flux_error / ML_MIN
        ax1.plot(gaps * 1e6, q, label=f"G = {modulus}")
        ax1.fill_between(gaps * 1e6, q - err, q + err, alpha=0.3)
    ax1.plot([gap * 1e6], [25.0], "k*", ms=10, label="sized: 25 mL/min")
    ax1.set_xscale("log")
    ax1.set_yscale("log")
    ax1.set_xticks([50, 70, 100, 150, 200], ["50", "70", "100", "150", "200"])
    ax1.set_xticks([], minor=True)
    ax1.set_xlabel("gap b [um]")
    ax1.set_ylabel("cutoff flux Q_c [mL/min]")
    ax1.set_title("pnas-small (R_o = 30 mm, d = 2 mm, water); bands: +/- error")
    ax1.grid(True, which="both", alpha=0.3)
    ax1.legend()

    # 3. The surrogate's C(A) with its band, against the full solver at a few A.
    a = np.geomspace(0.5, 1000.0, 200)
    cc = softfuse.critical_constant(a)
    ax2.plot(a, cc.value, label="surrogate C(A)")
    ax2.fill_between(a, cc.value - cc.error, cc.value + cc.error, alpha=0.3)
    ax2.axhline(softfuse.critical_constant(float("inf")).value, ls="--", c="gray",
                label="2D limit (A = inf)")
    for aspect in (1.0, 3.0, 8.57, 30.0):
        f = softfuse.fold(aspect)
        ax2.errorbar([aspect], [f.c_crit], yerr=[f.c_err], fmt="o", c="C3",
                     label="full solver (fold)" if aspect == 1.0 else None)
        print(f"fold at A = {aspect}: C = {f.c_crit:.6f} +/- {f.c_err:.1e}")
    ax2.set_xscale("log")
    ax2.set_xlabel("aspect ratio A = R_o/d")
    ax2.set_ylabel("critical constant C(A)")
    ax2.set_yscale("log")
    ticks = [1.4, 2, 3, 5, 10, 20, 50]
    ax2.set_yticks(ticks, [f"{t:g}" for t in ticks])
    ax2.set_yticks([], minor=True)
    ax2.grid(True, which="both", alpha=0.3)
    ax2.legend()
    fig.savefig(out, dpi=120)
    print(f"figure: {out}")


if __name__ == "__main__":
    main()
