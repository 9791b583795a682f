"""Near-Earth asteroid catalogues: the shipped GTOC5 and MPC files, and JPL Small-Body Database exports.

The nodal-flyby study of Mengali, Quarta & Aliasi (2012), section 6, needs the classical orbital
elements of a population of near-Earth asteroids (NEAs). This module reads them into one table,
whatever the source, so that the study and the asteroid missions never see a file format:

- ``"gtoc5"``: the NEA list of the 5th Global Trajectory Optimisation Competition (2010), shipped
  as ``esail_ocp/data/gtoc5_ast_ephem.txt`` (7075 bodies; MJD 55400 for 5656 of them, older epochs
  back to MJD 44222 for the rest). Tab-separated, 3 header lines, columns
  ``Epoch(MJD) a(AU) e i(deg) w(deg) Node(deg) M(deg) Name``: the argument of perihelion ``w``
  comes *before* the node. The file is the competition's own target list and is read as given:
  nothing in it is excluded (its first row, 14790 Beletskij, has q = 1.84 AU).
- ``"mpc"``: the Minor Planet Center's ``nea_extended.json.gz`` export (February 2026), shipped as
  ``esail_ocp/data/mpc_nea_extended.json.gz``: a gzip'd JSON list of 40874 records with ``a``
  (AU), ``e``, ``i``, ``Node``, ``Peri`` (argument of perihelion), ``M`` (deg, J2000 ecliptic) and
  ``Epoch`` (JD, TT). Three records have ``Orbit_type`` "Distant Object" and are not NEAs; they
  are excluded and counted, which leaves 40871. The file's ``Semilatus_rectum`` is wrong (for Eros
  0.6929 against a (1 - e^2) = 1.3857) and is never read.
- a JPL Small-Body Database export (not shipped): the CSV of the SBDB Query tool or the JSON of
  the SBDB Query API (``{"fields": [...], "data": [[...], ...]}``), with the fields
  ``full_name, a, e, i, om, w, ma`` and ``epoch`` (JD, TDB) or ``epoch_mjd``; optional ``class``
  and ``neo``. Rows that are not near-Earth objects are excluded and counted: ``neo == "N"`` where
  the column exists (and is filled), otherwise perihelion distance q = a (1 - e) >= 1.3 AU, the
  NEO definition of JPL's Center for Near-Earth Object Studies (CNEOS, "NEO Groups": an NEO has
  q < 1.3 au).

The provenance, counts and pitfalls above are those of ``esail_ocp/data/README.md``.

Every reader returns a :class:`~esail_ocp.data.table.Catalogue`: one row per NEA with the columns
:data:`~esail_ocp.data.table.COLUMNS` (angles in degrees as in the files, the epoch as
MJD = JD - 2400000.5), how many records were skipped or excluded and why, and the credit ``notice``
that must go with the data wherever it is shown or shipped (for MPC data,
:data:`MPC_ACKNOWLEDGEMENT`).

Designations are read by one rule, in the files and in queries (``433``, ``(433)``, ``433 Eros``,
``eros``, ``2002 AT15``): that of :mod:`esail_ocp.data.designations`. The elements are checked and
the NEA rule applied by :mod:`esail_ocp.data.validation`, the same for every format.

Credits
-------
MPC data: "This research has made use of data and/or services provided by the International
Astronomical Union's Minor Planet Center." GTOC5 data: the MIT licence notice
``esail_ocp/data/gtoc5_ast_ephem.LICENSE`` goes wherever the file goes. SBDB data: JPL Solar System
Dynamics.
"""

from __future__ import annotations

import csv
import gzip
import io
import json
import os
import zlib
from importlib import resources
from pathlib import Path
from typing import Any, Iterable, Sequence

from esail_ocp.data.designations import _clipped, _normalise, _shown, parse_designation
from esail_ocp.data.table import Catalogue
from esail_ocp.data.validation import _build, _Format, _Records

__all__ = [
    "MPC_ACKNOWLEDGEMENT",
    "SHIPPED",
    "read_catalogue",
    "read_gtoc5",
    "read_mpc",
    "read_sbdb",
]

SHIPPED = {"gtoc5": "gtoc5_ast_ephem.txt", "mpc": "mpc_nea_extended.json.gz"}
"""The catalogues shipped in ``esail_ocp/data/``, by the name :func:`read_catalogue` takes."""

MPC_ACKNOWLEDGEMENT = (
    "This research has made use of data and/or services provided by the International Astronomical Union's Minor Planet Center."
)
"""The acknowledgement the MPC asks for wherever its data is shipped or shown (verbatim)."""

GTOC5_NOTICE = (
    "NEA list of the 5th Global Trajectory Optimisation Competition (GTOC5, 2010), as kept in the "
    "MIT-licensed repository lfsimoes/beam_paco__gtoc5 (gtoc5/ast_ephem.txt), "
    "Copyright (c) 2017 Luís F. Simões; its MIT licence notice, "
    "esail_ocp/data/gtoc5_ast_ephem.LICENSE, goes wherever the data goes."
)
"""The credit for GTOC5 data: the source and the MIT licence notice that must accompany it."""

SBDB_NOTICE = (
    "Orbital elements from the JPL Small-Body Database (Solar System Dynamics Group, "
    "Jet Propulsion Laboratory, California Institute of Technology, https://ssd.jpl.nasa.gov/). "
    "Courtesy NASA/JPL-Caltech."
)
"""The credit for data exported from JPL's Small-Body Database."""

NEA_ORBIT_TYPES = ("Atira", "Aten", "Apollo", "Amor")
"""The MPC ``Orbit_type`` values of NEAs; a record with any other type is excluded."""

JD_MINUS_MJD = 2400000.5

MAX_CATALOGUE_BYTES = 256 * 1024 * 1024
"""The largest catalogue read, in bytes of content (after gunzipping): 256 MiB, ten times the
shipped MPC export of every known NEA (``mpc_nea_extended.json.gz``: 4.8 MB that decompress to
25.8 MB, read at a peak of about 140 MB more memory). A larger file is refused before it is read
or decompressed in full: deflate compresses up to about 1000:1, so a megabyte of gzip can
decompress to a gigabyte."""

_GUNZIP_CHUNK_BYTES = 1 << 20

_GTOC5_FIELDS = ("Epoch(MJD)", "a(AU)", "e", "i(deg)", "Node(deg)", "w(deg)", "M(deg)")  # canonical order
_GTOC5_COLUMNS = 8
_MPC_KEYS = ("Epoch", "a", "e", "i", "Node", "Peri", "M")
_SBDB_KEYS = ("epoch", "a", "e", "i", "om", "w", "ma")
_SBDB_REQUIRED = ("full_name", "a", "e", "i", "om", "w", "ma")
_GTOC5 = _Format("gtoc5", _GTOC5_FIELDS, GTOC5_NOTICE)
# Designation and class fields of an MPC record: each a string when present (Number may also be
# an integer); any other type makes the record malformed rather than a designation such as
# "433 {'x': 1}".
_MPC_TEXT_KEYS = ("Name", "Principal_desig", "Orbit_type")
_STR_OR_NONE = (str, type(None))
_NUMBER_TYPES = (str, int, type(None))  # not bool, not float: "433.0 Eros" would read as a name
_MPC = _Format("mpc", _MPC_KEYS, MPC_ACKNOWLEDGEMENT)


def _unreadable(p: Path, exc: OSError) -> OSError:
    """The error of a file that exists but could not be read, naming it (same errno, so same class)."""
    message = f"catalogue file {str(p)!r} could not be read: {exc.strerror or exc}"
    return OSError(exc.errno, message) if exc.errno is not None else OSError(message)


def _too_large(label: str, what: str) -> ValueError:
    return ValueError(
        f"{label}: not a catalogue: {what} more than MAX_CATALOGUE_BYTES = {MAX_CATALOGUE_BYTES} bytes "
        "(ten times the shipped MPC export of every known NEA)"
    )


def _read_bytes(path) -> tuple[bytes, Path]:
    """The file's content, gunzipped when it starts with the gzip magic bytes (whatever its suffix)."""
    if isinstance(path, bytes):
        path = os.fsdecode(path)
    if not isinstance(path, (str, os.PathLike)):
        raise ValueError(f"path = {path!r} is out of range: must be a path to a catalogue file")
    p = Path(path)
    try:
        is_file, exists = p.is_file(), p.exists()
    except OSError as exc:  # e.g. a folder on the way that may not be searched, a name too long
        raise _unreadable(p, exc) from exc
    if not is_file:
        if exists:
            raise ValueError(f"path = {str(p)!r} is not a file: must be a catalogue file")
        raise FileNotFoundError(f"catalogue file {str(p)!r} does not exist")
    try:
        too_large = p.stat().st_size > MAX_CATALOGUE_BYTES
        data = b"" if too_large else p.read_bytes()
    except OSError as exc:  # EACCES, EIO, ...: the message alone would not say which file
        raise _unreadable(p, exc) from exc
    if too_large:
        raise _too_large(str(p), "the file has")
    return _gunzip(data, str(p)), p


def _gunzip(data: bytes, label: str) -> bytes:
    if data[:2] != b"\x1f\x8b":
        return data
    # Decompressed piece by piece and refused past the limit: a small file can decompress to
    # gigabytes (a "gzip bomb"), which would exhaust the memory before any check.
    chunks, size = [], 0
    try:
        with gzip.GzipFile(fileobj=io.BytesIO(data)) as f:
            while chunk := f.read(_GUNZIP_CHUNK_BYTES):
                size += len(chunk)
                if size > MAX_CATALOGUE_BYTES:
                    raise _too_large(label, "it decompresses to")
                chunks.append(chunk)
    except (OSError, EOFError, zlib.error) as exc:
        raise ValueError(f"{label}: not a readable gzip file ({exc})") from None
    return b"".join(chunks)


def _text(data: bytes, label: str) -> str:
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{label}: not UTF-8 text ({exc})") from None


def _json(data: bytes, label: str):
    text = _text(data, label)
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{label}: not valid JSON ({exc})") from None
    except RecursionError:  # the parser recurses once per level of nesting
        raise ValueError(
            f"{label}: not a catalogue: its JSON nests lists or objects too deeply to be read "
            "(a catalogue nests them at most 3 deep)"
        ) from None
    except ValueError as exc:  # an integer of more than 4300 digits (Python's limit on converting one)
        raise ValueError(f"{label}: not a catalogue: a number in its JSON is too long ({str(exc).split(';')[0]})") from None


def _csv_rows(reader, label: str):
    """The rows of a csv.reader, its errors (a field over csv's 131072-character limit) naming the file and line."""
    try:
        yield from reader
    except csv.Error as exc:
        raise ValueError(f"{label}: line {reader.line_num}: not readable as CSV ({exc})") from None


def _shipped(name: str) -> tuple[bytes, str]:
    """The content of a shipped catalogue (via importlib.resources) and its name for messages."""
    resource = resources.files("esail_ocp").joinpath("data", SHIPPED[name])
    label = f"esail_ocp/data/{SHIPPED[name]}"
    return _gunzip(resource.read_bytes(), label), label


# GTOC5 ------------------------------------------------------------------------------------


def _gtoc5(text: str, source: str, label: str, skip_malformed: bool) -> Catalogue:
    lines = text.split("\n")  # not splitlines(), which also breaks at form feeds etc. and would shift line numbers
    if not lines or not lines[0].lstrip().startswith("Epoch"):
        raise ValueError(
            f"{label}: not a GTOC5 ephemeris: the first line must start with 'Epoch' "
            "(header of 3 lines, then Epoch(MJD) a(AU) e i(deg) w(deg) Node(deg) M(deg) Name)"
        )
    # the header is 3 lines: names, units "(MJD) (AU) ...", dashes; a shorter header would make
    # data rows disappear into it, so it is checked rather than assumed
    if len(lines) < 3 or not lines[1].lstrip().startswith("(MJD)") or set(lines[2].strip()) - set("-\t "):
        raise ValueError(
            f"{label}: not a GTOC5 ephemeris: lines 2 and 3 must be the header's units line, starting '(MJD)', "
            "and its line of dashes"
        )
    rec = _Records(kind="line")
    for lineno, line in enumerate(lines[3:], start=4):  # 1-based, counting the 3 header lines
        line = line.strip()
        if not line:
            continue
        f = line.split("\t")
        if len(f) != _GTOC5_COLUMNS:
            rec.malformed.append(
                (
                    lineno,
                    None,
                    f"{len(f)} tab-separated columns, expected {_GTOC5_COLUMNS} "
                    "(Epoch(MJD) a(AU) e i(deg) w(deg) Node(deg) M(deg) Name)",
                )
            )
            continue
        rec.location.append(lineno)
        rec.designation.append(f[7])
        # The file's order is epoch, a, e, i, w, Node, M: w (argp) before the node.
        for j, column in enumerate((0, 1, 2, 3, 5, 4, 6)):
            rec.values[j].append(f[column])
    n = len(rec.location)
    rec.epoch_offset = [0.0] * n  # already MJD
    rec.orbit_class = [None] * n
    rec.not_nea = [False] * n  # the competition's target list, read as given
    rec.not_nea_reason = [None] * n
    rec.other = [()] * n
    return _build(rec, _GTOC5, source, label, skip_malformed)


def read_gtoc5(path, *, skip_malformed: bool = False) -> Catalogue:
    """Read the GTOC5 NEA list (``gtoc5_ast_ephem.txt`` format).

    Tab-separated, 3 header lines, columns ``Epoch(MJD) a(AU) e i(deg) w(deg) Node(deg) M(deg)
    Name``: the argument of perihelion ``w`` comes before the node (``esail_ocp/data/README.md``).
    Names are written ``433 Eros``, ``5646 (1990 TR)``, ``(2002 AT15)``. Every row is read as an
    NEA: the file is the competition's target list. Rows at old epochs are osculating at that
    epoch, so two-body propagation far from it is an approximation.

    Parameters
    ----------
    path : str or PathLike
        The file (gzip'd or not). For the shipped copy use ``read_catalogue("gtoc5")``.
    skip_malformed : bool
        Skip malformed rows (wrong column count, non-numeric or non-finite value, a <= 0,
        e outside [0, 1), i outside [0, 180] deg, unparsable name) and list them in
        ``rejected``, instead of raising.

    Returns
    -------
    Catalogue
        ``format`` ``"gtoc5"``, ``notice`` the source's MIT licence notice.

    Raises
    ------
    FileNotFoundError
        If the file does not exist.
    OSError
        If it exists but cannot be read (EACCES, EIO): the message names the file.
    ValueError
        On a malformed row (naming the file, the 1-based line number counting the header, and
        the reason), if the file is not in this format, if it is larger than
        :data:`MAX_CATALOGUE_BYTES` (gunzipped), or if no row is left.

    Examples
    --------
    The shipped copy, read from its path:

    >>> from importlib import resources
    >>> from esail_ocp import read_gtoc5
    >>> cat = read_gtoc5(resources.files("esail_ocp.data") / "gtoc5_ast_ephem.txt")
    >>> cat.format, cat.n_bodies  # the asteroids of the GTOC5 problem
    ('gtoc5', 7075)
    """
    data, p = _read_bytes(path)
    return _gtoc5(_text(data, str(p)), str(p), str(p), skip_malformed)


# MPC --------------------------------------------------------------------------------------


def _mpc(records, source: str, label: str, skip_malformed: bool) -> Catalogue:
    if not isinstance(records, list):
        raise ValueError(f"{label}: not an MPC export: must be a JSON list of records, got a {type(records).__name__}")
    rec = _Records(kind="record")
    indexed = []
    for k, r in enumerate(records):
        why = _mpc_record_problem(r)
        if why is None:
            indexed.append((k, r))
        else:
            rec.malformed.append((k, _mpc_label(r), why))
    dicts = [r for _, r in indexed]
    rec.location = [k for k, _ in indexed]
    # One text for the one designation rule: "(433) Eros (A898 PA)", "(401925) (2002 AT15)".
    rec.designation = [_mpc_designation(r) for r in dicts]
    rec.values = [_column(dicts, key) for key in _MPC_KEYS]
    rec.epoch_offset = [JD_MINUS_MJD] * len(dicts)  # Epoch is a JD (TT)
    rec.orbit_class = [r.get("Orbit_type") or None for r in dicts]
    types = rec.orbit_class
    rec.not_nea = [None if t is None else t not in NEA_ORBIT_TYPES for t in types]
    rec.not_nea_reason = [
        None
        if t is None or t in NEA_ORBIT_TYPES
        else f"Orbit_type {_shown(t)} is not an NEA class ({', '.join(NEA_ORBIT_TYPES)})"
        for t in types
    ]
    rec.other = [_other_desigs(r.get("Other_desigs")) for r in dicts]
    return _build(rec, _MPC, source, label, skip_malformed)


def _mpc_record_problem(r) -> str | None:
    """Why a record is not a JSON object whose designation and class fields have their types, or None."""
    if type(r) is not dict:
        return f"not a JSON object: {type(r).__name__}"
    get = r.get
    other = get("Other_desigs")
    if (
        type(get("Name")) in _STR_OR_NONE
        and type(get("Principal_desig")) in _STR_OR_NONE
        and type(get("Orbit_type")) in _STR_OR_NONE
        and type(get("Number")) in _NUMBER_TYPES
        and (other is None or type(other) is str or (type(other) is list and all(type(v) is str for v in other)))
    ):
        return None  # the common case, checked at once: 40874 records on every read of the shipped file
    for key in _MPC_TEXT_KEYS:
        if type(get(key)) not in _STR_OR_NONE:
            return f"{key} = {_shown(get(key))} is not a string"
    if type(get("Number")) not in _NUMBER_TYPES:
        return f"Number = {_shown(get('Number'))} is not a string or an integer"
    return f"Other_desigs = {_shown(other)} is not a list of strings"


def _mpc_label(r) -> str | None:
    """The designation of a malformed record for its message, where its designation fields can be read."""
    if type(r) is not dict or any(type(r.get(key)) not in _STR_OR_NONE for key in ("Name", "Principal_desig")):
        return None
    if type(r.get("Number")) not in _NUMBER_TYPES:
        return None
    text = _mpc_designation(r)
    try:
        return None if text is None else parse_designation(text).label
    except ValueError:
        return text


def _mpc_designation(r: dict) -> str | None:
    get = r.get
    number, name, principal = get("Number"), get("Name"), get("Principal_desig")
    text = f"({principal})" if principal else ""
    if name:
        text = f"{name} {text}" if text else str(name)
    if number or number == 0:  # a number 0 is kept so that the parser rejects it
        text = f"{number} {text}" if text else str(number)
    return text or None


def _column(dicts: list[dict], key: str) -> list:
    try:
        return [r[key] for r in dicts]  # every record has it: the common case, and faster than .get
    except KeyError:
        return [r.get(key) for r in dicts]


def _other_desigs(value) -> tuple[str, ...]:
    if not value:
        return ()
    if isinstance(value, str):
        value = [value]
    return tuple(_normalise(v).upper() for v in value if v.strip())  # a list of strings (_mpc_record_problem)


def read_mpc(path, *, skip_malformed: bool = False) -> Catalogue:
    """Read a Minor Planet Center NEA export (``nea_extended.json`` or ``.json.gz``).

    A JSON list of records with ``a`` (AU), ``e``, ``i``, ``Node``, ``Peri`` (argument of
    perihelion), ``M`` (deg) and ``Epoch`` (JD, TT; stored as MJD = JD - 2400000.5), and the
    designation in ``Number`` (``"(433)"``), ``Name`` and ``Principal_desig``
    (``esail_ocp/data/README.md``). Records whose ``Orbit_type`` is not Atira, Aten, Apollo or Amor
    (the shipped file has 3 "Distant Object") are excluded and counted; a record without
    ``Orbit_type`` is kept if q = a (1 - e) < 1.3 AU. ``Semilatus_rectum`` is wrong in the MPC
    file and is never read. Gzip is detected by its magic bytes, not the suffix.

    Parameters
    ----------
    path : str or PathLike
        The file. For the shipped copy use ``read_catalogue("mpc")``.
    skip_malformed : bool
        Skip malformed records (missing field, non-numeric or non-finite value, a <= 0,
        e outside [0, 1), i outside [0, 180] deg, unparsable designation) and list them in
        ``rejected``, instead of raising.

    Returns
    -------
    Catalogue
        ``notice`` is :data:`MPC_ACKNOWLEDGEMENT`.

    Raises
    ------
    FileNotFoundError
        If the file does not exist.
    OSError
        If it exists but cannot be read (EACCES, EIO): the message names the file.
    ValueError
        On a malformed record (naming the file, the 0-based record index, the designation and the
        reason; also a ``Name``, ``Principal_desig`` or ``Orbit_type`` that is not a string, a
        ``Number`` that is neither a string nor an integer, ``Other_desigs`` that is not a string
        or a list of strings), if the file is not a JSON list (or nests too deeply to be parsed),
        if it is larger than :data:`MAX_CATALOGUE_BYTES` (gunzipped), or if no NEA is left.

    Examples
    --------
    An export of one record (433 Eros, the MPC's fields):

    >>> import json, tempfile
    >>> from pathlib import Path
    >>> from esail_ocp import read_mpc
    >>> eros = {"Number": "(433)", "Name": "Eros", "Principal_desig": "A898 PA", "Orbit_type": "Amor",
    ...         "Epoch": 2461000.5, "a": 1.458121, "e": 0.222836, "i": 10.82847, "Node": 304.2701,
    ...         "Peri": 178.92976, "M": 310.55432}
    >>> path = Path(tempfile.mkdtemp()) / "nea_extended.json"
    >>> _ = path.write_text(json.dumps([eros]))
    >>> cat = read_mpc(path)
    >>> cat.n_bodies, cat.elements["designation"][0], float(cat.elements["epoch_mjd"][0])  # MJD = JD - 2400000.5
    (1, '433 Eros', 61000.0)
    """
    data, p = _read_bytes(path)
    return _mpc(_json(data, str(p)), str(p), str(p), skip_malformed)


# SBDB -------------------------------------------------------------------------------------


def _sbdb(
    fields: Sequence[str], rows: Iterable[tuple[int, Any]], kind: str, source: str, label: str, skip_malformed: bool
) -> Catalogue:
    names = [f.strip() if isinstance(f, str) else _shown(f) for f in fields]
    cols = {name: j for j, name in enumerate(names)}
    missing = [c for c in _SBDB_REQUIRED if c not in cols]
    if "epoch" not in cols and "epoch_mjd" not in cols:
        missing.append("epoch (or epoch_mjd)")
    if missing:
        raise ValueError(
            f"{label}: SBDB export lacks the field(s) {', '.join(missing)}: "
            f"must have {', '.join(_SBDB_REQUIRED)} and epoch or epoch_mjd"
        )
    width = len(fields)
    expected = _clipped(", ".join(names))
    j_epoch, j_mjd = cols.get("epoch"), cols.get("epoch_mjd")
    j_class, j_neo = cols.get("class"), cols.get("neo")
    j_values = [cols.get(k) for k in _SBDB_KEYS]
    rec = _Records(kind=kind)
    for loc, row in rows:
        if not isinstance(row, list) or len(row) != width:
            size = len(row) if isinstance(row, list) else type(row).__name__
            name = row[cols["full_name"]] if isinstance(row, list) and len(row) > cols["full_name"] else None
            rec.malformed.append((loc, name, f"{size} fields, expected {width} ({expected})"))
            continue
        rec.location.append(loc)
        rec.designation.append(row[cols["full_name"]] or None)
        # epoch (JD, TDB) when given; epoch_mjd only when epoch is absent or empty.
        epoch = row[j_epoch] if j_epoch is not None else None
        if (epoch is None or (isinstance(epoch, str) and not epoch.strip())) and j_mjd is not None:
            rec.values[0].append(row[j_mjd])
            rec.epoch_offset.append(0.0)
        else:
            rec.values[0].append(epoch)
            rec.epoch_offset.append(JD_MINUS_MJD)
        for j in range(1, len(_SBDB_KEYS)):
            rec.values[j].append(row[j_values[j]])
        cls = row[j_class] if j_class is not None else None
        rec.orbit_class.append(cls.strip() or None if isinstance(cls, str) else None)
        neo = row[j_neo].strip().upper() if j_neo is not None and isinstance(row[j_neo], str) else ""
        # SBDB's own NEO flag where it is filled; otherwise the q < 1.3 AU rule (None).
        full_name = row[cols["full_name"]]
        comet = isinstance(full_name, str) and "/" in full_name  # "2P/Encke", "P/2010 A2 (LINEAR)", "C/..."
        # a comet is not an asteroid; then SBDB's own NEO flag where it is filled; otherwise the
        # q < 1.3 AU rule (None)
        rec.not_nea.append(True if comet or neo == "N" else False if neo == "Y" else None)
        rec.not_nea_reason.append(
            "a comet designation ('/'): not an asteroid"
            if comet
            else "neo = 'N': not a near-Earth object"
            if neo == "N"
            else None
        )
        rec.other.append(())
    epoch_name = "epoch_mjd" if j_epoch is None else "epoch" if j_mjd is None else "epoch (or epoch_mjd)"
    return _build(rec, _Format("sbdb", (epoch_name, *_SBDB_KEYS[1:]), SBDB_NOTICE), source, label, skip_malformed)


def _sbdb_json(obj, source: str, label: str, skip_malformed: bool) -> Catalogue:
    if not (isinstance(obj, dict) and isinstance(obj.get("fields"), list) and isinstance(obj.get("data", []), list)):
        raise ValueError(f"{label}: not an SBDB Query API answer: must be a JSON object with 'fields' and 'data' lists")
    return _sbdb(obj["fields"], enumerate(obj.get("data", [])), "record", source, label, skip_malformed)


def _sbdb_csv(text: str, source: str, label: str, skip_malformed: bool) -> Catalogue:
    reader = csv.reader(io.StringIO(text))
    read = _csv_rows(reader, label)
    header = next(read, None)
    if header is None:
        raise ValueError(f"{label}: empty file: an SBDB CSV export needs a header row (full_name,a,e,i,om,w,ma,epoch)")

    def rows():
        for row in read:
            if not any(cell.strip() for cell in row):
                continue
            # Empty cells are missing values, as the API's null.
            yield reader.line_num, [cell.strip() or None for cell in row]

    return _sbdb(header, rows(), "line", source, label, skip_malformed)


def read_sbdb(path, *, skip_malformed: bool = False) -> Catalogue:
    """Read a JPL Small-Body Database export: the Query tool's CSV or the Query API's JSON.

    The format is detected by content (a JSON object with ``fields`` and ``data``, else CSV with a
    header row). Fields used: ``full_name`` (``"   433 Eros (A898 PA)"``, ``"       (2002 AT15)"``),
    ``a`` (AU), ``e``, ``i``, ``om`` (node), ``w`` (argument of perihelion), ``ma`` (mean anomaly;
    deg), ``epoch`` (JD, TDB; stored as MJD) or, if ``epoch`` is absent or empty, ``epoch_mjd``;
    optional ``class`` (kept as ``orbit_class``) and ``neo``. Rows that are not near-Earth objects
    are excluded and counted: ``neo == "N"`` where that column exists and is filled, otherwise
    perihelion distance q = a (1 - e) >= 1.3 AU, the JPL/CNEOS NEO definition (q < 1.3 au).

    Parameters
    ----------
    path : str or PathLike
        The file (gzip'd or not).
    skip_malformed : bool
        Skip malformed rows (wrong field count, missing, non-numeric or non-finite value, a <= 0,
        e outside [0, 1), i outside [0, 180] deg, unparsable ``full_name``) and list them in
        ``rejected``, instead of raising.

    Returns
    -------
    Catalogue

    Raises
    ------
    FileNotFoundError
        If the file does not exist.
    OSError
        If it exists but cannot be read (EACCES, EIO): the message names the file.
    ValueError
        On a malformed row (naming the file and the CSV line number, 1-based counting the header,
        or the JSON record index, 0-based, with the designation, and the reason), on a missing
        field, on a CSV field longer than csv's limit of 131072 characters, if the file is larger
        than :data:`MAX_CATALOGUE_BYTES` (gunzipped), or if no NEA is left.

    Examples
    --------
    A Query API answer of two bodies, one of them no NEA (q = a (1 - e) >= 1.3 AU):

    >>> import json, tempfile
    >>> from pathlib import Path
    >>> from esail_ocp import read_sbdb
    >>> answer = {
    ...     "fields": ["full_name", "a", "e", "i", "om", "w", "ma", "epoch"],
    ...     "data": [
    ...         ["   433 Eros (A898 PA)", "1.458", "0.2229", "10.83", "304.3", "178.9", "310.6", "2461000.5"],
    ...         ["     1 Ceres (A801 AA)", "2.766", "0.0786", "10.59", "80.25", "73.30", "291.4", "2461000.5"],
    ...     ],
    ... }
    >>> path = Path(tempfile.mkdtemp()) / "sbdb.json"
    >>> _ = path.write_text(json.dumps(answer))
    >>> cat = read_sbdb(path)
    >>> cat.format, cat.n_bodies, cat.excluded_not_nea
    ('sbdb', 1, 1)
    """
    data, p = _read_bytes(path)
    text = _text(data, str(p))
    if text.lstrip().startswith("{"):
        return _sbdb_json(_json(data, str(p)), str(p), str(p), skip_malformed)
    return _sbdb_csv(text, str(p), str(p), skip_malformed)


# Any source -------------------------------------------------------------------------------


def read_catalogue(source, *, skip_malformed: bool = False) -> Catalogue:
    """Read a shipped NEA catalogue by name, or any supported file with its format detected.

    Parameters
    ----------
    source : str or PathLike
        ``"gtoc5"`` or ``"mpc"`` for the files shipped in ``esail_ocp/data/`` (:data:`SHIPPED`;
        these names win over files of the same name in the working folder), or a path. A file's
        format is detected from its content (gzip'd or not): a JSON list of records is an MPC
        export; a JSON object with ``fields`` and ``data`` an SBDB Query API answer; text whose
        first line starts with ``Epoch`` the GTOC5 list; CSV whose header has ``full_name`` an
        SBDB export.
    skip_malformed : bool
        Skip malformed records instead of raising (see :func:`read_gtoc5`, :func:`read_mpc`,
        :func:`read_sbdb`).

    Returns
    -------
    Catalogue
        For a shipped file, ``source`` is its name (``"gtoc5"``, ``"mpc"``).

    Raises
    ------
    FileNotFoundError
        If the file does not exist.
    OSError
        If it exists but cannot be read (EACCES, EIO): the message names the file.
    ValueError
        If the format is not recognised (naming the path), or as the format's reader does.

    Examples
    --------
    >>> from esail_ocp import read_catalogue
    >>> cat = read_catalogue("gtoc5")
    >>> cat.n_bodies, float(cat.get("433 Eros")["argp_deg"])
    (7075, 178.757943)
    """
    if isinstance(source, str) and source in SHIPPED:
        data, label = _shipped(source)
        if source == "gtoc5":
            return _gtoc5(_text(data, label), source, label, skip_malformed)
        return _mpc(_json(data, label), source, label, skip_malformed)
    if not isinstance(source, (str, bytes, os.PathLike)):
        raise ValueError(f"source = {source!r} is out of range: must be 'gtoc5', 'mpc' or a path to a catalogue file")
    if isinstance(source, str) and not Path(source).exists():
        raise FileNotFoundError(
            f"source = {source!r}: no such catalogue file, and not the name of a shipped one ({', '.join(map(repr, SHIPPED))})"
        )
    data, p = _read_bytes(source)
    label = str(p)
    text = _text(data, label)
    start = text.lstrip()[:1]
    if start in ("[", "{"):
        obj = _json(data, label)
        if isinstance(obj, list) and all(isinstance(r, dict) for r in obj[:1]):
            return _mpc(obj, label, label, skip_malformed)
        if isinstance(obj, dict) and "fields" in obj and "data" in obj:
            return _sbdb_json(obj, label, label, skip_malformed)
    else:
        first = text.lstrip("\r\n").split("\n", 1)[0]
        if first.lstrip().startswith("Epoch"):
            return _gtoc5(text, label, label, skip_malformed)
        try:
            header = next(csv.reader([first]), [])
        except csv.Error:  # a field over csv's size limit: no SBDB header
            header = []
        if "full_name" in (h.strip() for h in header):
            return _sbdb_csv(text, label, label, skip_malformed)
    raise ValueError(
        f"source = {label!r}: unknown catalogue format: expected an MPC JSON list of records, an SBDB "
        "Query API JSON object with 'fields' and 'data', a GTOC5 ephemeris whose first line starts "
        "with 'Epoch', or an SBDB CSV whose header has 'full_name'"
    )
