"""The rigidity file (HDF5): per frame ``/frames/<k>/rigidity/``.

```
/                      attrs: format="shearjam-rigidity", version=1, dim=2, network, forces
/frames/<k>/           attrs: strain, network_frame
/frames/<k>/rigidity/  attrs: n_sites, n_contacts, n_bonds, n_independent, n_redundant,
                              n_redundant_periodic, n_clusters, free_pebbles,
                              n_overconstrained, largest_cluster, largest_cluster_wraps,
                              time_game_s, time_clusters_s, time_percolation_s (seconds),
                              percolates_<rigid|stressed>_<x|y|dilative|compressive|one|all>
                              (the paper's extended-system definition), the same with
                              _box and _wrapping, and each with _periodic (wrapping
                              clusters corrected)
    contacts         int64 (C, 2) the network frame's contacts
    contact_cluster  int64 (C,)   rigid cluster of each contact, -1 floppy
    site_cluster     int64 (N,)   rigid cluster of each disc, -1 floppy
    overconstrained  bool  (N,)   rigid + stressed discs
    sliding          bool  (C,)   contacts counted as one bond (Coulomb limit)
    cluster_sizes    int64 (n_clusters,)
    cluster_wraps    bool  (n_clusters,)
```
"""

import numpy as np

from analysis.io.result_files import (
    ResultFrame,
    dataset,
    read_frames_file,
    write_frames_file,
)

FORMAT = "shearjam-rigidity"
VERSION = 1


class RigidityFrame(ResultFrame):
    """One frame of a rigidity file (datasets as attributes; counts and percolation flags
    in ``attrs``)."""

    REQUIRED = {"contacts": ("C", 2), "contact_cluster": ("C",), "site_cluster": ("N",),
                "overconstrained": ("N",), "sliding": ("C",), "cluster_sizes": ("K",),
                "cluster_wraps": ("K",)}
    REQUIRED_ATTRS = ("n_sites", "n_clusters", "largest_cluster", "n_overconstrained",
                      "percolates_rigid_all", "percolates_stressed_all")

    contact_cluster = dataset("contact_cluster", "(C,) rigid cluster of each contact, -1 floppy")
    site_cluster = dataset("site_cluster", "(N,) rigid cluster of each disc, -1 floppy")
    overconstrained = dataset("overconstrained", "(N,) bool: rigid + stressed discs")
    sliding = dataset("sliding", "(C,) bool: contacts counted as one bond")
    cluster_sizes = dataset("cluster_sizes", "(n_clusters,) discs per rigid cluster")
    cluster_wraps = dataset("cluster_wraps", "(n_clusters,) bool: the cluster wraps the box")

    @property
    def n_sites(self):
        return int(self.attrs["n_sites"])


def write_rigidity(path, frames, attrs):
    """``frames``: iterable of (network_frame_index, strain, contacts, Rigidity, sliding);
    returns the number written."""
    return write_frames_file(path, FORMAT, VERSION, {"dim": 2, **attrs}, frames, "rigidity", _fill)


def _fill(f, contacts, r, sliding):
    largest = int(np.argmax(r.cluster_sizes)) if r.n_clusters else -1
    f.attrs.update({
        "n_sites": r.n_sites, "n_contacts": r.n_contacts, "n_bonds": r.n_bonds,
        "n_independent": r.n_independent, "n_redundant": r.n_redundant,
        "n_redundant_periodic": r.n_redundant_periodic, "n_clusters": r.n_clusters,
        "free_pebbles": r.free_pebbles,
        "n_overconstrained": int(r.overconstrained.sum()),
        "largest_cluster": int(r.cluster_sizes[largest]) if largest >= 0 else 0,
        "largest_cluster_wraps": bool(r.cluster_wraps[largest]) if largest >= 0 else False,
        **{f"time_{k}_s": float(v) for k, v in r.timings.items()},
        **r.flags()})
    f.create_dataset("contacts", data=np.asarray(contacts, np.int64).reshape(-1, 2))
    f.create_dataset("contact_cluster", data=r.contact_cluster)
    f.create_dataset("site_cluster", data=r.site_cluster)
    f.create_dataset("overconstrained", data=r.overconstrained)
    f.create_dataset("sliding", data=np.asarray(sliding, bool))
    f.create_dataset("cluster_sizes", data=r.cluster_sizes.astype(np.int64))
    f.create_dataset("cluster_wraps", data=r.cluster_wraps)


def read_rigidity(path):
    """A ResultFile of RigidityFrame."""
    return read_frames_file(path, FORMAT, VERSION, "rigidity", RigidityFrame)
