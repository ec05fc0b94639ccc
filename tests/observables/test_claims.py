"""The claims table's verdict rules (analysis.observables.claims) on runs whose answer is
known by construction: a jamming strain placed where Z crosses D + 1 or away from it, a
steady or a rising Z, a binomial percolation probability."""

import math
import re
from pathlib import Path

import numpy as np
import pytest

from analysis.io.table import Table
from analysis.observables.claims import (
    Run,
    anisotropy_claims,
    dem_jamming_claims,
    ensemble_claims,
    fig5c_claim,
    jamming_claims,
    jamming_strains,
    limit_claim,
    marginal_claims,
    percolation_claims,
    pooled_threshold,
    saturation_strain,
    steady_state,
    table1_claims,
)
from analysis.observables.claims_table import markdown
from analysis.observables.contacts import Z_CONVENTIONS
from analysis.observables.paper_values import PAPER, QUOTES, in_claim_range
from analysis.observables.verdicts import (
    AGREES,
    DIFFERS,
    EXPLORATION,
    UNDECIDED,
    Claim,
    Estimate,
    by_distinct_claim,
    claim_verdict,
    order_verdict,
    value_verdict,
)


def test_value_verdict_two_standard_errors_plus_resolution():
    est = Estimate.of([1.0, 1.2, 0.8, 1.1, 0.9])            # mean 1, se = 0.0707
    assert value_verdict(est, 1.1) == AGREES                 # 1.4 se
    assert value_verdict(est, 1.2) == DIFFERS                # 2.8 se
    assert value_verdict(est, 1.2, resolution=0.1) == AGREES
    assert value_verdict(Estimate.of([1.0, 1.1]), 1.05) == UNDECIDED       # n < 3
    # found in 2 runs of 5: a mean over the runs that happened to find it
    assert value_verdict(Estimate.of([1.0, 1.0, 1.0, math.nan, math.nan, math.nan, math.nan]), 1.0) == UNDECIDED


def test_order_verdict_is_three_way():
    assert order_verdict(Estimate(0.5, 0.1, 5)) == AGREES
    assert order_verdict(Estimate(-0.5, 0.1, 5)) == DIFFERS
    assert order_verdict(Estimate(0.1, 0.1, 5)) == UNDECIDED
    assert order_verdict(Estimate(0.25, 0.1, 5), resolution=0.1) == UNDECIDED


def test_an_order_whose_predicted_gap_is_absent_beyond_the_error_differs():
    """The intermediate phase: the paper's gap 3.0 - 2.89; ours 0.000 +- 0.007 lies 15
    errors below it: the gap is absent, which is a disagreement, not an undecided order."""
    absent = Estimate(0.0, 0.007, 4)
    assert order_verdict(absent) == UNDECIDED                      # no size predicted
    assert order_verdict(absent, predicted_gap=0.11) == DIFFERS
    assert order_verdict(Estimate(0.05, 0.03, 4), predicted_gap=0.11) == UNDECIDED   # 0.11 within reach
    assert order_verdict(Estimate(0.2, 0.03, 4), predicted_gap=0.11) == AGREES


def _runs(z_of_strain, n_seeds=4, noise=0.02, jump_at=None, dim=3, phi=0.6, n=201, seed=0):
    """Runs whose Z_all follows ``z_of_strain`` (plus noise) and whose <f_c> jumps at
    ``jump_at`` (per seed, a list)."""
    rng = np.random.default_rng(seed)
    strain = np.linspace(0, 1, n)
    runs = []
    for k in range(n_seeds):
        z = z_of_strain(strain) + noise * rng.standard_normal(n)
        series = Table({"strain": strain, "z_all": z, "z": z, "z_core2": z})
        forces = {}
        if jump_at is not None:
            fs = strain[::5]
            forces["inf"] = Table({"strain": fs, "mean_force": np.where(fs >= jump_at[k], 1.0, 0.0),
                                          "stress_anisotropy": np.where(fs >= jump_at[k], 0.5, np.nan)})
        runs.append(Run(dim, 100, phi, k + 1, series, forces))
    return runs


def test_steady_state_tells_flat_from_rising():
    assert steady_state(_runs(lambda g: 4.5 + 0 * g)).steady
    assert not steady_state(_runs(lambda g: 3.0 + 2.0 * g)).steady
    # steady means no longer rising (docs/claims.md): a falling Z is steady
    assert steady_state(_runs(lambda g: 5.0 - 2.0 * g)).steady
    # one seed has no spread to compare the drift with
    assert not steady_state(_runs(lambda g: 4.5 + 0 * g, n_seeds=1)).steady


def test_z_at_jamming_agrees_where_the_jump_is_at_z_equal_d_plus_1_and_differs_elsewhere():
    ramp = lambda g: 3.0 + 2.0 * g              # Z = 4 at strain 0.5
    on = jamming_claims(_runs(ramp, jump_at=[0.5] * 4), 3, 100, ["inf"])
    off = jamming_claims(_runs(ramp, jump_at=[0.8] * 4), 3, 100, ["inf"])
    row = lambda rows: next(c for c in rows if c.key == "z_at_jamming")
    assert row(on).verdict == AGREES and abs(row(on).value - 4.0) < 0.05
    assert row(off).verdict == DIFFERS and abs(row(off).value - 4.6) < 0.05
    # jammed in 1 run of 4: not decidable
    few = jamming_claims(_runs(ramp, jump_at=[0.5, 2, 2, 2]), 3, 100, ["inf"])
    assert row(few).verdict == UNDECIDED


def test_lower_limit_is_bracketed_by_the_grid():
    jammed = {0.55: 0.0, 0.56: 0.25, 0.57: 0.75, 0.58: 1.0}
    steady = {p: True for p in jammed}
    assert limit_claim("k", "s", "t", 0.565, jammed, steady).verdict == AGREES
    assert limit_claim("k", "s", "t", 0.55, jammed, steady).verdict == DIFFERS
    assert limit_claim("k", "s", "t", 0.565, jammed, {**steady, 0.56: False}).verdict == UNDECIDED
    assert limit_claim("k", "s", "t", 0.55, {p: 0.0 for p in jammed}, steady).verdict == UNDECIDED
    # a density that jams below a non-jamming one does not extend the limit downwards
    assert limit_claim("k", "s", "t", 0.565, {**jammed, 0.55: 1.0}, steady).verdict == AGREES


@pytest.mark.parametrize("n", [30, 300])
def test_pooled_threshold_error_is_the_binomial_band(n):
    x = np.linspace(0, 1, 1001)
    p = np.clip((x - 0.3) / 0.4, 0, 1)          # P = 1/2 at 0.5, slope 2.5
    est = pooled_threshold(x, p, n)
    assert est.value == pytest.approx(0.5, abs=1e-3)
    assert est.error == pytest.approx(0.5 / math.sqrt(n) / 2.5, rel=0.02)


def test_saturation_strain_of_a_ramp_to_a_plateau():
    g = np.linspace(0, 1, 101)
    a = np.where(g < 0.2, np.nan, np.minimum(g, 0.5))        # rises from 0.2, flat from 0.5
    assert saturation_strain(g, a) == pytest.approx(0.45, abs=0.011)
    assert math.isnan(saturation_strain(g, np.full_like(g, np.nan)))


def _z_window(lo, hi, n_frames, n_solved, n_configurations, theta=1.3, gamma_g=0.55):
    return {"phi": 0.61, "z_window_lo": lo, "z_window_hi": hi, "strain_lo": 0.1, "strain_hi": 0.2,
            "n_frames": n_frames, "n_solved": n_solved, "n_configurations": n_configurations,
            "theta": theta, "theta_error": 0.01, "gamma_g": gamma_g, "gamma_g_error": 0.001}


def test_a_z_window_is_judged_on_the_runs_of_its_solved_frames():
    """theta is fitted to the forces of the solved frames alone, and the frames of one run
    are not independent configurations: 20 solved frames of 2 runs decide nothing, the
    same from 3 runs do; a window of 215 frames of which 1 has forces rests on one run."""
    rows = marginal_claims([], [_z_window(3.0, 4.0, 215, 1, 1), _z_window(3.0, 4.0, 215, 20, 3),
                                _z_window(3.0, 4.0, 215, 20, 2), _z_window(4.0, 4.3, 112, 7, 3),
                                _z_window(5.0, math.inf, 722, 2, 2)], [], 2000)
    assert [r.verdict for r in rows] == [UNDECIDED, DIFFERS, UNDECIDED, AGREES, UNDECIDED]
    assert "1 of 215 frames with forces, from 1 runs" in rows[0].note
    assert [r.n for r in rows] == [1, 3, 2, 3, 2]


def test_alpha_mean_of_frames_that_never_jam_decides_nothing():
    """alpha_mean = 0 where only F = 0 balances: the claim is that a jammed solution space
    shrinks towards the limit, which such frames do not test."""
    def row(baseline):
        return {"phi": 0.79, "alpha_mean": 0.0, "alpha_std": 0.0, "n_frames": 6,
                "alpha_random_baseline": baseline}
    unjammed = ensemble_claims([row(math.nan)], 2, 0.79)[0]
    jammed = ensemble_claims([row(40.0)], 2, 0.79)[0]
    assert unjammed.verdict == UNDECIDED and "no frame jammed" in unjammed.note
    assert jammed.verdict == AGREES


def test_fig5c_point_is_z_all_at_its_strain_and_density():
    """Fig. 5(c)'s Z = 2.928 at phi 0.82, strain 0.082 (2D): Z_all read at that strain, a
    value row; no row at another density."""
    rising = _runs(lambda g: 2.0 + 10.0 * g, dim=2, phi=0.82, noise=0.01)
    (row,) = fig5c_claim(rising, 100)
    assert row.key == "fig5c_z" and row.paper_value == 2.928
    assert row.value == pytest.approx(2.82, abs=0.02) and row.verdict == DIFFERS
    near = _runs(lambda g: 2.108 + 10.0 * g, dim=2, phi=0.82, noise=0.01)
    assert fig5c_claim(near, 100)[0].verdict == AGREES
    assert fig5c_claim(_runs(lambda g: 2.0 + 10.0 * g, dim=2, phi=0.80), 100) == []


def test_z_at_jamming_at_finite_mu_counts_the_contacts_that_carry_force():
    """mu = 1: the paper's Z counts force-carrying contacts (Fig. 2's caption). Z_all is
    3.5 at the jump and the load-bearing Z is 4.0: the row reads the latter."""
    runs = _runs(lambda g: 3.0 + 1.0 * g, jump_at=[0.5] * 4)
    for r in runs:
        fs = r.forces.pop("inf")
        r.forces["1"] = Table({**{k: fs[k] for k in ("strain", "mean_force", "stress_anisotropy")},
                               "z_load_bearing": np.where(np.asarray(fs["mean_force"]) > 0, 4.0, 0.0)})
    (row,) = [c for c in jamming_claims(runs, 3, 100, ["1"]) if c.key == "z_at_jamming"]
    assert row.value == pytest.approx(4.0) and row.verdict == AGREES
    assert "force-carrying" in row.statement


def test_a_bisected_jamming_strain_is_read_at_its_own_frame_and_resolution():
    """The force grid (every 5th of 201 frames) jumps between 0.475 and 0.5; the bisection
    (python -m analysis jamming) found the jump at 0.49.  gamma_J and Z at it follow the
    bisection: the load-bearing Z of the bisection frame (4.0), not an interpolation
    between the grid's unjammed 0 and jammed 4.0, and the resolution is one AQS step."""
    runs = _runs(lambda g: 3.0 + 1.0 * g, jump_at=[0.5] * 4, noise=0.0)
    for r in runs:
        fs = r.forces.pop("inf")
        r.forces["1"] = Table({**{k: fs[k] for k in ("strain", "mean_force", "stress_anisotropy")},
                               "z_load_bearing": np.where(np.asarray(fs["mean_force"]) > 0, 4.0, 0.0)})
        r.jamming["1"] = Table({"strain": np.array([0.485, 0.49]), "mean_force": np.array([0.0, 1.0]),
                                "z_load_bearing": np.array([0.0, 4.0])})
    gj, _, _, per_run = jamming_strains(runs, "1")
    assert per_run == pytest.approx([0.49] * 4)
    (row,) = [c for c in jamming_claims(runs, 3, 100, ["1"]) if c.key == "z_at_jamming"]
    assert row.value == pytest.approx(4.0) and "one AQS step" in row.note
    assert row.resolution == pytest.approx(abs((3.0 + 0.49) - (3.0 + 0.485)), rel=1e-6)


def _with_dem_shear(runs, jam_at, z_of_strain):
    """Give each run a DEM shear series (strain step 0.01) whose inertial number falls
    below the quasistatic limit at ``jam_at`` (pressure from ~0 to 100 at rate 1e-3) and
    whose Z_all follows ``z_of_strain``; its force grid becomes the mu = 1 one."""
    strain = np.round(np.arange(0, 0.31, 0.01), 10)
    for r in runs:
        r.dem_shear = Table({"strain": strain, "pressure": np.where(strain >= jam_at, 100.0, 1e-6),
                             "z_all": z_of_strain(strain)})
        r.forces["1"] = r.forces.pop("inf")          # the BCM grid, read at mu = 1
    return runs


def test_the_dem_jams_at_z_d_plus_1_and_in_2d_beside_bcm():
    """Fig. 1(d)/2 and the SI's 2D mu = 1 diagram: the DEM's Z_all at its jamming strain
    against D + 1; in 2D its strain against BCM's (3D: an exploration row, no verdict)."""
    rows = lambda runs, dim: {c.key: c for c in dem_jamming_claims(runs, dim, 100, 1e-3)}
    ramp3 = lambda g: 3.0 + 5.0 * g                      # Z_all = 4 at strain 0.2
    three = rows(_with_dem_shear(_runs(lambda g: 4.0 + 0 * g, jump_at=[0.5] * 4), 0.2, ramp3), 3)
    assert three["dem_at_d_plus_1"].verdict == AGREES and three["dem_at_d_plus_1"].value == pytest.approx(4.0)
    assert three["dem_bcm_3d"].verdict == EXPLORATION
    assert three["dem_bcm_3d"].value == pytest.approx(0.2 - 0.5, abs=1e-9)
    late = rows(_with_dem_shear(_runs(lambda g: 4.0 + 0 * g, jump_at=[0.5] * 4), 0.26, ramp3), 3)
    assert late["dem_at_d_plus_1"].verdict == DIFFERS and late["dem_at_d_plus_1"].value == pytest.approx(4.3)
    ramp2 = lambda g: 2.0 + 5.0 * g                      # Z_all = 3 at strain 0.2
    near = _with_dem_shear(_runs(lambda g: 3.0 + 0 * g, dim=2, phi=0.82, jump_at=[0.2] * 4), 0.2, ramp2)
    far = _with_dem_shear(_runs(lambda g: 3.0 + 0 * g, dim=2, phi=0.82, jump_at=[0.5] * 4), 0.2, ramp2)
    assert rows(near, 2)["dem_bcm_2d"].verdict == AGREES
    assert rows(far, 2)["dem_bcm_2d"].verdict == DIFFERS
    # below the paper's 2D mu = 1 limit (0.81) the claim says nothing: no row
    below = _with_dem_shear(_runs(lambda g: 3.0 + 0 * g, dim=2, phi=0.80, jump_at=[0.2] * 4), 0.2, ramp2)
    assert rows(below, 2) == {}


def test_the_2d_anisotropy_saturation_uses_its_magnitude():
    """The SI's 2D anisotropy (P2 - P1) / (P1 + P2) is <= 0: a plateau at -0.5 from the
    strain where Z_all = 3 saturates there (a plateau above 0 is never found)."""
    runs = _runs(lambda g: 2.0 + 2.0 * g, dim=2, phi=0.82, jump_at=[0.5] * 4, noise=0.0)
    for r in runs:
        r.forces["inf"] = Table({"strain": r.forces["inf"]["strain"], "mean_force": r.forces["inf"]["mean_force"],
                                 "stress_anisotropy": -np.asarray(r.forces["inf"]["stress_anisotropy"])})
    (row,) = anisotropy_claims(runs, 2, 100)
    assert row.source == "S14" and row.value == pytest.approx(0.0, abs=0.011) and row.verdict == AGREES


def _percolation(strain_at, z_at, n=30, one_at=None):
    """Pooled P(strain) and P(Z) tables: rigid and rigid + stress step up at the given
    strains and Z (None: never); with ``one_at``, rigid + stress in one direction too."""
    x = np.linspace(0, 1, 101)
    z = np.linspace(2.0, 4.0, 101)
    step = lambda grid, at: np.zeros_like(grid) if at is None else np.clip((grid - at) / 0.02 + 0.5, 0, 1)
    by_strain = Table({"strain": x, "percolates_rigid_all": step(x, strain_at[0]),
                       "percolates_stressed_all": step(x, strain_at[1]),
                       **({"percolates_stressed_one": step(x, one_at)} if one_at is not None else {})})
    by_z = Table({"z": z, "percolates_rigid_all": step(z, z_at[0]), "percolates_stressed_all": step(z, z_at[1])})
    return {0.8: (by_strain, by_z, n)}


def _claim_of(rows, key):
    return next(c for c in rows if c.key == key)


def _2d_runs(jump_at):
    """2D runs with Z_all = 2 + 2 gamma, and every Z convention of the table in their series."""
    runs = _runs(lambda g: 2.0 + 2.0 * g, dim=2, phi=0.8, jump_at=jump_at)
    for r in runs:
        r.series = Table({**r.series.columns, **{c: r.series["z_all"] for c in Z_CONVENTIONS}})
    return runs


def test_rigid_stress_percolation_without_jamming_differs():
    """Fig. 5(a) has rigid + stress percolation at the jamming strain: where it percolates
    in every run and BCM never jams, that is a disagreement (2D phi 0.79, 0.81), not an
    undecidable difference of a missing strain."""
    never = _2d_runs([5.0] * 4)
    rows = percolation_claims(_percolation((0.2, 0.3), (2.9, 3.0), n=4), never, 100, 0.01)
    row = _claim_of(rows, "stress_at_jamming")
    assert row.verdict == DIFFERS and "BCM jams in 0% of the runs" in row.note
    together = _2d_runs([0.3] * 4)
    rows = percolation_claims(_percolation((0.2, 0.3), (2.9, 3.0), n=4), together, 100, 0.01)
    assert _claim_of(rows, "stress_at_jamming").verdict == AGREES


def test_an_absent_intermediate_phase_differs():
    """Z_c(rigid) = Z_c(rigid + stress) to within a binomial band much smaller than the
    paper's gap of 0.11: differs; a gap of 0.1 agrees."""
    runs = _2d_runs([0.3] * 4)
    absent = _claim_of(percolation_claims(_percolation((0.2, 0.3), (3.0, 3.0), n=300), runs, 100, 0.01),
                       "intermediate_phase")
    assert absent.verdict == DIFFERS and abs(absent.value) < 1e-9
    present = _claim_of(percolation_claims(_percolation((0.2, 0.3), (2.9, 3.0), n=300), runs, 100, 0.01),
                        "intermediate_phase")
    assert present.verdict == AGREES


def test_a_density_outside_the_claims_range_gives_no_row():
    """Z = D + 1 at jamming is claimed above the lower limit: no row at 3D phi 0.55 (the
    paper: "above 0.55"), nor in 2D at mu = 1 below 0.81; rows at 0.56 and 0.81."""
    def rows(dim, phi, mu):
        runs = _runs(lambda g: dim + 0.5 * g, dim=dim, phi=phi, jump_at=[0.5] * 4)
        for r in runs:
            r.forces[mu] = Table({**r.forces["inf"].columns, "z_load_bearing": r.series["z_all"][::5]})
        return [c for c in jamming_claims(runs, dim, 100, [mu]) if c.key == "z_at_jamming"]
    assert rows(3, 0.55, "inf") == [] and len(rows(3, 0.56, "inf")) == 1
    assert rows(2, 0.79, "1") == [] and len(rows(2, 0.81, "1")) == 1 and len(rows(2, 0.79, "inf")) == 1
    assert in_claim_range(3, "1", 0.5501) and not in_claim_range(2, "inf", 0.789)


def test_the_z_convention_rows_carry_no_verdict_and_no_count():
    """Which Z convention gives the paper's 2D number is an exploration: its rows have no
    verdict, are left out of every tally and appear in a table of their own."""
    runs = _2d_runs([0.3] * 4)
    rows = percolation_claims(_percolation((0.2, 0.3), (2.9, 3.0), n=4), runs, 100, 0.01)
    explored = [c for c in rows if c.key == "z_convention"]
    assert explored and {c.verdict for c in explored} == {EXPLORATION}
    text = markdown(rows, "t")
    groups = by_distinct_claim(rows)
    assert not any(key[1].startswith(("z at", "z_all at", "z_core2 at")) for key in groups)
    assert "## Exploration (no verdict)" in text and f"{len(groups)} distinct claims" in text
    every = text.split("## Every row")[1].split("## Exploration")[0]
    assert not any(f"| {c.statement} |" in every for c in explored)


def test_a_distinct_claim_differs_where_one_of_its_rows_differs():
    rows = [Claim("k", "Fig. 1(d)", f"Z_all at the BCM jamming strain, 3D N = {N}, mu = inf, phi = {phi}",
                  "4", "x", verdict, "value") for N, phi, verdict in
            ((2000, 0.61, AGREES), (256, 0.61, AGREES), (2000, 0.58, UNDECIDED), (256, 0.58, DIFFERS))]
    (key, members), = by_distinct_claim(rows).items()
    assert key == ("Fig. 1(d)", "Z_all at the BCM jamming strain, 3D, mu = inf") and len(members) == 4
    assert claim_verdict(c.verdict for c in members) == DIFFERS
    assert claim_verdict([AGREES, UNDECIDED]) == AGREES and claim_verdict([UNDECIDED]) == UNDECIDED
    assert "1 distinct claims of the paper: 0 agrees, 1 differs, 0" in markdown(rows, "t")


def test_rigidity_percolates_before_jamming_and_before_one_direction_stress():
    """The paper: rigidity percolation precedes shear jamming, and rigid + stress
    percolation in one direction comes after rigid percolation (2D)."""
    runs = _2d_runs([0.3] * 4)
    perc = _percolation((0.2, 0.3), (2.9, 3.0), n=30, one_at=0.25)    # 30 pooled configurations, 4 BCM runs
    rows = percolation_claims(perc, runs, 100, 0.01)
    assert _claim_of(rows, "rigid_before_jamming").verdict == AGREES
    assert _claim_of(rows, "stressed_one_after_rigid").verdict == AGREES
    late = percolation_claims(_percolation((0.5, 0.6), (2.9, 3.0), n=30, one_at=0.4), runs, 100, 0.01)
    assert _claim_of(late, "rigid_before_jamming").verdict == DIFFERS
    assert _claim_of(late, "stressed_one_after_rigid").verdict == DIFFERS


def test_the_buckling_criterion_is_theta_b_above_one_minus_two_gamma_g():
    row = {"label": "0.61", "gamma_g": 0.46, "gamma_g_error": 0.01, "theta": 1.7, "theta_error": 0.05,
           "theta_b": 0.77, "theta_b_error": 0.02}
    (buckling,) = [c for c in table1_claims([row], {0.61: 20}) if c.key == "buckling"]
    assert buckling.verdict == AGREES and abs(buckling.value - (0.77 - (1 - 0.92))) < 1e-12
    low = {**row, "theta_b": 0.02}
    assert [c for c in table1_claims([low], {0.61: 20}) if c.key == "buckling"][0].verdict == DIFFERS
    assert not [c for c in table1_claims([{**row, "label": "0.55"}], {0.55: 20}) if c.key == "buckling"]


PAPER_TEXT = Path(__file__).resolve().parents[3] / "shared/seed/000_804155fa9527482c.txt"


def _numbers(value):
    """Every number in a PAPER entry's value (tuples nested), as printed text candidates."""
    if isinstance(value, (tuple, list)):
        return [x for v in value for x in _numbers(v)]
    return [] if value is None else [value]


@pytest.mark.skipif(not PAPER_TEXT.exists(), reason=f"the paper's text is not at {PAPER_TEXT}")
def test_every_paper_number_stands_in_its_quote_and_every_quote_in_the_paper():
    text = " ".join(PAPER_TEXT.read_text().split())
    assert set(QUOTES) == set(PAPER) - {"table1"}
    for key, quote in QUOTES.items():
        assert " ".join(quote.split()) in text, key
        value = PAPER[key][0] if key not in ("s5_points", "s5_steady_z") else PAPER[key]
        for x in _numbers(value):
            assert re.search(rf"(?<![\d.]){re.escape(f'{x:g}')}(?![\d])", quote) or \
                   (x == int(x) and re.search(rf"(?<![\d.]){int(x)}(?![\d.])", quote)), (key, x)


@pytest.mark.skipif(not PAPER_TEXT.exists(), reason=f"the paper's text is not at {PAPER_TEXT}")
def test_table1_is_the_papers_table():
    """PAPER['table1'] against the SI's table of exponents, row by row."""
    rows = {}
    for line in PAPER_TEXT.read_text().splitlines():
        cells = [c.strip().strip("$ ") for c in line.split("\\\\")[0].split("&")]
        if len(cells) == 6 and re.fullmatch(r"0\.\d+", cells[0]):
            phi, gamma_g, _, theta, _, theta_b = cells
            rows[float(phi)] = tuple(None if c == "--" else float(c) for c in (gamma_g, theta, theta_b))
    assert rows == PAPER["table1"]


def test_every_figure_column_the_claims_read_is_declared_by_its_writer():
    """The claims table reads six figure tables by column name; each name it reads (rows
    are ``r``, ``low``, ``row`` in claims.py) is in a header the writers declare once in
    the observables (and write with), and read_rows refuses a table without them."""
    import analysis.observables.claims as claims_module
    from analysis.observables.dem_compare import DEM_COLUMNS
    from analysis.observables.ensemble_stats import ENSEMBLE_COLUMNS
    from analysis.observables.stability import TABLE_HEADER, WINDOW_HEADER, Z_WINDOW_HEADER
    from analysis.observables.stress_correlation import FAR_FIELD_COLUMNS
    src = Path(claims_module.__file__).read_text()
    read = set(re.findall(r"""\b(?:r|low|row)\[["']([a-z_0-9]+)["']\]""", src))
    declared = {*ENSEMBLE_COLUMNS, *TABLE_HEADER, *FAR_FIELD_COLUMNS, *DEM_COLUMNS, *WINDOW_HEADER, *Z_WINDOW_HEADER}
    assert len(read) > 15 and read <= declared, read - declared


def test_read_rows_names_the_columns_a_table_lacks(tmp_path):
    from analysis.io.network import NetworkFormatError
    from analysis.io.table import read_rows, write_rows
    path = tmp_path / "t.csv"
    write_rows(path, ["phi", "alpha_mean"], [[0.6, 40.0]])
    assert read_rows(path, ["phi"]) == [{"phi": "0.6", "alpha_mean": "40.0"}]
    with pytest.raises(NetworkFormatError, match=r"t.csv: column\(s\) n_frames, alpha_std missing"):
        read_rows(path, ["phi", "n_frames", "alpha_std"])
