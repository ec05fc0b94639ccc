"""Per-frame observables of one network along the strain: Z, the LAMMPS stress and, for
networks that carry forces (DEM), the mean contact force."""

import csv
from dataclasses import dataclass

import numpy as np

from analysis.io.atomic import atomic_path
from analysis.io.network import NetworkFormatError
from analysis.observables.contacts import contact_number, fabric_anisotropy

COLUMNS = ("strain", "z", "z_single_pass", "z_core2", "z_all", "n_rattlers", "n_contacts", "shear_stress", "pressure",
           "energy", "mean_force", "mean_normal", "fabric_anisotropy", "fnorm", "min_retry")
# mean_force = <|F_c|> and mean_normal = <f_n> over all contacts, from the network's own
# forces (DEM); NaN for networks without forces (AQS: use the force files);
# fabric_anisotropy of all contacts (contacts.fabric_anisotropy); fnorm: LAMMPS's global
# force 2-norm where the minimiser stopped, min_retry: 0 converged, 1 after a FIRE
# retry, 2 not converged (NaN for networks not from the AQS templates)


@dataclass(frozen=True)
class StrainSeries:
    """Columns of :data:`COLUMNS`, one entry per frame.

    ``shear_stress`` is sigma_xy (2D) / sigma_xz (3D) = -P_xy / -P_xz of the LAMMPS
    virial pressure tensor (NaN where a frame carries none).
    """

    columns: dict

    def __getitem__(self, name):
        return self.columns[name]

    def write_csv(self, path):
        """The table's columns, those of COLUMNS first in that order (a table read back
        with other columns, e.g. a force series, is written as it is)."""
        names = [c for c in COLUMNS if c in self.columns] + [c for c in self.columns if c not in COLUMNS]
        with atomic_path(path) as tmp:
            with open(tmp, "w", newline="") as fh:
                w = csv.writer(fh)
                w.writerow(names)
                for row in zip(*(self.columns[c] for c in names)):
                    w.writerow([repr(float(v)) for v in row])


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
    return StrainSeries({c: np.asarray(v, float) for c, v in rows.items()})


def read_series_csv(path):
    """A table of numbers with a header line (series.csv, the percolation tables); a file
    that is not one raises NetworkFormatError naming the file, line and column."""
    rows = []
    try:
        with open(path, newline="") as fh:
            reader = csv.reader(fh)
            header = next(reader, None)
            if not header or not all(name.strip() for name in header) or _is_float(header[0]):
                raise NetworkFormatError(f"{path}: not a table of this package (its first line must "
                                         f"be the column names)")
            for line, row in enumerate(reader, start=2):
                if len(row) != len(header):
                    raise NetworkFormatError(f"{path}: line {line} has {len(row)} values, the header "
                                             f"{len(header)}")
                try:
                    rows.append([float(x) for x in row])
                except ValueError:
                    bad = next(k for k, x in enumerate(row) if not _is_float(x))
                    raise NetworkFormatError(f"{path}: line {line}, column {header[bad]!r}: "
                                             f"{row[bad][:30]!r} is not a number") from None
    except UnicodeDecodeError:
        raise NetworkFormatError(f"{path}: not a text (CSV) series table") from None
    data = np.array(rows, float).reshape(-1, len(header))
    return StrainSeries({c: data[:, k] for k, c in enumerate(header)})


def _is_float(text):
    try:
        float(text)
    except ValueError:
        return False
    return True
