# Snakemake script: the paper's null-space method vs direct minimisation (SI Fig. S1(b)).
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.common import group_by_density
from analysis.figures.forces import methods_figure
from analysis.io.force_file import read_forces

phis = [float(p) for p in snakemake.params.phis]
by_method = {}
for method in snakemake.params.methods:
    paths = [p for p in snakemake.input.forces if p.endswith(f"forces_{method}.h5")]
    by_phi = {}
    for phi, files in group_by_density(phis, paths).items():
        d = dict(mean_force=[], rel_unpolished=[], rel_polished=[], status=[])
        for path in files:
            for f in read_forces(path)[1]:
                d["status"] += list(f["status"])
                for fc, scale, unpol, rel in zip(f["mean_force"], f["scale"], f["residual_unpolished"],
                                                 f["rel_residual"]):
                    d["mean_force"].append(fc)
                    d["rel_unpolished"].append(unpol / fc if fc > 0 else float("nan"))
                    d["rel_polished"].append(rel)
        by_phi[phi] = d
    by_method[method] = by_phi
methods_figure(by_method, 3, png=snakemake.output.png, table=snakemake.output.csv)
