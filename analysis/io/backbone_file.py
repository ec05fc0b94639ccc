"""The backbone file (HDF5): per frame ``/frames/<k>/backbone/``.

```
/                      attrs: format="shearjam-backbone", version=1, dim, network, mu
/frames/<k>/           attrs: strain, network_frame
/frames/<k>/backbone/  attrs: status (solved | unjammed: empty | numerical-failure),
                              message, n_contacts, n_particles (in the backbone), z
                              (2 n_contacts / n_particles), rel_residual (of the
                              certificate), wall_time_s, rounds (conic programs
                              solved), exclusion_bound (no contact left out can carry
                              more than this of the largest force), and the percolation flags of
                              the backbone's particles and contacts,
                              percolates_<x|y|[z|]dilative|compressive|one|all> (the
                              extended-system definition) and the same with _box and
                              _wrapping (as in the rigidity file; 3D adds z)
    contacts     int64 (C, 2) the network frame's contacts
    contact      bool  (C,)   in the backbone: f_n > 0 in some admissible balanced solution
    particle     bool  (N,)   touches a backbone contact
```
"""

import numpy as np

from analysis.io.result_files import (
    ResultFrame,
    dataset,
    read_frames_file,
    write_frames_file,
)

FORMAT = "shearjam-backbone"
VERSION = 1


class BackboneFrame(ResultFrame):
    """One frame of a backbone file (status, z, ... in ``attrs``)."""

    REQUIRED = {"contacts": ("C", 2), "contact": ("C",), "particle": ("N",)}
    REQUIRED_ATTRS = ("status", "n_particles", "n_contacts")

    contact = dataset("contact", "(C,) bool: in the backbone")
    particle = dataset("particle", "(N,) bool: touches a backbone contact")


def write_backbone(path, dim, frames, attrs):
    """``frames``: iterable of (network_frame_index, strain, contacts, Backbone, flags dict);
    returns the number written."""
    return write_frames_file(path, FORMAT, VERSION, {"dim": dim, **attrs}, frames, "backbone", _fill)


def _fill(f, contacts, bb, flags):
    f.attrs.update({"status": bb.status, "message": bb.message, "n_contacts": bb.n_contacts,
                    "n_particles": bb.n_particles, "z": bb.z, "rel_residual": bb.rel_residual,
                    "wall_time_s": bb.wall_time_s, "rounds": bb.rounds,
                    "exclusion_bound": bb.exclusion_bound, **flags})
    f.create_dataset("contacts", data=np.asarray(contacts, np.int64).reshape(-1, 2))
    f.create_dataset("contact", data=np.asarray(bb.contact, bool))
    f.create_dataset("particle", data=np.asarray(bb.particle, bool))


def read_backbone(path):
    """A ResultFile of BackboneFrame."""
    return read_frames_file(path, FORMAT, VERSION, "backbone", BackboneFrame)
