"""The paper's linearised 3D Coulomb set against the exact cone, same guesses.

    python benchmarks/coulomb_linear.py NET.h5 [--frame -1] [--guesses 5] [--mu 1]

Prints, averaged over the guesses: the relative difference of the two projections,
the ratio of their mean contact forces, mean |f_t| / f_n of each, and the ratio of
their distances to the guess (the exact cone is the larger set: ratio >= 1).
"""

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from analysis.forces.balance import ForceBalance, random_guess  # noqa: E402
from analysis.forces.equilibrium import contact_basis, split  # noqa: E402
from analysis.io.network import read_network  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("network")
    ap.add_argument("--frame", type=int, default=-1)
    ap.add_argument("--guesses", type=int, default=5)
    ap.add_argument("--mu", type=float, default=1.0)
    args = ap.parse_args()
    frame = read_network(args.network).frames[args.frame]
    basis = contact_basis(frame)
    exact_fb = ForceBalance(basis, mu=args.mu, method="cone")
    linear_fb = ForceBalance(basis, mu=args.mu, method="cone", coulomb="linear")
    rows = []
    for seed in range(args.guesses):
        guess = random_guess(basis, args.mu, np.random.default_rng(seed))
        e, lin = exact_fb.solve(guess), linear_fb.solve(guess)
        if e.status != "solved" or lin.status != "solved":
            print(f"guess {seed}: exact {e.status}, linear {lin.status}")
            continue
        fe, te = split(e.F, basis)
        fl, tl = split(lin.F, basis)
        ratio = lambda t, f: float(np.mean(np.linalg.norm(t, axis=0)[f > 0] / f[f > 0]))  # noqa: E731
        rows.append((np.linalg.norm(lin.F - e.F) / np.linalg.norm(e.F), lin.mean_force / e.mean_force,
                     ratio(tl, fl), ratio(te, fe),
                     np.linalg.norm(lin.F - guess) / np.linalg.norm(e.F - guess)))
    r = np.mean(rows, axis=0)
    print(f"{len(rows)} guesses, N = {frame.n_particles}, C = {frame.n_contacts}, mu = {args.mu}")
    print(f"|F_lin - F_exact| / |F_exact| = {r[0]:.4f};  <f_c> lin / exact = {r[1]:.4f};  "
          f"mean |f_t|/f_n: lin {r[2]:.3f}, exact {r[3]:.3f};  distance to guess lin / exact = {r[4]:.4f}")


if __name__ == "__main__":
    main()
