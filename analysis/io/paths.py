"""What a path given to the package may be: an input is a regular file (checked before
any open, so a FIFO never blocks a read), an output is a regular file or a new path.

A symlink at an output path is followed: the file it points to is replaced, and the link
stays, as a shell's ``>`` and ``cp`` do.  A FIFO, a device, a socket or a directory at an
output path is refused, never replaced (``-o /dev/null`` run as root must not replace
/dev/null), and so is a symlink loop.  Errors are :class:`PathError` (an ``OSError``)
naming the path as the user gave it.
"""

import errno
import os
import stat
from pathlib import Path

_KINDS = ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
          (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
          (stat.S_ISSOCK, "a socket"))


class PathError(OSError):
    """A path that cannot be an input or an output of the package."""

    def __init__(self, message):
        super().__init__(message)

    def __str__(self):
        return self.args[0]


def _kind(mode):
    return next((name for test, name in _KINDS if test(mode)), "not a regular file")


def _resolve(path, role):
    try:
        return Path(os.path.realpath(path, strict=False)) if Path(path).is_symlink() else Path(path)
    except (OSError, RuntimeError):          # a loop (Python raises either, by version)
        raise PathError(f"{path}: symlink loop; expected a {role}") from None


def input_file(path):
    """``path`` as a Path when it names a regular file (through links); PathError
    otherwise, before anything opens it."""
    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        if os.path.islink(path):
            raise PathError(f"{path}: a broken symlink (its target does not exist)") from None
        raise PathError(f"{path}: no such file") from None
    except OSError as err:
        if err.errno == errno.ELOOP:
            raise PathError(f"{path}: symlink loop; expected a regular file") from None
        raise PathError(f"{path}: cannot read ({err.strerror})") from None
    if not stat.S_ISREG(mode):
        raise PathError(f"{path}: is {_kind(mode)}; expected a regular file")
    return Path(path)


def output_file(path):
    """The path a write of ``path`` replaces: ``path`` itself, or the target of the
    symlink at ``path``.  PathError when it cannot be a file to write (a directory, FIFO,
    device or socket, a symlink loop, a parent that is a file)."""
    target = _resolve(path, "file to write")
    try:
        mode = os.stat(target).st_mode
    except FileNotFoundError:
        mode = None
    except OSError as err:
        if err.errno == errno.ENOTDIR:
            raise PathError(f"{path}: cannot write (a parent of it is a file, not a directory)") from None
        if err.errno == errno.ELOOP:
            raise PathError(f"{path}: symlink loop; expected a file to write") from None
        raise PathError(f"{path}: cannot write ({err.strerror})") from None
    if mode is not None and not stat.S_ISREG(mode):
        raise PathError(f"{path}: is {_kind(mode)}; expected a regular file or a new path to write")
    for parent in target.parents:            # the first existing parent must be a directory
        if parent.exists() or parent.is_symlink():
            if not parent.is_dir():
                raise PathError(f"{path}: cannot write ({parent} is not a directory)")
            break
    return target


def check_inputs(*paths):
    """Each input (None: not given) is a regular file: PathError naming it otherwise."""
    for path in paths:
        if path is not None:
            input_file(path)


def check_outputs(outputs, inputs):
    """No output is (or resolves to, through links or '..') one of the inputs, and each
    can be a file to write: refused before any work, so a user's file is never written over."""
    from analysis.io.checks import OptionError

    for out in outputs:
        output_file(out)
        for src in inputs:
            if src is None:
                continue
            same = Path(out).resolve() == Path(src).resolve()
            try:
                same = same or (os.path.exists(out) and os.path.samefile(out, src))
            except OSError:
                pass
            if same:
                raise OptionError("-o", str(out), "an output path other than the inputs",
                                  f"-o {out} is the input {src}: refusing to write over it")
