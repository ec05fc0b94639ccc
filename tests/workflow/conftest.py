"""The workflow tests' common fixture: a copy of the workflow to run Snakemake in."""

import shutil

import pytest

from tests.conftest import ROOT


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    """A copy of the workflow (no results) to run in, one per test module."""
    d = tmp_path_factory.mktemp("wf")
    for name in ("Snakefile", "workflow", "lammps_inputs", "profiles"):
        src = ROOT / name
        (shutil.copytree if src.is_dir() else shutil.copy)(src, d / name)
    return d
