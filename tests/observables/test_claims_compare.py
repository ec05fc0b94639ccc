"""Two claims tables side by side: distinct claims, their verdicts over rows, and the
pre-registered adoption rule (docs/claims.md)."""

import pytest

from analysis.observables.claims_table import markdown
from analysis.observables.verdicts import AGREES, DIFFERS, UNDECIDED, Claim
from analysis.observables.claims_compare import (
    claim_of,
    claim_verdict,
    compare,
    read_claims_markdown,
)
from tests.conftest import run_cli


def _claim(statement, verdict, source="Fig. 1(d)"):
    return Claim("k", source, statement, "4", "4.0 +- 0.1 (n = 3)", verdict, "value", "a note")


def _rows(claims):
    return read_claims_markdown(markdown(claims, "t"))


def test_markdown_rows_read_back_as_written():
    claims = [_claim("Z_all at the BCM jamming strain, 3D N = 2000, mu = inf, phi = 0.61", AGREES),
              _claim("lower density limit of shear jamming, 2D N = 2000, mu = 1", UNDECIDED, "S10(a)")]
    rows = _rows(claims)
    assert [(r["source"], r["statement"], r["verdict"], r["note"]) for r in rows] == \
        [(c.source, c.statement, c.verdict, c.note) for c in claims]


def test_sizes_and_densities_are_measurements_of_one_claim():
    a = {"source": "s", "statement": "Z_all at the BCM jamming strain, 3D N = 2000, mu = inf, phi = 0.55"}
    b = {"source": "s", "statement": "Z_all at the BCM jamming strain, 3D N = 256, mu = inf, phi = 0.61"}
    c = {"source": "s", "statement": "Z_all at the BCM jamming strain, 3D N = 256, mu = 1, phi = 0.61"}
    assert claim_of(a) == claim_of(b) == ("s", "Z_all at the BCM jamming strain, 3D, mu = inf")
    assert claim_of(c) != claim_of(a)


def test_a_claim_differs_when_any_row_does_and_agrees_only_with_an_agreeing_row():
    assert claim_verdict([AGREES, UNDECIDED, DIFFERS]) == DIFFERS
    assert claim_verdict([UNDECIDED, AGREES]) == AGREES
    assert claim_verdict([UNDECIDED, UNDECIDED]) == UNDECIDED
    assert claim_verdict([]) == "(no row)"


def _table(verdicts):
    return _rows([_claim(f"claim {k}, 3D N = 100, phi = 0.6", v) for k, v in enumerate(verdicts)])


@pytest.mark.parametrize("before,after,adopt", [
    ([DIFFERS, DIFFERS, AGREES], [AGREES, DIFFERS, AGREES], True),      # half of the differing
    ([DIFFERS, DIFFERS, DIFFERS], [AGREES, DIFFERS, DIFFERS], False),   # a third
    ([DIFFERS, DIFFERS, AGREES], [AGREES, AGREES, DIFFERS], False),     # an agreeing claim broke
    ([AGREES, UNDECIDED], [AGREES, AGREES], False),                     # nothing differed
])
def test_the_pre_registered_adoption_rule(before, after, adopt):
    result = compare(_table(before), _table(after))
    assert result.adopt is adopt
    assert result.count(DIFFERS, AGREES) == sum(b == DIFFERS and a == AGREES for b, a in zip(before, after))


def test_cli_compares_two_tables_and_refuses_a_file_that_is_not_one(tmp_path):
    a, b = tmp_path / "a.md", tmp_path / "b.md"
    a.write_text(markdown([_claim("claim 1, 3D N = 100", DIFFERS)], "a"))
    b.write_text(markdown([_claim("claim 1, 3D N = 100", AGREES)], "b"))
    out = tmp_path / "cmp.md"
    r = run_cli("claims-compare", a, b, "-o", out, "--labels", "h_c = 1e-5", "h_c = 1.4e-4")
    assert r.returncode == 0, r.stderr
    text = out.read_text()
    assert "differs -> agrees 1" in text and "adopt h_c = 1.4e-4" in text
    bad = tmp_path / "bad.md"
    bad.write_text("no table here\n")
    r = run_cli("claims-compare", a, bad, "-o", tmp_path / "x.md")
    assert r.returncode == 2 and "bad.md" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "x.md").exists()


def test_z_convention_rows_are_compared_but_are_no_claim():
    rows = _rows([_claim("percolation threshold Z_c (rigid), 2D N = 2000", DIFFERS),
                  _claim("z_core2 at the rigid percolation strain, 2D N = 2000", AGREES)])
    result = compare(rows, rows)
    assert [c.claim for c in result.claims] == ["percolation threshold Z_c (rigid), 2D"]
    assert len(result.rows) == 2


def test_a_claim_one_table_lacks_is_listed_but_not_counted():
    a = _rows([_claim("claim 1, 3D N = 100", DIFFERS), _claim("claim 2, 3D N = 100", AGREES)])
    b = _rows([_claim("claim 1, 3D N = 100", AGREES)])
    result = compare(a, b)
    assert [c.after for c in result.claims] == [AGREES, "(no row)"]
    assert len(result.shared) == 1 and result.count(AGREES, UNDECIDED) == 0
    assert result.adopt                 # the one shared differing claim now agrees
