"""On-disk cache of built IPOPT solvers, so a new process does not redo a symbolic build.

A built direct problem is a few CasADi Functions (the IPOPT solver with its derivative functions,
the constraint bounds, the named outputs) plus a small description of where each variable and
constraint sits. :func:`store` writes them as one file named by a hash of the problem's
structural key, the esail_ocp version, a hash of the package's own source files (their names,
sizes and modification times: an edit changes the time, and reading every file's bytes would
cost a new process a fifth of its solver load) and the CasADi version, so another version -- or
the same version number with edited code -- never reads an entry written by this one; :func:`load` returns them or ``None``. The solvers queue their entries
(:func:`store_later`) and the process writes them when it ends (:func:`flush`), so a solve does
not wait for the write. The cache keeps at most
:data:`MAX_BYTES`; beyond that the entries used least recently are deleted.

Where: ``$ESAIL_OCP_CACHE_DIR`` if set, else the platform's user cache directory
(``$XDG_CACHE_HOME/esail_ocp`` or ``~/.cache/esail_ocp`` on Linux, ``~/Library/Caches/esail_ocp``
on macOS, ``%LOCALAPPDATA%\\esail_ocp\\Cache`` on Windows). ``ESAIL_OCP_CACHE_DIR=off`` (or
``0``, ``none``, ``false``, or empty) switches the cache off.

Safety: an entry is written to a temporary file in the same directory and renamed into place
(``os.replace`` is atomic), so a reader sees a whole entry or none, and two processes writing
the same entry at once both write whole files. An entry that cannot be read (truncated, a
checksum that does not match, written by another format) or whose recorded key differs from the
one asked for is ignored and replaced by the next :func:`store`; a cache directory that cannot
be written, or a function that cannot be serialised, is ignored too: the cache only ever saves
time, it never changes an answer or fails a solve.
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
import tempfile
import zlib
from pathlib import Path

import casadi as ca

from esail_ocp._version import __version__

#: Environment variable naming the cache directory, or switching the cache off.
ENV_VAR = "ESAIL_OCP_CACHE_DIR"
#: Values of :data:`ENV_VAR` that switch the cache off.
OFF_VALUES = ("", "0", "off", "none", "false", "no")
#: Bumped whenever the entry layout changes (3: CRC-32 checksums in place of SHA-256).
FORMAT = 3
#: Largest total size of the cache directory's entries, bytes.
MAX_BYTES = 1 << 30
_MAGIC = b"esail_ocp-solver-cache\n"
_SOURCE_HASH: str | None = None


def source_hash() -> str:
    """A hash of every Python source file of the installed package: its path, size and modification
    time in nanoseconds (computed once per process; an edited file has another time)."""
    global _SOURCE_HASH
    if _SOURCE_HASH is None:
        root = Path(__file__).resolve().parent
        digest = hashlib.sha256()
        # os.scandir, not Path.rglob: its entries carry their stat, and a new process pays for
        # this walk before its first solve (a quarter of the time, with pathlib).
        for relative, size, mtime_ns in sorted(_source_files(str(root), "")):
            digest.update(f"{relative}\0{size}\0{mtime_ns}\0".encode())
        _SOURCE_HASH = digest.hexdigest()[:16]
    return _SOURCE_HASH


def _source_files(folder: str, prefix: str) -> list[tuple[str, int, int]]:
    """(path relative to the package, size, mtime_ns) of every ``*.py`` file under ``folder``."""
    found = []
    with os.scandir(folder) as it:
        for entry in it:
            if entry.is_dir(follow_symlinks=False):
                found += _source_files(entry.path, f"{prefix}{entry.name}/")
            elif entry.name.endswith(".py"):
                stat = entry.stat()
                found.append((f"{prefix}{entry.name}", stat.st_size, stat.st_mtime_ns))
    return found


def directory() -> Path | None:
    """The cache directory in use, or ``None`` when the cache is switched off."""
    value = os.environ.get(ENV_VAR)
    if value is not None:
        return None if value.strip().lower() in OFF_VALUES else Path(value).expanduser()
    if sys.platform == "win32":
        base = Path(os.environ.get("LOCALAPPDATA", Path.home() / "AppData" / "Local"))
        return base / "esail_ocp" / "Cache"
    if sys.platform == "darwin":
        return Path.home() / "Library" / "Caches" / "esail_ocp"
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "esail_ocp"


def full_key(key: str) -> str:
    """The key an entry is stored under: the problem's key with both versions."""
    return f"esail_ocp {__version__} | source {source_hash()} | casadi {ca.__version__} | format {FORMAT} | {key}"


def path_for(key: str) -> Path | None:
    """The file an entry for ``key`` lives in (``None`` when the cache is off)."""
    folder = directory()
    if folder is None:
        return None
    return folder / (hashlib.sha256(full_key(key).encode()).hexdigest()[:32] + ".casadi")


def store(key: str, functions: dict[str, ca.Function], meta: dict) -> bool:
    """Write an entry whole, or not at all, now; True when it was written."""
    target = path_for(key)
    if target is None:
        return False
    _PENDING.pop(target, None)
    return _write(target, key, functions, meta)


def store_later(key: str, functions: dict[str, ca.Function], meta: dict) -> bool:
    """Queue an entry for :func:`flush`, which writes it (whole or not at all) at the latest when
    the process ends; True when it was queued.

    Serialising a built solver takes about as long as IPOPT's whole solve of Earth-Mars, so the
    solve that built it does not wait for the write. The process writes its queue when it exits
    normally (``atexit``; a ``multiprocessing`` worker through its finalizers), and
    :func:`entries`, :func:`load` and :func:`flush` write it on demand. A killed process, or a
    pool worker ended by ``terminate()`` (a ``multiprocessing.Pool`` left by its ``with``
    block), loses its queue, which costs the next process a build, never an answer.
    """
    target = path_for(key)
    if target is None:
        return False
    _register_flush()
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
    except OSError:
        return False
    _PENDING[target] = (key, functions, meta)
    return True


def flush() -> int:
    """Write every queued entry (:func:`store_later`) whose directory still exists; returns how
    many were written."""
    written = 0
    while _PENDING:
        target, (key, functions, meta) = _PENDING.popitem()
        if target.parent.is_dir():  # e.g. a temporary cache directory removed since
            written += _write(target, key, functions, meta)
    return written


#: Entries queued by store_later(): file -> (key, functions, meta); and the process that owns them.
_PENDING: dict[Path, tuple[str, dict, dict]] = {}
_FLUSH_PID: int | None = None


def _register_flush() -> None:
    """Make sure this process writes its queue when it ends, once per process. A child forked by
    multiprocessing inherits the queue and the flag but runs none of the parent's exit handlers
    (it clears their finalizers and ends with ``os._exit``): it drops the inherited queue, which
    the parent writes, and registers its own."""
    global _FLUSH_PID
    if _FLUSH_PID == os.getpid():
        return
    if _FLUSH_PID is not None:
        _PENDING.clear()  # the parent's entries: the parent writes them
    _FLUSH_PID = os.getpid()
    import atexit
    import multiprocessing.util

    atexit.register(flush)
    multiprocessing.util.Finalize(None, flush, exitpriority=0)  # run by a multiprocessing worker's exit


def _write(target: Path, key: str, functions: dict[str, ca.Function], meta: dict) -> bool:
    try:
        blobs = {name: f.serialize().encode("latin-1") for name, f in functions.items()}
    except Exception:  # noqa: BLE001 -- e.g. a user's law built on a Python callback: not cacheable
        return False
    header = json.dumps(
        {
            "key": full_key(key),
            "meta": meta,
            "sizes": {name: len(b) for name, b in blobs.items()},
            # A checksum against a truncated or damaged file, not a defence against an attacker
            # (who could rewrite the header too): CRC-32 reads a 3 MB solver several times faster
            # than SHA-256, before every first solve of a new process.
            "crc32": {name: zlib.crc32(b) for name, b in blobs.items()},
        }
    ).encode()
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=".tmp-", suffix=".casadi")
        try:
            with os.fdopen(fd, "wb") as out:
                out.write(_MAGIC + len(header).to_bytes(8, "little") + header)
                for blob in blobs.values():
                    out.write(blob)
            os.replace(tmp, target)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
    except OSError:
        return False  # a read-only or full cache directory costs time, not the solve
    _evict(target.parent)
    return True


def _entry_files(folder: Path) -> list[Path]:
    """The entries of ``folder``: ``*.casadi`` files, not another writer's temporary ones."""
    return [p for p in folder.glob("*.casadi") if not p.name.startswith(".")]


def _evict(folder: Path) -> None:
    """Delete the least recently used entries while the directory holds more than MAX_BYTES."""
    try:
        files = sorted(_entry_files(folder), key=lambda p: p.stat().st_mtime)  # load() touches what it reads
        total = sum(p.stat().st_size for p in files)
        while files and total > MAX_BYTES:
            oldest = files.pop(0)
            total -= oldest.stat().st_size
            oldest.unlink(missing_ok=True)
    except OSError:
        pass  # another process evicted it first


def load(key: str) -> tuple[dict[str, ca.Function], dict] | None:
    """The functions and description stored for ``key``, or ``None`` (absent, unreadable, stale)."""
    target = path_for(key)
    if target is None:
        return None
    if target in _PENDING:  # queued by this process: write it first, then read it as any entry
        queued_key, functions, meta = _PENDING.pop(target)
        if target.parent.is_dir():  # as flush(): a removed cache directory is not made again
            _write(target, queued_key, functions, meta)
    try:
        data = target.read_bytes()
    except OSError:
        return None
    try:
        header = _header(data)
        if header is None:
            return None
        start = len(_MAGIC)
        size = int.from_bytes(data[start : start + 8], "little")
        if header.get("key") != full_key(key):
            return None  # a hash collision or a hand-copied file: never trust it
        offset = start + 8 + size
        functions = {}
        view = memoryview(data)  # slices without copying the 3 MB
        for name, length in header["sizes"].items():
            blob = view[offset : offset + length]
            if len(blob) != length or zlib.crc32(blob) != header["crc32"][name]:
                return None
            functions[name] = ca.Function.deserialize(str(blob, "latin-1"))
            offset += length
        if offset != len(data):
            return None
        try:
            os.utime(target)  # used now: the last to be evicted
        except OSError:
            pass
        return functions, header["meta"]
    except Exception:  # noqa: BLE001 -- any unreadable entry is a cache miss, whatever CasADi raises
        return None


def _header(data: bytes) -> dict | None:
    if not data.startswith(_MAGIC):
        return None
    start = len(_MAGIC)
    size = int.from_bytes(data[start : start + 8], "little")
    return json.loads(data[start + 8 : start + 8 + size])


def entries() -> list[tuple[Path, str]]:
    """The readable entries of the cache directory: (file, the key it was stored under), after
    writing this process's queue (:func:`flush`)."""
    flush()
    folder = directory()
    if folder is None or not folder.is_dir():
        return []
    found = []
    for entry in sorted(_entry_files(folder)):
        try:
            header = _header(entry.read_bytes())
        except (OSError, ValueError):
            continue
        if header is not None and isinstance(header.get("key"), str):
            found.append((entry, header["key"].split(" | ", 4)[-1]))
    return found


def clear() -> int:
    """Delete every entry in the cache directory, and this process's queue; returns how many
    files were deleted."""
    folder = directory()
    for target in [t for t in _PENDING if t.parent == folder]:
        del _PENDING[target]
    if folder is None or not folder.is_dir():
        return 0
    count = 0
    for entry in _entry_files(folder):
        entry.unlink(missing_ok=True)
        count += 1
    return count
