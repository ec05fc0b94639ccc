"""The pipeline's cost model: seconds and memory of one per-run job, from measurement.

One job of stage s (a benchmark name: init, aqs, import, series, forces_muinf, rigidity,
...) of a system (dim) at size N and density phi is modelled as

    seconds = t_s(phi) * units * (N / N_ref) ** a_s         mem_mb = m0_s + m1_s * N

- units: the job's work (strain steps, frames solved x solutions, the fluid's MD steps;
  `units`).
- t_s(phi): the slowest CPU seconds per unit over the seeds measured at N_ref. It is taken at
  the measured density nearest at or above phi, as the cost rises with phi (AQS at 3D
  phi 0.627 is ~3x phi 0.61), or the densest one measured.
- a_s: measured between two sizes where a scene ran both, else the exponent the scaling
  benchmarks measured (`EXPONENT`; docs/performance.md).
- m0 + m1 N: a line through the peak memory (max_rss) at the sizes measured. With one
  size, m1 = m0 / N_ref: memory proportional to N, an upper estimate at large N.

`benchmarks/scene_cost.py --measure` writes the table (workflow/costs.yaml) from a
finished scene's benchmark files. The same table gives the SLURM profile's per-job
runtime and memory (`resources`) and scene_cost's estimate of a whole scene. Both read
it here, so the requests and the estimate cannot drift apart.
"""

import csv
import glob
import math
from collections import defaultdict
from pathlib import Path

import yaml

from scene import template_default

TABLE = Path(__file__).with_name("costs.yaml")

# The scaling benchmarks' exponents (docs/performance.md), used where no scene measured
# two sizes. AQS s/step N = 256 -> 2000: a = 1.04. Dual force balance: a = 1.2. The dense
# SVD of M (3D ensembles, the null-space method): a = 3. The direct method: a = 1.5. The
# pebble game and percolation: a = 1.1 (N = 2e3 -> 1e6). DEM per MD step: a = 1.
EXPONENT = {"init": 1.0, "compress": 1.0, "aqs": 1.04, "import": 1.0, "series": 1.0, "forces_muinf": 1.2,
            "forces_mu1": 1.2, "ensemble": 1.2, "forces_nullspace": 3.0, "forces_direct": 1.5,
            "rigidity": 1.1, "dem": 1.0, "dem_shear": 1.0, "backbone_muinf": 1.2, "backbone_mu1": 1.2,
            "jamming_muinf": 1.2, "jamming_mu1": 1.2}

# Snakemake rule -> its benchmark name (wildcards filled per job)
STAGE = {"lammps_init": "init", "lammps_compress": "compress", "lammps_aqs": "aqs", "import_network": "import",
         "import_network_transient": "import",
         "strain_series": "series", "contact_scan": "contact_scan", "forces": "forces_mu{mu}", "jamming": "jamming_mu{mu}",
         "forces_ensemble": "ensemble",
         "forces_method": "forces_{method}", "rigidity": "rigidity", "backbone": "backbone_mu{mu}",
         "lammps_dem": "dem", "lammps_dem_shear": "dem_shear"}

# A bisection frame lies next to the jamming strain, where force balance is slowest: it is
# priced as this many mean frames of its force job, the mean ratio measured over the
# default scene's 24 bisected runs x mu (median 1.8, mean 4.0, largest 14.8; the
# requests' 3x safety covers up to 12x; docs/performance.md, "The jamming strain, bisected").
BISECTION_FRAME_COST = 4

# The requests: 3x the model's CPU time (the slowest seed already; the rest is for I/O
# waits, which CPU time leaves out: the network import of a 3D N = 2000 run read its
# dumps for 104 s of wall time and 36 s of CPU time on shared cores), doubled again at each
# retry (the profile's `retries`); 1.5x the memory; a floor for startup and the scheduler.
RUNTIME_SAFETY = 3.0
MEMORY_SAFETY = 1.5
MIN_RUNTIME_MIN = 5
MIN_MEM_MB = 500
# LAMMPS jobs under MPI are charged as if they ran at half of ideal speed-up.  Measured
# at 2 ranks (benchmarks/mpi_efficiency.py, 2D phi 0.82): 0.92-0.99 at N = 2 * 10^4 and
# 1.13-1.19 at 10^5; the paper scene's 5 and 16 ranks are not measured, so the 0.5 stays
# (an upper estimate of MPI jobs' core-hours, up to 2x; a safe SLURM time request).
MPI_EFFICIENCY = 0.5


def lammps_ranks(lammps, N):
    """MPI ranks of one LAMMPS job of N particles: the scene's lammps.mpi_ranks, or with
    lammps.atoms_per_rank, ceil(N / atoms_per_rank) ranks, at least 1 and at most
    mpi_ranks (a small system on many ranks spends its time in communication)."""
    most = int(lammps["mpi_ranks"])
    per = lammps.get("atoms_per_rank")
    if not per:
        return most
    return max(1, min(most, math.ceil(int(N) / int(per))))


def core_seconds(secs, ranks):
    """Core-seconds of a job that takes ``secs`` CPU seconds on one core, run on
    ``ranks`` MPI ranks (ranks x wall time, at MPI_EFFICIENCY)."""
    return secs if ranks <= 1 else secs / MPI_EFFICIENCY


def n_frames(scene, dim):
    """Frames of one AQS run of system ``dim`` of the Scene ``scene`` (strain 0 included)."""
    a = scene.stage("aqs", dim)
    return int(round(a["gamma_max"] / a["dgamma"])) + 1


def n_selected(n, every, strain_min=None, dgamma=None):
    """How many of n frames `every:k` (and the last, from strain_min on) selects."""
    ks = sorted(set(range(0, n, every)) | {n - 1})
    if strain_min is not None:
        ks = [k for k in ks if k * dgamma >= strain_min - 1e-12]
    return len(ks)


def units(scene, stage, dim):
    """Work units of one job of ``stage`` in the Scene ``scene`` (None: no such job)."""
    n = n_frames(scene, dim)
    dg = scene.stage("aqs", dim)["dgamma"]
    f = scene.stage("forces", dim)
    if stage in ("init", "compress"):     # the fluid's MD steps (its cost; the quench: one minimisation)
        i = scene.stage("init", dim)
        if i["protocol"] != "fluid":
            return 1 if stage == "init" else None
        if i["compression"] == "per_seed":     # one compression per seed; each run holds
            return i["compress_steps"] if stage == "compress" else i["hold_steps"]
        return i["compress_steps"] + i["hold_steps"] if stage == "init" else None
    if stage in ("aqs", "import", "series"):
        return n
    if stage.startswith("forces_mu"):
        return n_selected(n, f["every"]) * f["solutions"] if f else None
    if stage.startswith("jamming_mu"):    # the bisection: at most ceil(log2 k) frames of the k-grid
        return (math.ceil(math.log2(f["every"])) * f["solutions"] * BISECTION_FRAME_COST
                if f and f["bisect_jamming"] else None)
    if stage.startswith("backbone_mu"):
        return n_selected(n, scene.section("backbone").get("every", 1))
    if stage == "ensemble":
        e = scene.section("ensemble")
        k = n_selected(n, e["every"], e["strain_min"], dg)
        return k if dim in e["null_space_dims"] else k * e["solutions"]   # the SVD dominates
    if stage in ("forces_nullspace", "forces_direct"):
        m = scene.section("methods")
        return n_selected(n, m["every"], m["strain_min"], dg)
    if stage == "rigidity":
        return n_selected(n, scene.section("rigidity").get("every", 1))
    if stage == "dem":      # the scene's, or the template's own default
        return scene.section("dem").get("relax") or template_default("dem.lmp", "relax")
    if stage == "dem_shear":
        shear = scene.section("dem_shear")
        return ((shear.get("gamma_max") or template_default("dem_shear.lmp", "gamma_max"))
                / (shear.get("erate") or template_default("dem_shear.lmp", "erate")))
    return None


def job_density(scene, dim, wildcards):
    """The density a job is priced at: its run's, or for a per-seed compression (no phi
    wildcard) the densest of its system, where it ends."""
    phi = wildcards.get("phi")
    return phi if phi is not None else max(scene.systems[dim]["phi"])


def _cpu_and_rss(path):
    """(CPU seconds, max_rss MB) of one Snakemake benchmark file: CPU seconds where
    measured, the job's work, not the time it waited for a core (a run paused or sharing
    its cores counts the wait in its wall time `s`)."""
    with open(path) as fh:
        row = next(csv.DictReader(fh, delimiter="\t"))
    rss = float(row["max_rss"]) if row.get("max_rss") not in (None, "", "-", "NA") else math.nan
    cpu = row.get("cpu_time")
    return (float(cpu) if cpu not in (None, "", "-", "NA") and float(cpu) > 0 else float(row["s"])), rss


def benchmark_rows(results):
    """[(stage, dim, N, phi, CPU seconds, max_rss MB)] of every per-run benchmark file under a
    scene's results directory (results/<scene>/<dim>/N*/phi*/seed*/benchmarks/*.tsv)."""
    out = []
    for path in sorted(glob.glob(f"{results}/*/N*/phi*/seed*/benchmarks/*.tsv")):
        p = Path(path)
        out.append((p.stem, p.parts[-6], int(p.parts[-5][1:]), float(p.parts[-4][3:]), *_cpu_and_rss(p)))
    # the per-seed compressions (results/<scene>/<dim>/N*/compression/benchmarks/seed*.tsv),
    # at the densest run of their size: the density they compress to
    for path in sorted(glob.glob(f"{results}/*/N*/compression/benchmarks/seed*.tsv")):
        p = Path(path)
        densest = max((float(q.name[3:]) for q in p.parents[2].glob("phi*")), default=math.nan)
        out.append(("compress", p.parts[-5], int(p.parts[-4][1:]), densest, *_cpu_and_rss(p)))
    return out


def _per_unit(results, scene):
    """{(stage, dim): [(N, phi, CPU seconds per unit, max_rss MB)]} of a finished scene."""
    groups = defaultdict(list)
    for stage, dim, N, phi, secs, rss in benchmark_rows(results):
        u = units(scene, stage, dim) if dim in scene.systems else None
        if u:
            groups[(stage, dim)].append((N, phi, secs / u, rss))
    return groups


def size_exponents(results, scene):
    """{(stage, dim): (a, smallest N, largest N, [m0, m1])} where a finished scene ran a
    stage at two or more sizes: t ~ N^a between the slowest seed per unit at its smallest
    and its largest N, at the densities both have (a finite-size series: one density), and
    the peak memory's line m0 + m1 N through those two sizes."""
    out = {}
    for key, rows in _per_unit(results, scene).items():
        sizes = sorted({N for N, _, _, _ in rows})
        if len(sizes) < 2:
            continue
        lo, hi = sizes[0], sizes[-1]
        common = {p for N, p, _, _ in rows if N == lo} & {p for N, p, _, _ in rows if N == hi}
        t_lo = max((t for N, p, t, _ in rows if N == lo and p in common), default=0)
        t_hi = max((t for N, p, t, _ in rows if N == hi and p in common), default=0)
        if t_lo > 0 and t_hi > 0:
            peak_lo = max(r for N, _, _, r in rows if N == lo)
            peak_hi = max(r for N, _, _, r in rows if N == hi)
            m1 = max((peak_hi - peak_lo) / (hi - lo), 0.0)
            out[key] = (round(math.log(t_hi / t_lo) / math.log(hi / lo), 3), lo, hi,
                        [round(max(peak_hi - m1 * hi, 0.0), 1), float(f"{m1:.4g}")])
    return out


def measure(results, scene, exponents=None):
    """The cost table (the content of workflow/costs.yaml) from a finished scene; with
    ``exponents`` ({(stage, dim): (a, N_lo, N_hi, [m0, m1])} of `size_exponents`: another
    scene's series of sizes), those exponents and memory lines replace the one-size
    defaults, and the entry says so (exponent_sizes)."""
    groups = _per_unit(results, scene)
    table = {}
    for (stage, dim), rows in sorted(groups.items()):
        sizes = sorted({N for N, _, _, _ in rows})
        ref = sizes[-1]
        per_phi = defaultdict(float)
        for N, phi, t, _ in rows:
            if N == ref:
                per_phi[round(phi, 4)] = max(per_phi[round(phi, 4)], t)
        a, measured_a = EXPONENT.get(stage, 1.0), False
        if len(sizes) >= 2:                      # the slowest per unit at each size, as t_s
            lo = max(t for N, _, t, _ in rows if N == sizes[0])
            hi = max(per_phi.values())
            if lo > 0 and hi > 0:
                a, measured_a = math.log(hi / lo) / math.log(ref / sizes[0]), True
        peak = {N: max(r for n, _, _, r in rows if n == N) for N in sizes}
        if len(sizes) >= 2 and peak[ref] > peak[sizes[0]]:
            m1 = (peak[ref] - peak[sizes[0]]) / (ref - sizes[0])
            m0 = peak[ref] - m1 * ref
        else:
            m0, m1 = peak[ref] / 2, peak[ref] / 2 / ref
        entry = {"N_ref": ref, "jobs": len(rows), "exponent": round(a, 3), "exponent_measured": measured_a}
        if not measured_a and exponents and (stage, dim) in exponents:   # and its memory line
            a, lo, hi, (m0, m1) = exponents[(stage, dim)]
            entry.update(exponent=a, exponent_measured=True, exponent_sizes=[lo, hi])
        table.setdefault(stage, {})[dim] = {
            **entry,
            "seconds_per_unit": {float(p): float(f"{t:.4g}") for p, t in sorted(per_phi.items())},
            "mem_mb": [round(m0, 1), float(f"{m1:.4g}")]}
    return table


def scene_of_run(scene, results):
    """The Scene as run in ``results`` (results/<scene>[@KEY=VALUE,...]): its run variant
    applied (Scene.variant), so that `units` counts the work of that run's jobs."""
    return scene.variant(Path(results).name)


def rescale(table, runs):
    """The cost table with its N exponents and memory lines re-measured against runs at a
    larger N: ``runs`` [(results directory, scene dict)] of finished runs (a variant's
    directory counts the variant's work). For each stage and system the runs have above the
    table's N_ref, at a density the table measured, a = log(t / t_ref) / log(N / N_ref)
    between the table's time per unit and the runs' slowest at their largest N, and the
    memory line goes through the table's m(N_ref) and the runs' peak there. The rest of
    the table is kept. Returns (table, {(stage, dim): (old exponent, new exponent, N)})."""
    out = {stage: {dim: dict(e) for dim, e in by_dim.items()} for stage, by_dim in table.items()}
    groups = defaultdict(list)
    for results, scene in runs:
        for key, rows in _per_unit(results, scene_of_run(scene, results)).items():
            groups[key].extend(rows)
    changed = {}
    for (stage, dim), rows in sorted(groups.items()):
        e = out.get(stage, {}).get(dim)
        if e is None:
            continue
        ref_phis = {round(float(p), 4): t for p, t in e["seconds_per_unit"].items()}
        rows = [r for r in rows if r[0] > e["N_ref"] and round(r[1], 4) in ref_phis]
        if not rows:
            continue
        N = max(r[0] for r in rows)
        at = [(phi, t, rss) for n, phi, t, rss in rows if n == N]
        phi = max(p for p, _, _ in at)                # one density: a size series has one
        t = max(t for p, t, _ in at if p == phi)
        if not (t > 0 and ref_phis[round(phi, 4)] > 0):
            continue                                  # a zero time has no exponent
        a = round(math.log(t / ref_phis[round(phi, 4)]) / math.log(N / e["N_ref"]), 3)
        m0, m1 = e["mem_mb"]
        m_ref, peak = m0 + m1 * e["N_ref"], max(r for _, _, r in at)
        if math.isfinite(peak):
            m1 = max((peak - m_ref) / (N - e["N_ref"]), 0.0)
            e["mem_mb"] = [round(max(peak - m1 * N, 0.0), 1), float(f"{m1:.4g}")]
        changed[(stage, dim)] = (e["exponent"], a, N)
        e.update(exponent=a, exponent_measured=True, exponent_sizes=[e["N_ref"], N])
    return out, changed


class CostModel:
    """The table of `measure` as predictions: ``seconds`` and ``mem_mb`` of one job."""

    def __init__(self, table):
        self.table = table or {}

    @classmethod
    def load(cls, path=TABLE):
        path = Path(path)
        return cls(yaml.safe_load(path.read_text())["stages"] if path.exists() else {})

    def entry(self, stage, dim):
        """The table's entry; the bisection's, until measured, is its force balance's (the
        same solver on frames of the same run, per frame solved)."""
        e = self.table.get(stage, {}).get(dim)
        if e is None and stage.startswith("jamming_mu"):
            return self.entry(stage.replace("jamming_mu", "forces_mu"), dim)
        if e is None and stage == "compress":      # the same MD, per step, as the initial state's
            return self.entry("init", dim)
        return e

    def seconds(self, stage, dim, N, phi, n_units):
        """Predicted seconds of one job on one core (None: not measured)."""
        e = self.entry(stage, dim)
        if e is None or not n_units:
            return None
        phis = sorted(e["seconds_per_unit"])
        at = next((p for p in phis if p >= float(phi) - 1e-9), phis[-1])
        return e["seconds_per_unit"][at] * n_units * (int(N) / e["N_ref"]) ** e["exponent"]

    def mem_mb(self, stage, dim, N):
        e = self.entry(stage, dim)
        if e is None:
            return None
        m0, m1 = e["mem_mb"]
        return max(m0 + m1 * int(N), 1.0)


def request(model, scene, stage, dim, N, phi, attempt=1, ranks=1):
    """(runtime minutes, mem_mb) to ask a scheduler for one job (None where not measured)."""
    secs = model.seconds(stage, dim, N, phi, units(scene, stage, dim))
    mem = model.mem_mb(stage, dim, N)
    runtime = None
    if secs is not None:
        secs = core_seconds(secs, ranks) / ranks          # wall time
        runtime = max(MIN_RUNTIME_MIN, math.ceil(RUNTIME_SAFETY * secs / 60 * 2 ** (attempt - 1)))
    if mem is not None and ranks > 1:           # each rank carries the base, the particles split
        m0, _ = model.entry(stage, dim)["mem_mb"]
        mem += m0 * (ranks - 1)
    memory = None if mem is None else max(MIN_MEM_MB, math.ceil(MEMORY_SAFETY * mem))
    return runtime, memory


# One node of the cluster, as the SLURM profile declares it (its `resources:`, which
# Snakemake also uses to fit a group's jobs side by side): no submission may ask for more.
# Snakemake itself would cap a larger request at these limits without a word (a 92 GB job
# asking for 64 GB), and SLURM leaves a request beyond its partition pending for ever.
NODE_KEYS = {"runtime": "minutes", "mem_mb": "MB", "cpus_per_task": "CPUs"}


def oversized(asked, node):
    """What a submission asks beyond one node: [(key, asked, limit)] for each key of
    NODE_KEYS that ``node`` limits (None: no limit) and ``asked`` exceeds."""
    return [(key, asked[key], node[key]) for key in NODE_KEYS
            if node.get(key) is not None and asked.get(key) is not None and asked[key] > node[key]]


def oversize_message(what, excess):
    """One line: a submission (``what``: rule and wildcards, or a group) and its excess."""
    parts = "; ".join(f"{key}={value} {NODE_KEYS[key]}, one node has {limit}" for key, value, limit in excess)
    return (f"{what} asks for more than one node: {parts} (the SLURM profile's `resources:`). "
            f"Raise them where the partition allows (profiles/slurm/config.yaml, or "
            f"--resources KEY=VALUE), or make the job smaller (N, lammps.atoms_per_rank, "
            f"the profile's group-components)")
