"""Atomic file and folder writes, shared by every layer (certificates, run records, figures).

A file is written to a temporary file in the target's folder, flushed to disk and renamed over the
target, so a reader never sees a partial file and a failed write leaves the old file as it was.
A folder of several files (:func:`atomic_folder`) is built beside the target under a temporary
name and renamed into place at the end, so it appears whole or not at all.

Both honour the process's umask, as a plain ``open(path, "w")`` or ``mkdir`` would:
:func:`tempfile.mkstemp` and :func:`tempfile.mkdtemp` create private (0600/0700) entries, and a
rename keeps that mode, which would leave every certificate unreadable to the group whatever the
user asked for.
"""

from __future__ import annotations

import errno
import os
import shutil
import tempfile
import threading
from contextlib import contextmanager
from pathlib import Path
from typing import Callable, Iterator

__all__ = ["atomic_write", "atomic_folder", "current_umask"]

_UMASK_LOCK = threading.Lock()


def current_umask() -> int:
    """The process's umask, read without changing it where the system allows.

    Linux reports it in ``/proc/self/status``. Elsewhere the only way is to set it and set it back
    (``os.umask``), which for an instant gives every thread of the process umask 0; the lock keeps
    at least this module's callers from racing each other there.

    Examples
    --------
    >>> old = os.umask(0o027)
    >>> oct(current_umask())
    '0o27'
    >>> _ = os.umask(old)
    """
    try:
        with open("/proc/self/status", encoding="ascii", errors="replace") as stream:
            for line in stream:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    with _UMASK_LOCK:
        mask = os.umask(0o077)
        os.umask(mask)
    return mask


def atomic_write(path: str | os.PathLike, write: Callable[[Path], object]) -> Path:
    """Create ``path`` atomically: ``write(temporary)`` then fsync and rename.

    The temporary file is in the target's folder (a rename within one file
    system is atomic) and ends with the target's suffix, so writers that
    infer a format from the name (``savefig``, ``np.savez``) see the right
    one.  The file gets mode ``0o666 & ~umask``, as a newly created file
    would.  On any error (Ctrl-C included) the temporary file is removed and
    the target is left as it was.

    Examples
    --------
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     old = os.umask(0o022)
    ...     target = atomic_write(Path(folder) / "a.txt", lambda p: p.write_text("hi"))
    ...     _ = os.umask(old)
    ...     print(target.read_text(), sorted(q.name for q in Path(folder).iterdir()), oct(target.stat().st_mode & 0o777))
    hi ['a.txt'] 0o644
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    handle, name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=f".tmp{target.suffix}", dir=target.parent)
    temporary = Path(name)
    try:
        os.close(handle)
        write(temporary)
        # After the writer: one that replaced the file (rather than writing into it) gets the mode too.
        os.chmod(temporary, 0o666 & ~current_umask())
        with open(temporary, "rb+") as stream:  # flush the writer's data before the rename makes it visible
            os.fsync(stream.fileno())
        os.replace(temporary, target)
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise
    return target


def _check_replaceable(entry: Path, destination: Path) -> None:
    """Raise the error ``os.replace(entry, destination)`` would raise for what is in the way, if anything."""
    if not (destination.exists() or destination.is_symlink()):
        return
    if destination.is_dir() and not destination.is_symlink():
        if not entry.is_dir():
            raise IsADirectoryError(errno.EISDIR, "a folder is in the way of a file built", str(destination))
        if any(destination.iterdir()):
            raise OSError(errno.ENOTEMPTY, "a non-empty folder is in the way of a folder built", str(destination))
    elif entry.is_dir():
        raise NotADirectoryError(errno.ENOTDIR, "a file is in the way of a folder built", str(destination))


@contextmanager
def atomic_folder(path: str | os.PathLike) -> Iterator[Path]:
    """Build the folder ``path`` whole or not at all: yield a temporary folder beside it, rename at the end.

    Inside the ``with`` block, write into the yielded folder (a hidden sibling of ``path``, on the
    same file system). When the block ends without an error the folder becomes ``path`` in one
    rename. If ``path`` is already a folder (a second run into the same ``--out``), its other files
    are kept: each entry built replaces the one of the same name, by a rename, only after all of
    them were built and none of the renames is found blocked (a folder where a file goes). On any
    error (Ctrl-C included) the temporary folder is removed and ``path`` is left as it was.

    The folder gets mode ``0o777 & ~umask``, as ``mkdir`` would give it.

    Raises
    ------
    NotADirectoryError
        ``path`` exists and is not a folder (checked before the block runs).
    OSError
        An entry of an existing ``path`` is in the way of one built (a folder where a file goes, a
        non-empty folder where a folder goes); then nothing of ``path`` has changed.

    Examples
    --------
    >>> with tempfile.TemporaryDirectory() as parent:
    ...     with atomic_folder(Path(parent) / "out") as building:
    ...         _ = (building / "a.txt").write_text("a")
    ...         seen = sorted(q.name for q in Path(parent).iterdir() if not q.name.startswith("."))
    ...     print(seen, sorted(q.name for q in Path(parent).iterdir()), (Path(parent) / "out" / "a.txt").read_text())
    [] ['out'] a
    """
    target = Path(path)
    if target.exists() and not target.is_dir():
        raise NotADirectoryError(errno.ENOTDIR, "exists and is not a folder", str(target))
    target.parent.mkdir(parents=True, exist_ok=True)
    building = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent))
    try:
        yield building
        os.chmod(building, 0o777 & ~current_umask())
        if target.is_dir():
            built = sorted(building.iterdir())
            for entry in built:  # every foreseeable refusal before the first entry moves
                _check_replaceable(entry, target / entry.name)
            for entry in built:
                os.replace(entry, target / entry.name)
            building.rmdir()
        else:
            os.rename(building, target)
    except BaseException:
        shutil.rmtree(building, ignore_errors=True)
        raise
