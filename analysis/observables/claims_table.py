"""The claims table's files: one CSV row per Claim (``COLUMNS``, ``as_rows``), the Markdown
table per distinct claim and per row (``markdown``), and the 2D percolation tables the
claims read (``read_percolation``)."""

from analysis.io.table import read_table
from analysis.observables.verdicts import (
    AGREES,
    DIFFERS,
    EXPLORATION,
    UNDECIDED,
    by_distinct_claim,
    claim_verdict,
)


COLUMNS = ("key", "source", "claim", "statement", "paper", "ours", "verdict", "rule", "note", "value", "error",
           "n", "n_runs", "paper_value", "resolution")


def as_rows(claims):
    return [[getattr(c, k) for k in COLUMNS] for c in claims]


def markdown(claims, title):
    """The claims table as Markdown: the tally and table per distinct claim of the paper
    (its verdict over its rows, ``claim_verdict``), then every row, then the exploration
    rows, which carry no verdict."""
    groups = by_distinct_claim(claims)
    verdicts = {key: claim_verdict(c.verdict for c in rows) for key, rows in groups.items()}
    rows = [c for c in claims if c.verdict != EXPLORATION]
    explored = [c for c in claims if c.verdict == EXPLORATION]

    def tally(values):
        return ", ".join(f"{sum(v == k for v in values)} {k}" for k in (AGREES, DIFFERS, UNDECIDED))

    lines = [f"# {title}", "",
             f"{len(groups)} distinct claims of the paper: {tally(verdicts.values())}.",
             f"They rest on {len(rows)} rows (sizes, densities, mu): {tally(c.verdict for c in rows)}; "
             f"{len(explored)} exploration rows carry no verdict.",
             "Rules: docs/claims.md (value: |ours - paper| <= 2 standard errors + resolution; "
             "order: the difference beyond that; limit: the paper's limit within our density bracket; "
             "a distinct claim differs where one of its rows differs).",
             "", "## Per distinct claim", "",
             "| source | claim | verdict | rows: agree / differ / not decidable |", "|---|---|---|---|"]
    for (source, claim), members in groups.items():
        counts = " / ".join(str(sum(c.verdict == v for c in members)) for v in (AGREES, DIFFERS, UNDECIDED))
        lines.append(f"| {source} | {claim} | **{verdicts[(source, claim)]}** | {counts} |")
    lines += ["", "## Every row", "",
              "| source | claim | paper | ours | verdict | note |", "|---|---|---|---|---|---|"]
    for c in rows:
        lines.append(f"| {c.source} | {c.statement} | {c.paper} | {c.ours} | **{c.verdict}** | {c.note} |")
    if explored:
        lines += ["", "## Exploration (no verdict)", "",
                  "| source | quantity | paper | ours | note |", "|---|---|---|---|---|"]
        for c in explored:
            lines.append(f"| {c.source} | {c.statement} | {c.paper} | {c.ours} | {c.note} |")
    return "\n".join(lines) + "\n"


def read_percolation(entries, paths):
    """{N: {phi: (P vs strain, P vs Z, configurations)}} from {N: [(phi, configurations)]}
    and the flat list of each entry's percolation_strain.csv and percolation_z.csv in turn."""
    files = iter(paths)
    return {int(N): {float(phi): (read_table(next(files)), read_table(next(files)), n) for phi, n in rows}
            for N, rows in entries.items()}
