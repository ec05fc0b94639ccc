"""Spatial correlation of the contact stress (SI Fig. S8).

Each contact c carries the bond stress s_c = b_a F_b (component ab of b (x) F_c, b the
branch vector, F_c the force on the first particle) at the contact point.  The paper's
correlation (SI, "Spatial Correlations of Stress": C = < sum_k s^(0) s^(k) delta(X^(0) -
X^(k) - X) >, no mean taken off) at separation X, normalised to 1 at X = 0:

    C_ab(X) = < s_c s_c' >_{pairs |x_c - x_c'| in bin X} / < s^2 >

Far away it tends to <s>^2 / <s^2>: finite in the shear plane, where the bonds carry a
mean shear stress, and ~0 in the other planes (the paper's reading of Fig. S8). The
connected correlation, with the mean taken off and divided by the variance, is kept
beside it (``connected``): it tends to 0 far away for any field, so it cannot show
the paper's effect, and it says how far the fluctuations reach.
ab = xz (3D) / xy (2D) is the shear plane; the other planes are the references of
Fig. S8(b).
"""

from dataclasses import dataclass

import numpy as np

from analysis.forces.equilibrium import contact_basis, force_on_i, from_lab
from analysis.io.force_file import read_forces
from analysis.io.neighbours import pairs_within
from analysis.io.network import read_network
from analysis.observables.grouping import group_by_density
from analysis.io.statuses import SOLVED

PLANES = {"xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}


@dataclass(frozen=True)
class StressCorrelation:
    distance: np.ndarray    # bin centres
    correlation: np.ndarray  # the paper's: <s s'> / <s^2>
    n_pairs: np.ndarray     # pairs per bin
    connected: np.ndarray   # <(s - <s>)(s' - <s>)> / Var(s)


def bond_stress(branch, force_on_i, plane):
    a, b = PLANES[plane]
    return -np.asarray(branch)[:, a] * np.asarray(force_on_i)[:, b]


def contact_points(position, contacts, branch, radius):
    """Contact points x_i + R_i / (R_i + R_j) b (b = x_j - x_i, minimum image)."""
    i, j = np.asarray(contacts).T
    R = np.asarray(radius, float)
    w = (R[i] / (R[i] + R[j]))[:, None]
    return np.asarray(position, float)[i] + w * np.asarray(branch, float)


def stress_correlation(points, values, box_lengths, box_tilt, r_max, bins=20):
    """C(X) of ``values`` sitting at ``points`` in the periodic box, X up to r_max: the
    paper's (no mean taken off) and the connected one (module docstring)."""
    s = np.asarray(values, float)
    d = s - s.mean()
    square, var = float(np.mean(s * s)), float(d.var())
    edges = np.linspace(0.0, r_max, bins + 1)
    centres = 0.5 * (edges[1:] + edges[:-1])
    if not square > 0:
        none = np.full(bins, np.nan)
        return StressCorrelation(centres, none, np.zeros(bins, np.int64), none)
    pairs, r = pairs_within(points, box_lengths, box_tilt, r_max)
    k = np.clip(np.digitize(r, edges) - 1, 0, bins - 1)
    n = np.bincount(k, minlength=bins)
    raw = np.bincount(k, weights=s[pairs[:, 0]] * s[pairs[:, 1]], minlength=bins)
    centred = np.bincount(k, weights=d[pairs[:, 0]] * d[pairs[:, 1]], minlength=bins)
    with np.errstate(invalid="ignore", divide="ignore"):
        c = np.where(n > 0, raw / n / square, np.nan)
        connected = np.where((n > 0) & (var > 0), centred / n / var, np.nan)
    return StressCorrelation(centres, c, n, connected)


BINS = 15                 # bins of X in the figure (15 bins up to r_max)
R_MAX_FRACTION = 0.45     # r_max = 0.45 x the shortest box length: below half of it, so a
                          # pair is counted once, through its nearest image only


def planes_of(dim):
    """The planes correlated in ``dim`` dimensions (2D: xy only)."""
    return [p for p in PLANES if dim == 3 or p == "xy"]


def shear_plane(dim):
    return "xz" if dim == 3 else "xy"


def pooled(parts):
    """Pair-weighted mean of correlations over frames and solutions (same bins)."""
    n = np.sum([c.n_pairs for c in parts], axis=0)

    def mean(name):
        total = np.nansum([getattr(c, name) * c.n_pairs for c in parts], axis=0)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(n > 0, total / n, np.nan)

    return StressCorrelation(parts[0].distance, mean("correlation"), n, mean("connected"))


def solution_correlations(ensemble_path, network_path, dim, bins=BINS, r_max_fraction=R_MAX_FRACTION):
    """{plane: [C(X) of each solution of each solved frame]} of one run's ensemble file."""
    planes = planes_of(dim)
    parts = {p: [] for p in planes}
    frames = read_forces(ensemble_path).frames
    network = read_network(network_path, frames=[f.network_frame for f in frames])
    for f, frame in zip(frames, network.frames):
        if f.status != SOLVED:
            continue
        basis = contact_basis(frame)
        points = contact_points(frame.position, frame.contacts, frame.branch, frame.radius)
        r_max = r_max_fraction * min(frame.box_lengths)
        for fn, ft in zip(f.normal, f.tangential):
            fi = force_on_i(from_lab(fn, ft, basis), basis)
            for p in planes:
                parts[p].append(stress_correlation(points, bond_stress(frame.branch, fi, p),
                                                   frame.box_lengths, frame.box_tilt, r_max, bins))
    return parts


def figure_panels(by_phi_planes, dim):
    """(shear-plane C(X) by density, the density of the planes panel, its C(X) by plane):
    the planes panel is the lowest density that carries forces (the paper shows 0.61)."""
    planes_phi = min(by_phi_planes) if by_phi_planes else float("nan")
    return ({phi: v[shear_plane(dim)] for phi, v in by_phi_planes.items()}, planes_phi,
            by_phi_planes.get(planes_phi, {}))


FAR = 1.0 / 3.0           # the far field: the outer third of the distances


def far_field(c, far=FAR):
    """(paper's, connected) correlation averaged over the bins of the outer ``far`` of
    the distances that have pairs (NaN where none has)."""
    d = np.asarray(c.distance, float)
    out = []
    for values in (c.correlation, c.connected):
        v = np.asarray(values, float)
        ok = np.isfinite(v) & (d >= d.max() * (1 - far))
        out.append(float(v[ok].mean()) if ok.any() else float("nan"))
    return tuple(out)


def correlations_by_run(phis, ensembles, networks, dim, bins=BINS, r_max_fraction=R_MAX_FRACTION):
    """{phi: [{plane: C(X) pooled over one run's solutions and frames}, one per run with
    solved frames]}: the configurations behind a density's correlation."""
    out = {}
    for phi, files in group_by_density(phis, zip(ensembles, networks)).items():
        runs = []
        for ens, net in files:
            parts = solution_correlations(ens, net, dim, bins, r_max_fraction)
            if parts[shear_plane(dim)]:
                runs.append({p: pooled(c) for p, c in parts.items()})
        if runs:
            out[phi] = runs
    return out


def pooled_over_runs(by_run):
    """{phi: {plane: C(X) pooled over the density's runs}} (pair-weighted, as over all
    their solutions at once) of `correlations_by_run`."""
    return {phi: {p: pooled([r[p] for r in runs]) for p in runs[0]} for phi, runs in by_run.items()}


FAR_FIELD_COLUMNS = ["phi", "run", "plane", "far_correlation", "far_connected"]


def far_field_rows(by_run, far=FAR):
    """Rows of FAR_FIELD_COLUMNS: each run's far field per plane (the claims' samples: n
    counts configurations, not distance bins)."""
    return [[phi, k, plane, *far_field(c, far)] for phi, runs in sorted(by_run.items())
            for k, run in enumerate(runs) for plane, c in run.items()]
