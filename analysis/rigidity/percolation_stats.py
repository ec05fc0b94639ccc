"""Percolation probabilities across configurations: vs strain, vs Z, thresholds, n(s).

Input: for each configuration (seed) of one density and N, its rigidity frames
(``read_rigidity``) and the contact number Z of every network frame (``series.csv``).
Output (``PercolationStats``): the probability of every ``percolates_*`` flag over the
configurations per strain step, the same pooled in bins of Z, the strain and Z where
each probability first reaches 1/2 (linear interpolation), and the size distribution
n(s) of rigid clusters and of connected over-constrained groups (per disc) in frames
whose Z lies within ``dz`` (or, if none does, the nearest frames) of the Z where the
largest rigid cluster percolates along all directions; and, as the paper's Fig. 5(d),
each configuration's own threshold Z_c (its rigid + stress cluster first spanning one
direction) with n(s) of over-constrained groups at several dZ = Z_c - Z below it.
"""

from dataclasses import dataclass

import numpy as np


@dataclass
class PercolationStats:
    flags: list
    strain: np.ndarray                 # (F,)
    z_strain: np.ndarray               # (F,) mean Z over configurations
    p_strain: np.ndarray               # (F, n_flags)
    z_bins: np.ndarray                 # (B,) bin centres
    p_z: np.ndarray                    # (B, n_flags)
    count_z: np.ndarray                # (B,) frames per bin
    thresholds: dict                   # flag -> {"strain": x, "z": x} (NaN: never reached)
    periodic_changes: dict             # flag -> fraction of frames where the wrapping
                                       # correction changes its answer
    sizes: np.ndarray                  # cluster size bin edges (log)
    n_s_rigid: np.ndarray
    n_s_stressed: np.ndarray
    z_c: np.ndarray                    # (configurations,) Z where the rigid + stress cluster
                                       # first spans one direction (NaN: never)
    dz: tuple                          # the dZ = Z_c - Z of n_s_dz
    n_s_dz: np.ndarray                 # (len(dz), bins) n(s) of over-constrained groups


def first_crossing(x, p, level=0.5):
    """Smallest x where p first reaches ``level`` (linear interpolation), NaN if never."""
    x, p = np.asarray(x, float), np.asarray(p, float)
    above = np.flatnonzero(p >= level)
    if above.size == 0:
        return float("nan")
    k = int(above[0])
    if k == 0 or p[k] == p[k - 1]:
        return float(x[k])
    return float(x[k - 1] + (level - p[k - 1]) * (x[k] - x[k - 1]) / (p[k] - p[k - 1]))


def connected_sizes(mask, contacts):
    """Sizes of the groups of ``mask`` discs connected through their contacts."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    mask = np.asarray(mask, bool)
    if not mask.any():
        return np.zeros(0, np.int64)
    idx = -np.ones(mask.size, np.int64)
    idx[mask] = np.arange(mask.sum())
    contacts = np.asarray(contacts, np.int64).reshape(-1, 2)
    e = idx[contacts[mask[contacts[:, 0]] & mask[contacts[:, 1]]]]
    g = coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(int(mask.sum()),) * 2)
    _, label = connected_components(g, directed=False)
    return np.bincount(label)


# Fig. 5(d): n(s) of rigid + stress clusters at these distances dZ = Z_c - Z below each
# configuration's own threshold Z_c (its rigid + stress cluster spanning one direction)
DZ_VALUES = (0.0, 0.02, 0.05, 0.1, 0.2)
CRITICAL_FLAG = "percolates_stressed_one"


def binned_by_z(z, value, z_bin=0.02):
    """Percolation probabilities pooled over configurations and frames in bins of Z:
    ``z`` (configurations, frames), ``value`` (configurations, frames, flags) of 0/1;
    (bin centres, frames per bin, probability per bin and flag; NaN in empty bins)."""
    zz = np.asarray(z, float).ravel()
    vv = np.asarray(value, float).reshape(zz.size, -1)
    lo = np.floor(zz.min() / z_bin) * z_bin
    edges = np.arange(lo, zz.max() + z_bin, z_bin)
    if edges.size < 2:
        edges = np.array([lo, lo + z_bin])
    which = np.clip(np.digitize(zz, edges) - 1, 0, len(edges) - 2)
    count = np.bincount(which, minlength=len(edges) - 1)
    p_z = np.array([vv[which == b].mean(axis=0) if count[b] else np.full(vv.shape[1], np.nan)
                    for b in range(len(edges) - 1)])
    return 0.5 * (edges[1:] + edges[:-1]), count, p_z


def percolation_by_convention(frames_per_run, z_per_run, flags, z_bin=0.02):
    """P against Z in each Z convention: ``frames_per_run`` the rigidity frames of each
    configuration, ``z_per_run`` {convention: [Z per network frame, one per configuration]},
    ``flags`` the percolates_* attributes to pool. {convention: (bin centres, frames per
    bin, P per bin and flag, the Z where each flag's P first reaches 1/2)}."""
    n_frames = min(len(f) for f in frames_per_run)
    value = np.array([[[bool(fr[k].attrs[name]) for name in flags] for k in range(n_frames)]
                      for fr in frames_per_run], float)
    out = {}
    for conv, zs in z_per_run.items():
        z = np.array([[zc[fr[k].network_frame] for k in range(n_frames)] for fr, zc in zip(frames_per_run, zs)])
        centres, count, p_z = binned_by_z(z, value, z_bin)
        filled = count > 0
        out[conv] = (centres, count, p_z, [first_crossing(centres[filled], p_z[filled, i]) for i in range(len(flags))])
    return out


def percolation_statistics(runs, z_bin=0.02, dz=0.05, dz_values=DZ_VALUES):
    """``runs``: list of (rigidity frames, Z per network frame)."""
    if not runs:
        raise ValueError("no configurations")
    flags = sorted(k for k in runs[0][0][0].attrs if k.startswith("percolates_"))
    n_frames = min(len(r[0]) for r in runs)
    strain = np.array([runs[0][0][k].strain for k in range(n_frames)])
    value = np.zeros((len(runs), n_frames, len(flags)))
    z = np.zeros((len(runs), n_frames))
    for a, (frames, zs) in enumerate(runs):
        for k in range(n_frames):
            f = frames[k]
            value[a, k] = [bool(f.attrs[name]) for name in flags]
            z[a, k] = zs[f.network_frame]
    p_strain = value.mean(axis=0)
    centres, count, p_z = binned_by_z(z, value, z_bin)
    filled = count > 0
    thresholds = {name: {"strain": first_crossing(strain, p_strain[:, i]),
                         "z": first_crossing(centres[filled], p_z[filled, i])}
                  for i, name in enumerate(flags)}
    # n(s) near the rigid threshold
    zc = thresholds.get("percolates_rigid_all", {"z": float("nan")})["z"]
    rigid_sizes, stressed_sizes, n_sites = [], [], 0
    window = max(dz, float(np.min(np.abs(z - zc)))) if np.isfinite(zc) else -1.0
    for a, (frames, zs) in enumerate(runs):
        for k in range(n_frames):
            if abs(z[a, k] - zc) <= window:
                f = frames[k]
                rigid_sizes.append(np.asarray(f.cluster_sizes))
                n_sites += int(f.attrs["n_sites"])
                stressed_sizes.append(connected_sizes(f.overconstrained, f.contacts))
    col = {name: i for i, name in enumerate(flags)}
    # per configuration: its own Z_c, and the frame nearest Z_c - dZ before it
    z_c = np.full(len(runs), np.nan)
    dz_chunks = {d: ([], 0) for d in dz_values}
    for a, (frames, zs) in enumerate(runs):
        hit = np.flatnonzero(value[a, :, col[CRITICAL_FLAG]]) if CRITICAL_FLAG in col else []
        if len(hit) == 0:
            continue
        z_c[a] = z[a, hit[0]]
        for d in dz_values:
            k = int(np.argmin(np.abs(z[a, :hit[0] + 1] - (z_c[a] - d))))
            f = frames[k]
            chunks, sites = dz_chunks[d]
            dz_chunks[d] = (chunks + [connected_sizes(f.overconstrained, f.contacts)],
                            sites + int(f.attrs["n_sites"]))
    all_sizes = np.concatenate(rigid_sizes + stressed_sizes + [c for ch, _ in dz_chunks.values() for c in ch]
                               + [np.zeros(0)])
    top = max(float(all_sizes.max()) if all_sizes.size else 2.0, 2.0)
    bins = np.unique(np.round(np.logspace(0, np.log10(top) + 0.01, 30)))

    def density(chunks, sites=n_sites):
        s = np.concatenate(chunks) if chunks else np.zeros(0)
        h, _ = np.histogram(s, bins=bins)
        return h / np.diff(bins) / max(sites, 1)
    changes = {name: float(np.mean(value[:, :, col[name]] != value[:, :, col[name + "_periodic"]]))
               for name in flags if name + "_periodic" in col}
    return PercolationStats(flags=flags, strain=strain, z_strain=z.mean(axis=0), p_strain=p_strain,
                            periodic_changes=changes,
                            z_bins=centres, p_z=p_z, count_z=count, thresholds=thresholds,
                            sizes=bins, n_s_rigid=density(rigid_sizes),
                            n_s_stressed=density(stressed_sizes), z_c=z_c, dz=tuple(dz_values),
                            n_s_dz=np.array([density(*dz_chunks[d]) for d in dz_values]).reshape(len(dz_values), -1))

