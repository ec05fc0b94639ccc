"""A quick look at one frame of one file (``shearjam plot``): a network's particles and
contacts, a force file's force chains, a rigidity file's clusters.

2D frames are drawn as they are; a 3D frame is projected onto the shear plane (x, the
flow, across; z, the gradient, up), each sphere a circle of its radius, each contact its
branch vector's projection. The box is drawn with its tilt.
"""

from dataclasses import dataclass

import numpy as np

from analysis.figures.common import pyplot
from analysis.io.atomic import atomic_path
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
