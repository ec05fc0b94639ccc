"""A scene that cannot or should not run is refused before Snakemake builds its DAG: one
line (what, where, which key), exit 2, nothing written; and the checks of
workflow/scene.py on their own (strict YAML, the schema's one-line errors and defaults,
the plan's bounds)."""

import copy
import re
import subprocess
import sys

import pytest
import yaml

from tests.conftest import ROOT

sys.path.insert(0, str(ROOT / "workflow"))
import scene as scene_model  # noqa: E402  (workflow/scene.py)

SCHEMA = ROOT / "workflow/schemas/scene.schema.yaml"
TEST_SCENE = yaml.safe_load((ROOT / "workflow/scenes/test.yaml").read_text())


def _scene(name, edit):
    s = copy.deepcopy(TEST_SCENE)
    s["scene"] = name
    edit(s)
    return s


def _set(path, value):
    def edit(s):
        node = s
        for key in path[:-1]:
            node = node[key]
        node[path[-1]] = value
    return edit


ABSURD = {
    "a billion particles": (_set(["systems", "3d", "N"], 10**9), "systems.3d.N"),
    "1e8 solutions": (_set(["forces", "solutions"], 10**8), "forces.solutions"),
    "1e5 ranks": (_set(["lammps", "mpi_ranks"], 100000), "lammps.mpi_ranks"),
    "1e9 strain steps": (_set(["aqs", "dgamma"], 1e-9), "aqs.dgamma"),
    "gamma_max below a step": (lambda s: s["aqs"].update(gamma_max=0.001, dgamma=0.01), "gamma_max"),
    "jammed before shear": (_set(["systems", "3d", "phi"], [0.70]), "0.639"),
    "an unknown key": (_set(["bogus_key"], 1), "bogus_key"),
    "many runs": (_set(["systems", "2d", "seeds"], list(range(1, 20001))), "runs"),
    "1e12 seeds as a count": (_set(["systems", "3d", "seeds"], 1e12), "runs"),
}


def _dry_run(workdir, path):
    return subprocess.run(["snakemake", "-n", "--configfile", str(path)], cwd=workdir,
                          capture_output=True, text=True, timeout=120)


def _refused_in_one_line(r, named):
    ours = [line for line in (r.stderr + r.stdout).splitlines()
            if not line.startswith("Using workflow specific profile")]     # Snakemake's own
    assert r.returncode == 2, (r.returncode, ours[-20:])
    assert len(ours) == 1 and ours[0].startswith("error: "), ours[-20:]
    assert named in ours[0], ours[0]
    assert "Traceback" not in ours[0]


@pytest.mark.slow
@pytest.mark.parametrize("case", ["a billion particles", "1e9 strain steps", "jammed before shear",
                                  "an unknown key", "1e12 seeds as a count"])   # every case in process below
def test_an_absurd_scene_is_refused_in_one_line_before_the_dag(workdir, case):
    edit, named = ABSURD[case]
    name = "absurd" + str(sorted(ABSURD).index(case))
    path = workdir / f"{name}.yaml"
    path.write_text(yaml.safe_dump(_scene(name, edit)))
    r = _dry_run(workdir, path)
    _refused_in_one_line(r, named)
    assert not (workdir / "results" / name).exists()


@pytest.mark.slow
def test_allow_large_lets_a_large_but_meant_scene_through(workdir):
    path = workdir / "meant.yaml"
    scene = _scene("meant", _set(["lammps", "mpi_ranks"], 2048))
    scene["allow_large"] = True
    path.write_text(yaml.safe_dump(scene))
    r = _dry_run(workdir, path)
    assert r.returncode == 0, r.stderr[-2000:]


@pytest.mark.slow
@pytest.mark.parametrize("text, named", [
    ("scene: dup\nscene: dup2\n", "'scene' is given twice"),
    ("figures: []\n", "no 'scene:' key"),
])
def test_a_scene_file_that_is_not_one_scene_is_refused(workdir, text, named):
    """(A file that is not a YAML mapping at all Snakemake refuses itself, before the
    Snakefile runs: its own two lines, exit 1; read_scene_file's test below.)"""
    path = workdir / "odd.yaml"
    path.write_text(text)
    _refused_in_one_line(_dry_run(workdir, path), named)


@pytest.mark.parametrize("text, named", [("- a list\n", "a YAML mapping"),
                                         ("scene: [unclosed\n", "not valid YAML")])
def test_a_file_that_is_not_a_yaml_mapping_is_refused(tmp_path, text, named):
    path = tmp_path / "odd.yaml"
    path.write_text(text)
    with pytest.raises(scene_model.SceneError, match=named):
        scene_model.read_scene_file(path)


def test_a_repeated_key_is_found_at_any_depth(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text("scene: s\naqs:\n  dgamma: 0.1\n  dgamma: 0.2\n")
    with pytest.raises(scene_model.SceneError, match=r"line 4: key 'dgamma' is given twice \(also on line 3\)"):
        scene_model.read_scene_file(path)


def test_validation_fills_the_schemas_defaults_as_snakemakes_validator_does():
    from snakemake.utils import validate as snakemake_validate

    for path in sorted((ROOT / "workflow/scenes").glob("*.yaml")):
        ours, theirs = (yaml.safe_load(path.read_text()) for _ in range(2))
        scene_model.validate(ours, SCHEMA)
        snakemake_validate(theirs, str(SCHEMA))
        assert ours == theirs, path.name


@pytest.mark.parametrize("edit, named", [
    (_set(["aqs", "dgamma"], -1), "aqs.dgamma"),
    (_set(["systems", "3d", "N"], "many"), "systems.3d.N"),
    (_set(["bogus"], 1), "'bogus' was unexpected"),
])
def test_a_schema_error_is_one_line_naming_the_key(edit, named):
    with pytest.raises(scene_model.SceneError) as err:
        scene_model.validate(_scene("bad", edit), SCHEMA)
    message = str(err.value)
    assert named in message and "\n" not in message and len(message) < 400


def _plan(scene):
    """What common.smk does with a scene before the DAG: validate, the seed lists, the plan."""
    scene_model.validate(scene, SCHEMA)
    for dim, s in scene["systems"].items():
        for size in [s, *s.get("sizes", [])]:
            size["seeds"] = scene_model.seed_list(size["seeds"], scene, f"systems.{dim}.seeds")
    scene_model.check_plan(scene, scene["systems"], lambda dim: scene["aqs"], lambda: 1.0)


def test_every_shipped_scene_passes_the_plan_checks():
    for path in sorted((ROOT / "workflow/scenes").glob("*.yaml")):
        _plan(yaml.safe_load(path.read_text()))


@pytest.mark.parametrize("case", sorted(set(ABSURD) - {"an unknown key"}))
def test_the_plan_check_refuses_each_absurd_plan(case):
    edit, named = ABSURD[case]
    with pytest.raises(scene_model.SceneError, match=named.replace(".", r"\.")):
        _plan(_scene("absurd", edit))


def test_the_bounds_sit_between_the_papers_largest_plan_and_the_absurd():
    paper = yaml.safe_load((ROOT / "workflow/scenes/paper.yaml").read_text())
    Ns = [size["N"] for s in paper["systems"].values() for size in [s, *s.get("sizes", [])]]
    assert max(Ns) <= scene_model.MAX_N
    assert paper["aqs"]["gamma_max"] / paper["aqs"]["dgamma"] <= scene_model.MAX_STEPS


from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

PATHS = [["aqs", "dgamma"], ["aqs", "gamma_max"], ["systems", "3d", "N"], ["systems", "2d", "phi"],
         ["systems", "3d", "seeds"], ["lammps", "mpi_ranks"], ["forces", "solutions"], ["scene"],
         ["figures"], ["contacts", "gap"], ["init", "compress_steps"], ["bogus"]]
VALUES = [0, -1, 1e-12, 1e12, 10**9, 0.5, 0.9, "x", None, [], [0.7], [True], {"a": 1}, True]


@settings(max_examples=80, deadline=None)
@given(edits=st.lists(st.tuples(st.sampled_from(PATHS), st.sampled_from(VALUES)), min_size=1, max_size=3))
def test_a_mutated_scene_validates_or_is_refused_in_one_line(edits):
    """Whatever the mutation: the scene passes, or SceneError in one line; never another
    exception (a KeyError, a TypeError in the plan check)."""
    scene = copy.deepcopy(TEST_SCENE)
    for path, value in edits:
        node = scene
        for key in path[:-1]:
            node = node.setdefault(key, {}) if isinstance(node, dict) else node
        if isinstance(node, dict):
            node[path[-1]] = copy.deepcopy(value)
    try:
        _plan(scene)
    except scene_model.SceneError as err:
        assert "\n" not in str(err) and str(err).startswith("scene ")


# The one resolver: a run variant goes through the schema, and the cost model reads the
# settings Snakemake runs with.

def _resolved(config):
    return scene_model.resolve(copy.deepcopy(config), SCHEMA)


@pytest.mark.parametrize("variant, named", [
    ("test@dgamma=-1", "aqs.dgamma"), ("test@dgamma=0.5", "aqs.dgamma"), ("test@init=melt", "init.protocol"),
    ("test@insertion=grid", "init.insertion"), ("test@maxiter=0", "aqs.maxiter"), ("test@gap=-1e-5", "contacts.gap"),
    ("test@phi_start=0.9", "init.phi_start"), ("test@gap=0,overlap_min=0", "two contact rules"),
])
def test_a_run_variants_value_meets_the_scene_keys_own_bounds(variant, named):
    with pytest.raises(scene_model.SceneError, match=named.replace(".", r"\.")):
        _resolved(TEST_SCENE).variant(variant)


def test_a_variant_sets_its_key_over_the_scene_and_each_systems_own():
    config = copy.deepcopy(TEST_SCENE)
    config["systems"]["2d"]["aqs"] = {"dgamma": 0.02}
    scene = _resolved(config)
    run = scene.variant("test@dgamma=0.005,gap=0.0003,init=fluid,phi_start=0.3")
    assert run.stage("aqs", "3d")["dgamma"] == run.stage("aqs", "2d")["dgamma"] == 0.005
    assert scene.stage("aqs", "2d")["dgamma"] == 0.02 and scene.stage("aqs", "3d")["dgamma"] == TEST_SCENE["aqs"]["dgamma"]
    assert run.stage("contacts") == {"gap": 0.0003}                  # the variant's rule replaces the scene's
    assert run.stage("init", "3d")["protocol"] == "fluid" and run.stage("init", "2d")["phi_start"] == {"2d": 0.3, "3d": 0.3}
    assert scene.variant("test@dgamma=0.005,gap=0.0003,init=fluid,phi_start=0.3") is run     # resolved once


def test_a_section_the_scene_leaves_out_has_the_schemas_defaults_and_no_one_shares_them():
    config = copy.deepcopy(TEST_SCENE)
    for key in ("ensemble", "methods", "init", "contacts", "distributions"):
        config.pop(key, None)
    scene, other = _resolved(config), _resolved(config)
    schema = yaml.safe_load(SCHEMA.read_text())["properties"]
    for section in ("ensemble", "methods"):
        defaults = {k: v["default"] for k, v in schema[section]["properties"].items() if "default" in v}
        assert scene.section(section) == defaults
    assert scene.section("init")["phi_start"] == {"3d": 0.25, "2d": 0.40} and scene.stage("contacts") == {"overlap_min": 0.0}
    assert scene.section("distributions")["z_windows"] == {"phi": 0.61, "edges": [3.0, 4.0, 4.3, 5.0]}
    scene.section("ensemble")["null_space_dims"].append("2d")          # one scene's copy, not the schema's
    assert other.section("ensemble")["null_space_dims"] == ["3d"]


@pytest.mark.slow
def test_costs_and_snakemake_see_the_same_settings_of_a_variant_run(workdir):
    """The dry run of a variant's AQS job passes LAMMPS the dgamma, gamma_max and ftol the
    cost model prices it with; a variant outside the schema's bounds is refused."""
    import costs

    run = "results/test@dgamma=0.02,ftol=1e-11/3d/N64/phi0.620/seed1/aqs/steps.txt"
    r = subprocess.run(["snakemake", "-n", "-p", "--forceall", run, "--configfile", "workflow/scenes/test.yaml"],
                       cwd=workdir, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-2000:]
    command = next(line for line in r.stdout.splitlines() if line.startswith("Shell command:") and "aqs.lmp" in line)
    passed = dict(re.findall(r"-var (dgamma|gamma_max|ftol) (\S+)", command))
    seen = _resolved(TEST_SCENE).variant("test@dgamma=0.02,ftol=1e-11")
    aqs = seen.stage("aqs", "3d")
    assert {k: float(v) for k, v in passed.items()} == {k: aqs[k] for k in ("dgamma", "gamma_max", "ftol")}
    assert costs.units(seen, "aqs", "3d") == round(aqs["gamma_max"] / 0.02) + 1
    bad = subprocess.run(["snakemake", "-n", run.replace("0.02", "-1"), "--configfile", "workflow/scenes/test.yaml"],
                         cwd=workdir, capture_output=True, text=True)
    assert bad.returncode != 0 and "aqs.dgamma: -1 is less than or equal to the minimum of 0" in bad.stdout + bad.stderr


FIGURE_NEEDS = {   # what workflow/figures.yaml says each figure asks of the scene, broken
    "overlay without mu = inf": (lambda s: s.update(figures=["overlay"], forces={**s["forces"], "mu": [1.0]},
                                                    backbone={**s["backbone"], "mu": [1.0]}),
                                 "the overlay figure needs mu = inf in forces.mu"),
    "contact_calibration without 3d": (lambda s: s.update(figures=["contact_calibration"], dims=["2d"]),
                                       "the contact_calibration figure needs a 3d system"),
    "force_network without a backbone at inf": (lambda s: s.update(figures=["force_network"],
                                                                   backbone={**s["backbone"], "mu": [1.0]}),
                                                "the force_network figure needs mu = inf in backbone.mu"),
}


@pytest.mark.slow
@pytest.mark.parametrize("case", sorted(FIGURE_NEEDS))
def test_what_the_figure_table_asks_of_a_scene_is_checked_before_the_dag(workdir, case):
    edit, named = FIGURE_NEEDS[case]
    name = "needs" + str(sorted(FIGURE_NEEDS).index(case))
    path = workdir / f"{name}.yaml"
    path.write_text(yaml.safe_dump(_scene(name, edit)))
    _refused_in_one_line(_dry_run(workdir, path), named)
