"""Minor-planet designations: the one rule that reads them, in the catalogue files and in queries, and
the matching of a query against a catalogue's bodies.

The NEA catalogues of :mod:`esail_ocp.data.catalogues` write a body's designation in several ways
(GTOC5 ``433 Eros`` and ``(2002 AT15)``, the MPC's ``Number``/``Name``/``Principal_desig`` fields,
SBDB's ``433 Eros (A898 PA)``; ``esail_ocp/data/README.md``); every one is read here into a
:class:`Designation`, and a user's query by the same rule.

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
"""

from __future__ import annotations

import re
import reprlib
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import pandas as pd

__all__ = ["Designation", "parse_designation"]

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
# A minor-planet number has at most 9 digits here: the largest in the shipped MPC file is 875056
# (six digits), so nine leave room for a thousandfold growth, and every such number fits the
# catalogue's Int64 number column (a longer one would overflow it, or, past 4300 digits, Python's
# own limit on converting digits to an integer).
MAX_NUMBER_DIGITS = 9
_LEADING_NUMBER = re.compile(r"\((\d+)\)(?= |$)|(\d+)(?= |$)")
_TRAILING_PARENTHESES = re.compile(r"(.*?) ?\(([^()]*)\)")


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


# Values quoted in messages are shortened: a file's field may be megabytes long or nested
# hundreds of levels deep, and a message is one line that names the value, not a copy of it.
_SHORT = reprlib.Repr()
_SHORT.maxstring = _SHORT.maxother = 80
_SHORT.maxlong = 40
_SHORT.maxlevel = 3


def _shown(value) -> str:
    """``repr(value)``, shortened with ``...`` past about 80 characters or 3 levels of nesting."""
    try:
        return _SHORT.repr(value)
    except (ValueError, RecursionError):  # an integer past Python's 4300-digit limit for repr
        return f"<a {type(value).__name__}>"


def _clipped(text: str) -> str:
    """``text`` itself if short, else its start and end around ``...`` (for names shown in messages)."""
    return text if len(text) <= _SHORT.maxstring else f"{text[:38]}...{text[-38:]}"


def _normalise(text: str) -> str:
    return " ".join(text.split())


def _number(digits: str, text: str) -> int:
    if len(digits) > MAX_NUMBER_DIGITS:
        raise ValueError(
            f"cannot parse designation {_shown(text)}: the number has {len(digits)} digits, "
            f"more than the {MAX_NUMBER_DIGITS} a minor-planet number has here"
        )
    return int(digits)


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
        raise ValueError(f"text = {_shown(text)} is out of range: must be a designation string such as '433 Eros'")
    s = _normalise(text)
    if not s:
        raise ValueError(f"text = {_shown(text)} is out of range: must be a non-empty designation such as '433 Eros'")
    m = _COMMON_SHAPE.fullmatch(s)
    if m:
        whole, n1, n2, name, provisional = m.groups()
        if whole is not None:  # "2002 AT15" is a provisional designation, not 2002 + "AT15"
            return Designation(None, None, s.upper())
        if name is None or not _is_provisional(name):
            number = n1 or n2
            return Designation(
                None if number is None else _number(number, text), name, None if provisional is None else provisional.upper()
            )
    return _parse_step_by_step(s, text)


def _parse_step_by_step(s: str, text: str) -> Designation:
    """The designation rule applied part by part to the normalised text ``s``."""
    number = None
    rest = s
    m = _LEADING_NUMBER.match(s)
    if m:
        number = _number(m.group(1) or m.group(2), text)
        if number == 0:
            raise ValueError(f"cannot parse designation {_shown(text)}: minor-planet numbers start at 1")
        rest = s[m.end() :].lstrip()
    provisional = None
    m = _TRAILING_PARENTHESES.fullmatch(rest)
    if m:
        inner = _normalise(m.group(2))
        if not _is_provisional(inner):
            raise ValueError(
                f"cannot parse designation {_shown(text)}: '({_clipped(inner)})' is not a provisional or survey "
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
            f"cannot parse designation {_shown(text)}: expected [number] [name] [(provisional designation)], "
            "e.g. '433 Eros', '5646 (1990 TR)' or '(2002 AT15)'"
        )
    return Designation(number, name, provisional)


def _check_query(query) -> str:
    if not isinstance(query, str) or not query.strip():
        raise ValueError(
            f"query = {_shown(query)} is out of range: must be a designation such as '433 Eros', '433' or '2002 AT15'"
        )
    return _normalise(query)


class _DesignationIndex:
    """The designations of a catalogue's rows, indexed for queries by the rule above.

    ``elements`` has the columns ``number``, ``name`` and ``provisional`` (one row per body);
    ``other_designations`` the body's other provisional designations per row, or ``()`` if the
    source has none. The lookup tables are built on first use.
    """

    def __init__(self, elements: pd.DataFrame, other_designations: tuple[tuple[str, ...], ...]) -> None:
        self._elements = elements
        self._other_designations = other_designations
        self._n = len(elements)

    @cached_property
    def _numbers(self) -> np.ndarray:
        return self._elements["number"].fillna(-1).to_numpy(dtype=np.int64)

    @cached_property
    def _names(self) -> np.ndarray:
        return np.array([None if n is None else n.casefold() for n in self._elements["name"]], dtype=object)

    @cached_property
    def _provisional_index(self) -> dict[str, list[int]]:
        index: dict[str, list[int]] = {}
        others = self._other_designations or ((),) * self._n
        for k, (principal, other) in enumerate(zip(self._elements["provisional"], others)):
            for desig in {principal, *other} - {None}:
                index.setdefault(desig, []).append(k)
        return index

    @cached_property
    def _has_provisional(self) -> np.ndarray:
        mask = np.zeros(self._n, dtype=bool)
        for rows in self._provisional_index.values():
            mask[rows] = True
        return mask

    def _with_provisional(self, provisional: str) -> np.ndarray:
        mask = np.zeros(self._n, dtype=bool)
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

    def find(self, query: str) -> np.ndarray:
        """The boolean mask of the rows whose designation matches ``query``, by the rule above."""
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
        return mask
