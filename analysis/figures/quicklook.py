"""A quick look at one frame of one file (``shearjam plot``): a network's particles and
contacts, a force file's force chains, a rigidity file's clusters.

2D frames are drawn as they are; a 3D frame is projected onto the shear plane (x, the
flow, across; z, the gradient, up), each sphere a circle of its radius, each contact its
branch vector's projection. The box is drawn with its tilt.
"""

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from analysis.figures.common import pyplot
from analysis.io.atomic import atomic_path
from analysis.io.checks import OptionError
from analysis.io.force_file import read_forces
from analysis.io.frame_analysis import select_frames
from analysis.io.network import NetworkFormatError, read_network, read_strains
from analysis.io.paths import check_inputs, check_outputs
from analysis.io.rigidity_file import read_rigidity
from analysis.observables.file_summary import file_format
from analysis.observables.force_network import force_arrays
from analysis.rigidity.clusters import disc_classes

CLASS_COLOURS = ("orange", "tab:green", "tab:blue")     # floppy, rigid, over-constrained


@dataclass
class QuickLook:
    """What was drawn: the figure, and the counts of particles and contact segments."""

    figure: object
    n_particles: int
    n_segments: int


def _plane(frame):
    """(positions (N, 2), branch vectors (C, 2), the box's two edge vectors) in the plane drawn."""
    if frame.dim == 2:
        lx, ly = frame.box_lengths
        return frame.position, frame.branch, np.array([lx, 0.0]), np.array([frame.box_tilt, ly])
    lx, _, lz = frame.box_lengths
    return (frame.position[:, [0, 2]], frame.branch[:, [0, 2]], np.array([lx, 0.0]),
            np.array([frame.box_tilt, lz]))


def quicklook(frame, forces=None, rigidity=None, solution=0, title=""):
    """Draw ``frame`` (a network Frame); with ``forces`` (a ForceFrame of it) the contacts
    that carry force, line width by |F_c| / <F_c>; with ``rigidity`` (a RigidityFrame) the
    discs coloured floppy / rigid / over-constrained.  Returns a :class:`QuickLook`."""
    from matplotlib.collections import LineCollection, PatchCollection
    from matplotlib.patches import Circle

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 6.4), constrained_layout=True)
    xy, branch, a, b = _plane(frame)
    colour = "0.75"
    if rigidity is not None:
        colour = np.array(CLASS_COLOURS)[disc_classes(rigidity.site_cluster, rigidity.overconstrained)]
    ax.add_collection(PatchCollection([Circle(x, r) for x, r in zip(xy, frame.radius)],
                                      facecolor=colour, edgecolor="0.4", linewidths=0.3, alpha=0.8))
    pad = 2 * float(frame.radius.max())
    x_range = max(a[0], a[0] + b[0]) - min(0, b[0]) + 2 * pad
    # line widths in points, scaled by a particle's size on the page (at any N)
    diameter_pt = 2 * float(frame.radius.mean()) * fig.get_figwidth() * 72 * 0.8 / x_range
    keep, width = np.ones(frame.n_contacts, bool), np.full(frame.n_contacts, max(0.3, 0.1 * diameter_pt))
    if forces is not None:          # the load-bearing contacts (an unjammed frame has none)
        arrays = force_arrays(forces, frame, solution)
        keep = arrays["load_bearing"].astype(bool)
        relative = arrays["force"] / (arrays["force"][keep].mean() if keep.any() else 1.0)
        width = diameter_pt * np.minimum(0.04 + 0.16 * relative, 0.8)
    i = frame.contacts[keep, 0]
    segments = np.stack([xy[i], xy[i] + branch[keep]], axis=1)
    ax.add_collection(LineCollection(segments, colors="black" if forces is None else "tab:red",
                                     linewidths=width[keep]))
    corners = np.array([[0, 0], a, a + b, b, [0, 0]])
    ax.plot(corners[:, 0], corners[:, 1], "k-", lw=0.8)
    ax.set_xlim(min(0, b[0]) - pad, max(a[0], a[0] + b[0]) + pad)
    ax.set_ylim(-pad, b[1] + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (flow)")
    ax.set_ylabel("y (gradient)" if frame.dim == 2 else "z (gradient); projected along y")
    if rigidity is not None:
        title += "\norange: floppy (or a rigid cluster < 5 discs), green: rigid, blue: over-constrained"
    ax.set_title(title, fontsize=9)
    return QuickLook(fig, len(xy), len(segments))


def save_quicklook(look, png):
    """Write the picture under a temporary name."""
    plt = pyplot()
    with atomic_path(png) as tmp:
        look.figure.savefig(tmp, dpi=100, format="png")
    plt.close(look.figure)


def plot_file(path, frame="last", network=None, solution=0, output=None):
    """``python -m analysis plot``: frame ``frame`` of a network, force or rigidity file
    (``network``: a result file's network, default the one it records) drawn to
    ``output`` (default FILE-STEM_frameK.png here).  Returns (png path, file frame
    index, network Frame, QuickLook)."""
    check_inputs(path, network)
    fmt = file_format(path)
    readers = {"shearjam-forces": read_forces, "shearjam-rigidity": read_rigidity}
    if fmt in (None, "shearjam-network"):
        _, _, strains = read_strains(path)
        k = select_frames(frame, len(strains), path)[0]
        network, network_frame, result = path, k, None
    elif fmt in readers:
        result_file = readers[fmt](path)
        k = select_frames(frame, len(result_file.frames), path)[0]
        result = result_file.frames[k]
        network, network_frame = network or result_file.attrs.get("network", ""), result.network_frame
        if not network or not os.path.isfile(network):
            raise OptionError("--network", network, "the network file the results were computed on",
                              f"{path}: its network {network!r} is not at hand: give it with --network")
    else:
        raise NetworkFormatError(f"{path}: root attribute 'format' = {fmt!r}: plot draws a network, "
                                 f"a force file or a rigidity file")
    out = Path(output or f"{Path(path).stem}_frame{k}.png")
    check_outputs([out], [path, network])
    drawn = read_network(network, frames=[network_frame]).frames[0]
    if result is not None and (len(result.contacts) != drawn.n_contacts or np.any(result.contacts != drawn.contacts)):
        raise NetworkFormatError(f"{path}: frame {k}: contacts differ from {network} frame {network_frame}")
    if result is not None and fmt == "shearjam-forces" and len(result.normal) and solution >= len(result.normal):
        raise OptionError("--solution", solution, f"a stored solution, 0..{len(result.normal) - 1}")
    title = f"{path}, frame {k}: strain {drawn.strain:.4g}, N = {drawn.n_particles}, C = {drawn.n_contacts}"
    look = quicklook(drawn, forces=result if fmt == "shearjam-forces" else None,
                     rigidity=result if fmt == "shearjam-rigidity" else None, solution=solution, title=title)
    save_quicklook(look, out)
    return out, k, drawn, look
