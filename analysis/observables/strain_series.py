"""Per-frame observables of one network along the strain: Z, the LAMMPS stress and, for
networks that carry forces (DEM), the mean contact force (a ``Table`` of :data:`COLUMNS`,
written as series.csv)."""

import numpy as np

from analysis.io.network import Network, iter_network, read_strains
from analysis.io.paths import check_inputs, check_outputs
from analysis.io.table import table_of
from analysis.observables.contacts import contact_number, fabric_anisotropy

COLUMNS = ("strain", "z", "z_single_pass", "z_core2", "z_all", "n_rattlers", "n_contacts", "shear_stress", "pressure",
           "energy", "mean_force", "mean_normal", "fabric_anisotropy", "fnorm", "min_retry")
# mean_force = <|F_c|> and mean_normal = <f_n> over all contacts, from the network's own
# forces (DEM); NaN for networks without forces (AQS: use the force files);
# fabric_anisotropy of all contacts (contacts.fabric_anisotropy); fnorm: LAMMPS's global
# force 2-norm where the minimiser stopped, min_retry: 0 converged, 1 after a FIRE
# retry, 2 not converged (NaN for networks not from the AQS templates)


def strain_series(net):
    rows = {c: [] for c in COLUMNS}
    for f in net.frames:
        zc = contact_number(f.n_particles, f.contacts, net.dim)
        p = f.attrs.get("pressure_tensor")
        rows["strain"].append(f.strain)
        rows["z"].append(zc.z)
        rows["z_single_pass"].append(zc.z_single_pass)
        rows["z_core2"].append(zc.z_core2)
        rows["z_all"].append(zc.z_all)
        rows["n_rattlers"].append(zc.n_rattlers)
        rows["n_contacts"].append(zc.n_contacts)
        rows["shear_stress"].append(-np.asarray(p)[0, net.dim - 1] if p is not None else np.nan)
        rows["pressure"].append(f.attrs.get("pressure", np.nan))
        rows["energy"].append(f.energy)
        rows["fabric_anisotropy"].append(fabric_anisotropy(f.branch))
        rows["fnorm"].append(f.attrs.get("fnorm", np.nan))
        rows["min_retry"].append(f.attrs.get("min_retry", np.nan))
        if f.force_normal is not None and f.n_contacts:
            ft = f.force_tangential if f.force_tangential is not None else np.zeros_like(f.branch)
            rows["mean_force"].append(float(np.hypot(f.force_normal, np.linalg.norm(ft, axis=1)).mean()))
            rows["mean_normal"].append(float(f.force_normal.mean()))
        else:
            rows["mean_force"].append(np.nan)
            rows["mean_normal"].append(np.nan)
    return table_of(rows)


def series_file(network, output, progress=None):
    """``python -m analysis series``: the series of a network file, its frames read one at
    a time (``progress(frames, total)`` wraps them), written to ``output``; returns it."""
    check_inputs(network)
    check_outputs([output], [network])
    dim, attrs, strains = read_strains(network)      # the root and the strain order first
    frames = iter_network(network)
    series = strain_series(Network(dim=dim, frames=progress(frames, len(strains)) if progress else frames,
                                   attrs=attrs))
    series.write_csv(output)
    return series
