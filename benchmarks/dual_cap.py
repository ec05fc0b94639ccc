"""The dual's iteration cap against its cone fallback, side by side on recorded frames.

Near the jamming threshold the dual's L-BFGS can stall; after ``max_iter`` iterations
``ForceBalance`` falls back to the interior-point ``cone`` solve of the same projection.
This benchmark solves every k-th frame of each network once per cap (the same random
guess for every cap, caps interleaved frame by frame so that the machine's noise hits
all alike) and prints, per network, the seconds per cap, how many frames fell back, how
many changed status, and the largest difference of the forces between the first and
the last cap relative to the mean contact force (the projection is unique: a difference
is the solvers' tolerance at work on a nearly degenerate admissible set).

    python benchmarks/dual_cap.py results/default/2d/N1000/phi0.820/seed2/network.h5 \\
        --mu 1 --caps 20000 4000 --every 10
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("networks", nargs="+")
    ap.add_argument("--mu", type=float, default=1.0)
    ap.add_argument("--caps", nargs="+", type=int, default=[20000, 4000],
                    help="the dual's max_iter values; the first is the reference")
    ap.add_argument("--every", type=int, default=10, help="every k-th frame (and the last)")
    args = ap.parse_args()
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    import analysis.forces.methods.dual as dual
    from analysis.forces.balance import ForceBalance, random_guess
    from analysis.forces.equilibrium import contact_basis
    from analysis.io.network import read_network, read_strains

    defaults = dual.solve_dual.__defaults__          # (tol, max_iter, memory, lam0, inverse)
    for path in args.networks:
        n = len(read_strains(path)[2])
        picked = sorted(set(range(0, n, args.every)) | {n - 1})
        seconds = {c: 0.0 for c in args.caps}
        fallbacks = {c: 0 for c in args.caps}
        changed, worst = 0, 0.0
        for index, frame in zip(picked, read_network(path, frames=picked).frames):
            basis = contact_basis(frame, f"{path}: frame {index}")
            out = {}
            for cap in args.caps:
                dual.solve_dual.__defaults__ = (defaults[0], cap) + defaults[2:]
                fb = ForceBalance(basis, mu=args.mu)
                guess = random_guess(basis, args.mu, np.random.default_rng(index))
                t = time.perf_counter()
                out[cap] = fb.solve(guess)
                seconds[cap] += time.perf_counter() - t
                fallbacks[cap] += "fallback" in out[cap].message
            dual.solve_dual.__defaults__ = defaults
            first, last = out[args.caps[0]], out[args.caps[-1]]
            changed += first.status != last.status
            if first.F is not None and last.F is not None and first.mean_force > 0:
                worst = max(worst, float(np.abs(first.F - last.F).max() / first.mean_force))
        times = ", ".join(f"cap {c}: {seconds[c]:.1f} s ({fallbacks[c]} fallbacks)" for c in args.caps)
        print(f"{path} mu {args.mu:g}, {len(picked)} frames: {times}; status changes {changed}; "
              f"max |dF| / <f_c> {worst:.2e}", flush=True)


if __name__ == "__main__":
    main()
