# The protocol study (docs/shear_jamming.md): each setting is a run
# variant of the scene (common.smk) built by the ordinary rules; this rule collects the
# strain series, the mu = inf force files and the benchmark files into one figure and
# two tables.

PROTOCOL = config.get("protocol", {})


def protocol_settings():
    """[(label, variant text, dims)]: the scene's own settings first, then each entry of
    protocol.settings (a variant; ``dims`` limits it to some systems)."""
    out = [("scene", "", list(SYSTEMS))]
    for entry in PROTOCOL.get("settings", []):
        entry = dict(entry)
        dims = entry.pop("dims", list(SYSTEMS))
        text = _variant_text(entry)
        out.append((text, text, [d for d in dims if d in SYSTEMS]))
    return out


def _protocol_runs(w):
    """[(label, dim, N, phi text, seed, scene text)] of every run of the study."""
    runs_out = []
    for label, text, dims in protocol_settings():
        scene = w.scene + ("@" + text if text else "")
        for dim in dims:
            runs_out += [(label, dim, N, p, seed, scene) for N, p, seed in runs(dim)]
    large = PROTOCOL.get("large")
    if large:
        runs_out += [("scene, N = %d" % large["N"], "3d", large["N"], fmt_phi(p), seed, w.scene)
                     for p in large["phi"] for seed in large["seeds"]]
    return runs_out


def _protocol_file(run, stage, name):
    label, dim, N, phi, seed, scene = run
    seg = upstream(scene, stage) if stage else scene
    return RUN.format(scene=seg, dim=dim, N=N, phi=phi, seed=seed) + "/" + name


def _protocol_inputs(w):
    rs = _protocol_runs(w)
    return {
        "series": [_protocol_file(r, "contacts", "series.csv") for r in rs],
        "forces": [_protocol_file(r, None, "forces_muinf.h5") for r in rs],
        "bench": [f for r in rs for f in (_protocol_file(r, "init", "benchmarks/init.tsv"),
                                          _protocol_file(r, "aqs", "benchmarks/aqs.tsv"),
                                          _protocol_file(r, "contacts", "benchmarks/import.tsv"),
                                          _protocol_file(r, None, "benchmarks/forces_muinf.tsv"))],
        # mu = 1 at the scene's own settings: the frictional jamming strain
        "forces_mu1": [_protocol_file(r, None, "forces_mu1.h5") for r in rs if r[0] == "scene"],
    }


rule figure_protocol:
    input:
        unpack(_protocol_inputs),
    output:
        png=report("results/{scene}/figures/protocol.png", caption="../report/protocol.rst",
                   category="Protocol study"),
        csv="results/{scene}/figures/protocol.csv",
        md="results/{scene}/figures/protocol.md",
    log:
        "results/{scene}/logs/figure_protocol.log",
    wildcard_constraints:
        scene=r"[A-Za-z0-9_-]+",
    params:
        runs=lambda w: [r[:5] for r in _protocol_runs(w)],
        settings=lambda w: [s[0] for s in protocol_settings()]
                           + (["scene, N = %d" % PROTOCOL["large"]["N"]] if PROTOCOL.get("large") else []),
        steady_min=PROTOCOL.get("steady_min", 0.3),
        curve_phi=PROTOCOL.get("curve_phi", [0.58, 0.61]),
        gamma_max=AQS["gamma_max"],
    script:
        "../scripts/figure_protocol.py"
