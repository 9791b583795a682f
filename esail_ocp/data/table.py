"""The NEA catalogue as the package holds it: one table of orbital elements, whatever the source file.

Every reader of :mod:`esail_ocp.data.catalogues` returns a :class:`Catalogue`: one row per
near-Earth asteroid with the columns :data:`COLUMNS` (angles in degrees as in the files, the epoch
as MJD = JD - 2400000.5), how many records were skipped or excluded and why, and the credit
``notice`` that must go with the data wherever it is shown or shipped (``esail_ocp/data/README.md``).
Its bodies are found by designation, by the rule of :mod:`esail_ocp.data.designations`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import pandas as pd

from esail_ocp.data.designations import _DesignationIndex, _shown

__all__ = ["COLUMNS", "Catalogue"]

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

    Examples
    --------
    Read by :func:`esail_ocp.data.catalogues.read_catalogue` and the readers beside it:

    >>> from esail_ocp import read_catalogue
    >>> from esail_ocp.data.table import COLUMNS
    >>> cat = read_catalogue("gtoc5")
    >>> tuple(cat.elements.columns) == COLUMNS
    True
    >>> eros = cat.get("433")  # by number, name or designation
    >>> eros["designation"], float(eros["a_au"])  # as the file has it
    ('433 Eros', 1.45815287)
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

    # The designations indexed for queries, built on first use (the frozen instance's __dict__
    # holds the cache).
    @cached_property
    def _designations(self) -> _DesignationIndex:
        return _DesignationIndex(self.elements, self.other_designations)

    def find(self, query: str) -> pd.DataFrame:
        """The rows whose designation matches ``query`` (possibly none).

        The rule (the designation rule of :mod:`esail_ocp.data.designations`): whitespace is
        stripped and collapsed and case is ignored. A query that is a whole provisional or survey designation (``2002 AT15``,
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
        return self.elements[self._designations.find(query)].copy()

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
                f"query = {_shown(query)}: no body of the {self.format} catalogue {self.source!r} matches it "
                "(numbers match '433' or '(433)', provisional designations '2002 AT15', names 'Eros')"
            )
        shown = [f"{d} (epoch MJD {t:g})" for d, t in zip(rows["designation"][:10], rows["epoch_mjd"][:10])]
        more = f", ... ({len(rows) - 10} more)" if len(rows) > 10 else ""
        raise ValueError(
            f"query = {_shown(query)} is ambiguous in the {self.format} catalogue {self.source!r}: "
            f"{len(rows)} bodies match: {', '.join(shown)}{more}"
        )
