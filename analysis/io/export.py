"""Force networks out to the viewers: a GSD file OVITO opens with its bond properties, and
VTK unstructured grids (.vtu) with a .pvd collection that ParaView opens
(``python -m analysis export``).

A record is one frame: ``position`` (N, D), ``radius`` (N,), ``box_lengths`` (D,),
``box_tilt``, ``strain``, ``contacts`` (C, 2), ``branch`` (C, D), ``particle`` {name:
(N,) array} and ``contact`` {name: (C,) array}.

* GSD (HOOMD-blue's schema, as OVITO reads it). The box is [Lx, Ly, Lz, xy, xz, yz]
  with tilt factors: xz = tilt / Lz in 3D, xy = tilt / Ly in 2D (Lz = 1, z = 0).
  Positions are in HOOMD's cell centred on the origin. Particle types are the distinct
  radii. Each contact is one bond. ``particle`` and ``contact`` arrays go to
  ``log/particles/<name>`` and ``log/bonds/<name>``, which OVITO loads as particle and
  bond properties.
* VTK: per frame, ``particles_<k>.vtu`` (one vertex per particle, with point data
  ``radius`` and the ``particle`` arrays) and ``contacts_<k>.vtu`` (one line per contact,
  from x_i to x_i + branch, so a contact across the periodic boundary is drawn where it
  acts, with cell data ``contact``), and ``particles.pvd`` / ``contacts.pvd``, which list
  the frames by strain.
"""

from pathlib import Path

import numpy as np

from analysis.io.atomic import atomic_files, atomic_path
from analysis.io.geometry import box_matrix


def _hoomd_box(rec):
    L, t = np.asarray(rec["box_lengths"], float), float(rec["box_tilt"])
    if L.size == 3:
        return [L[0], L[1], L[2], 0.0, t / L[2], 0.0], 3
    return [L[0], L[1], 1.0, t / L[1], 0.0, 0.0], 2


def _centred(rec):
    """Positions in HOOMD's cell: fractional coordinates in [-1/2, 1/2)."""
    H = box_matrix(rec["box_lengths"], rec["box_tilt"])
    s = np.linalg.solve(H, np.asarray(rec["position"], float).T).T
    s = s - np.floor(s + 0.5)
    x = (H @ s.T).T
    if x.shape[1] == 2:
        x = np.column_stack([x, np.zeros(len(x))])
    return x


def write_gsd(path, records):
    import gsd.hoomd

    with atomic_path(path) as tmp:
        with gsd.hoomd.open(str(tmp), "w") as traj:
            for step, rec in enumerate(records):
                f = gsd.hoomd.Frame()
                f.configuration.step = step
                f.configuration.box, f.configuration.dimensions = _hoomd_box(rec)
                radius = np.asarray(rec["radius"], float)
                sizes, typeid = np.unique(radius, return_inverse=True)
                f.particles.N = len(radius)
                f.particles.types = [f"R{r:g}" for r in sizes]
                f.particles.typeid = typeid.astype(np.uint32)
                f.particles.position = _centred(rec).astype(np.float32)
                f.particles.diameter = (2 * radius).astype(np.float32)
                contacts = np.asarray(rec["contacts"], np.int64).reshape(-1, 2)
                f.bonds.N = len(contacts)
                f.bonds.types = ["contact"]
                f.bonds.typeid = np.zeros(len(contacts), np.uint32)
                f.bonds.group = contacts.astype(np.uint32)
                f.log["strain"] = np.array([rec["strain"]], np.float64)
                for name, values in rec["particle"].items():
                    f.log[f"particles/{name}"] = np.asarray(values)
                for name, values in rec["contact"].items():
                    f.log[f"bonds/{name}"] = np.asarray(values)
                traj.append(f)


def _array(name, values, components=1):
    values = np.asarray(values)
    kind = "Int64" if values.dtype.kind in "iub" else "Float64"
    text = " ".join(str(int(v)) if kind == "Int64" else repr(float(v)) for v in values.ravel())
    comp = f' NumberOfComponents="{components}"' if components > 1 else ""
    return f'<DataArray type="{kind}" Name="{name}"{comp} format="ascii">{text}</DataArray>'


def _vtu(points, cells, cell_type, point_data, cell_data):
    n_points, n_cells = len(points), len(cells)
    offsets = np.cumsum([len(c) for c in cells]) if n_cells else np.zeros(0, int)
    conn = np.concatenate(cells) if n_cells else np.zeros(0, int)
    parts = ['<?xml version="1.0"?>',
             '<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">',
             "<UnstructuredGrid>", f'<Piece NumberOfPoints="{n_points}" NumberOfCells="{n_cells}">',
             "<Points>", _array("Points", points, 3), "</Points>",
             "<Cells>", _array("connectivity", conn.astype(np.int64)), _array("offsets", offsets.astype(np.int64)),
             _array("types", np.full(n_cells, cell_type, np.int64)), "</Cells>",
             "<PointData>", *(_array(k, v) for k, v in point_data.items()), "</PointData>",
             "<CellData>", *(_array(k, v) for k, v in cell_data.items()), "</CellData>",
             "</Piece>", "</UnstructuredGrid>", "</VTKFile>"]
    return "\n".join(parts) + "\n"


VTK_VERTEX, VTK_LINE = 1, 3


def _xyz(x):
    x = np.asarray(x, float)
    return np.column_stack([x, np.zeros(len(x))]) if x.shape[1] == 2 else x


def write_vtk(folder, records):
    """particles_<k>.vtu, contacts_<k>.vtu and the two .pvd collections in ``folder``."""
    with atomic_files():            # every file of the export, or none
        _write_vtk(Path(folder), records)


def _write_vtk(folder, records):
    listed = {"particles": [], "contacts": []}
    for k, rec in enumerate(records):
        x = _xyz(rec["position"])
        n = len(x)
        particles = _vtu(x, [np.array([i]) for i in range(n)], VTK_VERTEX,
                         {"radius": rec["radius"], **rec["particle"]}, {})
        contacts = np.asarray(rec["contacts"], np.int64).reshape(-1, 2)
        start = x[contacts[:, 0]]
        end = start + _xyz(rec["branch"])
        points = np.empty((2 * len(contacts), 3))
        points[0::2], points[1::2] = start, end
        lines = _vtu(points, [np.array([2 * c, 2 * c + 1]) for c in range(len(contacts))], VTK_LINE,
                     {}, rec["contact"])
        for kind, text in (("particles", particles), ("contacts", lines)):
            name = f"{kind}_{k}.vtu"
            with atomic_path(folder / name) as tmp:
                tmp.write_text(text)
            listed[kind].append((rec["strain"], name))
    for kind, entries in listed.items():
        rows = "\n".join(f'<DataSet timestep="{float(t)!r}" file="{name}"/>' for t, name in entries)
        with atomic_path(folder / f"{kind}.pvd") as tmp:
            tmp.write_text('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n'
                           f"<Collection>\n{rows}\n</Collection>\n</VTKFile>\n")
