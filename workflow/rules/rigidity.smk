# Rigidity (2D only): the (3,3) pebble game per run, then percolation over configurations.


def _rigidity_forces(w):
    mu = RIGIDITY.get("forces_mu")
    return [RUN.format(**w) + f"/forces_mu{fmt_mu(mu)}.h5"] if mu is not None else []


rule rigidity:
    input:
        network=RUN + "/network.h5",
        forces=_rigidity_forces,
    output:
        RUN + "/rigidity.h5",
    log:
        RUN + "/logs/rigidity.log",
    benchmark:
        RUN + "/benchmarks/rigidity.tsv"
    wildcard_constraints:
        dim="2d",
    params:
        every=lambda w: RIGIDITY["every"],
        forces=lambda w, input: f"--forces {input.forces[0]} --mu {RIGIDITY['forces_mu']}" if input.forces else "",
    resources:
        **job_resources("rigidity"),
    shell:
        "python -m analysis rigidity {input.network} -o {output} --frames every:{params.every}"
        " {params.forces} > {log} 2>&1"


def percolation_seeds(N):
    """The seeds of the 2D runs of size N that percolation pools: rigidity's seeds at the
    system's N or at a further size (its own ``rigidity`` count; default all its seeds)."""
    s = SYSTEMS["2d"]
    for size in s.get("sizes", []):
        if int(N) == size["N"]:
            return size_seeds("2d", size, "rigidity")
    return section_seeds("rigidity", "2d")


def percolation_by_size(w):
    """{N: [(phi, percolation directory, configurations)]} of the 2D sizes with percolation
    (the claims table and the finite-size figure read them)."""
    if not (RIGIDITY and "2d" in SYSTEMS):
        return {}
    s = SYSTEMS["2d"]
    return {N: [(p, f"results/{w.scene}/2d/N{N}/phi{fmt_phi(p)}/percolation/", len(percolation_seeds(N)))
                for p in s["phi"]]
            for N in [s["N"]] + [size["N"] for size in s.get("sizes", [])] if percolation_seeds(N)}


rule percolation:
    input:
        rigidity=lambda w: [RUN.format(scene=w.scene, dim="2d", N=w.N, phi=w.phi, seed=s) + "/rigidity.h5"
                            for s in percolation_seeds(w.N)],
        series=lambda w: [RUN.format(scene=w.scene, dim="2d", N=w.N, phi=w.phi, seed=s) + "/series.csv"
                          for s in percolation_seeds(w.N)],
    output:
        strain="results/{scene}/2d/N{N}/phi{phi}/percolation/percolation_strain.csv",
        z="results/{scene}/2d/N{N}/phi{phi}/percolation/percolation_z.csv",
        sizes="results/{scene}/2d/N{N}/phi{phi}/percolation/cluster_sizes.csv",
        sizes_dz="results/{scene}/2d/N{N}/phi{phi}/percolation/cluster_sizes_dz.csv",
        critical="results/{scene}/2d/N{N}/phi{phi}/percolation/critical_z.json",
        thresholds="results/{scene}/2d/N{N}/phi{phi}/percolation/thresholds.json",
        periodic="results/{scene}/2d/N{N}/phi{phi}/percolation/periodic_correction.json",
        conventions="results/{scene}/2d/N{N}/phi{phi}/percolation/percolation_z_conventions.csv",
    log:
        "results/{scene}/2d/N{N}/phi{phi}/logs/percolation.log",
    params:
        outdir=lambda w, output: str(Path(output.strain).parent),
    shell:
        "python -m analysis percolation {input.rigidity} --series {input.series}"
        " -o {params.outdir} > {log} 2>&1"


# The finite-size figure (S11): every 2D size with percolation, at the scene's densities.
FINITE_SIZE = SPEC.section("finite_size")


rule figure_finite_size:
    input:
        tables=lambda w: [d + name for entries in percolation_by_size(w).values() for _, d, _ in entries
                          for name in ("percolation_strain.csv", "percolation_z.csv")],
    output:
        png=fig_report("finite_size"),
        csv=FIG + "finite_size_{dim}.csv",
    log:
        FIG_LOG + "finite_size_{dim}.log",
    wildcard_constraints:
        dim="2d",
    params:
        entries=lambda w: {N: [(p, n) for p, _, n in entries] for N, entries in percolation_by_size(w).items()},
        phi=FINITE_SIZE["phi"],
    script:
        "../scripts/figure_finite_size.py"
