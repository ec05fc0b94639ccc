"""shearjam analysis: contact networks of sheared packings, force balance, rigidity.

The pipeline's stages are subpackages (docs/architecture.md): ``analysis.io`` (the
contact-network file, LAMMPS dumps, result files, networks from arrays, the
Lees-Edwards box), ``analysis.forces`` (force balance), ``analysis.rigidity`` (the 2D
pebble game and percolation), ``analysis.observables`` (what the figures show) and
``analysis.figures``; ``python -m analysis`` is the command line (``analysis.cli``).
The contact-network file (docs/file_format.md) is the one interface between simulation
and analysis.
"""

__version__ = "0.1.0"
