"""Where a force-balance solve near the jamming strain spends its time, side by side on
recorded frames: the default ``dual`` (L-BFGS on the dual; Clarabel's ``cone`` when it
stalls), the dual alone to its iteration cap, and the ``cone`` projection's interior-point
solve with Clarabel's default KKT solver and with ``fast_kkt`` (faer's supernodal LDL^T,
no iterative refinement: the backbone's), from the same random guess.

    python benchmarks/near_jamming_cost.py results/protocol/3d/N2000/phi0.600/seed1/network.h5 \\
        --frames 125 130 140 150 [--mu inf]

Prints per frame: contacts, seconds of each, the dual's state and iterations, Clarabel's
iterations, and the largest difference of the two cone answers relative to the mean
force (the projection is unique: a difference is the solvers' tolerance at work).
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("network")
    ap.add_argument("--frames", nargs="+", type=int, required=True, help="network frame indices")
    ap.add_argument("--mu", type=float, default=float("inf"))
    args = ap.parse_args()
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    import clarabel
    import scipy.sparse as sp
    from threadpoolctl import threadpool_limits

    from analysis.forces.ensemble import frame_forces
    from analysis.forces.equilibrium import contact_basis, equilibrium_matrix
    from analysis.forces.friction import Friction
    from analysis.forces.methods.cone import clarabel_settings, cone_problem
    from analysis.forces.methods.dual import solve_dual
    from analysis.io.network import read_network

    net = read_network(args.network, frames=args.frames)
    for index, frame in zip(args.frames, net.frames):
        basis = contact_basis(frame)
        M = equilibrium_matrix(basis)
        D, C = basis.dim, basis.n_contacts
        friction = Friction(D, args.mu)
        rng = np.random.default_rng(index)
        guess = np.concatenate([rng.uniform(0, 1, C), rng.normal(0, 0.3, (D - 1) * C)])
        t = time.perf_counter()
        result = frame_forces(frame, mu=args.mu)
        t_default = time.perf_counter() - t
        t = time.perf_counter()
        with threadpool_limits(limits=1, user_api="blas"):      # as the method runs it
            _, message, nit, state, _ = solve_dual(M, guess, friction, C)
        t_dual = time.perf_counter() - t
        A, b, cones = cone_problem(M, friction, C)
        P = sp.identity(D * C, format="csc")
        answers, line = [], ""
        for fast in (False, True):
            t = time.perf_counter()
            sol = clarabel.DefaultSolver(P, -guess, A, b, cones, clarabel_settings(1e-10, fast_kkt=fast)).solve()
            line += f" cone{' fast_kkt' if fast else ''} {time.perf_counter() - t:.2f} s ({sol.iterations} it, {sol.status});"
            answers.append(np.asarray(sol.x))
        scale = float(np.mean(np.abs(answers[0][:C])))
        print(f"frame {index} strain {frame.strain:.4g} C {C}: default {t_default:.2f} s ({result.statuses[0]});"
              f" dual alone {t_dual:.2f} s ({state}, {nit} it);{line}"
              f" max |cone - cone fast| / <f_n> = {np.abs(answers[0] - answers[1]).max() / scale:.2g}", flush=True)


if __name__ == "__main__":
    main()
