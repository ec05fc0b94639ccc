"""shearjam analysis: contact networks of sheared packings, force balance, rigidity.

The contact-network HDF5 file (docs/file_format.md) is the one
interface between simulation and analysis; every module here reads and writes it
through :mod:`analysis.io.network`.
"""

__version__ = "0.1.0"
