"""LAMMPS settings for large 2D systems, side by side: the AQS minimisation with the
templates as they are against one changed line each (neighbour skin, bin size, atom
sorting, the minimiser's line search: LAMMPS's default quadratic against backtrack and
forcezero), on the same initial state, interleaved.

    python benchmarks/lammps_settings.py                       # N = 20 000, ~15 min
    python benchmarks/lammps_settings.py --N 2000 --steps 2    # a smoke run

The templates in lammps_inputs/ are not touched: each variant is a patched copy of
aqs.lmp / minimize.lmp in a temporary folder (a changed template would make every
finished scene rerun).  One initial state (the compressed fluid of init_fluid.lmp with
--md-steps MD steps and the O(N) insertion; so short a compression leaves a contact-rich
state, so each strain step has a real minimisation; at phi 0.85 its own minimisation
takes longer than the whole benchmark), then --steps AQS steps of dgamma = 1e-3 per variant, the
variants in turn, --repeats rounds.  Per variant: CPU seconds per minimiser iteration
and per strain step (medians over rounds; CPU time, not wall time, so a busy machine
slows every variant alike), each as a ratio to the templates as they are, iterations per
step, neighbour-list builds during the minimisations (LAMMPS also rebuilds the list at
each minimisation's start, which it does not count), and whether the run is the same run: the largest relative difference of the last
step's energy and of its shear stress from the templates' run (a setting that only
changes how forces are summed moves them in the last bits, which the minimisation can
amplify; a different line search is a different minimisation).
"""

import argparse
import json
import resource
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
WRAP = ROOT / "workflow/scripts/run_lammps.py"
T = ROOT / "lammps_inputs"

SKIN_LINE = "neighbor        0.3 bin"
NEIGH_LINE = "neigh_modify    every 1 delay 0 check yes"
SORT_LINE = "atom_modify     map array sort 0 0.0"
MIN_STYLE_LINE = "min_style       ${min_style}"

# name -> {template: (line as it is, line instead)}
VARIANTS = {
    "as is (skin 0.3, no sort)": {},
    "skin 0.1": {"aqs.lmp": (SKIN_LINE, "neighbor        0.1 bin")},
    "skin 0.2": {"aqs.lmp": (SKIN_LINE, "neighbor        0.2 bin")},
    "skin 0.5": {"aqs.lmp": (SKIN_LINE, "neighbor        0.5 bin")},
    "bins of the full cutoff": {"aqs.lmp": (NEIGH_LINE, NEIGH_LINE + " binsize 1.7")},
    "sort every 1000 steps": {"aqs.lmp": (SORT_LINE, "atom_modify     map array sort 1000 0.0")},
    # LAMMPS's default line search is quadratic
    "line search backtrack": {"minimize.lmp": (MIN_STYLE_LINE, MIN_STYLE_LINE + "\nmin_modify      line backtrack")},
    "line search forcezero": {"minimize.lmp": (MIN_STYLE_LINE, MIN_STYLE_LINE + "\nmin_modify      line forcezero")},
}


def patched(folder, changes):
    """Copies of aqs.lmp and minimize.lmp in ``folder`` with ``changes`` applied; each
    changed line must be in the template exactly once (else the benchmark is stale)."""
    folder.mkdir(parents=True)
    for name in ("aqs.lmp", "minimize.lmp"):
        text = (T / name).read_text()
        if name in changes:
            old, new = changes[name]
            if text.count(old) != 1:
                raise SystemExit(f"lammps_settings: {T / name} has {text.count(old)} lines '{old}', expected 1")
            text = text.replace(old, new)
        (folder / name).write_text(text)
    return folder / "aqs.lmp", folder / "minimize.lmp"


def run(cmd, log):
    """Run ``cmd``; the CPU seconds (user + system) of it and its children."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    with open(log, "w") as fh:
        r = subprocess.run(cmd, stdout=fh, stderr=subprocess.STDOUT)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if r.returncode != 0:
        raise SystemExit(f"lammps_settings: {' '.join(map(str, cmd[:6]))} ... failed (exit {r.returncode}); see {log}")
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def lammps(outdir, outputs, template, minimize, *args, ranks=1):
    launch = "lmp" if ranks <= 1 else f"mpirun -np {ranks} lmp"
    return [sys.executable, str(WRAP), "--log", str(outdir / "lammps.log"), "--outdir", str(outdir),
            "--outputs", *outputs, "--launch", launch, "--", "-in", str(template),
            "-var", "minimize", str(minimize), "-var", "dim", "2", "-var", "min_style", "cg",
            "-var", "ftol", "1e-12", "-var", "epp_tol", "1e-16", "-var", "maxiter", "1000000",
            "-var", "allow_unconverged", "0", *map(str, args)]


def last_frame(out):
    """(positions by id, set of contacts) of a run's last AQS frame, the contacts by the
    scenes' gap rule (h_c = 1e-5: below jamming which pairs overlap is where the
    minimiser stopped, and the gap rule is what the analysis reads)."""
    from analysis.io.lammps_dump import import_lammps
    frame = import_lammps(out / "atoms.dump", out / "contacts.dump", out / "steps.txt", 2, gap=1e-5).frames[-1]
    return frame, {tuple(sorted(c)) for c in frame.contacts.tolist()}


def drift(run, base):
    """How far a run's last frame is from the templates' run: the median and largest
    displacement between them (in small-disc diameters; the box is the same, the affine
    steps being the same) and the fraction of contacts in one and not the other."""
    from analysis.io.geometry import minimum_image
    (f, c), (f0, c0) = run, base
    d = np.linalg.norm(minimum_image(f.position - f0.position, f0.box_lengths, f0.box_tilt), axis=1)
    return float(np.median(d)), float(d.max()), len(c ^ c0) / max(len(c | c0), 1)


def neighbour_builds(log):
    return sum(int(line.split("=")[1]) for line in Path(log).read_text().splitlines()
               if line.startswith("Neighbor list builds ="))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--N", type=int, default=20000)
    ap.add_argument("--phi", type=float, default=0.82, help="2D density (default 0.82, the finite-size scene's)")
    ap.add_argument("--md-steps", type=int, default=2000, help="MD steps of the initial state (default 2000)")
    ap.add_argument("--steps", type=int, default=5, help="AQS steps per variant (default 5)")
    ap.add_argument("--repeats", type=int, default=2, help="rounds over the variants (default 2)")
    ap.add_argument("--json", help="also write the numbers here")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        init = work / "init"
        init.mkdir()
        hold = max(args.md_steps // 9, 1)
        run(lammps(init, ["init.data"], T / "init_fluid.lmp", T / "minimize.lmp", "-var", "insertion", "relax",
                   "-var", "phi_start", 0.4, "-var", "temperature", 1e-5, "-var", "damping", 1.0,
                   "-var", "timestep", 0.05, "-var", "compress_steps", args.md_steps - hold, "-var", "hold_steps", hold,
                   "-var", "N", args.N, "-var", "phi", args.phi, "-var", "seed", 1), init / "init.log")
        base = next(iter(VARIANTS))                   # the templates as they are, first in each round
        templates = {name: patched(work / f"templates{i}", changes) for i, (name, changes) in enumerate(VARIANTS.items())}
        cpu = {name: [] for name in VARIANTS}          # CPU seconds per iteration, per round
        cpu_step = {name: [] for name in VARIANTS}     # ... per strain step
        last = {}
        for r in range(args.repeats):
            for i, name in enumerate(VARIANTS):
                out = work / f"v{i}r{r}"
                out.mkdir()
                aqs, minimize = templates[name]
                secs = run(lammps(out, ["atoms.dump", "contacts.dump", "steps.txt"], aqs, minimize,
                                  "-var", "data", init / "init.data", "-var", "dgamma", 1e-3,
                                  "-var", "gamma_max", 1e-3 * args.steps), out / "run.log")
                steps = np.loadtxt(out / "steps.txt", comments="#", ndmin=2)
                iterations = int(steps[:, 12].sum())
                cpu[name].append(secs / iterations)
                cpu_step[name].append(secs / args.steps)
                frame = last_frame(out)
                if name == base:
                    base_frame = frame
                median_dx, max_dx, contacts_differ = drift(frame, base_frame)
                last[name] = {"iterations_per_step": float(steps[1:, 12].mean()),
                              "neighbour_builds": neighbour_builds(out / "lammps.log"),
                              "median_displacement": median_dx, "max_displacement": max_dx,
                              "contacts_differ": contacts_differ}
                print(json.dumps({"variant": name, "round": r, "cpu_s": round(secs, 2), "iterations": iterations}),
                      flush=True)
    rows = []
    print(f"\nN = {args.N}, phi = {args.phi}, {args.steps} AQS steps of 1e-3, {args.repeats} rounds, 1 rank")
    print(f"{'variant':<28}{'ms CPU/iteration':>17}{'ratio':>7}{'s CPU/step':>11}{'ratio':>7}{'iter/step':>10}{'nbr builds':>11}"
          f"{'median dx':>10}{'max dx':>9}{'contacts differ':>16}")
    for name in VARIANTS:
        per = statistics.median(cpu[name]) * 1e3
        ratio = per / (statistics.median(cpu[base]) * 1e3)
        v = last[name]
        per_step = statistics.median(cpu_step[name])
        step_ratio = per_step / statistics.median(cpu_step[base])
        rows.append({"variant": name, "ms_cpu_per_iteration": per, "ratio": ratio, "s_cpu_per_step": per_step,
                     "step_ratio": step_ratio, **v})
        print(f"{name:<28}{per:>17.3f}{ratio:>7.2f}{per_step:>11.2f}{step_ratio:>7.2f}{v['iterations_per_step']:>10.0f}{v['neighbour_builds']:>11d}"
              f"{v['median_displacement']:>10.1e}{v['max_displacement']:>9.1e}{v['contacts_differ']:>16.1e}")
    if args.json:
        Path(args.json).write_text(json.dumps({"args": vars(args), "rows": rows}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
