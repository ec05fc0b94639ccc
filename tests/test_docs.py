"""The docs document: the README stays an entry page, dated runs and commit hashes live
on one page (docs/measurements.md), and every relative link of the README and the docs
resolves to a file."""

import re
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PAGES = sorted([REPO / "README.md", *(REPO / "docs").glob("*.md")])
MEASUREMENTS = REPO / "docs" / "measurements.md"
HEX = re.compile(r"(?<![\w.+-])[0-9a-f]{7,40}(?![\w-])")


def _is_commit(token):
    """A token that names a commit of this repository (any hex-looking word without git)."""
    try:
        r = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--verify", "--quiet", f"{token}^{{commit}}"],
                           capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired):
        return True
    if r.returncode not in (0, 1):      # not a git checkout (an sdist, a copy)
        return True
    return r.returncode == 0


def test_the_readme_is_an_entry_page():
    assert len((REPO / "README.md").read_text().splitlines()) <= 150


@pytest.mark.parametrize("page", [p for p in PAGES if p != MEASUREMENTS], ids=lambda p: p.name)
def test_no_commit_hash_outside_the_measurements_page(page):
    tokens = {t for t in HEX.findall(page.read_text()) if re.search("[a-f]", t) and re.search("[0-9]", t)}
    assert not [t for t in sorted(tokens) if _is_commit(t)], f"{page.name}: commit hashes belong in docs/measurements.md"


LINK = re.compile(r"\]\(([^)#\s]+)(#[^)\s]*)?\)")


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_relative_links_resolve(page):
    for target, _ in LINK.findall(page.read_text()):
        if "://" in target or target.startswith("mailto:"):
            continue
        assert (page.parent / target).exists(), f"{page.name}: link to {target}, which does not exist"
