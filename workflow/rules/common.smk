# Scene loading and validation, paths, and the target list of a scene.
import copy
import sys
from pathlib import Path

import yaml

from analysis.forces import methods as force_methods

SCENE_DIR = Path("workflow/scenes")
sys.path.insert(0, str(Path(workflow.basedir) / "workflow"))
import costs as cost_model                            # workflow/costs.py: the measured cost model
import scene as scene_model                           # workflow/scene.py: reading and checking a scene
import scheduling                                     # workflow/scheduling.py: one pending scheduler wake-up
from snakemake.scheduling.job_scheduler import JobScheduler

scheduling.coalesce(JobScheduler)


def _refuse(message):
    """A scene that cannot run: one line and exit 2, before Snakemake builds its DAG."""
    print(f"error: {message}", file=sys.stderr)
    sys.exit(2)


def _deep_update(base, extra):
    for key, value in extra.items():
        if isinstance(value, dict) and isinstance(base.get(key), dict):
            _deep_update(base[key], value)
        else:
            base[key] = value
    return base


try:     # the --configfile files as written: a repeated key, no `scene:` (Snakemake reads leniently)
    scene_model.check_files(workflow.overwrite_configfiles)
except scene_model.SceneError as err:
    _refuse(err)

# Plain `snakemake` runs the default scene; --config KEY=VALUE overrides apply on top.
# (No `configfile:` directive: Snakemake would merge it into every other scene.)
if "scene" not in config:
    _overrides = copy.deepcopy(dict(config))
    config.clear()
    config.update(_deep_update(yaml.safe_load((SCENE_DIR / "default.yaml").read_text()), _overrides))

# `--config phi=[0.600]` arrives as strings: read them as numbers (or fail below).
if isinstance(config.get("phi"), list):
    try:
        config["phi"] = [float(p) for p in config["phi"]]
    except ValueError as err:
        _refuse(f"--config phi: expected a list of numbers ({err})")

# figure -> (systems it is drawn for, scene sections it needs besides systems): the one
# table of figures, workflow/figures.yaml
FIGURES = yaml.safe_load((Path(workflow.basedir) / "workflow/figures.yaml").read_text())

# The one resolution of the scene (workflow/scene.py): validated in place against the
# schema, whose defaults it fills; costs and benchmarks read scenes through it too.
try:
    SPEC = scene_model.resolve(config, Path(workflow.basedir) / "workflow/schemas/scene.schema.yaml",
                               methods=force_methods.names(), figures=FIGURES)
except scene_model.SceneError as err:
    _refuse(err)
SCENE = SPEC.name
SYSTEMS = SPEC.systems
COSTS = cost_model.CostModel.load()
try:     # a plan no one means (a billion particles, 10^9 strain steps) stops here, priced
    scene_model.check_plan(
        config, SYSTEMS, lambda dim: SPEC.stage("aqs", dim),
        lambda: scene_model.simulation_hours(SYSTEMS, lambda stage, dim, N, phi: COSTS.seconds(
            stage, dim, N, phi, cost_model.units(SPEC, stage, dim))))
except scene_model.SceneError as err:
    _refuse(err)


def _transient_network_n():
    """Regex of the N wildcard of the runs whose network file is temporary (a further size
    with keep_networks: false).  Each alternative looks behind at "<dim>/N" in the run's
    path, so the pair (dim, N) decides and not N alone; "(?!)" matches nothing."""
    alternatives = [f"(?<={dim}/N){size['N']}" for dim, s in SYSTEMS.items()
                    for size in s.get("sizes", []) if not size.get("keep_networks", True)]
    return "|".join(alternatives) or "(?!)"


TRANSIENT_NETWORK_N = _transient_network_n()
INIT = SPEC.section("init")
AQS = SPEC.section("aqs")
CONTACTS = SPEC.section("contacts")
Z_HEADLINE = config["z_headline"]   # the Z convention of Fig. 1(a) and the Z = D + 1 strain
LAMMPS = config["lammps"]
STORAGE = SPEC.section("storage")
FORCES = config.get("forces")     # None: the scene solves no force balance
RIGIDITY = config.get("rigidity")  # None: no pebble game (2D systems only)
BACKBONE = config.get("backbone")  # None: no backbone (used only by the "backbone" figure)
# (their keys are LAMMPS variables of dem.lmp / dem_shear.lmp; `seeds` is not one)
DEM = {k: v for k, v in SPEC.section("dem").items() if k != "seeds"}
DEM_SHEAR = {k: v for k, v in config.get("dem_shear", {}).items() if k != "seeds"}
# the DEM shear rate (the scene's, or the template's own): the inertial number's rate
DEM_SHEAR_RATE = DEM_SHEAR.get("erate") or scene_model.template_default("dem_shear.lmp", "erate")
ENSEMBLE = SPEC.section("ensemble")
METHODS = SPEC.section("methods")
# z_windows: the paper's Z windows of Fig. 4(e)/(f) (SI S5, 3D phi = 0.61), beside the strain windows
DISTRIBUTIONS = SPEC.section("distributions")
OVERLAY = SPEC.section("overlay")
FORCE_NETWORK = SPEC.section("force_network")


def fmt_phi(phi):
    """Wildcard text of a density: three decimals (phi0.600), exactly."""
    text = f"{phi:.3f}"
    if abs(float(text) - phi) > 1e-12:
        raise ValueError(f"phi = {phi}: at most three decimals are supported")
    return text


# Run variants (results/<scene>@KEY=VALUE,...): the keys, their stages and the parser
# are workflow/variants.py's, shared with the cost model.
from variants import STAGES, VARIANT_KEYS, parse_variant  # noqa: E402


def stage_settings(scene_text, stage, dim=None):
    """The settings of a stage (init, aqs, contacts, forces) of the runs in
    results/<scene_text>: the scene's, with a run variant's keys (validated by the schema),
    and for system ``dim`` that system's own keys (workflow/scene.py, Scene.stage)."""
    return SPEC.variant(scene_text).stage(stage, dim)


def upstream(scene_text, stage):
    """The path segment of the run that holds a stage's output for this variant."""
    base, items = parse_variant(scene_text)
    keep = STAGES[:STAGES.index(stage) + 1]
    kept = [f"{k}={v}" for k, v in items if VARIANT_KEYS[k] in keep]
    return base + ("@" + ",".join(kept) if kept else "")


def variant_run(w, stage):
    """RUN of wildcards ``w`` with the scene segment of ``stage``'s output."""
    scene = upstream(w.scene, stage)
    return RUN.format(scene=scene, dim=w.dim, N=w.N, phi=w.phi, seed=w.seed)


wildcard_constraints:
    scene=r"[A-Za-z0-9_-]+(@[a-z_]+=[^/@,]+(,[a-z_]+=[^/@,]+)*)?",
    dim=r"2d|3d",
    N=r"\d+",
    phi=r"0\.\d{3}",
    seed=r"\d+",
    mu=r"inf|\d+(\.\d+)?(e[+-]?\d+)?",


RUN = "results/{scene}/{dim}/N{N}/phi{phi}/seed{seed}"
# init.compression: per_seed: one compression per seed and size, its snapshots in
# COMPRESSION (phi<phi>.data), its log and benchmark beside them in COMPRESSION_FILES
COMPRESSION_FILES = "results/{scene}/{dim}/N{N}/compression"
COMPRESSION = COMPRESSION_FILES + "/seed{seed}"


def compression_densities(dim):
    """The densities a per-seed compression of system ``dim`` passes (wildcard text,
    ascending): the system's own, shared by its further sizes."""
    return [fmt_phi(p) for p in sorted(set(SYSTEMS[dim]["phi"]))]


# Per-analysis sample counts: an analysis section's `seeds` limits that analysis (and the
# figures made from it) to some of each system's seeds: a count n (the first n seeds, all
# of them when a system has fewer), a list, or either per system ({2d: 5, 3d: [1, 2]});
# default every seed.  The paper's 2D BCM curves average 5 configurations where its
# percolation uses 300.
ANALYSES = ("forces", "backbone", "ensemble", "methods", "dem", "dem_shear", "rigidity")


def section_seeds(section, dim):
    """The seeds of system ``dim`` that analysis ``section`` runs on (None: all)."""
    seeds = list(SYSTEMS[dim]["seeds"])
    want = (config.get(section) or {}).get("seeds") if section else None
    if isinstance(want, dict):
        want = want.get(dim)
    if want is None:
        return seeds
    if isinstance(want, int):
        return seeds[:want]
    missing = [x for x in want if x not in seeds]
    if missing:
        _refuse(f"scene {SCENE}: {section}.seeds {want}: seeds {missing} are not among the "
                f"{dim} system's seeds {seeds}")
    return [x for x in seeds if x in want]


def runs(dim, section=None):
    """(N, phi-text, seed) of the runs of one system of the scene (of one analysis section:
    the seeds it runs on)."""
    s = SYSTEMS.get(dim)
    if s is None:
        return []
    seeds = section_seeds(section, dim)
    return [(s["N"], fmt_phi(p), seed) for p in s["phi"] for seed in seeds]


SIZE_ANALYSES = ("forces", "rigidity")   # the analyses a further size runs (sizes[].<analysis>)


def size_seeds(dim, size, section=None):
    """The seeds of a further size (an entry of the system's ``sizes``) that analysis
    ``section`` runs on: the entry's own count or list (0: none), default all its seeds."""
    seeds = list(size["seeds"])
    want = size.get(section) if section else None
    if want is None:
        return seeds
    if isinstance(want, int):
        return seeds[:want]
    missing = [x for x in want if x not in seeds]
    if missing:
        _refuse(f"scene {SCENE}: systems.{dim}.sizes (N = {size['N']}).{section} {want}: seeds "
                f"{missing} are not among that size's seeds {seeds}")
    return [x for x in seeds if x in want]


def size_runs(dim, section=None):
    """(N, phi-text, seed) of the runs of a system's further sizes (its ``sizes`` key), of
    one analysis when ``section`` is given: the per-run stages run on them, the figures do
    not read them."""
    s = SYSTEMS.get(dim)
    if s is None:
        return []
    return [(size["N"], fmt_phi(p), seed) for size in s.get("sizes", [])
            for p in s["phi"] for seed in size_seeds(dim, size, section)]


def aqs_of(w):
    """The AQS settings of a figure's system (wildcards with scene and dim)."""
    return stage_settings(w.scene, "aqs", w.dim)


def run_files(dim, name, scene=None, section=None):
    return [RUN.format(scene=scene or SCENE, dim=dim, N=N, phi=p, seed=seed) + "/" + name
            for N, p, seed in runs(dim, section)]


def _check_section_seeds():
    for dim in SYSTEMS:
        for section in ANALYSES:
            section_seeds(section, dim)               # raises on seeds the system lacks
        for size in SYSTEMS[dim].get("sizes", []):
            for section in SIZE_ANALYSES:
                size_seeds(dim, size, section)
        subsets = [("backbone", "forces")]            # the backbone figure compares with BCM
        if dim == "2d" and RIGIDITY:
            subsets.append(("backbone", "rigidity"))  # ... and with the pebble game
        for part, whole in subsets:
            if config.get(part) and config.get(whole):
                extra = set(section_seeds(part, dim)) - set(section_seeds(whole, dim))
                if extra:
                    _refuse(f"scene {SCENE}: {part} runs on {dim} seeds {sorted(extra)} that "
                            f"{whole} does not: {part}.seeds must be among {whole}.seeds")


# Per-job runtime (minutes) and memory (MB) for a cluster executor, from the measured cost
# model (workflow/costs.py, table workflow/costs.yaml): scaled with the job's N, density and
# work, doubled at each retry.  A local run does not use them.  Where the model has no
# measurement for a stage and system, the SLURM profile's default (60 min, 2000 MB).
UNMEASURED = {"runtime": 60, "mem_mb": 2000}


def lammps_ranks(w):
    """MPI ranks of a LAMMPS job (wildcards ``w``): lammps.mpi_ranks, or one rank per
    lammps.atoms_per_rank particles up to it (workflow/costs.py)."""
    return cost_model.lammps_ranks(LAMMPS, w.N)


def lammps_job(rule):
    """{runtime, mem_mb, tasks, mpi} of a LAMMPS rule: its requests at its own rank count.
    `mpi` (only where ranks > 1: the executor refuses it with one task) tells the SLURM
    executor that the job starts its own ranks: it runs the job's command in the
    allocation as it is, instead of inside an `srun -n 1` step of one CPU."""
    def mpi(wildcards):
        return lammps_launch(wildcards).split()[0] if lammps_ranks(wildcards) > 1 else None

    return {**job_resources(rule, ranks=lammps_ranks), "tasks": lammps_ranks, "mpi": mpi}


# One node of the cluster: the `resources:` of the SLURM profile (or --resources); a local
# run has none.  Every per-run job is checked against it when its request is made, and
# every submission (a group too) once the DAG is built (`check_submissions_fit`).
NODE = {key: workflow.global_resources.get(key).value for key in cost_model.NODE_KEYS}


def job_resources(rule, ranks=None):
    """{runtime, mem_mb} of a per-run rule, as functions of each job's wildcards
    (``ranks``: a function of the wildcards, for the LAMMPS rules).  A first request
    larger than one node is refused; a retry's doubled time is capped at the node's."""
    def _request(w, attempt):
        stage = cost_model.STAGE[rule].format(**w)
        cpus = ranks(w) if ranks else 1
        scene = SPEC.variant(w.scene)
        phi = cost_model.job_density(scene, w.dim, dict(w.items()))
        runtime, mem_mb = cost_model.request(COSTS, scene, stage, w.dim, w.N, phi, attempt, cpus)
        if attempt == 1:
            excess = cost_model.oversized({"runtime": runtime, "mem_mb": mem_mb, "cpus_per_task": cpus}, NODE)
            if excess:
                raise ValueError(cost_model.oversize_message(f"rule {rule} ({_wildcard_text(w)})", excess))
        return runtime, mem_mb

    def runtime(wildcards, attempt):
        return _request(wildcards, attempt)[0] or UNMEASURED["runtime"] * attempt

    def mem_mb(wildcards, attempt):
        return _request(wildcards, attempt)[1] or UNMEASURED["mem_mb"]

    return {"runtime": runtime, "mem_mb": mem_mb}


def _wildcard_text(w):
    return ", ".join(f"{k}={v}" for k, v in w.items())


def check_submissions_fit():
    """Before the first submission (onstart): every job and group the executor will
    submit asks for no more than one node.  A group's time is the sum of its layers
    (Snakemake fits side by side what fits the node and runs the rest in series), so a
    group of jobs that each fit may not.  Uses the DAG Snakemake has built (its
    `get_job_group`); the cluster tests run this path."""
    if all(limit is None for limit in NODE.values()):
        return
    dag = workflow.dag
    problems, seen = [], set()
    for job in dag.needrun_jobs():
        group = dag.get_job_group(job)
        if group is None:
            what, asked = f"rule {job.rule.name} ({_wildcard_text(job.wildcards_dict)})", job.resources
        elif id(group) not in seen:
            seen.add(id(group))
            what, asked = f"group {group.groupid} ({len(group.jobs)} jobs)", group.resources
        else:
            continue
        cpus = (asked.get("tasks") or 1) * (asked.get("cpus_per_task") or 1)
        excess = cost_model.oversized({"runtime": asked.get("runtime"), "mem_mb": asked.get("mem_mb"),
                                       "cpus_per_task": cpus}, NODE)
        if excess:
            problems.append(cost_model.oversize_message(what, excess))
    if problems:
        more = f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""
        _refuse(problems[0] + more)


def lammps_launch(w):
    """The command that starts a LAMMPS job (wildcards ``w``): plain `lmp`, or under MPI
    with its ranks."""
    ranks = lammps_ranks(w)
    if ranks <= 1:
        return "lmp"
    return LAMMPS.get("launcher", "mpirun -np {ranks}").format(ranks=ranks) + " lmp"


def fmt_mu(mu):
    """Wildcard text of a friction coefficient: inf, or the shortest float text (1, 0.5)."""
    mu = float(mu)
    return "inf" if mu == float("inf") else f"{mu:g}"


def scene_mus(dim=None):
    """The friction coefficients (wildcard text) of the scene's force balance: of system
    ``dim`` (its own systems.<dim>.forces.mu, default the scene's), or of any system."""
    if not FORCES:
        return []
    if dim is None:
        return [mu for mu in (fmt_mu(m) for m in FORCES["mu"]) if any(mu in scene_mus(d) for d in SYSTEMS)]
    own = SYSTEMS[dim].get("forces", {}).get("mu") if dim in SYSTEMS else None
    mus = [fmt_mu(m) for m in FORCES["mu"]]
    if own is None:
        return mus
    extra = [fmt_mu(m) for m in own if fmt_mu(m) not in mus]
    if extra:
        _refuse(f"scene {SCENE}: systems.{dim}.forces.mu has {extra}, not in forces.mu {mus}")
    return [mu for mu in mus if mu in {fmt_mu(m) for m in own}]


def backbone_mus():
    return [fmt_mu(m) for m in BACKBONE["mu"]] if BACKBONE else []


def forces_files(dim, mu, scene, section="forces"):
    """Force files at one mu (which must be in the scene's forces) of the runs of a system
    that ``section`` runs on."""
    if mu not in scene_mus(dim):
        _refuse(f"scene {SCENE}: this figure needs mu = {mu} in the {dim} system's forces.mu "
                f"(has {scene_mus(dim)})")
    return run_files(dim, f"forces_mu{mu}.h5", scene, section)


def jamming_files(force_files, dim, scene):
    """The bisection file beside each force file (rule jamming: the BCM jamming strain to
    one AQS step), or [] where the scene's forces.bisect_jamming is false."""
    if not stage_settings(scene, "forces", dim)["bisect_jamming"]:
        return []
    return [f.replace("/forces_mu", "/jamming_mu") for f in force_files]


# Figure outputs: every PNG (and Table 1) is registered for `snakemake --report`.
FIG = "results/{scene}/figures/"
FIG_LOG = "results/{scene}/logs/figure_"
FIG_BENCH = "results/{scene}/benchmarks/figure_"


def fig_report(name, ext="png"):
    return report(FIG + name + "_{dim}." + ext, caption=f"../report/{name}.rst",
                  category="Figures" if ext == "png" else "Tables", subcategory="{dim}")


def phis_of(w, section=None):
    return [p for _, p, _ in runs(w.dim, section)]


def scene_targets():
    targets = []
    _check_section_seeds()
    for dim in SYSTEMS:
        for mu in scene_mus(dim):
            targets += run_files(dim, f"forces_mu{mu}.h5", section="forces")
            targets += jamming_files(run_files(dim, f"forces_mu{mu}.h5", section="forces"), dim, SCENE)
            targets += [RUN.format(scene=SCENE, dim=dim, N=N, phi=p, seed=seed) + f"/forces_mu{mu}.h5"
                        for N, p, seed in size_runs(dim, "forces")]
    for dim in SYSTEMS:
        targets += [RUN.format(scene=SCENE, dim=dim, N=N, phi=p, seed=seed) + "/series.csv"
                    for N, p, seed in size_runs(dim)]
    if RIGIDITY and "2d" in SYSTEMS:
        s = SYSTEMS["2d"]
        targets += [f"results/{SCENE}/2d/N{N}/phi{fmt_phi(p)}/percolation/thresholds.json"
                    for N in [s["N"]] + [size["N"] for size in s.get("sizes", [])] for p in s["phi"]
                    if percolation_seeds(N)]
    for fig in config["figures"]:
        entry = FIGURES[fig]
        missing = [n for n in entry["needs"] if not config.get(n)]
        if missing:
            _refuse(f"scene {SCENE}: the {fig} figure needs the scene section(s) {missing}")
        if not set(entry.get("needs_systems", [])) <= set(SYSTEMS):
            _refuse(f"scene {SCENE}: the {fig} figure needs a {' and a '.join(entry['needs_systems'])} system")
        drawn = [d for d in SYSTEMS if d in entry["systems"]]
        for section, mus in entry.get("needs_mu", {}).items():
            # a figure of the whole scene needs them in any system, a figure per system in each
            have = [backbone_mus()] if section == "backbone" else \
                [scene_mus()] if entry.get("once") else [scene_mus(d) for d in drawn]
            if not all(set(mus) <= set(h) for h in have):
                _refuse(f"scene {SCENE}: the {fig} figure needs mu = {' and '.join(mus)} in {section}.mu")
        for dim in drawn if "backbone_in_forces" in entry.get("mu_checks", []) else []:
            if not set(backbone_mus()) <= set(scene_mus(dim)):
                _refuse(f"scene {SCENE}: the {fig} figure compares with BCM at each backbone.mu "
                        f"{backbone_mus()}: each must be in the {dim} system's forces.mu {scene_mus(dim)}")
        if entry.get("once"):        # one figure or table for the whole scene
            targets += [f"results/{SCENE}/figures/{name}" for name in entry["targets"]]
            continue
        targets += [f"results/{SCENE}/figures/{fig}_{dim}.png" for dim in drawn]
        targets += [f"results/{SCENE}/figures/{name.format(dim=dim)}" for name in entry.get("per_system", [])
                    for dim in drawn]
    return targets
