"""File output that is written whole or not at all."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Callable


def check_output_path(name: str, path: str | os.PathLike) -> Path:
    """Raise ``ValueError`` unless ``path`` names a file that can be created or replaced.

    Parameters
    ----------
    name : str
        The parameter or option the path came from, for the message.
    path : str or PathLike
        The file to be written.

    Returns
    -------
    Path
    """
    path = Path(path)
    if path.is_dir():
        raise ValueError(f"{name} = {str(path)!r} is a folder: must be a file name")
    if not path.parent.is_dir():
        raise ValueError(f"{name} = {str(path)!r}: folder {str(path.parent)!r} does not exist")
    if not os.access(path.parent, os.W_OK):
        raise ValueError(f"{name} = {str(path)!r}: folder {str(path.parent)!r} is not writable")
    return path


def write_atomic(path: str | os.PathLike, write: Callable[[Path], None]) -> Path:
    """Call ``write(tmp_path)`` on a temporary file beside ``path``, then rename it into place.

    The temporary file keeps ``path``'s suffix, so writers that pick a format from it (pandas,
    matplotlib) behave as for ``path``. On any error the temporary file is removed and
    ``path`` is left as it was.

    Parameters
    ----------
    path : str or PathLike
        Destination file.
    write : callable
        Writes the whole content to the path it is given.

    Returns
    -------
    Path
        ``path``.
    """
    path = check_output_path("path", path)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix, dir=path.parent)
    except OSError as exc:
        raise OSError(f"cannot write {str(path)!r}: {exc.strerror}") from None
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        write(tmp_path)
        # mkstemp creates the file private (0600); give it the permissions a plain open() would.
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp_path, 0o666 & ~umask)
        os.replace(tmp_path, path)
    except BaseException:
        tmp_path.unlink(missing_ok=True)
        raise
    return path


def write_csv(df, path: str | os.PathLike) -> Path:
    """Write the DataFrame ``df`` to the CSV file ``path`` atomically (no index column)."""
    return write_atomic(path, lambda p: df.to_csv(p, index=False))


#: Table formats :func:`write_table` and :func:`read_table` know, by file suffix.
TABLE_SUFFIXES = (".csv", ".parquet")


def check_table_path(name: str, path: str | os.PathLike) -> Path:
    """Raise ``ValueError`` unless ``path`` is a writable ``.csv`` or ``.parquet`` file name.

    Parquet needs pyarrow (``pip install 'esail-ocp[parquet]'``); without it a ``.parquet`` path
    is refused here, before any work is done, rather than after a long sweep.

    Parameters
    ----------
    name : str
        The parameter or option the path came from, for the message.
    path : str or PathLike

    Returns
    -------
    Path
    """
    path = check_output_path(name, path)
    suffix = path.suffix.lower()
    if suffix not in TABLE_SUFFIXES:
        raise ValueError(f"{name} = {str(path)!r}: unknown table format {path.suffix!r}: must be one of {list(TABLE_SUFFIXES)}")
    if suffix == ".parquet":
        try:
            import pyarrow  # noqa: F401
        except ImportError:
            raise ValueError(f"{name} = {str(path)!r}: Parquet needs pyarrow: pip install 'esail-ocp[parquet]'") from None
    return path


def write_table(df, path: str | os.PathLike) -> Path:
    """Write the DataFrame ``df`` atomically as CSV or Parquet, chosen by the suffix of ``path``.

    Returns
    -------
    Path
        ``path``.
    """
    path = check_table_path("path", path)
    if path.suffix.lower() == ".parquet":
        return write_atomic(path, lambda p: df.to_parquet(p, index=False))
    return write_csv(df, path)


def read_table(path: str | os.PathLike, name: str = "path"):
    """Read a table written by :func:`write_table` (CSV or Parquet, by suffix).

    Parameters
    ----------
    path : str or PathLike
    name : str
        The parameter or option the path came from, for the message.

    Returns
    -------
    pandas.DataFrame

    Raises
    ------
    ValueError
        If the suffix is neither ``.csv`` nor ``.parquet``, or the file is no table of that
        format (e.g. random bytes): the message names the file.
    """
    return read_resumable_table(path, name)[0]


def read_resumable_table(path: str | os.PathLike, name: str = "path"):
    """:func:`read_table`, with the CSV lines that have more fields than the header skipped and counted.

    A table that a stopped run wrote is whole (:func:`write_atomic`), but a file can still be
    edited or damaged by hand; a study resuming from it keeps what it can read and solves the
    rest again.

    Parameters
    ----------
    path : str or PathLike
    name : str
        The parameter or option the path came from, for the message.

    Returns
    -------
    (pandas.DataFrame, int)
        The table and the number of lines skipped (always 0 for Parquet).

    Raises
    ------
    ValueError
        As :func:`read_table`.
    """
    import pandas as pd

    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in TABLE_SUFFIXES:
        raise ValueError(f"{name} = {str(path)!r}: unknown table format {path.suffix!r}: must be one of {list(TABLE_SUFFIXES)}")
    skipped = []
    try:
        if suffix == ".parquet":
            return pd.read_parquet(path), 0
        # the python engine: the only one that hands the bad lines over to be counted
        table = pd.read_csv(path, engine="python", index_col=False, on_bad_lines=lambda line: skipped.append(line))
    except OSError:
        raise
    except Exception as exc:  # noqa: BLE001 -- UnicodeDecodeError, pandas' ParserError, pyarrow's ArrowInvalid, ...
        what = "Parquet" if suffix == ".parquet" else "CSV"
        reason = " ".join(str(exc).split())[:200]
        raise ValueError(
            f"{name} = {str(path)!r} is not a {what} table that esail_ocp wrote ({type(exc).__name__}: {reason}): "
            "move it away or name another file"
        ) from None
    return table, len(skipped)
