"""A scene's cost (core-hours) by rule and system size, from the measured cost model.

    # 1. measure: the cost table from a finished scene's benchmark files (--check: how
    #    the requests it gives compare with those jobs' own times)
    python benchmarks/scene_cost.py --measure results/claims --scene workflow/scenes/claims.yaml --check
    # 1b. re-measure the table's N exponents against runs at a larger N (a finite-size
    #    scene, a variant's directory counts the variant's work); the rest is kept
    python benchmarks/scene_cost.py --rescale workflow/scenes/finite_size.yaml results/finite_size results/finite_size@gamma_max=0.5
    # 2. estimate: every job of a scene's DAG (its own dry run), priced by the table
    python benchmarks/scene_cost.py --target workflow/scenes/paper.yaml

Step 1 writes workflow/costs.yaml (the model is workflow/costs.py: seconds per work unit
per density at the measured N, the N exponent, memory). The SLURM profile's per-job
requests come from the same table. Step 2 lists the target's jobs with `snakemake -n
--forceall`, so its sample counts per analysis and its sizes are the DAG's own. It prices
each job and prints core-hours by rule and N. A size above the measured ones is an
extrapolation with the exponent, and the table marks it so.
"""

import argparse
import re
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "workflow"))
import costs  # noqa: E402  (workflow/costs.py)
import scene as scene_model  # noqa: E402  (workflow/scene.py: the one scene resolver)


def dag_jobs(scene_file):
    """[(rule, wildcards dict)] of every job of the scene's DAG (a forced dry run)."""
    r = subprocess.run(["snakemake", "-n", "--forceall", "--configfile", str(scene_file)],
                       cwd=ROOT, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"scene_cost: the dry run of {scene_file} failed:\n{r.stderr[-2000:]}")
    jobs, rule = [], None
    for line in r.stdout.splitlines():
        m = re.match(r"^(?:local)?rule (\w+):$", line.strip())
        if m:
            rule = m.group(1)
        elif line.strip().startswith("wildcards:") and rule:
            pairs = (kv.strip().split("=", 1) for kv in line.strip()[len("wildcards:"):].split(", "))
            jobs.append((rule, dict(pairs)))
            rule = None
    return jobs


SIZE_NOTE = {0: "", 1: "measured at this N", 2: "interpolated in N", 3: "extrapolated in N"}


def size_status(entry, N):
    """How a table entry prices size N (SIZE_NOTE): at or below N_ref (0), at a size its
    exponent was measured at (1), between those sizes (2), above them (3)."""
    sizes = [entry["N_ref"]] + list(entry.get("exponent_sizes", []))
    if N <= entry["N_ref"]:
        return 0
    return 1 if N in sizes else 2 if N < max(sizes) else 3


def estimate(scene_file, model):
    """{(rule, dim, N): [jobs, core-hours, size status]} and the jobs the model cannot price."""
    scene = scene_model.load(scene_file)
    out, unpriced = defaultdict(lambda: [0, 0.0, 0]), defaultdict(int)
    for rule, w in dag_jobs(scene_file):
        if rule not in costs.STAGE or "N" not in w:
            continue
        stage = costs.STAGE[rule].format(**w)
        run_scene = scene.variant(w.get("scene", scene.name))
        secs = model.seconds(stage, w["dim"], w["N"], costs.job_density(run_scene, w["dim"], w),
                             costs.units(run_scene, stage, w["dim"]))
        key = (rule, w["dim"], int(w["N"]))
        out[key][0] += 1
        if secs is None:
            unpriced[key] += 1
            continue
        ranks = costs.lammps_ranks(scene.config["lammps"], w["N"]) if rule.startswith("lammps_") else 1
        out[key][1] += costs.core_seconds(secs, ranks) / 3600     # core-hours: ranks x wall
        out[key][2] = max(out[key][2], size_status(model.entry(stage, w["dim"]), int(w["N"])))
    return out, unpriced


def check_requests(results, scene, model):
    """{stage: (jobs, min, median, max of requested / used seconds, jobs over their
    request)} for the jobs of a finished scene, each priced at its own N and density."""
    out, above = defaultdict(list), defaultdict(list)
    for stage, dim, N, phi, secs, _ in costs.benchmark_rows(results):
        runtime, _ = costs.request(model, costs.scene_of_run(scene, results), stage, dim, N, phi)
        if runtime is not None and secs > 0:
            out[stage].append(runtime * 60 / secs)
            if runtime > costs.MIN_RUNTIME_MIN:
                above[stage].append(runtime * 60 / secs)

    def median(v):
        return sorted(v)[len(v) // 2] if v else float("nan")
    return {k: (len(v), min(v), median(v), max(v), sum(r < 1 for r in v), len(above[k]), median(above[k]))
            for k, v in sorted(out.items())}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--measure", metavar="RESULTS", help="results/<scene> of a finished scene: write the table")
    ap.add_argument("--scene", help="the scene file that produced RESULTS (with --measure)")
    ap.add_argument("--exponents", nargs=2, metavar=("RESULTS", "SCENE"),
                    help="with --measure: the N exponents from another finished scene that ran "
                         "several sizes (e.g. results/finite_size workflow/scenes/finite_size.yaml)")
    ap.add_argument("--rescale", nargs="+", metavar=("SCENE", "RESULTS"),
                    help="re-measure the table's N exponents and memory lines against the finished "
                         "runs of SCENE in the RESULTS directories (at N above the table's N_ref)")
    ap.add_argument("--target", help="the scene to estimate")
    ap.add_argument("--table", default=str(costs.TABLE), help="the cost table (default workflow/costs.yaml)")
    ap.add_argument("--split", type=int, default=20000,
                    help="also total 3D plus 2D N <= this (default 20000, the paper scene's goal)")
    ap.add_argument("--check", action="store_true",
                    help="with --measure: print requested / used time per stage for its jobs")
    args = ap.parse_args(argv)
    if args.measure:
        if not args.scene:
            ap.error("--measure needs --scene")
        exponents = None
        if args.exponents:
            exponents = costs.size_exponents(args.exponents[0], scene_model.load(args.exponents[1]))
        table = costs.measure(args.measure, scene_model.load(args.scene), exponents)
        also = f" --exponents {' '.join(args.exponents)}" if args.exponents else ""
        header = (f"# The measured cost model (workflow/costs.py), written by\n"
                  f"#   python benchmarks/scene_cost.py --measure {args.measure} --scene {args.scene}{also}\n"
                  f"# seconds_per_unit: the slowest seed per density at N_ref, on one core of the\n"
                  f"# machine that ran it; mem_mb: [m0, m1], peak memory m0 + m1 N.\n")
        tmp = Path(args.table).with_suffix(".yaml.tmp")
        tmp.write_text(header + yaml.safe_dump({"source": args.measure, "stages": table}, sort_keys=False))
        tmp.replace(args.table)
        print(f"wrote {args.table}: {sum(len(v) for v in table.values())} stage/system entries")
        if args.check:
            print(f"{'stage':<18}{'jobs':>6}{'requested / used: min':>24}{'median':>8}{'max':>8}{'over':>6}"
                  f"{'above the floor: jobs':>24}{'median':>8}")
            for stage, (n, lo, mid, hi, over, n_above, mid_above) in check_requests(
                    args.measure, scene_model.load(args.scene), costs.CostModel(table)).items():
                print(f"{stage:<18}{n:>6}{lo:>24.2f}{mid:>8.2f}{hi:>8.2f}{over:>6}{n_above:>24}{mid_above:>8.2f}")
    if args.rescale:
        if len(args.rescale) < 2:
            ap.error("--rescale needs a scene file and at least one results directory")
        missing = [r for r in args.rescale[1:] if not Path(r).is_dir()]
        if missing:
            ap.exit(2, f"scene_cost: --rescale: {missing[0]}: no such results directory\n")
        try:
            scene = scene_model.load(args.rescale[0])
            text = Path(args.table).read_text()
            written = yaml.safe_load(text)
            table, changed = costs.rescale(written["stages"], [(r, scene) for r in args.rescale[1:]])
        except (OSError, ValueError, KeyError, TypeError, yaml.YAMLError, scene_model.SceneError) as err:
            ap.exit(2, f"scene_cost: --rescale {args.rescale[0]} (table {args.table}): {err}\n")
        if not changed:
            print(f"{args.table}: no stage of the table was measured at a larger N in {args.rescale[1:]}",
                  file=sys.stderr)
            return 1
        header = "".join(line + "\n" for line in text.splitlines() if line.startswith("#"))
        header += (f"# N exponents of {', '.join(f'{s} {d}' for s, d in changed)} re-measured by\n"
                   f"#   python benchmarks/scene_cost.py --rescale {' '.join(args.rescale)}\n")
        tmp = Path(args.table).with_suffix(".yaml.tmp")
        tmp.write_text(header + yaml.safe_dump({**written, "stages": table}, sort_keys=False))
        tmp.replace(args.table)
        for (stage, dim), (old, new, N) in changed.items():
            print(f"{stage:<12}{dim:<4} exponent {old} -> {new} (from N_ref to N = {N})")
    if not args.target:
        return 0
    model = costs.CostModel.load(args.table)
    rows, unpriced = estimate(args.target, model)
    total = small = 0.0
    width = max([len("rule")] + [len(rule) for rule, _, _ in rows]) + 2
    print(f"{'rule':<{width}}{'system':<12}{'jobs':>8}{'core-h':>10}  note")
    for (rule, dim, N), (jobs, hours, extra) in sorted(rows.items()):
        note = SIZE_NOTE[extra]
        if unpriced.get((rule, dim, N)):
            note = f"{unpriced[(rule, dim, N)]} jobs not priced (no measurement)"
        print(f"{rule:<{width}}{dim + ' N' + str(N):<12}{jobs:>8}{hours:>10.1f}  {note}")
        total += hours
        small += hours if (dim == "3d" or N <= args.split) else 0.0
    print(f"total (per-run rules; figures and percolation are minutes): {total:.0f} core-hours")
    print(f"3D plus 2D N <= {args.split}: {small:.0f} core-hours")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
