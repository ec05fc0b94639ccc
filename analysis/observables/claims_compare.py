"""Two claims tables side by side (issue 35: the table at h_c = 1e-5 against the table at
the calibrated h_c*): row by row, and per distinct claim of the paper.

A distinct claim is a row's source and statement with the system size and density taken
out ("Z_all at the BCM jamming strain, 3D, mu = inf"): the sizes and densities of a
scene are measurements of one claim.  The Z-convention rows (``EXPLORATION``) are no
claim of the paper and are compared row by row only.  A claim's verdict over its rows: *differs* when
any row differs, *agrees* when at least one agrees and none differs, *not decidable*
otherwise.

The decision rule written before the numbers (docs/claims.md): the calibrated convention
becomes the default if it turns at least half of the distinct claims that differ into
agreement without turning an agreeing claim into a difference.
"""

import re
from dataclasses import dataclass
from pathlib import Path

from analysis.io.atomic import atomic_path
from analysis.io.checks import OptionError
from analysis.io.paths import check_inputs, check_outputs
from analysis.observables.verdicts import AGREES, DIFFERS, NO_ROW, UNDECIDED, claim_verdict, distinct_claim

# the rows that read each Z convention at the percolation strains explore which convention
# the paper's 2D numbers are in; the paper claims no value of them (issue 36)
EXPLORATION = re.compile(r"^(z|z_single_pass|z_core2|z_all) at the ")


def read_claims_markdown(text):
    """The rows of a claims table in the Markdown that ``claims.markdown`` writes:
    [{source, statement, paper, ours, verdict, note}]."""
    rows = []
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) != 6 or cells[0] in ("source", "---") or set(cells[0]) <= {"-"}:
            continue
        verdict = cells[4].strip("*")
        if verdict not in (AGREES, DIFFERS, UNDECIDED):
            raise ValueError(f"claims table row {cells[1]!r}: verdict {cells[4]!r} is not one of "
                             f"{AGREES!r}, {DIFFERS!r}, {UNDECIDED!r}")
        rows.append(dict(zip(("source", "statement", "paper", "ours", "verdict", "note"), cells[:4] + [verdict, cells[5]])))
    return rows


def read_claims_file(path):
    """The rows of a claims table file; OptionError naming the file when it is none."""
    try:
        rows = read_claims_markdown(Path(path).read_text())
    except (UnicodeDecodeError, ValueError) as err:
        raise OptionError("table", str(path), "a claims table (claims.md)", f"{path}: {err}") from None
    if not rows:
        raise OptionError("table", str(path), "a claims table (claims.md)",
                          f"{path}: no claims-table row (| source | claim | paper | ours | verdict | note |)")
    return rows


def claim_of(row):
    """The distinct claim a row measures: (source, statement without size and density)."""
    return distinct_claim(row["source"], row["statement"])


@dataclass(frozen=True)
class ClaimChange:
    source: str
    claim: str
    before: str            # verdict over the rows of table A (NO_ROW: none)
    after: str

    @property
    def in_both(self):
        return NO_ROW not in (self.before, self.after)
    rows_before: int
    rows_after: int


@dataclass(frozen=True)
class Comparison:
    claims: tuple          # ClaimChange per distinct claim, in table A's order, then B's new ones
    rows: tuple            # (statement, paper, ours A, verdict A, ours B, verdict B) matched by statement

    @property
    def shared(self):
        """The claims both tables have rows for: the counts and the decision use these."""
        return [c for c in self.claims if c.in_both]

    def count(self, before, after):
        return sum(c.before == before and c.after == after for c in self.shared)

    @property
    def adopt(self):
        """The pre-registered decision: >= half of the differing claims now agree, and no
        agreeing claim differs."""
        differing = sum(c.before == DIFFERS for c in self.shared)
        return bool(differing) and 2 * self.count(DIFFERS, AGREES) >= differing and \
            self.count(AGREES, DIFFERS) == 0


def compare(rows_a, rows_b):
    order, groups = [], {}
    for side, rows in (("a", rows_a), ("b", rows_b)):
        for r in rows:
            if EXPLORATION.match(r["statement"]):
                continue
            key = claim_of(r)
            if key not in groups:
                order.append(key)
                groups[key] = {"a": [], "b": []}
            groups[key][side].append(r["verdict"])
    claims = tuple(ClaimChange(src, text, claim_verdict(groups[(src, text)]["a"]),
                               claim_verdict(groups[(src, text)]["b"]), len(groups[(src, text)]["a"]),
                               len(groups[(src, text)]["b"])) for src, text in order)
    by_statement = {r["statement"]: r for r in rows_b}
    rows = tuple((r["statement"], r["paper"], r["ours"], r["verdict"],
                  by_statement.get(r["statement"], {}).get("ours", "(no row)"),
                  by_statement.get(r["statement"], {}).get("verdict", "(no row)")) for r in rows_a)
    return Comparison(claims, rows)


def markdown(comparison, label_a, label_b):
    c = comparison
    both = c.shared
    differing = sum(x.before == DIFFERS for x in both)
    lines = [f"# The claims at {label_a} and at {label_b}", "",
             f"{len(c.claims)} distinct claims (rows grouped by source and statement, sizes and "
             f"densities taken out; analysis/observables/claims_compare.py), {len(both)} with rows in "
             f"both tables; the counts and the decision are over those.",
             f"At {label_a}: {sum(x.before == AGREES for x in both)} agree, {differing} differ, "
             f"{sum(x.before == UNDECIDED for x in both)} not decidable. At {label_b}: "
             f"{sum(x.after == AGREES for x in both)} agree, {sum(x.after == DIFFERS for x in both)} differ, "
             f"{sum(x.after == UNDECIDED for x in both)} not decidable.",
             f"Changes: differs -> agrees {c.count(DIFFERS, AGREES)}, agrees -> differs "
             f"{c.count(AGREES, DIFFERS)}, differs -> not decidable {c.count(DIFFERS, UNDECIDED)}, "
             f"not decidable -> agrees {c.count(UNDECIDED, AGREES)}, not decidable -> differs "
             f"{c.count(UNDECIDED, DIFFERS)}, agrees -> not decidable {c.count(AGREES, UNDECIDED)}.",
             f"Pre-registered decision (docs/claims.md): {'adopt' if c.adopt else 'keep'} {label_b if c.adopt else label_a} "
             f"({c.count(DIFFERS, AGREES)} of {differing} differing claims turn into agreement; "
             f"{c.count(AGREES, DIFFERS)} agreeing claims turn into a difference).", "",
             "## Per distinct claim", "",
             f"| source | claim | {label_a} | {label_b} | rows |", "|---|---|---|---|---|"]
    lines += [f"| {x.source} | {x.claim} | {x.before} | {'**' + x.after + '**' if x.after != x.before else x.after} | "
              f"{x.rows_before} / {x.rows_after} |" for x in c.claims]
    lines += ["", "## Per row", "", f"| claim | paper | ours, {label_a} | verdict | ours, {label_b} | verdict |",
              "|---|---|---|---|---|---|"]
    lines += ["| " + " | ".join(r) + " |" for r in c.rows]
    return "\n".join(lines) + "\n"


def compare_files(before, after, output, labels=("before", "after")):
    """``python -m analysis claims-compare``: two claims table files compared, the Markdown
    written to ``output``; returns the Comparison."""
    check_inputs(before, after)
    check_outputs([output], [before, after])
    result = compare(read_claims_file(before), read_claims_file(after))
    with atomic_path(output) as tmp:
        Path(tmp).write_text(markdown(result, *labels))
    return result
