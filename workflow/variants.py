"""Run variants: a run can differ from its scene by a variant, written after the scene's
name in the path: results/<scene>@dgamma=0.001,ftol=1e-14/3d/N256/phi0.600/seed1/...
Each key belongs to one stage; a stage reads its input from the run whose variant keeps
only the keys of the stages before it, so a contacts-only variant reuses the scene's AQS
run, and a variant without init keys shares the scene's initial configurations
(workflow/rules/common.smk builds the paths; workflow/costs.py prices a variant's jobs)."""

STAGES = ("init", "aqs", "contacts", "forces")
VARIANT_KEYS = {"init": "init", "insertion": "init", "temperature": "init", "compress_steps": "init",
                "hold_steps": "init", "phi_start": "init", "compression": "init",
                "dgamma": "aqs", "gamma_max": "aqs", "ftol": "aqs", "epp_tol": "aqs",
                "min_style": "aqs", "maxiter": "aqs",
                "overlap_min": "contacts", "gap": "contacts",
                "method": "forces", "coulomb": "forces", "tol": "forces", "solutions": "forces",
                "every": "forces"}


def parse_variant(scene_text):
    """(base scene, [(key, value text), ...]) of a results/ path segment."""
    base, sep, rest = scene_text.partition("@")
    items = []
    for item in rest.split(",") if sep else []:
        key, eq, value = item.partition("=")
        if not eq or key not in VARIANT_KEYS:
            raise ValueError(f"run variant {scene_text!r}: {item!r} is not KEY=VALUE with KEY in "
                             f"{sorted(VARIANT_KEYS)}")
        items.append((key, value))
    return base, items
