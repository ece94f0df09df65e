#!/usr/bin/env python3
"""The "converged" choke times of the README's convergence table, from the output of

    MESHES="default fine xfine" TOLS="1e-4 1e-5 1e-6" \
        cargo run --release -p softfuse-solver --example choke_convergence -- A RATIO... \
        | scripts/choke-converged.py

For each (A, Q/Q_c): each mesh's t(1e-3) extrapolated in the tolerance (Richardson at the
observed ratio of the 1e-4/1e-5 and 1e-5/1e-6 differences), then the mesh sequence
default/fine/xfine extrapolated the same way (no correction where the observed ratio is
not above 1). Prints one line per case: the per-mesh values, the converged value and the
two observed ratios.
"""
import re
import sys

LINE = re.compile(r"A (\S+) ratio (\S+) mesh (\S+) tol (\S+): .*?t\(1e-3\) (\S+)")


def richardson(coarse, middle, fine):
    """(extrapolated, observed ratio) of a sequence converging geometrically."""
    if fine == middle:
        return fine, float("inf")
    ratio = (coarse - middle) / (middle - fine)
    if ratio <= 1.0:
        return fine, ratio
    return fine + (fine - middle) / (ratio - 1.0), ratio


def main():
    runs = {}
    for line in sys.stdin:
        m = LINE.match(line.strip())
        if m:
            a, q, mesh, tol, t = m.groups()
            runs.setdefault((a, q), {}).setdefault(mesh, {})[float(tol)] = float(t)
    for (a, q), meshes in runs.items():
        per_mesh = {}
        for mesh, by_tol in meshes.items():
            tols = sorted(by_tol, reverse=True)
            if len(tols) == 3:
                per_mesh[mesh] = richardson(*(by_tol[t] for t in tols))
        if all(m in per_mesh for m in ("default", "fine", "xfine")):
            value, ratio = richardson(*(per_mesh[m][0] for m in ("default", "fine", "xfine")))
            cols = " / ".join(
                " ".join(f"{meshes[m][t]:.7f}" for t in sorted(meshes[m], reverse=True))
                for m in ("default", "fine", "xfine")
            )
            tol_ratios = ", ".join(f"{per_mesh[m][1]:.1f}" for m in ("default", "fine", "xfine"))
            print(f"A {a} Q/Q_c {q}: {cols}; converged {value:.7f} (mesh ratio {ratio:.1f}; tolerance ratios {tol_ratios})")


if __name__ == "__main__":
    main()
