# Snakemake script: strong forces over rigid and over-constrained discs, one run (Fig. 5(c), S15).
import sys

import numpy as np

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.rigidity import overlay_figure
from analysis.io.force_file import read_forces
from analysis.io.network import read_network
from analysis.io.rigidity_file import read_rigidity
from analysis.observables.force_distribution import force_magnitudes
from analysis.io.table import read_table

_, rig_frames = read_rigidity(snakemake.input.rigidity)
_, force_frames = read_forces(snakemake.input.forces)
series = read_table(snakemake.input.series)
forces = {f["network_frame"]: f for f in force_frames}
common = [r for r in rig_frames if r["network_frame"] in forces]
pick = [common[int(k)] for k in np.linspace(0, len(common) - 1, min(snakemake.params.panels, len(common)))]
network = read_network(snakemake.input.network, frames=[r["network_frame"] for r in pick])
panels = []
for r, frame in zip(pick, network.frames):
    f = forces[r["network_frame"]]
    mag = force_magnitudes(f["normal"], f["tangential"])[0] if f["attrs"]["status"] == "solved" else None
    panels.append(dict(frame=frame, rigidity=r, force=mag, strain=frame.strain,
                       z=series["z_all"][r["network_frame"]]))
overlay_figure(panels, png=snakemake.output.png, table=snakemake.output.csv)
