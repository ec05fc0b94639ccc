"""The import rules of docs/architecture.md, read from every module's source (module
level and inside functions): a subpackage imports only the stages it may, and nothing
in analysis/ knows Snakemake."""

import ast
import importlib
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / "analysis"

# subpackage (or top-level module) -> the parts of analysis it may import besides itself
ALLOWED = {
    "io": set(),
    "forces": {"io"},
    "rigidity": {"io"},
    "observables": {"io", "forces", "rigidity"},
    "figures": {"io", "forces", "rigidity", "observables"},
    "cli": {"io", "forces", "rigidity", "observables", "figures"},   # figures: `plot` only
    "__main__": {"cli"},
    "__init__": set(),
}
SHARED = {"_api"}      # the lazy-API helper every subpackage's __init__ uses


def _part(path):
    rel = path.relative_to(ROOT)
    return rel.parts[0] if len(rel.parts) > 1 else rel.stem


def _imports(path):
    """(line, top-level module, analysis part or None) of every import in the file."""
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            assert node.level == 0, f"{path}:{node.lineno}: use absolute imports"
            names = [node.module]
        else:
            continue
        for name in names:
            parts = name.split(".")
            yield node.lineno, parts[0], parts[1] if parts[0] == "analysis" and len(parts) > 1 else None


MODULES = sorted(p for p in ROOT.rglob("*.py") if "__pycache__" not in p.parts)


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(ROOT)))
def test_module_imports_only_what_its_stage_may(path):
    part = _part(path)
    assert part in ALLOWED or part in SHARED, f"{path}: not in a stage of docs/architecture.md"
    allowed = ALLOWED.get(part, set()) | {part} | SHARED
    for line, top, inner in _imports(path):
        assert top != "snakemake", f"{path}:{line}: analysis/ must not know Snakemake"
        if top == "analysis":
            assert inner in allowed, f"{path}:{line}: {part} may not import analysis.{inner}"


def test_every_name_of_each_public_api_resolves():
    for part in ("io", "forces", "rigidity", "observables", "figures"):
        package = importlib.import_module(f"analysis.{part}")
        for name in package.__all__:
            assert getattr(package, name) is not None, f"analysis.{part}.{name}"
        with pytest.raises(AttributeError):
            getattr(package, "no_such_name")


def test_the_stages_are_folders():
    folders = {p.name for p in ROOT.iterdir() if p.is_dir() and p.name != "__pycache__"}
    assert folders == {"io", "forces", "rigidity", "observables", "figures"}
    assert not [p.name for p in ROOT.glob("*.py") if _part(p) not in ALLOWED and _part(p) not in SHARED]


SCRIPTS = Path(__file__).resolve().parents[1] / "workflow" / "scripts"
# run_lammps.py is no figure script: it launches a LAMMPS job safely (orchestration)
GLUE = sorted(p for p in SCRIPTS.glob("*.py") if p.name != "run_lammps.py")
ARITHMETIC = (ast.Add, ast.Sub, ast.Mult, ast.Div, ast.FloorDiv, ast.Mod, ast.Pow, ast.MatMult)


@pytest.mark.parametrize("path", GLUE, ids=[p.name for p in GLUE])
def test_workflow_scripts_only_read_call_analysis_and_plot(path):
    """A figure script reads its inputs, calls analysis and hands the result to a figure:
    no loops, functions or arithmetic of its own (comprehensions over its inputs are the
    reading), and no import but sys, json and analysis."""
    tree = ast.parse(path.read_text(), str(path))
    for node in ast.walk(tree):
        where = f"{path.name}:{getattr(node, 'lineno', '?')}"
        assert not isinstance(node, (ast.For, ast.While, ast.FunctionDef, ast.Lambda, ast.ClassDef)), \
            f"{where}: {type(node).__name__} in a workflow script: move the computation to analysis/"
        assert not (isinstance(node, ast.BinOp) and isinstance(node.op, ARITHMETIC)), \
            f"{where}: arithmetic in a workflow script: move it to analysis/"
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else [node.module]
            for name in names:
                assert name in ("sys", "json") or name.startswith("analysis."), f"{where}: imports {name}"


REPO = ROOT.parent
OUTSIDE = sorted([REPO / "Snakefile", *(REPO / "workflow").rglob("*.py"), *(REPO / "workflow").rglob("*.smk"),
                  *(REPO / "benchmarks").rglob("*.py")])
PRIVATE_IMPORT = re.compile(r"^\s*from\s+(analysis(?:\.\w+)*)\s+import\s+(.*)$", re.M)


@pytest.mark.parametrize("path", OUTSIDE, ids=lambda p: str(p.relative_to(REPO)))
def test_code_outside_the_package_uses_only_its_public_names(path):
    """The workflow and the benchmarks import no private name of analysis (a leading
    underscore): a private name may change without notice; what they need is public."""
    for module, names in PRIVATE_IMPORT.findall(path.read_text()):
        imported = [n.split(" as ")[0].strip(" ()") for n in names.split("#")[0].split(",")]
        private = [n for n in imported if n.startswith("_")]
        assert not private and not any(p.startswith("_") for p in module.split(".")), \
            f"{path.relative_to(REPO)}: imports {private or module} from {module}"
