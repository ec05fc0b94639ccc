"""XYZ files, plain and extended, read in double precision.

A frame is a line with the particle count N, a comment line and N lines
``SPECIES x y z [more columns]``.  In the *extended* XYZ of ASE, OVITO and others the
comment line holds ``key=value`` pairs: ``Lattice="ax ay az bx by bz cx cy cz"`` (the
cell's vectors a, b, c, one after the other) and ``Properties=name:type:columns:...``
(type S, R, I or L), which names the columns: ``pos`` (3 columns), ``species`` and,
for this package, a ``radius`` or ``diameter`` column (case-insensitive).  A plain XYZ
file has no cell: the importer's ``--box`` gives it.

The package's own reader rather than MDAnalysis's: that one skips the comment line (no
cell, so no extended XYZ could ever be imported) and keeps positions in single
precision.
"""

import shlex
from dataclasses import dataclass

import numpy as np

from analysis.io.network import NetworkFormatError
from analysis.io.paths import input_file

_TYPES = "SRIL"              # string, real, integer, logical


@dataclass
class XYZFrame:
    """One frame: positions (N, 3), species (N,) as text, the cell (3, 3; rows a, b, c)
    or None, and radii (N,) from a radius or diameter column, or None."""

    position: np.ndarray
    species: np.ndarray
    cell: np.ndarray | None
    radius: np.ndarray | None


def _fail(path, message):
    raise NetworkFormatError(f"{path}: {message}")


def comment_fields(line):
    """The ``key=value`` pairs of an extended-XYZ comment line ({} for a plain comment)."""
    try:
        tokens = shlex.split(line, posix=True)
    except ValueError:           # an unbalanced quote: a plain comment
        return {}
    out = {}
    for token in tokens:
        key, sep, value = token.partition("=")
        if sep and key:
            out[key.lower()] = value
    return out


def _columns(properties, where):
    """{name: (first column, count, type)} from a Properties value."""
    parts = properties.split(":")
    if len(parts) % 3:
        _fail(where, f"Properties={properties!r}: expected name:type:count triples")
    out, col = {}, 0
    for name, kind, count in zip(parts[0::3], parts[1::3], parts[2::3]):
        if kind.upper() not in _TYPES or len(kind) != 1 or not count.isdigit():
            _fail(where, f"Properties={properties!r}: {name}:{kind}:{count} is not name:S|R|I|L:count")
        out[name.lower()] = (col, int(count), kind.upper())
        col += int(count)
    return out, col


def _cell(text, where):
    try:
        values = np.array([float(v) for v in text.split()])
    except ValueError:
        values = np.array([])
    if values.shape != (9,) or not np.all(np.isfinite(values)):
        _fail(where, f"Lattice={text!r}: expected nine finite numbers (the vectors a, b, c)")
    return values.reshape(3, 3)


def _frame(lines, path, k, first_line):
    where = f"{path}: frame {k} (line {first_line})"
    fields = comment_fields(lines[1])
    n = len(lines) - 2
    if "properties" in fields:
        columns, width = _columns(fields["properties"], where)
        if "pos" not in columns or columns["pos"][1] != 3:
            _fail(where, f"Properties={fields['properties']!r} has no pos:R:3 column")
    else:
        columns, width = {"species": (0, 1, "S"), "pos": (1, 3, "R")}, 4
    rows = [line.split() for line in lines[2:]]
    short = next((i for i, r in enumerate(rows) if len(r) < width), None)
    if short is not None:
        _fail(where, f"line {first_line + 2 + short}: {len(rows[short])} columns, expected {width} "
                     f"({'the Properties' if 'properties' in fields else 'species x y z'})")
    table = np.array([r[:width] for r in rows], dtype=object).reshape(n, width)

    def numbers(name):
        col, count, _ = columns[name]
        try:
            values = table[:, col:col + count].astype(float)
        except ValueError:
            _fail(where, f"column {name!r} holds a value that is not a number")
        return values if count > 1 else values[:, 0]

    position = numbers("pos")
    species = (table[:, columns["species"][0]].astype(str) if "species" in columns
               else np.full(n, "1"))
    radius = None
    if "radius" in columns:
        radius = numbers("radius")
    elif "diameter" in columns:
        radius = 0.5 * numbers("diameter")
    cell = _cell(fields["lattice"], where) if "lattice" in fields else None
    return XYZFrame(position, species, cell, radius)


def read_xyz(path):
    """Every frame of an XYZ file (plain or extended), as :class:`XYZFrame` objects."""
    path = input_file(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        _fail(path, f"cannot read as text ({getattr(err, 'strerror', None) or err})")
    lines = text.splitlines()
    frames, at = [], 0
    while at < len(lines):
        if not lines[at].strip():                 # blank lines between or after frames
            at += 1
            continue
        head = lines[at].strip()
        if not head.isdigit() or int(head) < 1:
            _fail(path, f"line {at + 1}: expected the particle count of a frame, found {head[:40]!r}")
        n = int(head)
        if at + 2 + n > len(lines):
            _fail(path, f"frame {len(frames)} (line {at + 1}) announces {n} particles; the file ends "
                        f"after {max(0, len(lines) - at - 2)}")
        frames.append(_frame(lines[at:at + 2 + n], path, len(frames), at + 1))
        at += 2 + n
    if not frames:
        _fail(path, "holds no frame")
    return frames
