"""What ``python -m analysis info`` prints: any file the package writes, validated by
its reader and summarised one line per frame (a network: contacts, Z_all = 2C/N and the
(D+1)-core Z with its rattlers; a force file: status, <f_c>, residual; a rigidity file:
clusters, over-constrained discs, percolation; a backbone file: status, size, rounds), or
a CSV table's rows and columns."""

from pathlib import Path

import h5py
import numpy as np

from analysis.io.backbone_file import read_backbone
from analysis.io.force_file import read_forces
from analysis.io.network import NetworkFormatError, read_network
from analysis.io.paths import check_inputs
from analysis.io.rigidity_file import read_rigidity
from analysis.io.table import read_table
from analysis.observables.contacts import contact_number

READERS = {"shearjam-forces": read_forces, "shearjam-rigidity": read_rigidity,
           "shearjam-backbone": read_backbone}


def file_format(path):
    """The root attribute 'format' of an HDF5 file of this package (None if it has none)."""
    try:
        with h5py.File(path, "r") as h5:
            fmt = h5.attrs.get("format")
    except (OSError, ValueError, TypeError) as err:
        raise NetworkFormatError(f"{path}: cannot open as HDF5 ({err})") from None
    return fmt.decode() if isinstance(fmt, bytes) else fmt


def summary(path):
    """The summary of ``path`` as lines of text (the file validated on the way)."""
    check_inputs(path)
    if Path(path).suffix.lower() == ".csv" and not h5py.is_hdf5(path):   # series, percolation tables
        table = read_table(path)
        names = list(table.columns)
        rows = len(table[names[0]]) if names else 0
        return [f"{path}: a table of {rows} row{'s' if rows != 1 else ''}, columns {', '.join(names)}"]
    fmt = file_format(path)
    if fmt in (None, "shearjam-network"):
        return _network_summary(path)
    if fmt not in READERS:
        raise NetworkFormatError(f"{path}: root attribute 'format' = {fmt!r}, expected one of "
                                 f"{['shearjam-network', *READERS]}")
    result = READERS[fmt](path)
    attrs, frames = result.attrs, result.frames
    shown = {k: v for k, v in attrs.items() if k not in ("format", "version")}
    lines = [f"{path}: {fmt} v{attrs.get('version')}, {len(frames)} frames",
             "  " + ", ".join(f"{k}={v}" for k, v in sorted(shown.items()))]
    if fmt == "shearjam-forces":
        lines.append(f"  {'frame':>5} {'network':>7} {'strain':>10} {'status':>18} {'<f_c>':>10} {'rel.resid':>10}")
        for k, f in enumerate(frames):
            mean = float(np.mean(f.mean_force)) if len(f.mean_force) else float("nan")
            lines.append(f"  {k:>5} {f.network_frame:>7} {f.strain:>10.5g} {f.status:>18} "
                         f"{mean:>10.4g} {f.attrs['rel_residual']:>10.2g}")
    elif fmt == "shearjam-rigidity":
        lines.append(f"  {'frame':>5} {'network':>7} {'strain':>10} {'clusters':>8} {'largest':>8} "
                     f"{'overconstr.':>11} {'rigid all':>9} {'stressed all':>12}")
        for k, f in enumerate(frames):
            a = f.attrs
            lines.append(f"  {k:>5} {f.network_frame:>7} {f.strain:>10.5g} {a['n_clusters']:>8} "
                         f"{a['largest_cluster']:>8} {a['n_overconstrained']:>11} "
                         f"{bool(a['percolates_rigid_all'])!s:>9} {bool(a['percolates_stressed_all'])!s:>12}")
    else:
        lines.append(f"  {'frame':>5} {'network':>7} {'strain':>10} {'status':>18} {'particles':>9} "
                     f"{'contacts':>8} {'rounds':>6}")
        for k, f in enumerate(frames):
            a = f.attrs
            lines.append(f"  {k:>5} {f.network_frame:>7} {f.strain:>10.5g} {a['status']:>18} "
                         f"{a['n_particles']:>9} {a['n_contacts']:>8} {a.get('rounds', 0):>6}")
    return lines


def _network_summary(path):
    net = read_network(path)
    lines = [f"{path}: shearjam-network v{net.attrs.get('version')}, dim {net.dim}, "
             f"{len(net.frames)} frames, N {net.frames[0].n_particles}"]
    meta = {k: v for k, v in net.attrs.items() if k not in ("format", "version", "dim")}
    if meta:
        lines.append("  " + ", ".join(f"{k}={v}" for k, v in sorted(meta.items())))
    lines.append("  Z_all = 2C/N; Z and rattlers: the (D+1)-core (particles with < D + 1 contacts "
                 "removed iteratively)")
    lines.append(f"  {'frame':>5} {'strain':>10} {'contacts':>9} {'Z_all':>8} {'Z':>8} {'rattlers':>8}")
    for k, f in enumerate(net.frames):
        zc = contact_number(f.n_particles, f.contacts, net.dim)
        lines.append(f"  {k:>5} {f.strain:>10.5g} {f.n_contacts:>9} {zc.z_all:>8.4f} {zc.z:>8.4f} {zc.n_rattlers:>8}")
    return lines
