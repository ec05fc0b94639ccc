"""Write a file under a temporary name and rename it into place on success.

An interrupted or failed job then leaves either the old file or nothing, never a
partial file under the final name.  Two writers of one path never disturb each other:
each writes its own temporary file (``.<name>.<host>-<pid>.<8 hex>.part``) and the last
rename wins, with both files complete.  A writer killed outright (SIGKILL) cannot remove
its temporary file; a later write of the same path removes it once its writer is known
to be gone: on this host, when no process has that pid; from another host (a cluster's
shared file system), when the file is older than ``FOREIGN_STALE_S``.

The file is created with mode 0666 less the umask, like any file the user writes, and
an error while writing names the path the user gave, not the temporary one.
"""

import contextlib
import glob
import os
import re
import secrets
import socket
import time
from pathlib import Path

# a temporary file of another host is a dead writer's after this long without a write
# (a writer fills its file in one go: seconds, not hours)
FOREIGN_STALE_S = 3600.0
_HOST = re.sub(r"[^A-Za-z0-9_.]", "_", socket.gethostname()) or "host"


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:        # another user's live process
        return True
    return True


def _remove_stale(path):
    pattern = re.compile(rf"\.{re.escape(path.name)}\.(?:(?P<host>[A-Za-z0-9_.]+)-(?P<pid>\d+)\.)?"
                         rf"[0-9A-Za-z_]{{8}}\.part")
    now = time.time()
    for stale in path.parent.glob(f".{glob.escape(path.name)}.*.part"):
        m = pattern.fullmatch(stale.name)
        if m is None:
            continue
        if m["host"] == _HOST:
            gone = not _alive(int(m["pid"]))
        else:      # another host's, or an earlier version's name without a pid
            try:
                gone = now - stale.stat().st_mtime > FOREIGN_STALE_S
            except FileNotFoundError:
                continue
        if gone:
            stale.unlink(missing_ok=True)


def _create_temporary(path):
    while True:
        tmp = path.with_name(f".{path.name}.{_HOST}-{os.getpid()}.{secrets.token_hex(4)}.part")
        try:     # mode 0666 & ~umask, as open() gives any new file
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        except FileExistsError:
            continue
        os.close(fd)
        return tmp


def check_writable(path):
    """Raise OSError naming ``path`` when it cannot be an output file (a directory)."""
    path = Path(path)
    if path.is_dir():
        raise OSError(f"{path}: is a directory; expected the path of a file to write")


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path``; rename it to ``path`` on success."""
    path = Path(path)
    check_writable(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        _remove_stale(path)
        tmp = _create_temporary(path)
    except OSError as err:
        raise OSError(f"{path}: cannot write ({err.strerror or err})") from None
    try:
        yield tmp
        os.replace(tmp, path)
    except OSError as err:
        reason = str(err.strerror or err).replace(str(tmp), str(path))
        raise OSError(f"{path}: cannot write ({reason})") from None
    finally:
        tmp.unlink(missing_ok=True)
