"""Write a file under a temporary name and rename it into place on success.

An interrupted or failed job then leaves either the old file or nothing, never a
partial file under the final name.  A job killed outright (SIGKILL) cannot remove its
temporary file; the next write of the same path removes it.
"""

import contextlib
import glob
import os
import tempfile
from pathlib import Path


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path``; rename it to ``path`` on success."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    # a killed writer's file: mkstemp's names are the prefix, 8 random characters, the suffix
    for stale in path.parent.glob(f".{glob.escape(path.name)}.{'?' * 8}.part"):
        stale.unlink(missing_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=path.parent)
    os.close(fd)
    tmp = Path(tmp)
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
