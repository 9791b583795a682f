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

Every reader returns a :class:`Catalogue`: one row per NEA with the columns :data:`COLUMNS`
(angles in degrees as in the files, the epoch as MJD = JD - 2400000.5), how many records were
skipped or excluded and why, and the credit ``notice`` that must go with the data wherever it is
shown or shipped (for MPC data, :data:`MPC_ACKNOWLEDGEMENT`).

Designation rule
----------------
One rule reads every designation, in the files and in queries (:func:`parse_designation`):
whitespace is stripped and collapsed and case is ignored. A text is
``[NUMBER] [NAME] [(PROVISIONAL)]``:

- a whole text that is a provisional or survey designation (``2002 AT15``, ``1990 TR``,
  ``A898 PA``, ``5025 P-L``, ``2010 T-1``; patterns ``NNNN L[L][digits]``, ``LNNN LL`` and
  ``N... P-L|T-1|T-2|T-3``) is a provisional designation, never a number and a name: ``2002 AT15``
  is not number 2002 named "AT15";
- a leading integer, bare or parenthesised (``433``, ``(433)``), is the number;
- a parenthesised provisional designation (``(2002 AT15)``, the ``(1990 TR)`` of
  ``5646 (1990 TR)``, the ``(A898 PA)`` of SBDB's ``433 Eros (A898 PA)``) is the provisional
  designation;
- what remains (``Eros``) is the name.

A query is matched on its number if it has one, else on its provisional designation (against the
body's principal designation and, in MPC data, its ``Other_desigs``), else on its name; every other
part it gives must agree with the body where the body's value is known. So ``433``, ``(433)``,
``433 Eros`` and ``eros`` find Eros, and ``2002 AT15`` finds the body GTOC5 writes
``(2002 AT15)`` and the MPC numbers 401925, in both shipped files. A query that cannot be parsed
is matched as a name.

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
import math
import os
import re
import zlib
from dataclasses import dataclass, field
from functools import cached_property
from importlib import resources
from pathlib import Path
from typing import Any, Iterable, Sequence

import numpy as np
import pandas as pd

__all__ = [
    "COLUMNS",
    "MPC_ACKNOWLEDGEMENT",
    "NEO_PERIHELION_AU",
    "SHIPPED",
    "Catalogue",
    "Designation",
    "parse_designation",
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

NEO_PERIHELION_AU = 1.3
"""A near-Earth object has perihelion distance q < 1.3 AU (the JPL/CNEOS NEO definition)."""

NEA_ORBIT_TYPES = ("Atira", "Aten", "Apollo", "Amor")
"""The MPC ``Orbit_type`` values of NEAs; a record with any other type is excluded."""

COLUMNS = (
    "designation",
    "number",
    "name",
    "provisional",
    "epoch_mjd",
    "a_au",
    "e",
    "i_deg",
    "node_deg",
    "argp_deg",
    "mean_anomaly_deg",
    "orbit_class",
)
"""The columns of :attr:`Catalogue.elements`, in order."""

JD_MINUS_MJD = 2400000.5

# The seven orbital quantities, in the order the internal arrays hold them.
_ELEMENTS = ("epoch", "a", "e", "i", "node", "argp", "M")
_ELEMENT_COLUMNS = ("epoch_mjd", "a_au", "e", "i_deg", "node_deg", "argp_deg", "mean_anomaly_deg")

_GTOC5_FIELDS = ("Epoch(MJD)", "a(AU)", "e", "i(deg)", "Node(deg)", "w(deg)", "M(deg)")  # canonical order
_GTOC5_COLUMNS = 8
_MPC_KEYS = ("Epoch", "a", "e", "i", "Node", "Peri", "M")
_SBDB_KEYS = ("epoch", "a", "e", "i", "om", "w", "ma")
_SBDB_REQUIRED = ("full_name", "a", "e", "i", "om", "w", "ma")

# Provisional designations: modern "2002 AT15" / "1990 TR" (a year 1800-2099, a half-month letter
# A-Y without I, an optional second letter without I, a cycle count), the old form "A898 PA", and
# the Palomar-Leiden and Trojan survey designations "5025 P-L", "2010 T-1". Matched on upper case.
# The year range keeps "3271 Ul" (number 3271, named Ul) a number and a name.
_PROVISIONAL_PATTERN = r"(?:18|19|20)\d\d [A-HJ-Y][A-HJ-Z]?\d*|[A-Z]\d{3} [A-Z]{2}|\d+ (?:P-L|T-1|T-2|T-3)"
_PROVISIONAL = re.compile(_PROVISIONAL_PATTERN, re.IGNORECASE)
# The common shapes in one match, "[(]433[)] Name (2002 AT15)" with every part optional and a name
# that starts with a letter (a fast path: 40874 MPC records are parsed on every read). Anything it
# does not match goes through the step-by-step rule below, which gives the same answer or the error.
_COMMON_SHAPE = re.compile(
    r"(?P<whole>" + _PROVISIONAL_PATTERN + r")|"
    r"(?:(?:\((?P<n1>[1-9]\d*)\)|(?P<n2>[1-9]\d*))(?= |$))? ?"
    r"(?P<name>[^\W\d_][^()]*?)?"
    r"(?: ?\((?P<prov>" + _PROVISIONAL_PATTERN + r")\))?",
    re.IGNORECASE,
)
_LEADING_NUMBER = re.compile(r"\((\d+)\)(?= |$)|(\d+)(?= |$)")
_TRAILING_PARENTHESES = re.compile(r"(.*?) ?\(([^()]*)\)")


# ---------------------------------------------------------------------------------------------
# Designations


@dataclass(frozen=True)
class Designation:
    """A minor-planet designation split into its parts (see the module's designation rule).

    Attributes
    ----------
    number : int or None
        The permanent number (433 for Eros).
    name : str or None
        The name, as written (``"Eros"``).
    provisional : str or None
        The provisional or survey designation, upper case (``"2002 AT15"``, ``"5025 P-L"``).
    """

    number: int | None
    name: str | None
    provisional: str | None

    @property
    def label(self) -> str:
        """The display label: ``"433 Eros"``, ``"5646 (1990 TR)"``, ``"2002 AT15"``."""
        if self.number is not None:
            if self.name is not None:
                return f"{self.number} {self.name}"
            if self.provisional is not None:
                return f"{self.number} ({self.provisional})"
            return str(self.number)
        if self.name is not None:
            return self.name if self.provisional is None else f"{self.name} ({self.provisional})"
        return str(self.provisional)


def _normalise(text: str) -> str:
    return " ".join(text.split())


def _is_provisional(text: str) -> bool:
    return _PROVISIONAL.fullmatch(text) is not None


def parse_designation(text: str) -> Designation:
    """Split a designation into number, name and provisional designation.

    The one rule used for the files and for queries (module docstring, "Designation rule"):
    whitespace is stripped and collapsed; a whole provisional or survey designation
    (``2002 AT15``, ``A898 PA``, ``5025 P-L``) is a provisional designation; otherwise a leading
    integer, bare or parenthesised, is the number, a trailing parenthesised provisional
    designation is the provisional designation, and what remains is the name.

    Parameters
    ----------
    text : str
        E.g. ``"433 Eros"``, ``"(433)"``, ``"5646 (1990 TR)"``, ``"(2002 AT15)"``,
        ``"   433 Eros (A898 PA)"`` (SBDB), ``"Eros"``.

    Returns
    -------
    Designation

    Raises
    ------
    ValueError
        If ``text`` is not a non-empty string, if its parentheses hold something other than a
        provisional designation, or if what would be the name has no letter.

    Examples
    --------
    >>> parse_designation("5646 (1990 TR)")
    Designation(number=5646, name=None, provisional='1990 TR')
    >>> parse_designation("2002 at15")
    Designation(number=None, name=None, provisional='2002 AT15')
    """
    if not isinstance(text, str):
        raise ValueError(f"text = {text!r} is out of range: must be a designation string such as '433 Eros'")
    s = _normalise(text)
    if not s:
        raise ValueError(f"text = {text!r} is out of range: must be a non-empty designation such as '433 Eros'")
    m = _COMMON_SHAPE.fullmatch(s)
    if m:
        whole, n1, n2, name, provisional = m.groups()
        if whole is not None:  # "2002 AT15" is a provisional designation, not 2002 + "AT15"
            return Designation(None, None, s.upper())
        if name is None or not _is_provisional(name):
            number = n1 or n2
            return Designation(
                None if number is None else int(number), name, None if provisional is None else provisional.upper()
            )
    return _parse_step_by_step(s, text)


def _parse_step_by_step(s: str, text: str) -> Designation:
    """The designation rule applied part by part to the normalised text ``s``."""
    number = None
    rest = s
    m = _LEADING_NUMBER.match(s)
    if m:
        number = int(m.group(1) or m.group(2))
        if number == 0:
            raise ValueError(f"cannot parse designation {text!r}: minor-planet numbers start at 1")
        rest = s[m.end() :].lstrip()
    provisional = None
    m = _TRAILING_PARENTHESES.fullmatch(rest)
    if m:
        inner = _normalise(m.group(2))
        if not _is_provisional(inner):
            raise ValueError(
                f"cannot parse designation {text!r}: '({inner})' is not a provisional or survey "
                "designation such as (2002 AT15), (A898 PA) or (5025 P-L)"
            )
        provisional = inner.upper()
        rest = m.group(1).strip()
    elif rest and _is_provisional(rest):
        provisional = rest.upper()
        rest = ""
    name = rest or None
    if name is not None and ("(" in name or ")" in name or not any(c.isalpha() for c in name)):
        raise ValueError(
            f"cannot parse designation {text!r}: expected [number] [name] [(provisional designation)], "
            "e.g. '433 Eros', '5646 (1990 TR)' or '(2002 AT15)'"
        )
    return Designation(number, name, provisional)


# ---------------------------------------------------------------------------------------------
# The catalogue


def _empty_rejected() -> pd.DataFrame:
    return pd.DataFrame(
        {
            "location": pd.Series([], dtype="int64"),
            "designation": pd.Series([], dtype=object),
            "reason": pd.Series([], dtype=object),
        }
    )


@dataclass(frozen=True, eq=False)
class Catalogue:
    """Orbital elements of a population of near-Earth asteroids, as read from one file.

    Attributes
    ----------
    elements : pandas.DataFrame
        One row per NEA, columns :data:`COLUMNS` in that order: ``designation`` (display label,
        e.g. ``"433 Eros"``, ``"5646 (1990 TR)"``, ``"2002 AT15"``), ``number`` (``Int64``, <NA> if
        unnumbered), ``name`` and ``provisional`` (str or None), ``epoch_mjd``, ``a_au``, ``e``,
        ``i_deg``, ``node_deg`` (longitude of the ascending node), ``argp_deg`` (argument of
        perihelion), ``mean_anomaly_deg`` (floats; angles J2000 ecliptic, as in the file) and
        ``orbit_class`` (str or None: the MPC ``Orbit_type``, the SBDB ``class``; None for GTOC5).
        The text columns have dtype ``object`` so that a missing value stays ``None``.
    source : str
        ``"gtoc5"`` or ``"mpc"`` for the shipped files, otherwise the path read.
    format : str
        ``"gtoc5"``, ``"mpc"`` or ``"sbdb"``.
    skipped_malformed : int
        Records skipped as malformed (only with ``skip_malformed=True``).
    excluded_not_nea : int
        Well-formed records excluded because they are not NEAs.
    rejected : pandas.DataFrame
        One row per skipped or excluded record: ``location`` (1-based line number in a text file,
        counting the header; 0-based record index in a JSON file), ``designation`` (the label, or
        the raw text, if known) and ``reason``.
    notice : str
        The credit that must accompany the data wherever it is shown or shipped: the MPC
        acknowledgement for MPC data, the GTOC5 source and its MIT licence notice, a JPL SSD credit
        for SBDB data.
    other_designations : tuple of tuple of str
        Per row of ``elements``, the body's other provisional designations (MPC ``Other_desigs``);
        empty when the source has none. :meth:`find` matches them too.
    """

    elements: pd.DataFrame = field(repr=False)
    source: str
    format: str
    skipped_malformed: int
    excluded_not_nea: int
    rejected: pd.DataFrame = field(repr=False)
    notice: str = field(repr=False)
    other_designations: tuple[tuple[str, ...], ...] = field(default=(), repr=False)

    def __repr__(self) -> str:
        return (
            f"Catalogue(format={self.format!r}, source={self.source!r}, n_bodies={self.n_bodies}, "
            f"skipped_malformed={self.skipped_malformed}, excluded_not_nea={self.excluded_not_nea})"
        )

    @property
    def n_bodies(self) -> int:
        """Number of NEAs, ``len(elements)``."""
        return len(self.elements)

    def to_dataframe(self) -> pd.DataFrame:
        """A copy of :attr:`elements`."""
        return self.elements.copy()

    # Lookup tables, built on first use (the frozen instance's __dict__ holds the cache).
    @cached_property
    def _numbers(self) -> np.ndarray:
        return self.elements["number"].fillna(-1).to_numpy(dtype=np.int64)

    @cached_property
    def _names(self) -> np.ndarray:
        return np.array([None if n is None else n.casefold() for n in self.elements["name"]], dtype=object)

    @cached_property
    def _provisional_index(self) -> dict[str, list[int]]:
        index: dict[str, list[int]] = {}
        others = self.other_designations or ((),) * self.n_bodies
        for k, (principal, other) in enumerate(zip(self.elements["provisional"], others)):
            for desig in {principal, *other} - {None}:
                index.setdefault(desig, []).append(k)
        return index

    @cached_property
    def _has_provisional(self) -> np.ndarray:
        mask = np.zeros(self.n_bodies, dtype=bool)
        for rows in self._provisional_index.values():
            mask[rows] = True
        return mask

    def _with_provisional(self, provisional: str) -> np.ndarray:
        mask = np.zeros(self.n_bodies, dtype=bool)
        mask[self._provisional_index.get(provisional, [])] = True
        return mask

    def _match(self, d: Designation) -> np.ndarray:
        name = None if d.name is None else d.name.casefold()
        if d.number is not None:
            mask = self._numbers == d.number
        elif d.provisional is not None:
            mask = self._with_provisional(d.provisional)
            if name is not None and not mask.any():
                # "Eros (A898 PA)" in a file that records no provisional designation for Eros:
                # the name, with the designation agreeing where the body has one
                return (self._names == name) & (~self._has_provisional | mask)
        else:
            return self._names == name
        # The other parts must agree where the body's value is known.
        if name is not None:
            known = self._names != None  # noqa: E711 (elementwise on an object array)
            mask &= ~known | (self._names == name)
        if d.provisional is not None and d.number is not None:
            mask &= ~self._has_provisional | self._with_provisional(d.provisional)
        return mask

    def find(self, query: str) -> pd.DataFrame:
        """The rows whose designation matches ``query`` (possibly none).

        The rule (the module's "Designation rule"): whitespace is stripped and collapsed and case
        is ignored. A query that is a whole provisional or survey designation (``2002 AT15``,
        ``1990 TR``, ``A898 PA``, ``5025 P-L``), also in parentheses (``(2002 AT15)``), matches
        the body's provisional designation (in MPC data, also its ``Other_desigs``); a bare
        integer (``433``, ``(433)``) matches the number; ``NUMBER NAME`` or ``NUMBER (DESIG)``
        (``433 Eros``, ``5646 (1990 TR)``) matches the number and, where the body's name or
        provisional designation is known, requires it to agree; anything else (``Eros``) matches
        the name.

        Parameters
        ----------
        query : str

        Returns
        -------
        pandas.DataFrame
            A copy of the matching rows of :attr:`elements` (index kept).
        """
        q = _check_query(query)
        try:
            d = parse_designation(q)
        except ValueError:
            d = Designation(None, q, None)  # "anything else matches the name"
        mask = self._match(d)
        if not mask.any() and d.number is None and d.name is None and d.provisional is not None:
            # a whole text of the provisional shape that no body carries may still be a 4-digit
            # number and a short name ("2002 Eu" style): try that reading too
            number, _, rest = _normalise(q).partition(" ")
            if number.isdigit() and rest.isalpha():
                mask = self._match(Designation(int(number), rest, None))
        return self.elements[mask].copy()

    def get(self, query: str) -> pd.Series:
        """The one row whose designation matches ``query`` (the rule of :meth:`find`).

        Parameters
        ----------
        query : str

        Returns
        -------
        pandas.Series
            The row, indexed by :data:`COLUMNS`.

        Raises
        ------
        ValueError
            If no body matches, or more than one does (the message lists the candidates).
        """
        rows = self.find(query)
        if len(rows) == 1:
            return rows.iloc[0]
        if rows.empty:
            raise ValueError(
                f"query = {query!r}: no body of the {self.format} catalogue {self.source!r} matches it "
                "(numbers match '433' or '(433)', provisional designations '2002 AT15', names 'Eros')"
            )
        shown = [f"{d} (epoch MJD {t:g})" for d, t in zip(rows["designation"][:10], rows["epoch_mjd"][:10])]
        more = f", ... ({len(rows) - 10} more)" if len(rows) > 10 else ""
        raise ValueError(
            f"query = {query!r} is ambiguous in the {self.format} catalogue {self.source!r}: "
            f"{len(rows)} bodies match: {', '.join(shown)}{more}"
        )


def _check_query(query) -> str:
    if not isinstance(query, str) or not query.strip():
        raise ValueError(f"query = {query!r} is out of range: must be a designation such as '433 Eros', '433' or '2002 AT15'")
    return _normalise(query)


# ---------------------------------------------------------------------------------------------
# Reading


@dataclass
class _Records:
    """What a reader extracts before the common validation: parallel lists, one entry per record."""

    kind: str  # "line" or "record": how a location is named in a message
    location: list[int] = field(default_factory=list)
    designation: list[Any] = field(default_factory=list)  # text for parse_designation, or None
    values: list[list[Any]] = field(default_factory=lambda: [[] for _ in _ELEMENTS])  # raw, per element
    epoch_offset: list[float] = field(default_factory=list)  # subtracted from the epoch: JD -> MJD
    orbit_class: list[Any] = field(default_factory=list)
    # Per record: True = not an NEA (with the reason below), False = an NEA, None = decide by q.
    not_nea: list[bool | None] = field(default_factory=list)
    not_nea_reason: list[str | None] = field(default_factory=list)
    other: list[tuple[str, ...]] = field(default_factory=list)
    # Records rejected while being read (wrong column count, not a JSON object): (location, designation, reason).
    malformed: list[tuple[int, Any, str]] = field(default_factory=list)


def _to_float(x) -> float:
    if type(x) is float:
        return x
    if isinstance(x, bool) or x is None:
        return math.nan
    if isinstance(x, (int, str)):
        try:
            return float(x)
        except ValueError:
            return math.nan
        except OverflowError:  # an integer beyond the float range
            return math.inf
    return math.nan


def _floats(raw: list) -> np.ndarray:
    """The values as floats, NaN where missing or not a number (the reason is found later)."""
    if set(map(type, raw)) <= {float, int}:  # JSON numbers: one conversion (bool is not int here)
        try:
            return np.array(raw, dtype=float)
        except OverflowError:
            pass
    return np.array([_to_float(x) for x in raw], dtype=float)


def _value_problem(name: str, raw, value: float, element: str) -> str | None:
    """Why one raw value is not acceptable, or None."""
    if raw is None or (isinstance(raw, str) and not raw.strip()):
        return f"{name} is missing"
    if isinstance(raw, bool) or not isinstance(raw, (int, float, str)):
        return f"{name} = {raw!r} is not a number"
    if math.isnan(value) and not (isinstance(raw, float) or raw.strip().lower() in ("nan", "+nan", "-nan")):
        return f"{name} = {raw!r} is not a number"
    if not math.isfinite(value):
        return f"{name} = {raw!r} is not finite"
    if element == "a" and not value > 0.0:
        return f"{name} = {raw!r} is out of range: must be > 0 AU"
    if element == "e" and not 0.0 <= value < 1.0:
        return f"{name} = {raw!r} is out of range: must be in [0, 1) (a closed orbit)"
    if element == "i" and not 0.0 <= value <= 180.0:
        return f"{name} = {raw!r} is out of range: must be in [0, 180] deg"
    return None


def _build(
    rec: _Records, fmt: str, source: str, label: str, names: Sequence[str], notice: str, skip_malformed: bool
) -> Catalogue:
    """Validate the extracted records, apply the NEA rule and assemble the Catalogue."""
    n = len(rec.location)
    # Designations: one parse per record, the same rule as queries.
    parsed: list[Designation | None] = [None] * n
    problems: dict[int, str] = {}
    # A record its source already classes as no NEA (an MPC "Distant Object", an SBDB comet or
    # neo = "N") is left out as such, whatever its designation's or elements' form.
    flagged = np.array([flag is True for flag in rec.not_nea], dtype=bool)
    for k, text in enumerate(rec.designation):
        if flagged[k]:
            try:  # for the label in ``rejected`` only
                parsed[k] = None if text is None else parse_designation(text)
            except ValueError:
                pass
            continue
        if text is None:
            problems[k] = "no designation"
            continue
        try:
            parsed[k] = parse_designation(text)
        except ValueError as exc:
            problems[k] = str(exc)
    # Elements: build the arrays, check them vectorised, and explain only the failures.
    arrays = [_floats(raw) for raw in rec.values]
    epoch, a, e, i = arrays[0], arrays[1], arrays[2], arrays[3]
    with np.errstate(invalid="ignore"):
        bad = ~np.isfinite(np.vstack(arrays)).all(axis=0) if n else np.zeros(0, dtype=bool)
        bad |= ~(a > 0.0) | ~(e >= 0.0) | ~(e < 1.0) | ~(i >= 0.0) | ~(i <= 180.0)
    for k in np.flatnonzero(bad & ~flagged):
        for j, element in enumerate(_ELEMENTS):
            why = _value_problem(names[j], rec.values[j][k], float(arrays[j][k]), element)
            if why is not None:
                problems.setdefault(k, why)
                break

    def shown(k: int):
        return parsed[k].label if parsed[k] is not None else rec.designation[k]

    malformed = list(rec.malformed) + [(rec.location[k], shown(k), why) for k, why in problems.items()]
    malformed.sort(key=lambda r: r[0])
    if malformed and not skip_malformed:
        loc, desig, why = malformed[0]
        where = (f"line {loc}" if rec.kind == "line" else f"record {loc} (0-based)") + (
            f" ({desig})" if desig and str(desig) not in why else ""
        )
        raise ValueError(
            f"{label}: {where}: {why}; {len(malformed)} malformed record(s) in all (pass skip_malformed=True to skip them)"
        )

    good = np.ones(n, dtype=bool)
    good[list(problems)] = False
    # NEA rule: the source's own classification where it has one, otherwise q = a (1 - e) < 1.3 AU.
    with np.errstate(invalid="ignore"):
        q = a * (1.0 - e)
    undecided = np.array([flag is None for flag in rec.not_nea], dtype=bool)
    with np.errstate(invalid="ignore"):
        by_q = good & undecided & (q >= NEO_PERIHELION_AU)
    out = by_q | (good & flagged)
    excluded: list[tuple[int, Any, str]] = []
    for k in np.flatnonzero(out):
        why = (
            f"perihelion distance q = a (1 - e) = {q[k]:.6g} AU >= {NEO_PERIHELION_AU} AU: not a near-Earth object"
            if by_q[k]
            else rec.not_nea_reason[k]
        )
        excluded.append((rec.location[k], shown(k), why))
    good &= ~out

    keep = np.flatnonzero(good)
    if keep.size == 0:
        raise ValueError(
            f"{label}: no near-Earth asteroid left to read ({n + len(rec.malformed)} record(s): "
            f"{len(malformed)} malformed, {len(excluded)} not NEAs)"
        )
    kept = [parsed[k] for k in keep]
    offset = np.asarray(rec.epoch_offset, dtype=float)[keep]
    columns: dict[str, Any] = {
        "designation": pd.Series([d.label for d in kept], dtype=object),
        "number": pd.array([d.number for d in kept], dtype="Int64"),
        "name": pd.Series([d.name for d in kept], dtype=object),
        "provisional": pd.Series([d.provisional for d in kept], dtype=object),
        "epoch_mjd": epoch[keep] - offset,
    }
    for column, values in zip(_ELEMENT_COLUMNS[1:], arrays[1:]):
        columns[column] = values[keep]
    columns["orbit_class"] = pd.Series([rec.orbit_class[k] for k in keep], dtype=object)
    elements = pd.DataFrame(columns, columns=list(COLUMNS))

    rejected = sorted(malformed + excluded, key=lambda r: r[0])
    rejected_df = (
        _empty_rejected()
        if not rejected
        else pd.DataFrame(
            {
                "location": pd.Series([r[0] for r in rejected], dtype="int64"),
                "designation": pd.Series([r[1] for r in rejected], dtype=object),
                "reason": pd.Series([r[2] for r in rejected], dtype=object),
            }
        )
    )
    other = tuple(rec.other[k] for k in keep) if any(rec.other) else ()
    return Catalogue(
        elements=elements,
        source=source,
        format=fmt,
        skipped_malformed=len(malformed),
        excluded_not_nea=len(excluded),
        rejected=rejected_df,
        notice=notice,
        other_designations=other,
    )


def _read_bytes(path) -> tuple[bytes, Path]:
    """The file's content, gunzipped when it starts with the gzip magic bytes (whatever its suffix)."""
    if isinstance(path, bytes):
        path = os.fsdecode(path)
    if not isinstance(path, (str, os.PathLike)):
        raise ValueError(f"path = {path!r} is out of range: must be a path to a catalogue file")
    p = Path(path)
    if not p.is_file():
        if p.exists():
            raise ValueError(f"path = {str(p)!r} is not a file: must be a catalogue file")
        raise FileNotFoundError(f"catalogue file {str(p)!r} does not exist")
    return _gunzip(p.read_bytes(), str(p)), p


def _gunzip(data: bytes, label: str) -> bytes:
    if data[:2] != b"\x1f\x8b":
        return data
    try:
        return gzip.decompress(data)
    except (OSError, EOFError, zlib.error) as exc:
        raise ValueError(f"{label}: not a readable gzip file ({exc})") from None


def _text(data: bytes, label: str) -> str:
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{label}: not UTF-8 text ({exc})") from None


def _json(data: bytes, label: str):
    try:
        return json.loads(_text(data, label))
    except json.JSONDecodeError as exc:
        raise ValueError(f"{label}: not valid JSON ({exc})") from None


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
    return _build(rec, "gtoc5", source, label, _GTOC5_FIELDS, GTOC5_NOTICE, skip_malformed)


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

    Raises
    ------
    FileNotFoundError
        If the file does not exist.
    ValueError
        On a malformed row (naming the file, the 1-based line number counting the header, and
        the reason), if the file is not in this format, or if no row is left.
    """
    data, p = _read_bytes(path)
    return _gtoc5(_text(data, str(p)), str(p), str(p), skip_malformed)


# MPC --------------------------------------------------------------------------------------


def _mpc(records, source: str, label: str, skip_malformed: bool) -> Catalogue:
    if not isinstance(records, list):
        raise ValueError(f"{label}: not an MPC export: must be a JSON list of records, got a {type(records).__name__}")
    rec = _Records(kind="record")
    if all(type(r) is dict for r in records):
        indexed = list(enumerate(records))
    else:
        indexed = []
        for k, r in enumerate(records):
            if isinstance(r, dict):
                indexed.append((k, r))
            else:
                rec.malformed.append((k, None, f"not a JSON object: {type(r).__name__}"))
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
        None if t is None or t in NEA_ORBIT_TYPES else f"Orbit_type {t!r} is not an NEA class ({', '.join(NEA_ORBIT_TYPES)})"
        for t in types
    ]
    rec.other = [_other_desigs(r.get("Other_desigs")) for r in dicts]
    return _build(rec, "mpc", source, label, _MPC_KEYS, MPC_ACKNOWLEDGEMENT, skip_malformed)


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
    return tuple(_normalise(v).upper() for v in value if isinstance(v, str) and v.strip())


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
    ValueError
        On a malformed record (naming the file, the 0-based record index, the designation and the
        reason), if the file is not a JSON list, or if no NEA is left.
    """
    data, p = _read_bytes(path)
    return _mpc(_json(data, str(p)), str(p), str(p), skip_malformed)


# SBDB -------------------------------------------------------------------------------------


def _sbdb(
    fields: Sequence[str], rows: Iterable[tuple[int, Any]], kind: str, source: str, label: str, skip_malformed: bool
) -> Catalogue:
    cols = {str(f).strip(): j for j, f in enumerate(fields)}
    missing = [c for c in _SBDB_REQUIRED if c not in cols]
    if "epoch" not in cols and "epoch_mjd" not in cols:
        missing.append("epoch (or epoch_mjd)")
    if missing:
        raise ValueError(
            f"{label}: SBDB export lacks the field(s) {', '.join(missing)}: "
            f"must have {', '.join(_SBDB_REQUIRED)} and epoch or epoch_mjd"
        )
    width = len(fields)
    j_epoch, j_mjd = cols.get("epoch"), cols.get("epoch_mjd")
    j_class, j_neo = cols.get("class"), cols.get("neo")
    j_values = [cols.get(k) for k in _SBDB_KEYS]
    rec = _Records(kind=kind)
    for loc, row in rows:
        if not isinstance(row, list) or len(row) != width:
            size = len(row) if isinstance(row, list) else type(row).__name__
            name = row[cols["full_name"]] if isinstance(row, list) and len(row) > cols["full_name"] else None
            rec.malformed.append((loc, name, f"{size} fields, expected {width} ({', '.join(map(str, fields))})"))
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
        comet = "/" in str(row[cols["full_name"]] or "")  # "2P/Encke", "P/2010 A2 (LINEAR)", "C/..."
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
    names = [epoch_name, *_SBDB_KEYS[1:]]
    return _build(rec, "sbdb", source, label, names, SBDB_NOTICE, skip_malformed)


def _sbdb_json(obj, source: str, label: str, skip_malformed: bool) -> Catalogue:
    if not (isinstance(obj, dict) and isinstance(obj.get("fields"), list) and isinstance(obj.get("data", []), list)):
        raise ValueError(f"{label}: not an SBDB Query API answer: must be a JSON object with 'fields' and 'data' lists")
    return _sbdb(obj["fields"], enumerate(obj.get("data", [])), "record", source, label, skip_malformed)


def _sbdb_csv(text: str, source: str, label: str, skip_malformed: bool) -> Catalogue:
    reader = csv.reader(io.StringIO(text))
    header = next(reader, None)
    if header is None:
        raise ValueError(f"{label}: empty file: an SBDB CSV export needs a header row (full_name,a,e,i,om,w,ma,epoch)")

    def rows():
        for row in reader:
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
    ValueError
        On a malformed row (naming the file and the CSV line number, 1-based counting the header,
        or the JSON record index, 0-based, with the designation, and the reason), on a missing
        field, or if no NEA is left.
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
    ValueError
        If the format is not recognised (naming the path), or as the format's reader does.

    Examples
    --------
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
        header = next(csv.reader([first]), [])
        if "full_name" in (h.strip() for h in header):
            return _sbdb_csv(text, label, label, skip_malformed)
    raise ValueError(
        f"source = {label!r}: unknown catalogue format: expected an MPC JSON list of records, an SBDB "
        "Query API JSON object with 'fields' and 'data', a GTOC5 ephemeris whose first line starts "
        "with 'Epoch', or an SBDB CSV whose header has 'full_name'"
    )
