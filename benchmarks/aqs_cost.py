"""What the AQS costs and what the stopping rule does to Z.

    python benchmarks/aqs_cost.py            # full matrix (about 4 minutes on 2 cores)
    python benchmarks/aqs_cost.py --quick    # N = 256 only

For each case: an initial configuration + AQS run through the workflow's LAMMPS
wrapper, then seconds per strain step (LAMMPS wall time / steps) and the mean Z in
the steady state (second half of the strain range) with rattlers removed
iteratively (Z), once (Z_1pass), and over all particles (Z_all).  Cases run one
after the other, so their timings are comparable within one run.
"""

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from analysis.io.lammps_dump import import_lammps  # noqa: E402
from analysis.observables.contacts import contact_number  # noqa: E402

T = ROOT / "lammps_inputs"
WRAP = ROOT / "workflow/scripts/run_lammps.py"


def lammps(outdir, outputs, *args):
    cmd = [sys.executable, str(WRAP), "--log", str(outdir / f"{outputs[0]}.log"), "--outdir",
           str(outdir), "--outputs", *outputs, "--", *map(str, args)]
    subprocess.run(cmd, check=True)


def case(dim, N, phi, ftol, epp_tol, dgamma, gamma_max, seed=1):
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        base = ["-var", "minimize", T / "minimize.lmp", "-var", "dim", dim]
        rule = base + ["-var", "ftol", ftol, "-var", "epp_tol", epp_tol]
        # the same initial configuration (default rule) for every stopping rule of the AQS
        lammps(d, ["init.data"], "-in", T / "init.lmp", *base, "-var", "N", N, "-var", "phi", phi,
               "-var", "seed", seed)
        t0 = time.perf_counter()
        lammps(d, ["atoms.dump", "contacts.dump", "steps.txt"], "-in", T / "aqs.lmp", *rule,
               "-var", "data", d / "init.data", "-var", "dgamma", dgamma,
               "-var", "gamma_max", gamma_max)
        wall = time.perf_counter() - t0
        net = import_lammps(d / "atoms.dump", d / "contacts.dump", d / "steps.txt", dim)
    ss = [f for f in net.frames if f.strain >= gamma_max / 2]
    zs = [contact_number(f.n_particles, f.contacts, dim) for f in ss]
    its = [f.attrs["min_iterations"] for f in net.frames[1:]]
    return {"dim": dim, "N": N, "phi": phi, "ftol": ftol, "epp_tol": epp_tol, "dgamma": dgamma,
            "gamma_max": gamma_max, "steps": len(net.frames) - 1,
            "s_per_step": wall / (len(net.frames) - 1), "iterations_per_step": float(np.mean(its)),
            "Z": float(np.mean([z.z for z in zs])),
            "Z_1pass": float(np.mean([z.z_single_pass for z in zs])),
            "Z_all": float(np.mean([z.z_all for z in zs]))}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=str(ROOT / "benchmarks/results/aqs_cost.json"))
    args = ap.parse_args()
    default = dict(ftol=1e-12, epp_tol=1e-16)
    cases = []
    for N in (256,) if args.quick else (256, 2000):
        cases += [dict(dim=3, N=N, phi=0.60, **default),
                  dict(dim=3, N=N, phi=0.60, ftol=1e-14, epp_tol=1e-16),
                  dict(dim=3, N=N, phi=0.60, ftol=1e-12, epp_tol=0.0)]
    # force rule alone, 100x tighter (N = 256 only: at N = 2000 |F| < 1e-14 is near
    # round-off for 6000 force components and the minimiser crawls)
    cases += [dict(dim=3, N=256, phi=0.60, ftol=1e-14, epp_tol=0.0)]
    cases += [dict(dim=3, N=256, phi=p, **default) for p in (0.56, 0.63)]
    cases += [dict(dim=2, N=1000, phi=p, **default) for p in (0.80, 0.82)]
    rows = []
    print(f"{'dim':>3} {'N':>5} {'phi':>6} {'ftol':>7} {'epp_tol':>7} {'s/step':>8} "
          f"{'iter/step':>9} {'Z':>6} {'Z_1pass':>7} {'Z_all':>6}")
    for c in cases:
        r = case(dgamma=2e-3, gamma_max=0.6, **c)
        rows.append(r)
        print(f"{r['dim']:>3} {r['N']:>5} {r['phi']:>6.3f} {r['ftol']:>7.0e} {r['epp_tol']:>7.0e} "
              f"{r['s_per_step']:>8.4f} {r['iterations_per_step']:>9.0f} {r['Z']:>6.3f} "
              f"{r['Z_1pass']:>7.3f} {r['Z_all']:>6.3f}", flush=True)
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
