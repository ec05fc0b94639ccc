# The accuracy figure: every sweep point of the scene's `accuracy` section is a run
# variant (common.smk) built by the ordinary rules; this rule only collects what they
# measured (benchmark files, solver timers) into one figure and table.

ACCURACY = config.get("accuracy", {})


def _variant_text(entry):
    return ",".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}" for k, v in entry.items())


def accuracy_variants(stage):
    return [_variant_text(e) for e in ACCURACY.get(stage, [])]


def _runs_3d(scene, name):
    return run_files("3d", name, scene)


def _sizes_files(w, name):
    s = SYSTEMS["2d"]
    return [RUN.format(scene=w.scene, dim="2d", N=N, phi=fmt_phi(p), seed=seed) + "/" + name
            for N in ACCURACY["sizes"] for p in s["phi"] for seed in s["seeds"]]


def _accuracy_inputs(w):
    base = w.scene
    v_aqs = [f"{base}@{v}" for v in accuracy_variants("aqs")]
    v_con = [f"{base}@{v}" for v in accuracy_variants("contacts")]
    v_for = [f"{base}@{v}" for v in accuracy_variants("forces")]
    s2 = SYSTEMS["2d"]
    return {
        "aqs_series": [f for sc in [base] + v_aqs for f in _runs_3d(sc, "series.csv")],
        "aqs_bench": [f for sc in [base] + v_aqs for f in _runs_3d(sc, "benchmarks/aqs.tsv")],
        "aqs_forces": [f for sc in [base] + v_aqs for f in _runs_3d(sc, "forces_muinf.h5")],
        "contacts_series": [f for sc in [base] + v_con for f in _runs_3d(sc, "series.csv")],
        "contacts_forces": [f for sc in [base] + v_con for f in _runs_3d(sc, "forces_muinf.h5")],
        "forces": [f for sc in [base] + v_for for mu in scene_mus("3d") for f in _runs_3d(sc, f"forces_mu{mu}.h5")],
        "forces_bench": [f for sc in [base] + v_for for mu in scene_mus("3d")
                         for f in _runs_3d(sc, f"benchmarks/forces_mu{mu}.tsv")],
        "ensembles": _runs_3d(base, "ensemble.h5"),
        "sizes_rigidity": _sizes_files(w, "rigidity.h5"),
        "sizes_rigidity_bench": _sizes_files(w, "benchmarks/rigidity.tsv"),
        "sizes_aqs_bench": _sizes_files(w, "benchmarks/aqs.tsv"),
        "sizes_forces_bench": _sizes_files(w, "benchmarks/forces_muinf.tsv"),
        "sizes_thresholds": [f"results/{w.scene}/2d/N{N}/phi{fmt_phi(p)}/percolation/thresholds.json"
                             for N in ACCURACY["sizes"] for p in s2["phi"]],
    }


rule figure_accuracy:
    input:
        unpack(_accuracy_inputs),
    output:
        png=report("results/{scene}/figures/accuracy.png", caption="../report/accuracy.rst",
                   category="Accuracy"),
        csv=report("results/{scene}/figures/accuracy.csv", caption="../report/accuracy_table.rst",
                   category="Accuracy"),
        md="results/{scene}/figures/accuracy.md",
    log:
        "results/{scene}/logs/figure_accuracy.log",
    wildcard_constraints:
        scene=r"[A-Za-z0-9_-]+",
    params:
        runs=lambda w: [f"phi {p} seed {s}" for _, p, s in runs("3d")],
        aqs=lambda w: ["scene"] + accuracy_variants("aqs"),
        contacts=lambda w: ["scene"] + accuracy_variants("contacts"),
        forces=lambda w: ["scene"] + accuracy_variants("forces"),
        mus=lambda w: scene_mus("3d"),
        solutions=ACCURACY.get("solutions", []),
        sizes=ACCURACY.get("sizes", []),
        n_2d=lambda w: len(SYSTEMS["2d"]["phi"]) * len(SYSTEMS["2d"]["seeds"]),
        strain_min=lambda w: ACCURACY["strain_min"],
        gamma_max=lambda w: {v: stage_settings(f"{w.scene}@{v}" if v != "scene" else w.scene, "aqs")["gamma_max"]
                             for v in ["scene"] + accuracy_variants("aqs")},
        scene_settings=lambda w: {"aqs": {k: AQS[k] for k in ("dgamma", "ftol", "epp_tol", "maxiter")},
                                  "contacts": CONTACTS, "forces": {"method": FORCES["method"],
                                                                   "tol": FORCES["tol"]}},
        theta_range=DISTRIBUTIONS["theta_range"],
    script:
        "../scripts/figure_accuracy.py"
