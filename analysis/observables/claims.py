"""The paper's quantitative claims against our runs, claim family by claim family: each
claim's value in the paper (``paper_values``), ours with its error and the number of
configurations behind it, and a verdict by the fixed rules of ``verdicts``.

Rules of the families themselves (docs/claims.md):

* ``limit_claim``: the lower density limit is bracketed by the densities of the scene's
  grid: the lowest density from which on at least half of the runs jam at every higher
  density, and the density below it, which must be steady (Z no longer rising) to count
  as not jamming; the paper's limit agrees when it lies in that bracket.
* ``steady_state``: the last third of the strain is steady unless Z still rises across
  it: the mean over seeds of each seed's drift (a straight-line fit) exceeds both two of
  its standard errors and two standard errors of Z there.

``Run`` is one configuration (its series, its force series per mu, the bisection frames
of its jamming strain); ``all_claims`` makes every row.  Nothing here is tuned to the
paper: the paper's numbers enter only as the values the verdicts compare with.
"""

import math
from dataclasses import dataclass, field

import numpy as np

from analysis.observables.contacts import Z_CONVENTIONS
from analysis.observables.ensemble_stats import null_space_zero
from analysis.observables.jamming import (
    QUASISTATIC_I,
    dem_inertial_number,
    isostatic_transition,
    jamming_transition,
    quasistatic_transition,
)
from analysis.observables.paper_values import PAPER, in_claim_range
from analysis.observables.stability import marginal_strain
from analysis.observables.verdicts import (
    AGREES,
    DIFFERS,
    EXPLORATION,
    N_MIN,
    SIGMAS,
    UNDECIDED,
    Claim,
    Estimate,
    decidable,
    difference,
    make_claim,
    order_verdict,
    value_verdict,
)
from analysis.rigidity.percolation_stats import first_crossing
from analysis.io.statuses import SOLVED

STEADY_FRACTION = 1.0 / 3.0
SATURATION = 0.9     # stress anisotropy saturated: 90 % of its plateau (median of the last third)

# ----------------------------------------------------------------------------- runs

@dataclass
class Run:
    """One configuration: its strain series, its force series per mu (text: inf, 1) and,
    where the jamming strain was bisected (``python -m analysis jamming``), the series of
    the bisection's frames per mu; where the scene ran it, the DEM shear protocol's series."""

    dim: int
    N: int
    phi: float
    seed: int
    series: object                  # Table of series.csv
    forces: dict = field(default_factory=dict)   # mu text -> force_series Table
    jamming: dict = field(default_factory=dict)  # mu text -> force_series Table of the bisection frames
    dem_shear: object = None        # Table of dem_shear/series.csv (the DEM shear protocol, mu = 1)


def _value_at(strain, values, at):
    if not np.isfinite(at):
        return float("nan")
    return float(np.interp(at, np.asarray(strain, float), np.asarray(values, float)))


def _groups(runs, **match):
    out = {}
    for r in runs:
        if all(getattr(r, k) == v for k, v in match.items()):
            out.setdefault(r.phi, []).append(r)
    return dict(sorted(out.items()))


@dataclass(frozen=True)
class SteadyState:
    z: Estimate           # per-seed mean Z over the last third
    drift: float          # change of the seed-mean Z across the last third (line fit)
    steady: bool


def steady_window(strain, fraction=STEADY_FRACTION):
    """The frames of the last ``fraction`` of the strain: the steady-state window."""
    strain = np.asarray(strain, float)
    return strain >= strain[-1] * (1.0 - fraction) - 1e-12


def steady_state(runs, column="z_all", fraction=STEADY_FRACTION):
    """Has Z stopped rising over the last ``fraction`` of the strain of these runs (one
    density)?"""
    n = min(len(r.series["strain"]) for r in runs)
    strain = np.asarray(runs[0].series["strain"][:n], float)
    window = steady_window(strain, fraction)
    z = np.array([np.asarray(r.series[column][:n], float) for r in runs])
    per_seed = Estimate.of(z[:, window].mean(axis=1))
    x = strain[window]
    if x.size < 3:
        return SteadyState(per_seed, float("nan"), False)
    # each seed's drift across the window (line fit). Steady means no longer rising
    # (docs/claims.md): Z still rises when the mean drift is positive beyond its own noise
    # and beyond the uncertainty of Z itself; a falling Z is not rising
    drifts = Estimate.of([np.polyfit(x, zk, 1)[0] * (x[-1] - x[0]) for zk in z[:, window]])
    moving = drifts.value > SIGMAS * drifts.error and drifts.value > SIGMAS * per_seed.error
    # one seed: no spread to compare with, so never called steady
    steady = bool(np.isfinite(drifts.error) and not moving)
    return SteadyState(per_seed, drifts.value, steady)


def jamming_strains(runs, mu):
    """(Estimate of gamma_J over the runs, Estimate of Z_all at gamma_J, fraction of the
    runs jammed at all, gamma_J per run)."""
    per_run = [jamming_transition(r.forces[mu]["strain"], r.forces[mu]["mean_force"],
                                  refinement=(r.jamming[mu]["strain"], r.jamming[mu]["mean_force"])
                                  if mu in r.jamming else None) for r in runs]
    zs = [_value_at(r.series["strain"], r.series["z_all"], t.strain) for r, t in zip(runs, per_run)]
    jammed = sum(t.kind in ("found", "from-start") for t in per_run)
    strains = [t.strain for t in per_run]
    return Estimate.of(strains), Estimate.of(zs), jammed / len(runs), strains


def _force_column(run, mu, column):
    """(strain, column) of a run's force frames at mu, the bisection's among them."""
    f, b = run.forces[mu], run.jamming.get(mu)
    strain = np.asarray(f["strain"], float)
    values = np.asarray(f[column], float)
    if b is not None and len(b["strain"]):
        strain = np.concatenate([strain, np.asarray(b["strain"], float)])
        values = np.concatenate([values, np.asarray(b[column], float)])
        order = np.argsort(strain, kind="stable")
        strain, values = strain[order], values[order]
    return strain, values


def _step_name(runs, mu):
    return "one AQS step: gamma_J bisected" if all(mu in r.jamming for r in runs) else "one BCM step"


def _force_step(runs, mu):
    """The resolution of gamma_J: the strain between force frames, or between AQS
    frames where every run's jamming strain was bisected."""
    bisected = all(mu in r.jamming for r in runs)
    s = np.asarray(runs[0].series["strain"] if bisected else runs[0].forces[mu]["strain"], float)
    return float(np.median(np.diff(s))) if s.size > 1 else 0.0


# ----------------------------------------------------------------------------- claims

def jamming_claims(runs, dim, N, mus):
    """Fig. 1(d), 5(a), S10(a): Z = D + 1 at the shear-jamming strain, per mu and density;
    gamma_J(0.61) against S5; the lower density limit per mu."""
    out = []
    sys = f"{dim}D N = {N}"
    groups = _groups(runs, dim=dim, N=N)
    for mu in mus:
        jammed, steady = {}, {}
        for phi, rs in groups.items():
            rs = [r for r in rs if mu in r.forces]
            if not rs:
                continue
            gj, zj, frac, per_run = jamming_strains(rs, mu)
            if mu != "inf":      # the paper's Z at finite mu: contacts that carry force (Fig. 2)
                zj = Estimate.of([_value_at(*_force_column(r, mu, "z_load_bearing"), g)
                                  for r, g in zip(rs, per_run)], len(rs))
            jammed[phi] = frac
            steady[phi] = steady_state(rs).steady
            # resolution in Z: what Z_all changes over one force-balance step at gamma_J
            step = _force_step(rs, mu)
            dz = Estimate.of([_value_at(r.series["strain"], r.series["z_all"], g) -
                              _value_at(r.series["strain"], r.series["z_all"], g - step)
                              for r, g in zip(rs, per_run)]).value
            z_name = "Z_all" if mu == "inf" else "Z of force-carrying contacts"
            if in_claim_range(dim, mu, phi):
                out.append(make_claim("z_at_jamming", "Fig. 1(d), 5(a), S10(a)",
                                  f"{z_name} at the BCM jamming strain, {sys}, mu = {mu}, phi = {phi:g}",
                                  dim + 1, zj, value_verdict(zj, dim + 1, np.nan_to_num(abs(dz))),
                                  "value", f"gamma_J = {gj.text()}; resolution: Z_all change over {_step_name(rs, mu)}",
                                  np.nan_to_num(abs(dz))))
            if dim == 3 and mu == "inf" and abs(phi - 0.61) < 1e-9:
                p, src = PAPER["gamma_J_061"]
                out.append(make_claim("gamma_J", src, f"BCM jamming strain, {sys}, mu = inf, phi = 0.61",
                                  p, gj, value_verdict(gj, p, step), "value",
                                  f"resolution {step:g} ({_step_name(rs, mu)})", step))
        key = f"lower_limit_{dim}d_{mu}"
        if key in PAPER and jammed:
            p, src = PAPER[key]
            out.append(limit_claim(key, src, f"lower density limit of shear jamming, {sys}, mu = {mu}",
                                   p, jammed, steady))
    return out


def limit_claim(key, source, statement, paper, jammed, steady):
    """The lower limit bracketed on the density grid (module docstring)."""
    phis = sorted(jammed)
    at = None
    for k in range(len(phis) - 1, -1, -1):       # from the top while at least half jam
        if jammed[phis[k]] >= 0.5:
            at = phis[k]
        else:
            break
    if at is None:
        note = "no density of the grid jams in half of its runs"
        return Claim(key, source, statement, f"{paper}", f"> {phis[-1]:g}", UNDECIDED, "limit", note)
    below = [p for p in phis if p < at]
    if not below:        # the limit lies at or below the grid: only a limit above it differs
        return Claim(key, source, statement, f"{paper}", f"<= {at:g} (the grid's lowest density jams)",
                     DIFFERS if paper > at + 1e-9 else UNDECIDED, "limit",
                     "the grid does not go lower", at, float("nan"), 0)
    lo = below[-1]
    ours = f"in ({lo:g}, {at:g}]: {jammed[at]:.0%} of the runs jam at {at:g}, {jammed[lo]:.0%} at {lo:g}"
    if not steady.get(lo, False):
        return Claim(key, source, statement, f"{paper}", ours, UNDECIDED, "limit",
                     f"Z_all at {lo:g} still drifts over the last third of the strain: it may jam later",
                     at, float("nan"), 0)
    verdict = AGREES if lo < paper <= at + 1e-9 else DIFFERS
    return Claim(key, source, statement, f"{paper}", ours, verdict, "limit", "", at, at - lo, 0)


def z_curve_claims(runs, dim, N, phi):
    """S5: Z(gamma) at phi = 0.61 and its steady state (3D)."""
    rs = _groups(runs, dim=dim, N=N).get(phi, [])
    if not rs:
        return []
    sys = f"{dim}D N = {N}, phi = {phi:g}"
    out = []
    for gamma, z in PAPER["s5_points"]:
        est = Estimate.of([_value_at(r.series["strain"], r.series["z_all"], gamma) for r in rs])
        other = Estimate.of([_value_at(r.series["strain"], r.series["z"], gamma) for r in rs])
        out.append(make_claim("z_curve", "S5", f"Z_all at strain {gamma:g}, {sys}", z, est,
                          value_verdict(est, z), "value", f"(D+1)-core Z there: {other.text()}"))
    ss = steady_state(rs)
    out.append(make_claim("z_curve", "S5", f"steady-state Z_all (last third of the strain), {sys}",
                      PAPER["s5_steady_z"], ss.z,
                      value_verdict(ss.z, PAPER["s5_steady_z"]) if ss.steady else UNDECIDED, "value",
                      f"drift over the last third {ss.drift:+.3f}" + ("" if ss.steady else ": not steady")))
    return out


def fig5c_claim(runs, N, phi=0.82):
    """Fig. 5(c): Z = 2.928 at phi 0.82, strain 0.082 (2D): the one 2D point that fixes
    the paper's Z convention there."""
    rs = _groups(runs, dim=2, N=N).get(phi, [])
    if not rs:
        return []
    (gamma, z), src = PAPER["fig5c_z"]
    est = Estimate.of([_value_at(r.series["strain"], r.series["z_all"], gamma) for r in rs])
    core2 = Estimate.of([_value_at(r.series["strain"], r.series["z_core2"], gamma) for r in rs])
    return [make_claim("fig5c_z", src, f"Z_all at strain {gamma:g}, 2D N = {N}, phi = {phi:g}", z, est,
                   value_verdict(est, z), "value", f"2-core Z there: {core2.text()}")]


def steady_z_claims(runs, dim, N, paper_phi):
    """S3: the steady-state Z(phi) reaches D + 1 at the lower limit: the zero of a line fit
    of Z_ss - (D + 1) against phi over the steady densities, and Z_ss at the lowest one."""
    groups = _groups(runs, dim=dim, N=N)
    states = {phi: steady_state(rs) for phi, rs in groups.items()}
    steady = {phi: s for phi, s in states.items() if s.steady}
    sys = f"{dim}D N = {N}"
    if len(steady) < 2:
        return [Claim("steady_z", "S3", f"phi where the steady Z_all reaches D + 1, {sys}",
                      f"{paper_phi}", f"{len(steady)} steady densities", UNDECIDED, "value")]
    x = np.array(list(steady))
    fit = null_space_zero(x, [s.z.value - (dim + 1) for s in steady.values()])
    est = Estimate(fit.zero, fit.zero_error, fit.n_points)
    not_steady = sorted(set(states) - set(steady))
    out = [make_claim("steady_z", "S3", f"phi where the steady Z_all reaches D + 1 (line fit), {sys}",
                  paper_phi, est, value_verdict(est, paper_phi, n_min=N_MIN), "value",
                  f"fit over phi {x.min():g}-{x.max():g}" +
                  (f"; not steady (left out): {', '.join(f'{p:g}' for p in not_steady)}" if not_steady else ""))]
    lowest = min(groups)
    s = states[lowest]
    out.append(make_claim("steady_z", "S3", f"steady Z_all at phi = {lowest:g}, {sys}", dim + 1, s.z,
                      value_verdict(s.z, dim + 1) if s.steady else UNDECIDED, "value",
                      f"drift {s.drift:+.3f}" + ("" if s.steady else ": not steady")))
    return out


def ensemble_claims(table, dim, paper_phi):
    """Fig. 3(a), S3 from the ensemble figure's table: alpha_mean -> 0 at the lower limit,
    alpha_mean below the random baseline at 0.627, D_ns/6N's line vanishing at 0.55."""
    rows = sorted(table, key=lambda r: float(r["phi"]))
    if not rows:
        return []
    out = []
    low = rows[0]
    n = int(float(low["n_frames"]))
    # the claim is that a jammed solution space shrinks towards the limit: where no frame
    # jams, alpha = 0 only because F = 0 is the one balance (the baseline has no forces),
    # so no configuration tests it
    jammed = np.isfinite(float(low["alpha_random_baseline"]))
    est = Estimate(float(low["alpha_mean"]), float(low["alpha_std"]) / math.sqrt(max(n, 1)), n if jammed else 0, n)
    out.append(make_claim("alpha_mean", "Fig. 3(a)", f"alpha_mean (deg) at the lowest phi = {float(low['phi']):g}, {dim}D",
                      0.0, est, value_verdict(est, 0.0), "value",
                      "n: steady-state frames (configurations) pooled over seeds" if jammed else
                      "no frame jammed: alpha = 0 because F = 0 is the only balance, which does not "
                      "test a jammed solution space shrinking"))
    top = [r for r in rows if abs(float(r["phi"]) - 0.627) < 1e-9]
    if top:
        r = top[0]
        n = int(float(r["n_frames"]))
        est = Estimate(float(r["alpha_mean"]), float(r["alpha_std"]) / math.sqrt(max(n, 1)), n)
        base, src = PAPER["alpha_random_baseline"]
        diff = Estimate(base - est.value, est.error, n)
        out.append(make_claim("alpha_mean", src, f"alpha_mean (deg) at phi = 0.627 below the random baseline, {dim}D",
                          f"below {base}", est, order_verdict(diff), "order",
                          f"our baseline for these networks: {float(r['alpha_random_baseline']):.3g}"))
    if dim == 3:
        zero, err = float(low["d_ns_zero_phi"]), float(low["d_ns_zero_phi_error"])
        n = sum(int(float(r["n_null_space"])) for r in rows)
        est = Estimate(zero, err, n)
        out.append(make_claim("d_ns", "S3", "phi where the line fit of D_ns/6N vanishes, 3D", paper_phi, est,
                          value_verdict(est, paper_phi), "value", "n: frames with D_ns, all densities"))
    return out


def table1_claims(table, n_configurations):
    """Table 1: gamma_g, theta, theta_b per density (3D, steady state), the stability
    margin theta - (1/gamma_g - 2) per density and the density where it vanishes."""
    out, margins, buckling = [], {}, []
    for row in table:
        phi = round(float(row["label"]), 3)
        n = n_configurations.get(phi, 0)
        values = {k: Estimate(float(row[k]), float(row[f"{k}_error"]), n)
                  for k in ("gamma_g", "theta", "theta_b")}
        g, tb = values["gamma_g"], values["theta_b"]
        if np.isfinite(g.value) and np.isfinite(values["theta"].value) and g.value > 0:
            m_err = math.sqrt(values["theta"].error ** 2 + (g.error / g.value ** 2) ** 2)
            margins[phi] = Estimate(values["theta"].value - (1 / g.value - 2), m_err, n)
        (a, b), src = PAPER["buckling"]
        if np.isfinite(g.value) and np.isfinite(tb.value) and in_claim_range(3, "inf", phi):
            margin = Estimate(tb.value - (a - b * g.value), math.sqrt(tb.error ** 2 + (b * g.error) ** 2), n)
            buckling.append(make_claim("buckling", src, f"theta_b - (1 - 2 gamma_g) > 0 (stable to buckling) at "
                                   f"phi = {phi:g}, 3D", "> 0", margin, order_verdict(margin), "order",
                                   f"theta_b {tb.text()}, gamma_g {g.text()}"))
        paper = PAPER["table1"].get(phi)
        if paper is None:
            continue
        for k, p in zip(("gamma_g", "theta", "theta_b"), paper):
            if p is not None:
                out.append(make_claim("table1", "Table 1", f"{k} at phi = {phi:g}, 3D", p, values[k],
                                  value_verdict(values[k], p), "value",
                                  "error: the maximum-likelihood fit's; n: steady-state configurations"))
    for phi, m in sorted(margins.items()):
        if not in_claim_range(3, "inf", phi):
            continue
        out.append(make_claim("stability", "Fig. 4(d), Table 1",
                          f"theta - (1/gamma_g - 2) > 0 (stable to extended modes) at phi = {phi:g}, 3D",
                          "> 0 above 0.55", m, order_verdict(m), "order"))
    if len(margins) >= 2:
        fit = null_space_zero(list(margins), [m.value for m in margins.values()])
        est = Estimate(fit.zero, fit.zero_error, fit.n_points)
        out.append(make_claim("stability", "Fig. 4(d)", "phi where the stability margin vanishes (line fit), 3D",
                          PAPER["lower_limit_3d_inf"][0], est,
                          value_verdict(est, PAPER["lower_limit_3d_inf"][0]), "value"))
    return out + buckling


def marginal_claims(windows, z_windows, runs, N):
    """Fig. 4(b): the marginal strain (from which theta > 1/gamma_g - 2 in every later strain
    window) at the BCM jamming strain, per density; Fig. 4(f) in the paper's Z windows:
    unstable below Z = D + 1 = 4, stable above (``windows``, ``z_windows``: the
    marginal-stability figure's tables, 3D)."""
    out = []
    groups = _groups(runs, dim=3, N=N)
    by_phi = {}
    for r in windows:
        by_phi.setdefault(round(float(r["phi"]), 3), []).append(r)
    for phi, rows in sorted(by_phi.items()):
        if not in_claim_range(3, "inf", phi):
            continue
        rows = sorted(rows, key=lambda r: float(r["strain_lo"]))
        g = marginal_strain([float(r["strain_lo"]) for r in rows], [float(r["stable"]) for r in rows])
        rs = [r for r in groups.get(phi, []) if "inf" in r.forces]
        if not rs:
            continue
        gj = jamming_strains(rs, "inf")[0]
        width = float(np.median([float(r["strain_hi"]) - float(r["strain_lo"]) for r in rows]))
        d = Estimate(g - gj.value, gj.error, gj.n if np.isfinite(g) else 0, gj.n_runs)
        out.append(make_claim("marginal_strain", "Fig. 4(b)",
                          f"marginal strain minus BCM jamming strain, 3D N = {N}, phi = {phi:g}", 0.0, d,
                          value_verdict(d, 0.0, width), "value",
                          f"marginal strain {g:.3g} (lower end of its strain window), gamma_J {gj.text()}; "
                          f"resolution: the median window width", width))
    for r in z_windows:
        lo, hi = float(r["z_window_lo"]), float(r["z_window_hi"])
        theta, te = float(r["theta"]), float(r["theta_error"])
        gg, ge = float(r["gamma_g"]), float(r["gamma_g_error"])
        n, n_solved = int(float(r["n_frames"])), int(float(r["n_solved"]))
        n_configurations = int(float(r["n_configurations"]))
        margin = theta - (1 / gg - 2) if gg > 0 else float("nan")
        err = math.sqrt(te ** 2 + (ge / gg ** 2) ** 2) if gg > 0 else float("nan")
        # theta is fitted to P(f) of the solved frames only; frames of one run are not
        # independent configurations: n is the runs with a solved frame in the window
        est = Estimate(margin, err, n_configurations if np.isfinite(margin) else 0, n_configurations)
        stable_expected = lo >= 4.0 - 1e-9
        verdict = order_verdict(est if stable_expected else Estimate(-est.value, est.error, est.n, est.n_runs))
        window = f"[{lo:g}, {hi:g})" if np.isfinite(hi) else f"[{lo:g}, SS]"
        out.append(make_claim("z_windows", "Fig. 4(e), 4(f), S5",
                          f"theta - (1/gamma_g - 2) in the Z_all window {window}, 3D N = {N}, "
                          f"phi = {float(r['phi']):g}", "> 0" if stable_expected else "< 0 (before jamming)",
                          est, verdict, "order",
                          f"{n_solved} of {n} frames with forces, from {n_configurations} runs; strain "
                          f"{float(r['strain_lo']):.3g}-{float(r['strain_hi']):.3g}; gamma_g {gg:.3g}"))
    return out


def saturation_strain(strain, values, fraction=SATURATION):
    """First strain where ``values`` reach ``fraction`` of their plateau (median of the
    last third of the finite values); NaN if there is no positive plateau."""
    strain, values = np.asarray(strain, float), np.asarray(values, float)
    ok = np.isfinite(values)
    if ok.sum() < 3:
        return float("nan")
    v = values[ok]
    plateau = float(np.median(v[-max(1, v.size // 3):]))
    if not plateau > 0:
        return float("nan")
    hit = np.flatnonzero(ok & (np.nan_to_num(values) >= fraction * plateau))
    return float(strain[hit[0]]) if hit.size else float("nan")


def anisotropy_claims(runs, dim, N):
    """Fig. 3(b) (3D; S14 in 2D): the stress anisotropy's magnitude (BCM, mu = inf)
    saturates where Z = D + 1."""
    out = []
    for phi, rs in _groups(runs, dim=dim, N=N).items():
        rs = [r for r in rs if "inf" in r.forces]
        if not rs or not in_claim_range(dim, "inf", phi):
            continue
        diffs = []
        for r in rs:       # its magnitude: the 2D definition (SI, as printed) is <= 0
            sat = saturation_strain(r.forces["inf"]["strain"], np.abs(np.asarray(r.forces["inf"]["stress_anisotropy"], float)))
            iso = isostatic_transition(r.series["strain"], r.series["z_all"], dim)
            diffs.append(sat - iso.strain if iso.kind == "found" else float("nan"))
        est = Estimate.of(diffs)
        out.append(make_claim("anisotropy", "Fig. 3(b)" if dim == 3 else "S14",
                          f"strain of stress-anisotropy saturation minus strain of Z_all = D + 1, "
                          f"{dim}D N = {N}, phi = {phi:g}", 0.0, est,
                          value_verdict(est, 0.0, _force_step(rs, "inf")), "value",
                          f"saturation: {SATURATION:.0%} of the plateau; resolution: one BCM step",
                          _force_step(rs, "inf")))
    return out


def stress_correlation_claims(table, paper_phi=0.61):
    """S8: the contact-stress correlation (the SI's, no mean taken off) stays finite at
    large distance in the shear plane xz above the lower limit and vanishes in the other
    planes. ``table``: each run's far field per plane (`far_field_rows`), so n counts
    configurations."""
    out = []
    by = {}
    for r in table:
        by.setdefault((round(float(r["phi"]), 3), r["plane"]), []).append(float(r["far_correlation"]))
    for (phi, plane), values in sorted(by.items()):
        est = Estimate.of(values)          # over the configurations
        if plane == "xz" and in_claim_range(3, "inf", phi):
            out.append(make_claim("stress_correlation", "S8", f"far-field stress correlation in xz > 0, 3D, phi = {phi:g}",
                              "> 0 above 0.55", est, order_verdict(est), "order",
                              "each configuration's mean over the outer third of the distances"))
        elif abs(phi - paper_phi) < 1e-9:
            out.append(make_claim("stress_correlation", "S8", f"far-field stress correlation in {plane} = 0, 3D, phi = {phi:g}",
                              0.0, est, value_verdict(est, 0.0), "value",
                              "each configuration's mean over the outer third of the distances"))
    return out


def pooled_threshold(x, p, n_configurations):
    """Where a probability pooled over configurations first reaches 1/2, with the error
    from its binomial spread: half the x-range over which P crosses 1/2 -+ 1/(2 sqrt n)."""
    x, p = np.asarray(x, float), np.asarray(p, float)
    x, p = x[np.isfinite(p)], p[np.isfinite(p)]          # Z bins without frames
    if n_configurations < 1 or x.size == 0:
        return Estimate(float("nan"), float("nan"), 0, max(n_configurations, 0))
    mid = first_crossing(x, p, 0.5)
    d = 0.5 / math.sqrt(n_configurations)
    lo, hi = first_crossing(x, p, 0.5 - d), first_crossing(x, p, min(0.5 + d, 1.0))
    err = 0.5 * (hi - lo) if np.isfinite(lo) and np.isfinite(hi) else float("nan")
    return Estimate(mid, err, n_configurations if np.isfinite(mid) else 0, n_configurations)


def percolation_claims(percolation, runs, N, rigidity_step):
    """Fig. 5(a), (b), S11 (2D): rigid percolation before Z = 3, rigid + stress percolation
    at the BCM jamming strain, the intermediate phase (Z_c rigid < Z_c rigid + stress), and
    the thresholds in Z against the paper's.  ``percolation``: phi -> (P vs strain table,
    P vs Z table, configurations)."""
    out = []
    groups = _groups(runs, dim=2, N=N)
    for phi, (by_strain, by_z, n) in sorted(percolation.items()):
        if not in_claim_range(2, "inf", phi):
            continue
        rs = groups.get(phi, [])
        g_rigid = pooled_threshold(by_strain["strain"], by_strain["percolates_rigid_all"], n)
        g_stress = pooled_threshold(by_strain["strain"], by_strain["percolates_stressed_all"], n)
        z_rigid = pooled_threshold(by_z["z"], by_z["percolates_rigid_all"], n)
        z_stress = pooled_threshold(by_z["z"], by_z["percolates_stressed_all"], n)
        iso = Estimate.of([isostatic_transition(r.series["strain"], r.series["z_all"], 2).strain for r in rs],
                          len(rs))
        sys = f"2D N = {N}, phi = {phi:g}"
        out.append(make_claim("rigid_before_z3", "Fig. 5(a)", f"rigid percolation strain before the Z_all = 3 strain, {sys}",
                          "before", g_rigid, order_verdict(difference(g_rigid, iso), rigidity_step), "order",
                          f"Z_all = 3 at strain {iso.text()}", rigidity_step))
        if "percolates_stressed_one" in by_strain.columns:
            g_one = pooled_threshold(by_strain["strain"], by_strain["percolates_stressed_one"], n)
            out.append(make_claim("stressed_one_after_rigid", PAPER["stressed_one_after_rigid"][1],
                              f"rigid percolation strain before rigid + stress percolation in one direction, {sys}",
                              "before", g_rigid, order_verdict(difference(g_rigid, g_one), rigidity_step), "order",
                              f"rigid + stress, one direction: {g_one.text()}", rigidity_step))
        bcm = [r for r in rs if "inf" in r.forces]
        if bcm:
            gj, _, jam_fraction, _ = jamming_strains(bcm, "inf")
            step = max(rigidity_step, _force_step(bcm, "inf"))
            out.append(make_claim("rigid_before_jamming", PAPER["rigid_before_jamming"][1],
                              f"rigid percolation strain before the BCM jamming strain, {sys}", "before", g_rigid,
                              order_verdict(difference(g_rigid, gj), step), "order",
                              f"gamma_J {gj.text()}; resolution: the coarser of the two strain grids", step))
            d = difference(gj, g_stress)
            verdict = value_verdict(d, 0.0, _force_step(bcm, "inf"))
            note = f"rigid + stress {g_stress.text()}, gamma_J {gj.text()}"
            # the paper has them together: one without the other (in half the runs) differs
            percolates = bool(np.isfinite(g_stress.value))
            if n >= N_MIN and len(bcm) >= N_MIN and percolates != (jam_fraction >= 0.5):
                verdict = DIFFERS
                note += (f"; rigid + stress percolates, BCM jams in {jam_fraction:.0%} of the runs" if percolates
                         else f"; BCM jams in {jam_fraction:.0%} of the runs, rigid + stress does not percolate")
            out.append(make_claim("stress_at_jamming", "Fig. 5(a)",
                              f"rigid + stress percolation strain minus BCM jamming strain, {sys}", 0.0, d,
                              verdict, "value", note, _force_step(bcm, "inf")))
        gap = PAPER["z_c_stressed"][0] - PAPER["z_c_rigid"][0]
        out.append(make_claim("intermediate_phase", "Fig. 5(b)", f"Z_c(rigid) < Z_c(rigid + stress), {sys}",
                          f"{PAPER['z_c_rigid'][0]} < {PAPER['z_c_stressed'][0]}", difference(z_rigid, z_stress),
                          order_verdict(difference(z_rigid, z_stress), predicted_gap=gap), "order",
                          f"Z_c rigid {z_rigid.text()}, rigid + stress {z_stress.text()}; "
                          f"the paper's gap {gap:.2g}: absent beyond the error differs"))
        for key, est, strain in (("z_c_rigid", z_rigid, g_rigid), ("z_c_stressed", z_stress, g_stress)):
            p, src = PAPER[key]
            out.append(make_claim(key, src, f"percolation threshold Z_c ({key[4:]}), {sys}", p, est,
                              value_verdict(est, p), "value",
                              "the paper's value is from its system-size analysis (N up to 1e6); ours at this N"))
            # which Z convention would give the paper's number: each one at the pooled strain
            for c in Z_CONVENTIONS:
                zc = Estimate.of([_value_at(r.series["strain"], r.series[c], strain.value) for r in rs])
                out.append(make_claim("z_convention", src, f"{c} at the {key[4:]} percolation strain, {sys}", p, zc,
                                  EXPLORATION, "exploration",
                                  f"strain {strain.text()}; {Z_CONVENTIONS[c]}; as the value rule would judge it: "
                                  f"{value_verdict(zc, p)}"))
    return out


def mean_z_c_claim(critical, phi, N):
    """Methods / Fig. 5(d): <Z_c>, the Z where each configuration's rigid + stress cluster
    first spans one direction (``critical``: the percolation command's critical_z.json)."""
    zc = [np.nan if x is None else x for x in critical["per_configuration"]]
    est = Estimate.of(zc)
    p, src = PAPER["mean_z_c_stressed_one"]
    return make_claim("mean_z_c", src, f"<Z_c> (rigid + stress, one direction), 2D N = {N}, phi = {phi:g}", p, est,
                  value_verdict(est, p), "value", f"{critical['z_column']} at each configuration's first spanning frame")


def cluster_exponent_claims(sizes_dz, critical, phi, N):
    """Fig. 5(d): the exponent of n(s) of rigid + stress clusters at each dZ = Z_c - Z, by
    a least-squares line in log-log over the filled bins below the largest tenth of s."""
    s = np.sqrt(np.asarray(sizes_dz["s_low"], float) * np.asarray(sizes_dz["s_high"], float))
    p, src = PAPER["cluster_exponent"]
    n_conf = sum(x is not None for x in critical["per_configuration"])
    out = []
    for dz in critical["dz"]:
        n = np.asarray(sizes_dz[f"n_s_dz{dz:g}"], float)
        ok = (n > 0) & (s < 0.1 * s.max())
        if ok.sum() < 3:
            est = Estimate(float("nan"), float("nan"), 0, n_conf)
        else:
            (a, _), cov = np.polyfit(np.log(s[ok]), np.log(n[ok]), 1, cov=True)
            est = Estimate(float(a), float(math.sqrt(cov[0, 0])), n_conf)
        out.append(make_claim("cluster_exponent", src,
                          f"n(s) exponent of rigid + stress clusters at dZ = {dz:g}, 2D N = {N}, phi = {phi:g}",
                          p, est, value_verdict(est, p), "value",
                          "each configuration's frame nearest Z_c - dZ; error: the line fit's"))
    return out


DEM_CORRELATION = 0.9       # S2's "agree very well": correlation of the normal forces >= 0.9


def dem_claims(table, dim):
    """S2: BCM forces = DEM forces on the same contacts (Pearson correlation of the normal
    forces in each jammed frame compared)."""
    corr = [float(r["corr_normal"]) for r in table if r["bcm_status"] == SOLVED]
    est = Estimate.of(corr, len(table))
    worst = min(corr) if corr else float("nan")
    verdict = (UNDECIDED if not decidable(est, N_MIN) else
               AGREES if worst >= DEM_CORRELATION else DIFFERS)
    # S2 compares in 3D; the 2D row applies its statement beyond what the paper shows
    source = "S2" if dim == 3 else "S2's statement (shown there in 3D only)"
    return [make_claim("dem", source, f"correlation of BCM and DEM normal forces, {dim}D",
                   f">= {DEM_CORRELATION} (\"agree very well\")", est, verdict, "threshold",
                   f"worst frame {worst:.3g}; median relative difference "
                   f"{np.nanmedian([float(r['median_rel_normal']) for r in table]) if table else float('nan'):.3g}")]


def dem_jamming_claims(runs, dim, N, erate):
    """Fig. 1(d), 2 and the SI's 2D mu = 1 phase diagram: the frictional DEM shear protocol
    (mu = 1) jams where Z = D + 1, Z_all = 2C/N over the contacts the DEM keeps (the paper
    counts the contacts that remain); in 2D its jamming strain is close to BCM's at
    mu = 1 (in 3D the paper finds the two apart: an exploration row).  The DEM jamming
    strain is where the inertial number falls below the quasistatic limit
    (``quasistatic_transition``), at shear rate ``erate``."""
    out = []
    sys = f"{dim}D N = {N}"
    for phi, rs in _groups(runs, dim=dim, N=N).items():
        rs = [r for r in rs if r.dem_shear is not None]
        if not rs or not in_claim_range(dim, "1", phi):
            continue
        per_run = [quasistatic_transition(r.dem_shear["strain"], dem_inertial_number(r.dem_shear, dim, erate))
                   for r in rs]
        strains = [t.strain for t in per_run]
        gj = Estimate.of(strains)
        zj = Estimate.of([_value_at(r.dem_shear["strain"], r.dem_shear["z_all"], g) for r, g in zip(rs, strains)],
                         len(rs))
        step = float(np.median(np.diff(np.asarray(rs[0].dem_shear["strain"], float))))
        dz = abs(np.nan_to_num(Estimate.of([_value_at(r.dem_shear["strain"], r.dem_shear["z_all"], g)
                                            - _value_at(r.dem_shear["strain"], r.dem_shear["z_all"], g - step)
                                            for r, g in zip(rs, strains)]).value))
        out.append(make_claim("dem_at_d_plus_1", PAPER["dem_at_d_plus_1"][1],
                              f"Z_all of the DEM shear protocol at its jamming strain, {sys}, mu = 1, phi = {phi:g}",
                              dim + 1, zj, value_verdict(zj, dim + 1, dz), "value",
                              f"DEM gamma_J (inertial number < {QUASISTATIC_I:g}) = {gj.text()}; "
                              f"resolution: Z_all change over one DEM output step", dz))
        bcm = [r for r in rs if "1" in r.forces]
        if bcm:
            g_bcm = jamming_strains(bcm, "1")[0]
            d = difference(g_bcm, gj)
            resolution = max(step, _force_step(bcm, "1"))
            key = "dem_bcm_2d" if dim == 2 else "dem_bcm_3d"
            out.append(make_claim(key, PAPER[key][1],
                                  f"DEM jamming strain minus BCM jamming strain, {sys}, mu = 1, phi = {phi:g}",
                                  0.0 if dim == 2 else "apart", d,
                                  value_verdict(d, 0.0, resolution) if dim == 2 else EXPLORATION, "value",
                                  f"DEM {gj.text()}, BCM {g_bcm.text()}; resolution: the coarser of the two "
                                  f"strain grids", resolution))
    return out


def all_claims(runs, mus, *, ensemble, table1, stress_correlation, dem, windows, z_windows,
               percolation, critical_z, cluster_sizes_dz, z_curve_phi, cluster_phi,
               rigidity_step, dem_erate=None):
    """Every row of the claims table.  ``runs``: Run of every configuration (every N of each
    system); ``ensemble``, ``dem``: {dim: figure table rows}; ``table1``,
    ``stress_correlation``, ``windows``, ``z_windows``: 3D figure table rows; ``percolation``: {N: {phi: (P vs strain,
    P vs Z, configurations)}} (2D); ``critical_z``, ``cluster_sizes_dz``: the percolation
    command's critical_z.json and cluster_sizes_dz.csv at ``cluster_phi`` (2D, the
    system's N); ``dem_erate``: the shear rate of the runs' DEM shear protocol (where they
    have one)."""
    out = []
    sizes = sorted({(r.dim, r.N) for r in runs}, key=lambda x: (-x[0], -x[1]))
    for dim, N in sizes:
        out += jamming_claims(runs, dim, N, mus)
    for dim, N in sizes:
        if dem_erate is not None and "1" in mus:
            out += dem_jamming_claims(runs, dim, N, dem_erate)
    for dim, N in sizes:
        if dim == 3:
            out += z_curve_claims(runs, dim, N, z_curve_phi)
            out += steady_z_claims(runs, dim, N, PAPER["lower_limit_3d_inf"][0])
    for dim, N in sizes:
        if dim == 2:
            out += fig5c_claim(runs, N)
    for dim, N in sizes:
        out += anisotropy_claims(runs, dim, N)
    if 3 in ensemble:
        out += ensemble_claims(ensemble[3], 3, PAPER["lower_limit_3d_inf"][0])
    if table1:
        # the configurations behind each Table 1 density: the 3D ensemble's steady-state frames
        n_configurations = {round(float(r["phi"]), 3): int(float(r["n_frames"])) for r in ensemble.get(3, [])}
        out += table1_claims(table1, n_configurations)
    if windows or z_windows:
        out += marginal_claims(windows, z_windows, runs, max(N for d, N in sizes if d == 3))
    if stress_correlation:
        out += stress_correlation_claims(stress_correlation, z_curve_phi)
    for N, by_phi in sorted(percolation.items(), reverse=True):
        out += percolation_claims(by_phi, runs, N, rigidity_step)
    two_d = [N for d, N in sizes if d == 2]
    if critical_z is not None:
        out.append(mean_z_c_claim(critical_z, cluster_phi, two_d[0]))
        out += cluster_exponent_claims(cluster_sizes_dz, critical_z, cluster_phi, two_d[0])
    for dim in sorted(dem, reverse=True):
        out += dem_claims(dem[dim], dim)
    return out
