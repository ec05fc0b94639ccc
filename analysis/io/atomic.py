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
import contextvars
import errno
import glob
import hashlib
import os
import re
import secrets
import socket
import time
from pathlib import Path

from analysis.io.paths import output_file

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


# a file name may have 255 bytes (NAME_MAX); the temporary's adds host, pid and a token
_NAME_ROOM = max(64, 255 - len(f"..{_HOST}-{2**22}.{'0' * 8}.part") - 8)


def _stem(path):
    """The temporary's name stem: the output's name, or for a name too long to extend
    its head and a hash of the whole (a legal 240-character name still gets a temporary)."""
    name = path.name
    if len(name.encode()) <= _NAME_ROOM:
        return name
    digest = hashlib.sha1(name.encode()).hexdigest()[:8]
    return name.encode()[:_NAME_ROOM - 9].decode(errors="ignore") + "~" + digest


def _remove_stale(path):
    stem = _stem(path)
    pattern = re.compile(rf"\.{re.escape(stem)}\.(?:(?P<host>[A-Za-z0-9_.]+)-(?P<pid>\d+)\.)?"
                         rf"[0-9A-Za-z_]{{8}}\.part")
    now = time.time()
    for stale in path.parent.glob(f".{glob.escape(stem)}.*.part"):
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
        tmp = path.with_name(f".{_stem(path)}.{_HOST}-{os.getpid()}.{secrets.token_hex(4)}.part")
        try:     # mode 0666 & ~umask, as open() gives any new file
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        except FileExistsError:
            continue
        os.close(fd)
        return tmp


def check_writable(path):
    """Raise PathError naming ``path`` when it cannot be an output file (a directory, a
    FIFO, a device, a socket, a symlink loop); see :mod:`analysis.io.paths`."""
    output_file(path)


# errors of a write that the disk, not the program, caused: one line naming the output
_DISK_ERRNOS = {errno.ENOSPC: "no space left on the device", errno.EFBIG: "file too large (a file size limit)",
                errno.EDQUOT: "disk quota exceeded", errno.EIO: "input/output error",
                errno.EROFS: "read-only file system"}
_HDF5_ERRNO = re.compile(r"errno = (\d+)")


def _disk_cause(err):
    """The disk's reason for a failed write (None when ``err`` is not one): an OSError's
    errno, or the errno HDF5 reports inside h5py's message."""
    number = getattr(err, "errno", None)
    if number not in _DISK_ERRNOS and isinstance(err, (OSError, RuntimeError, ValueError)):
        m = _HDF5_ERRNO.search(str(err))
        number = int(m[1]) if m else None
    return _DISK_ERRNOS.get(number)


_GROUP = contextvars.ContextVar("atomic_group", default=None)


@contextlib.contextmanager
def atomic_files():
    """Outputs written together (a command's several tables, an export's files): every
    :func:`atomic_path` inside the block renames its file only when the whole block
    succeeds.  On any failure none is renamed, their temporaries are removed, and so are
    the directories the block created."""
    group = {"renames": [], "created": []}
    token = _GROUP.set(group)
    try:
        yield
        for tmp, path in group["renames"]:
            os.replace(tmp, path)
        group["renames"].clear()
    finally:
        _GROUP.reset(token)
        for tmp, _ in group["renames"]:
            tmp.unlink(missing_ok=True)
        if group["renames"]:
            _remove_created(group["created"])


def _missing_parents(path):
    """The parents of ``path`` that do not exist yet, the deepest first."""
    return [p for p in path.parents if not p.exists()]


def _remove_created(directories):
    for d in directories:           # the deepest first; only if nothing else was put there
        try:
            d.rmdir()
        except OSError:
            pass


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path``; rename it to ``path`` on success (a symlink
    at ``path`` is followed: its target is replaced).  On failure nothing is left: no
    temporary, no directory this write created, the previous file intact."""
    path = Path(path)
    target = output_file(path)
    group = _GROUP.get()
    created = _missing_parents(target)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        _remove_stale(target)
        tmp = _create_temporary(target)
    except OSError as err:
        _remove_created(created)
        raise OSError(f"{path}: cannot write ({err.strerror or err})") from None
    if group is not None:
        group["created"][:0] = created
    done = False
    try:
        yield tmp
        if group is None:
            os.replace(tmp, target)
        else:
            group["renames"].append((tmp, target))
        done = True
    except (OSError, RuntimeError, ValueError) as err:
        cause = _disk_cause(err)
        if cause is None and not (isinstance(err, OSError) and str(tmp) in str(err)):
            raise                    # not the write's own failure (e.g. a bad input read)
        reason = cause or str(err.strerror or err).replace(str(tmp), str(path))
        raise OSError(f"{path}: cannot write ({reason})") from None
    finally:
        if not done:
            tmp.unlink(missing_ok=True)
            _remove_created(created)
