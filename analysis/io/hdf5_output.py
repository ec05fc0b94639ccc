"""Write an HDF5 file so that a full disk ends in one clean error, never a crash.

When the disk refuses a write (no space, quota, a file size limit), the HDF5 library
reports it inside h5py's object deallocation, where Python ignores the exception: the
write goes on with a broken file and the process later dies with a segfault.  So h5py
writes through :class:`_WriteGuard`, a file object that records the first refused write
and keeps what follows in memory (HDF5 reads back what it wrote, and gets it): the library
never sees an error.  The writer calls :meth:`HDF5Output.check` after each frame, so the
memory held is at most one frame's, and the error is raised once the file is closed, with
the temporary removed by :func:`analysis.io.atomic.atomic_path`.
"""

import contextlib
import os

from analysis.io.atomic import atomic_path


class _WriteGuard:
    """The temporary file, unbuffered, as h5py's file object (h5py calls seek, tell,
    read, write, truncate and flush)."""

    def __init__(self, fh):
        self._fh, self._pos, self._size = fh, 0, 0
        self.failure = None
        self._held = []                  # (offset, bytes) written after the failure

    def seek(self, offset, whence=os.SEEK_SET):
        base = {os.SEEK_SET: 0, os.SEEK_CUR: self._pos, os.SEEK_END: self._size}[whence]
        self._pos = base + offset
        return self._pos

    def tell(self):
        return self._pos

    def write(self, data):
        data = bytes(data)
        if self.failure is None:
            try:
                self._fh.seek(self._pos)
                view = memoryview(data)
                while view:                 # an unbuffered write may be partial
                    view = view[self._fh.write(view):]
            except OSError as err:
                self.failure = err
        if self.failure is not None:
            self._held.append((self._pos, data))
        self._pos += len(data)
        self._size = max(self._size, self._pos)
        return len(data)

    def read(self, n=-1):
        n = self._size - self._pos if n is None or n < 0 else n
        self._fh.seek(self._pos)
        out = bytearray(self._fh.read(n) or b"")
        out.extend(bytes(max(0, min(n, self._size - self._pos) - len(out))))
        for offset, data in self._held:      # what the disk refused, from memory
            lo, hi = max(offset, self._pos), min(offset + len(data), self._pos + len(out))
            if lo < hi:
                out[lo - self._pos:hi - self._pos] = data[lo - offset:hi - offset]
        self._pos += len(out)
        return bytes(out)

    def truncate(self, size=None):
        size = self._pos if size is None else size
        if self.failure is None:
            try:
                self._fh.truncate(size)
            except OSError as err:
                self.failure = err
        self._size = size
        return size

    def flush(self):
        pass                                 # unbuffered: nothing waits


class HDF5Output:
    """An HDF5 file open for writing (``file``, an ``h5py.File``) and its guard."""

    def __init__(self, h5, guard):
        self.file, self._guard = h5, guard

    def check(self):
        """Raise the disk's error (OSError) if a write was refused."""
        err = self._guard.failure
        if err is not None:
            raise OSError(err.errno, err.strerror)


@contextlib.contextmanager
def hdf5_output(path):
    """Yield an :class:`HDF5Output` at a temporary path beside ``path``, renamed to
    ``path`` when the block ends and every write went to disk; a refused write raises
    OSError naming ``path`` and the cause (see :func:`~analysis.io.atomic.atomic_path`),
    after a clean close."""
    import h5py

    with atomic_path(path) as tmp:
        with open(tmp, "r+b", buffering=0) as fh:
            guard = _WriteGuard(fh)
            h5 = h5py.File(guard, "w")
            out = HDF5Output(h5, guard)
            try:
                yield out
            finally:
                h5.close()
            out.check()
