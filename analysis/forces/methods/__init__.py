"""The force-balance methods: one module per family and the one registry that
``ForceBalance`` dispatches through, the CLI's ``--method`` lists and the scene check reads
(through :func:`names`).

A method is a class built once per frame from a :class:`~analysis.forces.methods.base.Problem`
and called once per guess::

    class MyMethod:
        summary = "one line for --help"
        linear_coulomb = False   # True: it also takes the paper's linearised 3D Coulomb set
        fallback = None          # optional: a registry name to retry with on numerical-failure
        polish_inverse = None    # optional: an approximate (M M^T)^-1 the polish may use

        def __init__(self, problem): ...          # per-frame set-up (timed as "setup")
        def solve(self, guess) -> Attempt: ...    # guess at unit force scale

Every answer then gets the same polish and statuses (``analysis.forces.balance``).
Adding a method is its module and one line here (docs/architecture.md, "Where to add").
Modules are imported lazily, so cvxpy is imported only when ``cvxpy`` is chosen.
"""

from importlib import import_module

# name -> (module, class), in the order the CLI lists them
REGISTRY = {
    "dual": ("analysis.forces.methods.dual", "Dual"),
    "cone": ("analysis.forces.methods.cone", "Cone"),
    "cvxpy": ("analysis.forces.methods.cvxpy_model", "CvxpyProjection"),
    "nullspace": ("analysis.forces.methods.paper", "Nullspace"),
    "direct": ("analysis.forces.methods.paper", "Direct"),
}


def names():
    """The registered method names, in the registry's order."""
    return tuple(REGISTRY)


def method_class(name):
    """The class registered under ``name`` (KeyError for an unknown name)."""
    module, cls = REGISTRY[name]
    return getattr(import_module(module), cls)
