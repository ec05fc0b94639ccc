# Snakemake script: strong forces over rigid and over-constrained discs, one run (Fig. 5(c), S15).
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.rigidity import overlay_figure
from analysis.observables.force_network import overlay_panels

panels = overlay_panels(snakemake.input.rigidity, snakemake.input.forces, snakemake.input.series,
                        snakemake.input.network, snakemake.params.panels)
overlay_figure(panels, png=snakemake.output.png, table=snakemake.output.csv)
