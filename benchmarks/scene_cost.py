"""Expected cost of a scene (core-hours), from the per-job times a finished scene measured.

    python benchmarks/scene_cost.py results/default --scene workflow/scenes/default.yaml \
        --target workflow/scenes/paper.yaml

Every per-run rule writes a Snakemake benchmark file (results/<scene>/<dim>/N*/phi*/seed*/
benchmarks/<rule>.tsv, column s = wall seconds of a one-core job).  For each rule and
system the measured seconds are divided by the job's work units in the measured scene
(frames solved x solutions, strain steps, MD steps ...) and by N^a, then multiplied by the
target scene's units and N^a.  The exponents a are measured elsewhere (docs/performance.md,
"Performance"): AQS s/step N = 256 -> 2000: x 8.5 (a = 1.04); dual force balance 0.08 s ->
0.96 s (a = 1.2); the dense SVD of M for D_ns (3D ensembles) and the null-space method:
a = 3 (LAPACK, one per frame); the direct method a = 1.5 (L-BFGS-B iterations grow with N);
the pebble game and percolation: a = 1.1 (N = 2e3 -> 1e6).  DEM time per MD step: a = 1.
This is a model, not a measurement of the target: it says where the core-hours go.
"""

import argparse
import csv
import glob
import math
from collections import defaultdict
from pathlib import Path

import yaml

EXPONENT = {"init": 1.0, "aqs": 1.04, "import": 1.0, "series": 1.0, "forces_muinf": 1.2,
            "forces_mu1": 1.2, "ensemble": 1.2, "forces_nullspace": 3.0, "forces_direct": 1.5,
            "rigidity": 1.1, "dem": 1.0, "dem_shear": 1.0}


def aqs_of(scene, dim):
    """The scene's aqs section with the system's own keys over it (systems.<dim>.aqs)."""
    return {**scene["aqs"], **scene["systems"].get(dim, {}).get("aqs", {})}


def frames(scene, dim):
    a = aqs_of(scene, dim)
    return int(round(a["gamma_max"] / a["dgamma"])) + 1


def selected(n, every, strain_min=None, dgamma=None):
    ks = sorted(set(range(0, n, every)) | {n - 1})
    if strain_min is not None:
        ks = [k for k in ks if k * dgamma >= strain_min - 1e-12]
    return len(ks)


def units(scene, rule, dim):
    """Work units of one job of ``rule`` in ``scene`` (None: the scene has no such job)."""
    n = frames(scene, dim)
    dg = aqs_of(scene, dim)["dgamma"]
    f = scene.get("forces") or {}
    e = {"strain_min": 0.5, "every": 100, "solutions": 8, "null_space_dims": ["3d"], **scene.get("ensemble", {})}
    m = {"strain_min": 0.5, "every": 250, **scene.get("methods", {})}
    dem = scene.get("dem", {})
    shear = scene.get("dem_shear", {})
    figs = scene["figures"]
    if rule in ("init",):
        return 1
    if rule in ("aqs", "import", "series"):
        return n
    if rule.startswith("forces_mu"):
        return selected(n, f.get("every", 1)) * f.get("solutions", 1) if f else None
    if rule == "ensemble":
        if not {"ensemble", "force_distributions", "stress_correlation"} & set(figs):
            return None
        k = selected(n, e["every"], e["strain_min"], dg)
        return k if dim in e["null_space_dims"] else k * e["solutions"]   # the SVD dominates
    if rule in ("forces_nullspace", "forces_direct"):
        return selected(n, m["every"], m["strain_min"], dg) if "methods" in figs and dim == "3d" else None
    if rule == "rigidity":
        return selected(n, scene["rigidity"].get("every", 1)) if scene.get("rigidity") and dim == "2d" else None
    if rule == "dem":
        return dem.get("relax", 20000) if "dem" in figs else None
    if rule == "dem_shear":
        return shear.get("gamma_max", 0.3) / shear.get("erate", 1e-3) if "dem_shear" in figs else None
    return None


def measured(results):
    """{(rule, dim, N): [seconds per job]}."""
    out = defaultdict(list)
    for path in glob.glob(f"{results}/*/N*/phi*/seed*/benchmarks/*.tsv"):
        p = Path(path)
        dim, N = p.parts[-6], int(p.parts[-5][1:])
        with open(p) as fh:
            row = next(csv.DictReader(fh, delimiter="\t"))
        out[(p.stem, dim, N)].append(float(row["s"]))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", help="results/<scene> of a finished scene")
    ap.add_argument("--scene", required=True, help="the scene file that produced it")
    ap.add_argument("--target", required=True, help="the scene to estimate")
    args = ap.parse_args(argv)
    src = yaml.safe_load(open(args.scene))
    dst = yaml.safe_load(open(args.target))
    times = measured(args.results)
    total = 0.0
    print(f"{'rule':<18}{'system':<10}{'s/job here':>12}{'jobs there':>12}{'s/job there':>14}{'core-h':>10}")
    for (rule, dim, N), secs in sorted(times.items()):
        if rule not in EXPONENT or dim not in dst["systems"]:
            continue
        u_src, u_dst = units(src, rule, dim), units(dst, rule, dim)
        if not u_src or not u_dst:
            continue
        t = dst["systems"][dim]
        seeds = t["seeds"] if isinstance(t["seeds"], int) else len(t["seeds"])
        jobs = len(t["phi"]) * seeds
        a = EXPONENT[rule]
        if rule == "ensemble" and dim in dst.get("ensemble", {}).get("null_space_dims", ["3d"]):
            a = 3.0                                   # dense SVD of M per frame
        per = sum(secs) / len(secs) / u_src * u_dst * (t["N"] / N) ** a
        hours = per * jobs / 3600
        total += hours
        print(f"{rule:<18}{dim + ' N' + str(N):<10}{sum(secs) / len(secs):>12.2f}{jobs:>12}{per:>14.1f}{hours:>10.1f}")
    print(f"total (per-run rules; figures and percolation are minutes): {total:.1f} core-hours"
          f" = {total / 24:.1f} core-days")
    return 0 if math.isfinite(total) else 1


if __name__ == "__main__":
    raise SystemExit(main())
