"""File output that is written whole or not at all."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Callable


def write_atomic(path: str | os.PathLike, write: Callable[[Path], None]) -> Path:
    """Call ``write(tmp_path)`` on a temporary file beside ``path``, then rename it into place.

    The temporary file keeps ``path``'s suffix, so writers that pick a format from it (pandas,
    matplotlib) behave as for ``path``. On any error the temporary file is removed and
    ``path`` is left as it was.
    """
    path = Path(path)
    if not path.parent.is_dir():
        raise ValueError(f"path = {str(path)!r}: folder {str(path.parent)!r} does not exist")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix, dir=path.parent)
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        write(tmp_path)
        os.replace(tmp_path, path)
    except BaseException:
        tmp_path.unlink(missing_ok=True)
        raise
    return path


def write_csv(df, path: str | os.PathLike) -> Path:
    """Write a DataFrame to CSV atomically."""
    return write_atomic(path, lambda p: df.to_csv(p, index=False))
