"""Settings of one system side by side on their runs at one density: the BCM jamming
strain (mu = inf) and the steady-state Z_all, each as the mean over seeds with its
standard error, and each setting's difference from the first in standard errors (the
check behind the protocol rows of docs/shear_jamming.md).

    python benchmarks/compare_settings.py results/protocol_more/3d/N256/phi0.600 \\
        "results/protocol_more@compression=per_seed/3d/N256/phi0.600" --steady-min 0.3

Each argument is a density folder with seed*/series.csv and seed*/forces_muinf.h5; only
the seeds every folder has are compared (pass --seeds to choose them).
"""

import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from analysis.observables.protocol_study import run_record  # noqa: E402


def seeds_of(folder):
    return {int(p.name[4:]) for p in Path(folder).glob("seed*")
            if (p / "series.csv").is_file() and (p / "forces_muinf.h5").is_file()}


def mean_se(values):
    v = np.asarray([x for x in values if math.isfinite(x)], float)
    if v.size == 0:
        return float("nan"), float("nan"), 0
    return float(v.mean()), float(v.std(ddof=1) / math.sqrt(v.size)) if v.size > 1 else float("nan"), int(v.size)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folders", nargs="+", help="density folders: the first is the reference")
    ap.add_argument("--steady-min", type=float, default=0.3, help="steady state from this strain (default 0.3)")
    ap.add_argument("--seeds", type=int, nargs="+", help="the seeds to compare (default: those all folders have)")
    args = ap.parse_args()
    seeds = sorted(set(args.seeds) if args.seeds else set.intersection(*map(seeds_of, args.folders)))
    if not seeds:
        raise SystemExit("compare_settings: no seed has series.csv and forces_muinf.h5 in every folder")
    rows = []
    for folder in args.folders:
        dim = 3 if "/3d/" in f"/{folder}/" else 2
        records = [run_record("", dim, 0.0, s, Path(folder) / f"seed{s}/series.csv",
                              Path(folder) / f"seed{s}/forces_muinf.h5", [], args.steady_min) for s in seeds]
        rows.append((folder, mean_se([r.jamming.strain for r in records]),
                     mean_se([r.z_steady["z_all"] for r in records])))
    print(f"seeds {seeds}; steady state from strain {args.steady_min:g}")
    (_, g0, z0) = rows[0]
    for folder, g, z in rows:
        line = (f"{folder}: gamma_J {g[0]:.3f} +- {g[1]:.3f} (found in {g[2]}); "
                f"steady Z_all {z[0]:.2f} +- {z[1]:.2f}")
        if (g, z) != (g0, z0):
            line += (f"; against the first: gamma_J {g[0] - g0[0]:+.3f} = {(g[0] - g0[0]) / math.hypot(g[1], g0[1]):+.1f} SE,"
                     f" Z_all {z[0] - z0[0]:+.2f} = {(z[0] - z0[0]) / math.hypot(z[1], z0[1]):+.1f} SE")
        print(line)


if __name__ == "__main__":
    main()
