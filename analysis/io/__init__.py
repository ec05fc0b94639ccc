"""Files and the periodic box: the contact-network file, LAMMPS dumps, the force and
rigidity result files, the CSV tables, networks from arrays, Lees-Edwards geometry, neighbour search.

Imports nothing of ``analysis`` beyond itself: every other stage reads and writes
through it.
"""

from analysis._api import lazy_api

__getattr__, __dir__, __all__ = lazy_api(__name__, {
    "network": ["Frame", "Network", "NetworkFormatError", "read_network", "write_network",
                "iter_network", "write_network_frames", "validate_network", "validate_frame"],
    "arrays": ["network_frame", "make_network"],
    "lammps_dump": ["import_lammps", "stream_lammps", "read_dump", "iter_dump", "DumpFormatError"],
    "force_file": ["read_forces", "write_forces"],
    "rigidity_file": ["read_rigidity", "write_rigidity"],
    "backbone_file": ["read_backbone", "write_backbone"],
    "geometry": ["box_matrix", "minimum_image"],
    "neighbours": ["gap_contacts", "pair_vectors"],
    "atomic": ["atomic_path"],
    "checks": ["OptionError"],
    "table": ["Table", "read_table"],
})
