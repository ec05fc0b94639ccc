# Snakemake script: the 3D force network of one run before, at and after the jamming strain.
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.forces import force_network_figure
from analysis.io.backbone_file import read_backbone
from analysis.io.force_file import read_forces
from analysis.io.network import read_network
from analysis.observables.force_network import frame_record, showcase_frames
from analysis.observables.force_series import force_series

series = force_series(snakemake.input.forces)
_, force_frames = read_forces(snakemake.input.forces)
backbones = {f["network_frame"]: f for f in read_backbone(snakemake.input.backbone)[1]}
picked = [force_frames[k] for k in showcase_frames(series["strain"], series["mean_force"])]
picked = [f for f in picked if f["network_frame"] in backbones]
network = read_network(snakemake.input.network, frames=[f["network_frame"] for f in picked])
records = [frame_record(frame, forces=f, backbone=backbones[f["network_frame"]])
           for f, frame in zip(picked, network.frames)]
labels = (["before jamming", "at the jamming strain", "steady state"] if len(records) == 3
          else ["frame"] * len(records))
force_network_figure(records, labels, png=snakemake.output.png, table=snakemake.output.csv)
