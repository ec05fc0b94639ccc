"""The package's CSV tables: a header line of column names, then one row of numbers per
frame (series.csv, force and backbone series, the percolation tables), and the figures'
tables (text and numbers).  A reader and a writer of each, the writers writing under a
temporary name."""

import csv
from dataclasses import dataclass

import numpy as np

from analysis.io.atomic import atomic_path
from analysis.io.network import NetworkFormatError
from analysis.io.paths import input_file


@dataclass(frozen=True)
class Table:
    """Named numeric columns of equal length, in the order they are written.

    ``table["z"]`` is a column (a float array); ``table.names`` the column names.  The
    producers (``strain_series``, ``force_series``, ``backbone_series``,
    ``read_table``) fix the order; writing keeps it, so a table read back and written
    again is the same file.
    """

    columns: dict

    def __post_init__(self):
        lengths = {name: len(v) for name, v in self.columns.items()}
        if len(set(lengths.values())) > 1:
            raise ValueError(f"table columns of different lengths: {lengths}")

    def __getitem__(self, name):
        return self.columns[name]

    def __contains__(self, name):
        return name in self.columns

    @property
    def names(self):
        return tuple(self.columns)

    def write_csv(self, path):
        """Every column, in order, each number as repr(float) (round-trips exactly)."""
        write_rows(path, self.names, ([repr(float(v)) for v in row]
                                      for row in zip(*(self.columns[c] for c in self.names))))


def table_of(rows):
    """A Table from {column: list of numbers} (the producers' accumulators)."""
    return Table({c: np.asarray(v, float) for c, v in rows.items()})


def write_rows(path, header, rows):
    """A CSV file of a header and rows of any values (the figures' tables)."""
    with atomic_path(path) as tmp:
        with open(tmp, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(header)
            w.writerows(rows)


def read_rows(path, columns=()):
    """A CSV table as a list of {column: text} (the figures' tables, text and numbers).
    ``columns``: the columns the reader needs (the writer's declared header, e.g.
    ``stability.Z_WINDOW_HEADER``); a table without one of them raises
    NetworkFormatError naming the file and the columns, before any row is used."""
    with open(input_file(path), newline="") as fh:
        reader = csv.DictReader(fh)
        missing = [c for c in columns if c not in (reader.fieldnames or ())]
        if missing:
            raise NetworkFormatError(f"{path}: column(s) {', '.join(missing)} missing (the table has "
                                     f"{', '.join(reader.fieldnames or ()) or 'no header'}): not the table "
                                     f"this reader expects, or written by another version")
        return list(reader)


def read_table(path):
    """A table of numbers with a header line; a file that is not one raises
    NetworkFormatError naming the file, line and column."""
    rows = []
    input_file(path)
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
    return Table({c: data[:, k] for k, c in enumerate(header)})


def _is_float(text):
    try:
        float(text)
    except ValueError:
        return False
    return True
