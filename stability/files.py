"""Atomic file writes, shared by every layer (certificates, run records, figures).

A file is written to a temporary file in the target's folder, flushed to disk and renamed over the
target, so a reader never sees a partial file and a failed write leaves the old file as it was.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Callable

__all__ = ["atomic_write"]


def atomic_write(path: str | os.PathLike, write: Callable[[Path], object]) -> Path:
    """Create ``path`` atomically: ``write(temporary)`` then fsync and rename.

    The temporary file is in the target's folder (a rename within one file
    system is atomic) and ends with the target's suffix, so writers that
    infer a format from the name (``savefig``, ``np.savez``) see the right
    one.  On any error the temporary file is removed and the target is
    left as it was.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     target = atomic_write(Path(folder) / "a.txt", lambda p: p.write_text("hi"))
    ...     print(target.read_text(), sorted(q.name for q in Path(folder).iterdir()))
    hi ['a.txt']
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    handle, name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=f".tmp{target.suffix}", dir=target.parent)
    os.close(handle)
    temporary = Path(name)
    try:
        write(temporary)
        with open(temporary, "rb+") as stream:  # flush the writer's data before the rename makes it visible
            os.fsync(stream.fileno())
        os.replace(temporary, target)
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise
    return target
