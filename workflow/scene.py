"""A scene, read and checked before Snakemake builds its DAG: the files given with
--configfile read strictly, the scene validated against workflow/schemas/scene.schema.yaml
(its defaults filled in, as Snakemake's own validator does), and its plan checked for
sanity.  Every refusal is one line (what, where, which key): :class:`SceneError`.

Bounds on the plan (each names the scene key that lifts it):

* an AQS run of more than ``MAX_STEPS`` strain steps (gamma_max / dgamma), a system of
  more than ``MAX_N`` particles (the paper's largest, 2D rigidity at 10^6), more than
  ``MAX_RANKS`` MPI ranks per LAMMPS run, or more than ``MAX_RUNS`` runs (density x seed x
  size): refused with the estimated cost unless ``allow_large: true``;
* a density at or above the system's isotropic jamming density (``PHI_J``): such a
  packing is jammed before any shear, so there is no shear jamming to see; refused unless
  ``allow_jammed: true``;
* gamma_max below one strain step, and more force solutions per frame than the force
  balance allows (analysis.forces.ensemble.MAX_SOLUTIONS): always refused.
"""

import copy
import functools
import math
import re
from pathlib import Path

import yaml

from analysis.io.checks import parse_value

MAX_STEPS = 100_000        # the paper: 2 000 (dgamma 5e-4 to strain 1)
MAX_N = 1_000_000          # the paper's largest system (2D, rigidity percolation)
MAX_RANKS = 1024
MAX_RUNS = 10_000
# isotropic (random close packing) jamming densities of the two systems, O'Hern et al.,
# PRE 68, 011306 (2003): monodisperse spheres 0.639, 50:50 discs of diameter ratio 1.4 0.842
PHI_J = {"3d": 0.639, "2d": 0.842}


class SceneError(ValueError):
    """A scene that cannot run: one line naming the file or the key."""


class _StrictLoader(yaml.SafeLoader):
    """YAML where a key given twice in one mapping is an error (PyYAML keeps the last)."""


def _mapping(loader, node, deep=False):
    seen = {}
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in seen:
            raise SceneError(f"{loader.name}: line {key_node.start_mark.line + 1}: key {key!r} is given "
                             f"twice (also on line {seen[key]}); YAML would keep the last silently")
        seen[key] = key_node.start_mark.line + 1
    return loader.construct_mapping(node, deep=deep)


_StrictLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _mapping)


def read_scene_file(path):
    """A scene file's mapping, read strictly: a repeated key, a file that is not a YAML
    mapping, or one without ``scene:`` is refused."""
    try:
        text = Path(path).read_text()
    except (OSError, UnicodeDecodeError) as err:
        raise SceneError(f"{path}: cannot read the scene ({getattr(err, 'strerror', None) or err})") from None
    try:
        loader = _StrictLoader(text)
        loader.name = str(path)
        try:
            data = loader.get_single_data()
        finally:
            loader.dispose()
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f"line {mark.line + 1}: " if mark else ""
        raise SceneError(f"{path}: {where}not valid YAML ({getattr(err, 'problem', None) or err})") from None
    if not isinstance(data, dict):
        raise SceneError(f"{path}: a scene is a YAML mapping (scene: NAME, systems: ..., ...); "
                         f"found {type(data).__name__}")
    if "scene" not in data:
        raise SceneError(f"{path}: no 'scene:' key: a scene file names itself (scene: NAME; outputs go "
                         f"to results/NAME/) and is not merged into the default scene")
    return data


def check_files(paths):
    """Every --configfile read strictly (Snakemake reads them leniently)."""
    for path in paths:
        read_scene_file(path)


def _with_defaults(validator_class):
    """The validator that fills each missing property's schema default, as Snakemake's
    ``validate`` does (the jsonschema FAQ's recipe)."""
    from jsonschema import validators

    check_properties = validator_class.VALIDATORS["properties"]

    def properties(validator, props, instance, schema):
        if isinstance(instance, dict):
            for name, sub in props.items():
                if "default" in sub:      # a copy: a filled-in list or mapping is the scene's own
                    instance.setdefault(name, copy.deepcopy(sub["default"]))
        yield from check_properties(validator, props, instance, schema)

    return validators.extend(validator_class, {"properties": properties})


@functools.lru_cache(maxsize=4)
def _validator(schema_path):
    from jsonschema import Draft202012Validator
    return _with_defaults(Draft202012Validator)(yaml.safe_load(Path(schema_path).read_text()))


def validate(config, schema_path):
    """Validate ``config`` in place (defaults filled in); the first error as one line."""
    from jsonschema.exceptions import best_match

    error = best_match(_validator(str(schema_path)).iter_errors(config))
    if error is None:
        return config
    where = ".".join(str(p) for p in error.absolute_path) or "top level"
    message = error.message
    if error.validator == "additionalProperties":
        message = f"{message} (the keys a scene may have: {Path(schema_path).name})"
    if len(message) > 240:
        message = message[:240] + " ..."
    raise SceneError(f"scene {config.get('scene')}: {where}: {message}")


def _n_seeds(seeds):
    """How many seeds: a list, or a count (JSON Schema takes 5.0 as the integer 5)."""
    return int(seeds) if isinstance(seeds, (int, float)) else len(seeds)


def seed_list(seeds, config, where):
    """A system's seeds as a list (a count n: 1..n), refused above MAX_RUNS before the
    list is made (``seeds: 1e12`` must not fill the memory)."""
    n = _n_seeds(seeds)
    if n > MAX_RUNS and not config.get("allow_large", False):
        raise SceneError(f"scene {config['scene']}: {where}: {n:,} seeds, above {MAX_RUNS:,} runs: "
                         f"set allow_large: true if this is meant")
    return list(range(1, n + 1)) if isinstance(seeds, (int, float)) else list(seeds)


def _runs(systems):
    """(dim, N, number of runs) per system size."""
    out = []
    for dim, s in systems.items():
        for size in [s, *s.get("sizes", [])]:
            n_phi = len(size.get("phi", s["phi"]))
            out.append((dim, int(size["N"]), n_phi * _n_seeds(size["seeds"])))
    return out


def check_plan(config, systems, aqs_of, simulation_hours):
    """Refuse a plan no one means (module docstring).  ``aqs_of(dim)``: the system's aqs
    settings; ``simulation_hours()``: the estimated core-hours of its LAMMPS runs."""
    name = config["scene"]
    large = config.get("allow_large", False)

    def cost():
        hours = simulation_hours()
        return "" if hours is None else f"; estimated {hours:,.3g} core-hours of simulation"

    def too_large(what, key):
        if not large:
            raise SceneError(f"scene {name}: {key}: {what}{cost()}: set allow_large: true if this is meant")

    for dim, s in systems.items():
        a = aqs_of(dim)
        if a["gamma_max"] < a["dgamma"]:
            raise SceneError(f"scene {name}: aqs: gamma_max = {a['gamma_max']:g} is below one strain step "
                             f"(dgamma = {a['dgamma']:g}): the run would have no sheared frame")
        steps = a["gamma_max"] / a["dgamma"]
        if steps > MAX_STEPS:
            too_large(f"{steps:,.0f} AQS steps per run ({dim}: gamma_max {a['gamma_max']:g} / dgamma "
                      f"{a['dgamma']:g}), above {MAX_STEPS:,}", "aqs.dgamma")
        jammed = [p for p in s["phi"] if p >= PHI_J[dim]]
        if jammed and not config.get("allow_jammed", False):
            raise SceneError(f"scene {name}: systems.{dim}.phi: {jammed[0]:g} is at or above the isotropic "
                             f"jamming density of the {dim} system ({PHI_J[dim]}): jammed before any shear "
                             f"(set allow_jammed: true if this is meant)")
    runs = _runs(systems)
    for dim, n, _ in runs:
        if n > MAX_N:
            too_large(f"N = {n:,} ({dim}), above {MAX_N:,}", f"systems.{dim}.N")
    total = sum(k for _, _, k in runs)
    if total > MAX_RUNS:
        too_large(f"{total:,} runs (density x seed x size), above {MAX_RUNS:,}", "systems")
    ranks = int(config.get("lammps", {}).get("mpi_ranks", 1))
    if ranks > MAX_RANKS:
        too_large(f"mpi_ranks = {ranks:,}, above {MAX_RANKS:,}", "lammps.mpi_ranks")
    from analysis.forces.ensemble import MAX_SOLUTIONS
    for section in ("forces", "ensemble"):
        solutions = (config.get(section) or {}).get("solutions", 1)
        if solutions > MAX_SOLUTIONS:
            raise SceneError(f"scene {name}: {section}.solutions = {solutions:,}: at most {MAX_SOLUTIONS:,} "
                             f"independent solutions per frame (analysis.forces.ensemble.MAX_SOLUTIONS)")


def simulation_hours(systems, seconds_of):
    """Core-hours of a scene's initial states, AQS runs and imports (the cost model's
    estimate; None where it has no entry).  ``seconds_of(stage, dim, N, phi)``."""
    total = 0.0
    for dim, s in systems.items():
        for size in [s, *s.get("sizes", [])]:
            phis = size.get("phi", s["phi"])
            for phi in phis:
                for stage in ("init", "aqs", "import"):
                    secs = seconds_of(stage, dim, size["N"], phi)
                    if secs is None:
                        return None
                    total += secs * _n_seeds(size["seeds"])
            # one compression per seed (init.compression: per_seed; None: not this scene's)
            total += (seconds_of("compress", dim, size["N"], max(phis)) or 0.0) * _n_seeds(size["seeds"])
    return total / 3600 if math.isfinite(total) else None


# ---------------------------------------------------------------------------------------
# The one resolution of a scene: what Snakemake, the cost model and the benchmarks read.

SCHEMA = Path(__file__).resolve().parent / "schemas" / "scene.schema.yaml"
TEMPLATES = Path(__file__).resolve().parents[1] / "lammps_inputs"
# the scene sections a stage of a run reads (and a run variant's keys change)
STAGE_SECTIONS = ("init", "aqs", "contacts", "forces")
SYSTEM_SECTIONS = ("init", "aqs", "forces")      # a system may override these keys


def _non_finite(node, where="", mu=False):
    """The first number that is NaN, or infinite outside a friction coefficient (mu), as
    (place, value); JSON Schema's minimum/maximum let NaN through (every comparison with
    it is false)."""
    if isinstance(node, dict):
        items = ((f"{where}.{key}".lstrip("."), value, mu or key == "mu") for key, value in node.items())
    elif isinstance(node, list):
        items = ((f"{where}[{k}]", value, mu) for k, value in enumerate(node))
    else:
        if isinstance(node, float) and (math.isnan(node) or (math.isinf(node) and not mu)):
            return where, node
        return None
    for place, value, is_mu in items:
        found = _non_finite(value, place, is_mu)
        if found:
            return found
    return None


def _systems(config):
    """The scene's systems after its dims and phi keys, each size's seeds as a list."""
    name, systems = config["scene"], config["systems"]
    if "dims" in config:
        missing = [d for d in config["dims"] if d not in systems]
        if missing:
            raise SceneError(f"scene {name}: dims {missing} not among its systems {list(systems)}")
        systems = {d: s for d, s in systems.items() if d in config["dims"]}
    if "phi" in config:
        systems = {d: {**s, "phi": list(config["phi"])} for d, s in systems.items()}
    out = {}
    for dim, s in systems.items():
        s = {**s, "sizes": [dict(size) for size in s.get("sizes", [])]} if "sizes" in s else dict(s)
        for size in [s, *s.get("sizes", [])]:     # a count of seeds (1..n): the list, once bounded
            size["seeds"] = seed_list(size["seeds"], config, f"systems.{dim}.seeds")
        if any(size["N"] == s["N"] for size in s.get("sizes", [])):
            raise SceneError(f"scene {name}: sizes repeats the system's own N = {s['N']}")
        out[dim] = s
    return out


def template_default(template, variable):
    """A LAMMPS template's own default of a variable (``variable NAME index VALUE``): what
    a job runs with when the scene does not set it."""
    pattern = re.compile(rf"^variable\s+{re.escape(variable)}\s+index\s+(\S+)", re.M)
    found = pattern.search((TEMPLATES / template).read_text())
    if found is None:
        raise KeyError(f"lammps_inputs/{template}: no default of variable {variable}")
    return parse_value(found[1])


class Scene:
    """A scene resolved once: its configuration validated against the schema (defaults
    filled in), its systems after the dims / phi / seeds keys, and the settings each stage
    reads.  ``variant(text)`` is the scene as run in ``results/<text>``: the run variant's
    keys applied to their sections and validated by the same schema."""

    def __init__(self, config, schema=SCHEMA):
        self.config, self.schema = config, Path(schema)
        self.systems = _systems(config)
        self._variants, self._defaults = {}, {}

    @property
    def name(self):
        return self.config["scene"]

    def section(self, name, dim=None):
        """The scene's section ``name`` with the schema's defaults (a section the scene
        does not give: its defaults alone, or {} where it has required keys); with ``dim``,
        that system's own keys of the section over it."""
        value = self.config.get(name)
        if value is None:            # its defaults, found once (a validation of the whole scene)
            if name not in self._defaults:
                trial = {**self.config, name: {}}
                try:
                    validate(trial, self.schema)
                    self._defaults[name] = trial[name]
                except SceneError:
                    self._defaults[name] = {}
            value = copy.deepcopy(self._defaults[name])
        if dim is not None and name in SYSTEM_SECTIONS:
            value = {**value, **self.systems.get(dim, {}).get(name, {})}
        return value

    def stage(self, stage, dim=None):
        """The settings a stage of a run reads (init, aqs, contacts, forces): the section,
        and for init, aqs and forces of system ``dim`` the system's own keys over it."""
        if stage not in STAGE_SECTIONS:
            raise KeyError(f"{stage!r}: expected one of {STAGE_SECTIONS}")
        if stage == "forces" and not self.config.get("forces"):
            return {}
        return self.section(stage, dim)

    def variant(self, scene_text):
        """The scene as run in results/<scene_text> (``<scene>[@KEY=VALUE,...]``): each
        key set in its stage's section (and in every system's own copy of it), and the
        whole validated again, so a variant's value meets the scene key's own bounds."""
        if scene_text not in self._variants:
            self._variants[scene_text] = self._with_variant(scene_text)
        return self._variants[scene_text]

    def _with_variant(self, scene_text):
        from variants import VARIANT_KEYS, parse_variant

        base, items = parse_variant(scene_text)
        if not items:
            return self
        config = copy.deepcopy(self.config)
        contacts = [k for k, _ in items if VARIANT_KEYS[k] == "contacts"]
        if len(contacts) > 1:
            raise SceneError(f"run variant {scene_text!r}: gap and overlap_min are two contact rules; give one")
        for key, text in items:
            stage, value = VARIANT_KEYS[key], parse_value(text)
            if key == "init":
                key = "protocol"                       # the init variant key names the protocol
            if key == "phi_start":
                value = {"2d": value, "3d": value}     # one value for the run's system
            if stage == "contacts":                    # a variant's rule replaces the scene's
                config["contacts"] = {}
            config[stage] = {**(config.get(stage) or {}), key: value}
            for system in config["systems"].values():
                if stage in system and stage in SYSTEM_SECTIONS:
                    system[stage] = {**system[stage], key: value}
        try:
            validate(config, self.schema)
        except SceneError as err:
            raise SceneError(f"run variant {scene_text!r}: {str(err).split(': ', 1)[1]}") from None
        return Scene(config, self.schema)


def resolve(config, schema=SCHEMA, methods=None, figures=None):
    """Validate ``config`` in place against the schema (its defaults filled in) and return
    the Scene.  ``methods``: the force methods a scene may name (the registry);
    ``figures``: the figure names it may list (workflow/figures.yaml).  SceneError, one
    line, on the first thing wrong."""
    bad = _non_finite(config)
    if bad:
        raise SceneError(f"scene {config.get('scene')}: {bad[0]} = {bad[1]}: expected a finite number")
    validate(config, schema)
    name = config["scene"]
    sections = [("forces", config.get("forces") or {})] + [
        (f"accuracy.forces[{k}]", v) for k, v in enumerate((config.get("accuracy") or {}).get("forces", []))]
    for where, section in sections if methods is not None else []:
        if "method" in section and section["method"] not in methods:
            raise SceneError(f"scene {name}: {where}.method = {section['method']!r}: expected one of "
                             f"{', '.join(methods)} (the registry analysis.forces.methods)")
    if {"gap", "overlap_min"} <= set(config.get("contacts") or {}):
        raise SceneError(f"scene {name}: contacts has both gap and overlap_min: they are two "
                         f"contact rules (the gap rule from positions, the overlap rule from LAMMPS's "
                         f"pair list); give one")
    unknown = [f for f in config.get("figures", []) if figures is not None and f not in figures]
    if unknown:
        raise SceneError(f"scene {name}: figures {unknown}: expected names of workflow/figures.yaml "
                         f"({', '.join(figures)})")
    return Scene(config, schema)


def load(path, schema=SCHEMA):
    """The Scene of a scene file, read strictly (the benchmarks' and tools' way in)."""
    return resolve(read_scene_file(path), schema)
