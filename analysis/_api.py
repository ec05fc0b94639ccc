"""The lazy public API of a subpackage (PEP 562): a name resolves to its module on first
use, so importing one module (the command line's start-up, a workflow script) does not
load every other module's dependencies (MDAnalysis, numba, Clarabel, matplotlib)."""

import importlib


def lazy_api(package, api):
    """(__getattr__, __dir__, __all__) for ``package`` whose public names are
    ``{module: [name, ...]}``."""
    home = {name: module for module, names in api.items() for name in names}

    def __getattr__(name):
        module = home.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        return getattr(importlib.import_module(f"{package}.{module}"), name)

    def __dir__():
        return sorted(home)

    return __getattr__, __dir__, sorted(home)
