"""The bisected jamming strain against every frame of its bracket, on a scene's runs.

For each run and mu whose force file (a grid of every k-th frame) brackets the jump of
<f_c>, this solves every frame inside the bracket with the force file's own options
(what ``python -m analysis forces --frames all`` would hold there) and compares the
bisection's answer (``jamming_mu<mu>.h5``, rule jamming) with the first crossing of the
threshold among those frames, and its cost with theirs.  It prints one line per run and
the totals: how many answers are the full bracket's first crossing, how many are a later
one (<f_c> crosses more than once inside the bracket), and the solver seconds of the
bisection against those of the full bracket.

    python benchmarks/bisection_check.py results/default --mu inf
"""

import argparse
import glob
import sys
import time
from pathlib import Path

import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", help="a scene's results folder (results/<scene>)")
    ap.add_argument("--mu", default="inf", help="the mu text of the file names (inf, 1)")
    args = ap.parse_args()
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    from analysis.forces.network_forces import NetworkForces
    from analysis.io.force_file import read_forces
    from analysis.io.network import iter_network
    from analysis.observables.force_series import bcm_jamming, force_series
    from analysis.observables.jamming import jamming_bracket
    from analysis.observables.network_jamming import frame_mean_force

    first = later = runs = 0
    seconds_bisection = seconds_full = 0.0
    for path in sorted(glob.glob(f"{args.results}/*/N*/phi*/seed*/jamming_mu{args.mu}.h5")):
        run = Path(path).parent
        grid_path = run / f"forces_mu{args.mu}.h5"
        grid = force_series(grid_path)
        bracket = jamming_bracket(grid["strain"], grid["mean_force"], grid["network_frame"])
        if bracket is None:
            continue
        a = read_forces(grid_path).attrs
        tol = float(a["tol"]) if "tol" in a else 1e-10
        solver = NetworkForces(run / "network.h5", mu=float(a["mu"]), method=a["method"],
                               solutions=int(a["solutions"]), seed=int(a["seed"]), coulomb=a["coulomb"],
                               guess=a["guess"], tol=tol)
        inside = list(range(bracket.lo_frame + 1, bracket.hi_frame))
        above, seconds = {bracket.hi_frame: True}, {}
        for k, frame in zip(inside, iter_network(run / "network.h5", inside)):
            t = time.perf_counter()
            above[k] = frame_mean_force(solver.single_frame(k, frame)[3]) >= bracket.threshold
            seconds[k] = time.perf_counter() - t
        crossing = next(k for k in inside + [bracket.hi_frame] if above[k])
        bisected = read_forces(path)
        # the same frames' seconds in this run: the bisection's share of the full bracket
        seconds_full += sum(seconds.values())
        seconds_bisection += sum(seconds[f.network_frame] for f in bisected.frames)
        t_b = bcm_jamming(grid_path, path)
        k_b = int(np.argmin(np.abs(solver.strains - t_b.strain)))
        same = k_b == crossing
        first += same
        later += not same
        runs += 1
        print(f"{run}: bracket {bracket.lo_frame}..{bracket.hi_frame}, bisected frame {k_b}, "
              f"first crossing {crossing}, {len(bisected.frames)} solves"
              + ("" if same else "  (a later crossing)"))
    print(f"{runs} runs at mu = {args.mu}: {first} bisected = the bracket's first crossing, {later} a later one; "
          f"solver seconds: bisection {seconds_bisection:.1f}, every frame of the brackets {seconds_full:.1f}")


if __name__ == "__main__":
    main()
