"""Ensembles of force solutions for one frame and what the paper derives from them.

``frame_forces(frame, mu=1.0, solutions=100, seed=1)`` draws S independent initial
guesses, solves each with one set-up of ``ForceBalance`` (reused: the matrix, the
Clarabel problem data or the null-space basis) and returns a ``FrameForces`` with the
solutions and, per solution: mean contact force <f_c> (and its normal and tangential
parts), load-bearing contacts and their Z, the pressure tensor, shear stress and
stress anisotropy; per frame: the mean pairwise angle alpha_mean between solutions and,
when asked for, the null-space dimension D_ns.
"""

from dataclasses import dataclass, field

import numpy as np

from analysis.forces.balance import ForceBalance, null_space_dimension, random_guess
from analysis.forces.equilibrium import (
    contact_basis,
    contact_force_magnitude,
    from_lab,
    pressure_tensor,
    split,
    stress_anisotropy,
    tangential_lab,
)
from analysis.io import checks
from analysis.io.statuses import INFEASIBLE, NUMERICAL_FAILURE, SOLVED, UNJAMMED

LOAD_BEARING = 1e-10     # a contact carries load when |F_c| > LOAD_BEARING x scale


def mean_pairwise_angle(vectors):
    """Mean angle (degrees) over all pairs of the rows of ``vectors`` (NaN for < 2)."""
    V = np.asarray(vectors, float)
    if V.shape[0] < 2:
        return float("nan")
    U = V / np.linalg.norm(V, axis=1, keepdims=True)
    cos = np.clip(U @ U.T, -1.0, 1.0)
    iu = np.triu_indices(V.shape[0], 1)
    return float(np.degrees(np.arccos(cos[iu])).mean())


@dataclass
class FrameForces:
    """Force solutions of one frame (only solved/unjammed ones carry forces)."""

    status: str
    message: str
    mu: float
    method: str
    coulomb: str
    statuses: list                 # per attempted solution
    messages: list
    normal: np.ndarray             # (S, C) f_n of the solutions that carry forces
    tangential: np.ndarray         # (S, C, D) lab-frame f_t
    per_solution: dict             # name -> (S,) or (S, D, D) arrays
    alpha_mean: float = float("nan")
    null_space_dim: int = -1       # -1: not computed
    attrs: dict = field(default_factory=dict)


def _frame_status(statuses):
    s = set(statuses)
    if NUMERICAL_FAILURE in s:
        return NUMERICAL_FAILURE
    if INFEASIBLE in s:
        return INFEASIBLE
    if s == {UNJAMMED}:
        return UNJAMMED
    return SOLVED


def _empty_frame(D, mu, method, coulomb, solutions):
    """A frame without contacts (e.g. a dilute DEM state): only F = 0, i.e. unjammed."""
    zeros = np.zeros(solutions)
    per = {k: zeros.copy() for k in ("residual", "rel_residual", "violation", "residual_unpolished",
                                     "wall_time_s", "scale", "mean_force", "mean_normal",
                                     "mean_tangential", "z_load_bearing", "pressure", "shear_stress")}
    per["stress_anisotropy"] = np.full(solutions, np.nan)
    per["n_load_bearing"] = np.zeros(solutions, np.int64)
    per["pressure_tensor"] = np.zeros((solutions, D, D))
    message = "no contacts: only F = 0"
    return FrameForces(status=UNJAMMED, message=message, mu=float(mu), method=method,
                       coulomb=coulomb, statuses=[UNJAMMED] * solutions,
                       messages=[message] * solutions, normal=np.zeros((solutions, 0)),
                       tangential=np.zeros((solutions, 0, D)), per_solution=per,
                       attrs={"setup_time_s": 0.0})


# independent solutions per frame at most: the paper's ensembles are 100 (SI); 10^4 already
# takes hours per frame at N = 2000, and the solutions are held in memory until written
MAX_SOLUTIONS = 10_000


def frame_forces(frame, mu=float("inf"), method="dual", solutions=1, seed=1, coulomb="exact",
                 guess="random", tol=1e-10, with_null_space_dim=False, where="frame"):
    """Solve one frame S times from independent initial guesses (see module docstring).

    ``guess="network"``: the first initial guess is the frame's own forces
    (force_normal / force_tangential, e.g. DEM), the others random.
    """
    solutions = checks.count(solutions, "solutions", maximum=MAX_SOLUTIONS)
    for s in (seed if isinstance(seed, (list, tuple)) else [seed]):
        checks.seed(s, "seed")
    checks.choice(guess, "guess", ("random", "network"))
    if frame.n_contacts == 0:
        return _empty_frame(frame.dim, mu, method, coulomb, solutions)
    basis = contact_basis(frame, where)
    fb = ForceBalance(basis, mu=mu, method=method, coulomb=coulomb, tol=tol)
    rng = np.random.default_rng(seed)
    guesses = []
    if guess == "network":
        if frame.force_normal is None:
            raise ValueError(f"{where}: --guess network needs the frame's 'force_normal' dataset")
        ft = (frame.force_tangential if frame.force_tangential is not None
              else np.zeros_like(frame.branch))
        guesses.append(from_lab(frame.force_normal, ft, basis))
    while len(guesses) < solutions:
        guesses.append(random_guess(basis, mu, rng))

    results = [fb.solve(g) for g in guesses]
    kept = [r for r in results if r.ok]
    D, C = basis.dim, basis.n_contacts
    rows = {k: [] for k in ("residual", "rel_residual", "violation", "residual_unpolished",
                            "wall_time_s", "scale", "mean_force", "mean_normal",
                            "mean_tangential", "n_load_bearing", "z_load_bearing",
                            "pressure", "shear_stress", "stress_anisotropy")}
    tensors, normals, tangentials = [], [], []
    for r in kept:
        fn, _ = split(r.F, basis)
        ft = tangential_lab(r.F, basis)
        mag = contact_force_magnitude(r.F, basis)
        bearing = mag > LOAD_BEARING * r.scale
        carriers = np.unique(basis.contacts[bearing])
        P = pressure_tensor(r.F, basis, frame.volume)
        rows["residual"].append(r.residual)
        rows["rel_residual"].append(r.rel_residual)
        rows["violation"].append(r.violation)
        rows["residual_unpolished"].append(r.residual_unpolished)
        rows["wall_time_s"].append(r.timings.get("solve", 0.0) + r.timings.get("polish", 0.0))
        rows["scale"].append(r.scale)
        rows["mean_force"].append(mag.mean())
        rows["mean_normal"].append(fn.mean())
        rows["mean_tangential"].append(np.linalg.norm(ft, axis=1).mean())
        rows["n_load_bearing"].append(int(bearing.sum()))
        rows["z_load_bearing"].append(2.0 * bearing.sum() / carriers.size if carriers.size else 0.0)
        rows["pressure"].append(np.trace(P) / D)
        rows["shear_stress"].append(-P[0, D - 1])
        rows["stress_anisotropy"].append(stress_anisotropy(P) if np.trace(P) != 0 else float("nan"))
        tensors.append(P)
        normals.append(fn)
        tangentials.append(ft)
    per = {k: np.asarray(v, float) for k, v in rows.items()}
    per["n_load_bearing"] = per["n_load_bearing"].astype(np.int64)
    per["pressure_tensor"] = np.asarray(tensors, float).reshape(-1, D, D)
    solved = [r.F for r in kept if r.status == SOLVED]
    statuses = [r.status for r in results]
    status = _frame_status(statuses)
    counts = {s: statuses.count(s) for s in dict.fromkeys(statuses)}
    message = "; ".join(f"{n} {s}" for s, n in counts.items())
    bad = [r.message for r in results if not r.ok]
    if bad:
        message += f"; first failure: {bad[0]}"
    nsd = fb.null_space_dim
    if nsd is None and with_null_space_dim:
        nsd = null_space_dimension(fb.M)
    return FrameForces(status=status, message=message, mu=float(mu), method=method,
                       coulomb=coulomb, statuses=statuses, messages=[r.message for r in results],
                       normal=np.asarray(normals, float).reshape(-1, C),
                       tangential=np.asarray(tangentials, float).reshape(-1, C, D),
                       per_solution=per, alpha_mean=mean_pairwise_angle(solved),
                       null_space_dim=-1 if nsd is None else int(nsd),
                       attrs={"setup_time_s": fb.setup_time})
