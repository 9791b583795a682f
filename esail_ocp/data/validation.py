"""Validation of the records a catalogue reader extracts: the element checks, the NEA rule, the Catalogue.

Each reader of :mod:`esail_ocp.data.catalogues` extracts its file's records into parallel lists
(:class:`_Records`) and leaves the rest to one function, the same for every format: each
designation is parsed by the rule of :mod:`esail_ocp.data.designations`; each element must be a
finite number, with a > 0 AU, e in [0, 1) (a closed orbit) and i in [0, 180] deg; a malformed
record raises, naming the file, its place and the reason, or with ``skip_malformed`` is skipped
and listed. A well-formed record is an NEA if its source classes it as one or, where the source
has no class, if its perihelion distance q = a (1 - e) < 1.3 AU (:data:`NEO_PERIHELION_AU`, the
NEO definition of JPL's Center for Near-Earth Object Studies); the others are excluded and counted
(``esail_ocp/data/README.md``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd

from esail_ocp.data.designations import Designation, _clipped, _shown, parse_designation
from esail_ocp.data.table import COLUMNS, Catalogue

__all__ = ["NEO_PERIHELION_AU"]

# How a caller skips malformed records: the readers' keyword, and the flag of the one command that
# passes it on (``esail-ocp reproduce`` reads its catalogue whole, with no such flag).
_SKIP_ADVICE = "pass skip_malformed=True, or --skip-malformed to esail-ocp nea, to skip them"

NEO_PERIHELION_AU = 1.3
"""A near-Earth object has perihelion distance q < 1.3 AU (the JPL/CNEOS NEO definition)."""

# The seven orbital quantities, in the order the internal arrays hold them.
_ELEMENTS = ("epoch", "a", "e", "i", "node", "argp", "M")
_ELEMENT_COLUMNS = ("epoch_mjd", "a_au", "e", "i_deg", "node_deg", "argp_deg", "mean_anomaly_deg")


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


@dataclass(frozen=True)
class _Format:
    """A catalogue format as the validation names it: its name, each element's name in its files, its credit."""

    name: str  # "gtoc5", "mpc" or "sbdb": Catalogue.format
    element_names: tuple[str, ...]  # the file's name of each of the seven elements, in the order of _ELEMENTS
    notice: str  # the credit that goes with the data: Catalogue.notice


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
        return f"{name} = {_shown(raw)} is not a number"
    if math.isnan(value) and not (isinstance(raw, float) or raw.strip().lower() in ("nan", "+nan", "-nan")):
        return f"{name} = {_shown(raw)} is not a number"
    if not math.isfinite(value):
        return f"{name} = {_shown(raw)} is not finite"
    if element == "a" and not value > 0.0:
        return f"{name} = {_shown(raw)} is out of range: must be > 0 AU"
    if element == "e" and not 0.0 <= value < 1.0:
        return f"{name} = {_shown(raw)} is out of range: must be in [0, 1) (a closed orbit)"
    if element == "i" and not 0.0 <= value <= 180.0:
        return f"{name} = {_shown(raw)} is out of range: must be in [0, 180] deg"
    return None


def _empty_rejected() -> pd.DataFrame:
    return pd.DataFrame(
        {
            "location": pd.Series([], dtype="int64"),
            "designation": pd.Series([], dtype=object),
            "reason": pd.Series([], dtype=object),
        }
    )


def _build(rec: _Records, fmt: _Format, source: str, label: str, skip_malformed: bool) -> Catalogue:
    """Validate the extracted records, apply the NEA rule and assemble the Catalogue.

    ``source`` is what the catalogue records as read (a shipped file's name, or the path);
    ``label`` names the file in messages.
    """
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
            why = _value_problem(fmt.element_names[j], rec.values[j][k], float(arrays[j][k]), element)
            if why is not None:
                problems.setdefault(k, why)
                break

    def shown(k: int):
        if parsed[k] is not None:
            return parsed[k].label
        text = rec.designation[k]
        return text if text is None or isinstance(text, str) else _shown(text)

    malformed = list(rec.malformed) + [(rec.location[k], shown(k), why) for k, why in problems.items()]
    malformed.sort(key=lambda r: r[0])
    if malformed and not skip_malformed:
        loc, desig, why = malformed[0]
        text = None if not desig else desig if isinstance(desig, str) else _shown(desig)
        # the designation, unless the reason quotes it already ("cannot parse designation '...'")
        where = (f"line {loc}" if rec.kind == "line" else f"record {loc} (0-based)") + (
            f" ({_clipped(text)})" if text and text not in why and _shown(text) not in why else ""
        )
        raise ValueError(f"{label}: {where}: {why}; {len(malformed)} malformed record(s) in all ({_SKIP_ADVICE})")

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
        format=fmt.name,
        skipped_malformed=len(malformed),
        excluded_not_nea=len(excluded),
        rejected=rejected_df,
        notice=fmt.notice,
        other_designations=other,
    )
