"""The statuses of a frame's force balance or backbone, the one table of them (as
scipy.integrate's ``MESSAGES``): what each means, and which are a result.  Force files
and backbone files store them as text; every reader and writer compares with these."""

SOLVED = "solved"
UNJAMMED = "unjammed"
INFEASIBLE = "infeasible"
NUMERICAL_FAILURE = "numerical-failure"

STATUSES = {
    SOLVED: "balanced forces found and polished: the largest per-particle residual is at most "
            "the tolerance times the mean contact force, every constraint holds to it",
    UNJAMMED: "the only balanced forces at the given scale are zero (the mean contact force "
              "collapses below 1e-8 of the guess's): the network carries no load",
    INFEASIBLE: "the solver certified the constraints infeasible; F = 0 is always admissible, so "
                "this is a solver problem, reported with its message",
    NUMERICAL_FAILURE: "the solver stopped without an answer, or its answer could not be polished "
                       "to the tolerance; the message says which",
}
RESULTS = (SOLVED, UNJAMMED)        # a frame with one of these has an answer
