"""Nodal flyby of near-Earth asteroids with radial thrust: the population study.

Mengali, Quarta & Aliasi 2012, section 6. A spacecraft in the ecliptic, switched on from the
1 AU circle with purely radial thrust, jettisons its E-sail on a Keplerian orbit in period
resonance q = T_k / T_n with the asteroid, and meets the asteroid where its orbit crosses the
ecliptic: at the ascending node, r_asc = a (1 - e^2) / (1 + e cos w), or the descending node,
r_desc = a (1 - e^2) / (1 - e cos w) (Eq. (41)). Per asteroid and q:

* radial thrust keeps the angular momentum, so the coast orbit has the semilatus rectum of the
  parking orbit, p = r0 = 1 AU; its period q T_n fixes a_k = (q T_n / T_0)^(2/3) r0 (Eq. (37)),
  e_k = sqrt(1 - r0 / a_k) (Eq. (38)), r_p and r_a (Eqs. (35)-(36));
* *infeasible* when q T_n <= T_0: outward thrust only raises the energy (the paper's
  "q < T_0 / T_n"; q T_n = T_0 is the parking orbit itself, which meets only a node at exactly
  1 AU, and is counted here as infeasible too);
* *no node in range* when neither node lies in [r_p, r_a];
* otherwise beta_min and the jettison distance r_j are the resonance analysis of section 5
  (:func:`esail_ocp.analytic.radial.resonance`) at the period ratio q T_n / T_0: case a (Eq. (39)) when the
  resonant orbit's aphelion lies within the tangency radius r_t, jettison at the aphelion; case
  b otherwise, beta_min = beta* (an infimum) and r_j from Eq. (40), generalised to any kappa.

*Unreachable* = infeasible + no node in range, as the paper counts them (Fig. 17). The analysis
depends on the asteroid only through a, e and w, so the whole catalogue is one vectorised pass
(:func:`nodal_study`); :func:`nodal_study_per_body` is the same study by a loop over
:func:`esail_ocp.analytic.radial.resonance`, the reference the vectorised pass is tested and benchmarked
against.

Beyond the paper, :func:`esail_ocp.studies.flyby.steered_flyby` solves the minimum-time version
with a steered sail (alpha_max > 0), with the solvers; this module is plain numpy and pandas.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from numbers import Real
from typing import Iterable, Sequence

import numpy as np
import pandas as pd

from esail_ocp import _validate
from esail_ocp.analytic.parking import ParkingOrbit
from esail_ocp.analytic.radial import RATIO_MAX, parse_ratio, ratio_label, resonance
from esail_ocp.analytic.well import tangency, work
from esail_ocp.constants import TU_DAYS, canonical_to_mm_s2
from esail_ocp.data.catalogues import read_catalogue
from esail_ocp.data.table import Catalogue
from esail_ocp.models.esail import KAPPA_DEFAULT

#: Period ratios q T_n / T_0 at or below this are infeasible (as in :func:`esail_ocp.analytic.radial.resonance`).
FEASIBLE_RATIO_MIN = 1.0 + 1e-9
#: Range of the resonance ratio q accepted. With the largest NEA semimajor axes (~320 AU in the
#: MPC file) q T_n / T_0 then stays below radial.RATIO_MAX, where the analysis' range ends; a body
#: that still exceeds it is refused by name (:func:`_evaluate`).
Q_RANGE = (0.01, 100.0)
#: The paper's characteristic accelerations of Table 2 [mm/s^2] (Mengali et al. 2012, Table 2).
TABLE_2_A0_MM_S2 = (0.07, 0.1, 0.2, 0.3, 0.4, 0.5)

#: The study's statuses, in the order the table's ``status`` column is categorised.
STATUSES = ("reachable", "infeasible", "no node in range")

#: Columns of :attr:`NodalStudy.table`, in order.
STUDY_COLUMNS = (
    "designation",
    "q",
    "q_label",
    "a_au",
    "e",
    "argp_deg",
    "period_days",
    "period_ratio",
    "r_asc_au",
    "r_desc_au",
    "a_k_au",
    "e_k",
    "r_p_au",
    "r_a_au",
    "asc_in_range",
    "desc_in_range",
    "status",
    "reachable",
    "case",
    "beta_min",
    "a0_min_mm_s2",
    "attained",
    "jettison_au",
)


def node_distances(a_au, e, argp_deg) -> tuple[np.ndarray, np.ndarray]:
    """Sun distances of the ascending and descending nodes, Mengali et al. 2012, Eq. (41).

    Parameters
    ----------
    a_au, e, argp_deg : array_like
        Semimajor axis [AU], eccentricity (< 1) and argument of perihelion [deg].

    Returns
    -------
    (r_asc_au, r_desc_au) : tuple of ndarray
    """
    a, e = np.asarray(a_au, dtype=float), np.asarray(e, dtype=float)
    p = a * (1.0 - e * e)  # from a and e: never a catalogue's own semilatus rectum
    c = e * np.cos(np.radians(np.asarray(argp_deg, dtype=float)))
    return p / (1.0 + c), p / (1.0 - c)  # cos(pi - w) = -cos(w)


def resonant_orbits(period_ratio) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """a_k, e_k, r_p and r_a of the coast orbit of period ratio T_k / T_0 (r0 = 1 AU), Eqs. (35)-(38).

    Ratios <= 1 give NaN (no closed orbit with p = r0 and a smaller period).
    """
    ratio = np.asarray(period_ratio, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        one_minus = -np.expm1(-(2.0 / 3.0) * np.log(ratio))  # 1 - r0 / a_k, to full precision near 1
        one_minus = np.where(ratio > 1.0, one_minus, np.nan)
        a_k = ratio ** (2.0 / 3.0)
        e_k = np.sqrt(one_minus)
    return np.where(ratio > 1.0, a_k, np.nan), e_k, 1.0 / (1.0 + e_k), 1.0 / (1.0 - e_k)


def parse_q(q) -> float:
    """A resonance ratio q = T_k / T_n, as a number (1.5) or ``"p:q"`` (``"3:2"``).

    Parameters
    ----------
    q : float, int or str
        In [0.01, 100] (:data:`Q_RANGE`).

    Returns
    -------
    float

    Raises
    ------
    ValueError
        Naming q, if it is not a finite number or ``"p:q"`` pair in range.
    """
    low, high = Q_RANGE
    if isinstance(q, Real) and not isinstance(q, bool):
        q = float(q)
    try:
        value = parse_ratio(q)
    except ValueError:
        value = None
    if value is None or not low <= value <= high:
        raise ValueError(f"q = {q!r} is out of range: must be a number or 'p:q' in [{low:g}, {high:g}]")
    return value


def checked_elements(catalogue) -> tuple[pd.DataFrame, Catalogue | None]:
    """The catalogue's elements (designation, a_au, e, argp_deg), checked, and the Catalogue, if any.

    Parameters
    ----------
    catalogue : str, path, Catalogue or pandas.DataFrame
        A catalogue to read (:func:`esail_ocp.data.catalogues.read_catalogue`), one read, or a
        table with ``a_au``, ``e`` and ``argp_deg`` columns (and ``designation``).

    Returns
    -------
    (pandas.DataFrame, Catalogue or None)
        The elements, and the Catalogue they came from (None for a table).
    """
    if isinstance(catalogue, (str, bytes)) or hasattr(catalogue, "__fspath__"):
        catalogue = read_catalogue(catalogue)
    if isinstance(catalogue, Catalogue):
        return catalogue.elements, catalogue
    if isinstance(catalogue, pd.DataFrame):
        missing = [c for c in ("a_au", "e", "argp_deg") if c not in catalogue]
        if missing:
            raise ValueError(f"catalogue is missing columns {missing}: must have a_au, e and argp_deg (and designation)")
        if catalogue.empty:
            raise ValueError("catalogue has no rows: must hold at least one asteroid")
        columns = {}
        for name in ("a_au", "e", "argp_deg"):
            values = pd.to_numeric(catalogue[name], errors="coerce").to_numpy(float)
            bad = ~np.isfinite(values)
            bad |= {"a_au": ~(values > 0), "e": ~((values >= 0) & (values < 1)), "argp_deg": np.zeros_like(bad)}[name]
            if bad.any():
                i = int(np.flatnonzero(bad)[0])
                valid = {"a_au": "a finite number > 0", "e": "a number in [0, 1)", "argp_deg": "a finite number of degrees"}[name]
                raw = catalogue[name].iloc[i]
                raw = raw.item() if isinstance(raw, np.generic) else raw
                raise ValueError(f"catalogue row {i}: {name} = {raw!r} is out of range: must be {valid}")
            columns[name] = values
        return catalogue.assign(**columns), None
    raise ValueError(f"catalogue = {catalogue!r} is out of range: must be a Catalogue, a DataFrame, 'gtoc5', 'mpc' or a path")


def _check_q(q) -> tuple[float, ...]:
    if isinstance(q, (str, Real)):
        values = (q,)
    elif isinstance(q, Iterable):
        values = tuple(q)
    else:
        raise ValueError(f"q = {q!r} is out of range: must be a resonance ratio or a sequence of them")
    if not values:
        raise ValueError(f"q = {q!r} is out of range: must be one or more resonance ratios")
    out = tuple(parse_q(v) for v in values)
    if len(set(out)) != len(out):
        raise ValueError(f"q = {q!r} is out of range: the ratios must be distinct")
    return out


def _check_period_ratios(elements: pd.DataFrame, qs: tuple) -> None:
    """Refuse, by name, a body whose q T_n / T_0 lies beyond the resonance analysis' range."""
    a = elements["a_au"].to_numpy(float)
    k = int(np.argmax(a))
    with np.errstate(over="ignore"):  # an absurd a gives inf, refused just below
        ratio = max(qs) * a[k] ** 1.5
    if not ratio <= RATIO_MAX:
        name = elements["designation"].iloc[k] if "designation" in elements else f"row {k}"
        raise ValueError(
            f"q = {max(qs):g} with {name} (a_au = {a[k]!r}) gives q T_n / T_0 = {ratio:.3g}: out of range, must be at most "
            f"{RATIO_MAX:g} (the resonant orbit's aphelion would leave the analysis' range)"
        )


@dataclass(frozen=True, eq=False)
class NodalStudy:
    """The nodal-flyby study over a catalogue: one row per asteroid and q.

    Attributes
    ----------
    table : pandas.DataFrame
        :data:`STUDY_COLUMNS`: the asteroid's elements and period, its node distances (Eq. (41)),
        the resonant orbit (a_k, e_k, r_p, r_a), which nodes lie in [r_p, r_a], the ``status``
        (one of :data:`STATUSES`), and for the reachable ones the paper's ``case`` (``"a"``/
        ``"b"``), ``beta_min``, ``a0_min_mm_s2`` (beta_min in mm/s^2), ``attained`` (False for an
        infimum, case b) and ``jettison_au``.
    q : tuple of float
        The resonance ratios studied.
    kappa : float
        Thrust-law exponent (7/6 by default; 1 reproduces the paper).
    beta_star, r_t_au : float
        The tangency of the 1 AU circle (Eqs. (19)-(21)) for this kappa; r_t_au is None when the
        supremum is reached only as r -> infinity.
    source : str
        Where the catalogue came from.
    n_bodies, skipped_malformed, excluded_not_nea : int
        NEAs studied, and the records the reader skipped or left out (0 for a DataFrame).
    notice : str
        The credit that goes with the catalogue's data.
    catalogue : Catalogue or None
        The catalogue studied (None for a DataFrame), for :meth:`for_body`.
    """

    table: pd.DataFrame = field(repr=False)
    q: tuple
    kappa: float
    beta_star: float
    r_t_au: float | None
    source: str
    n_bodies: int
    skipped_malformed: int = 0
    excluded_not_nea: int = 0
    notice: str = ""
    catalogue: Catalogue | None = field(default=None, repr=False)

    def to_dataframe(self) -> pd.DataFrame:
        """The table, one row per asteroid and q."""
        return self.table

    def at(self, q) -> pd.DataFrame:
        """The rows of one resonance ratio ``q`` (a number or ``"p:q"``)."""
        value = parse_q(q)
        rows = self.table[np.isclose(self.table["q"], value, rtol=1e-12, atol=0.0)]
        if rows.empty:
            raise ValueError(f"q = {q!r} is not in this study: must be one of {[ratio_label(v) for v in self.q]}")
        return rows

    def for_body(self, body) -> pd.DataFrame:
        """The rows of one body, one per q.

        Parameters
        ----------
        body : str or int
            A designation, by the rule of :mod:`esail_ocp.data.catalogues` (``"433 Eros"``, ``"433"``,
            ``"Eros"``, ``"2002 AT15"``; needs a study of a Catalogue), or the body's 0-based
            position in the catalogue.
        """
        if isinstance(body, str):
            if self.catalogue is None:
                raise ValueError(
                    f"body = {body!r}: a designation needs a study of a Catalogue; give the 0-based position instead"
                )
            body = self.catalogue.elements.index.get_loc(self.catalogue.get(body).name)
        position = _validate.integer_at_least("body", body, 0)
        if position >= self.n_bodies:
            raise ValueError(f"body = {position!r} is out of range: must be a position below the {self.n_bodies} bodies")
        return self.table.iloc[[position + k * self.n_bodies for k in range(len(self.q))]]

    def reachable_with(self, a0_max_mm_s2: float, q) -> int:
        """Asteroids reachable at resonance ``q`` with a0_min <= ``a0_max_mm_s2`` (Table 2).

        For case b, a0_min is an infimum (beta*): any larger a0 works, a0_min itself never does;
        the count includes it, as the paper's "a_earth <= ..." rows do.
        """
        a0 = _validate.positive("a0_max_mm_s2", a0_max_mm_s2)
        rows = self.at(q)
        return int((rows["reachable"] & (rows["a0_min_mm_s2"] <= a0)).sum())

    def counts(self, q, a0_max_mm_s2: Sequence[float] = ()) -> dict:
        """The population's counts at one ``q``: ``infeasible``, ``unreachable`` (infeasible + no
        node in range), ``both_nodes_inside_half_au`` (both nodes below r0 / 2 = 0.5 AU, never
        reachable since r_p > r0 / 2), ``no_node_in_range``, ``reachable``, ``case_b_fraction``
        (the reachable bodies that need beta*), and ``reachable_with_a0``: ``{"a0_max_mm_s2": x,
        "count": n}`` for each x given."""
        rows = self.at(q)
        status = rows["status"]
        infeasible = int((status == "infeasible").sum())
        no_node = int((status == "no node in range").sum())
        half = int(((rows["r_asc_au"] < 0.5) & (rows["r_desc_au"] < 0.5)).sum())
        return {
            "q": float(rows["q"].iloc[0]),
            "q_label": str(rows["q_label"].iloc[0]),
            "infeasible": infeasible,
            "no_node_in_range": no_node,
            "unreachable": infeasible + no_node,
            "unreachable_percent": 100.0 * (infeasible + no_node) / self.n_bodies,
            "both_nodes_inside_half_au": half,
            "reachable": int(rows["reachable"].sum()),
            "case_b_fraction": _case_b_fraction(rows),
            "reachable_with_a0": [
                {"a0_max_mm_s2": float(x), "count": self.reachable_with(x, rows["q"].iloc[0])} for x in a0_max_mm_s2
            ],
        }

    def summary(self, a0_max_mm_s2: Sequence[float] = ()) -> dict:
        """JSON-ready summary: the catalogue's counts and :meth:`counts` for every q."""
        return {
            "catalogue": self.source,
            "kappa": self.kappa,
            "beta_star": self.beta_star,
            "r_t_au": self.r_t_au,
            "n_bodies": self.n_bodies,
            "skipped_malformed": self.skipped_malformed,
            "excluded_not_nea": self.excluded_not_nea,
            "studies": [self.counts(q, a0_max_mm_s2) for q in self.q],
            "notice": self.notice,
        }


def _case_b_fraction(rows: pd.DataFrame) -> float | None:
    """Fraction of the reachable bodies that need beta* (case b, the paper's "beta_min = beta*")."""
    reachable = rows[rows["reachable"]]
    return None if reachable.empty else float((reachable["case"] == "b").mean())


def check_inputs(q, kappa) -> tuple[float, tuple[float, ...]]:
    """The study's kappa and resonance ratios, checked before any catalogue is read.

    Parameters
    ----------
    q : float, str or sequence
        As :func:`nodal_study`.
    kappa : float
        As :func:`nodal_study`.

    Returns
    -------
    (float, tuple of float)
        kappa and the q values.

    Raises
    ------
    ValueError
        Naming ``q`` or ``kappa``, its value and the valid range.

    Examples
    --------
    >>> check_inputs(["1", "3:2"], 1.0)
    (1.0, (1.0, 1.5))
    """
    from esail_ocp.analytic.well import _kappa

    return _kappa(kappa), _check_q(q)


def _prepare(catalogue, q, kappa):
    """The checked inputs of a study: kappa, the q values, the elements, the Catalogue (or None)
    and the tangency of the 1 AU circle for this kappa (computed once per study)."""
    kappa, qs = check_inputs(q, kappa)
    elements, cat = checked_elements(catalogue)
    _check_period_ratios(elements, qs)
    return kappa, qs, elements, cat, tangency(ParkingOrbit(), kappa)


def _evaluate(a: np.ndarray, r_asc: np.ndarray, r_desc: np.ndarray, q: float, kappa: float, tan) -> dict:
    """The study's arrays for one q: the resonant orbit, the node test, status, beta_min and r_j."""
    b_star = tan.beta_star  # the slope b = beta r0^(2 - kappa) is beta itself for r0 = 1 AU
    ratio = q * a**1.5  # q T_n / T_0 with T_0 the period of the 1 AU circle
    a_k, e_k, r_p, r_a = resonant_orbits(ratio)
    feasible = ratio > FEASIBLE_RATIO_MIN
    asc_in = feasible & (r_asc >= r_p) & (r_asc <= r_a)
    desc_in = feasible & (r_desc >= r_p) & (r_desc <= r_a)
    with np.errstate(invalid="ignore", divide="ignore"):
        gap = 0.5 * (1.0 - 1.0 / a_k)  # E~_k - E~0, Eq. (34) with E~0 = -1/2
        x_a = -np.log1p(-e_k)  # log(r_a / r0)
        h_a = gap / work(x_a, kappa)  # slope of the energy line ending on the well at r_a, Eq. (39)
        # h(x) rises to the tangency x_t and falls beyond it (checked against the per-body
        # search of radial.resonance in the tests), so the end on the well is the cheapest
        # line exactly when x_a <= x_t; with no tangency (supremum as r -> infinity) always
        case_a = feasible & (x_a <= (math.inf if tan.x_t is None else tan.x_t))
        # case b: the line of slope beta* reaches E~_k where g(x_j) = gap / beta*, Eq. (40). For
        # kappa > 1 the total work g(inf) = 1 / (kappa - 1) is finite, but beta* >= h(inf) =
        # (kappa - 1) / 2, so beta* g(inf) >= 1/2 > gap for every closed orbit: x_j always exists
        if abs(1.0 - kappa) < 1e-12:
            x_j = gap / b_star
        else:
            x_j = np.log1p((1.0 - kappa) * gap / b_star) / (1.0 - kappa)
    in_range = asc_in | desc_in
    status = np.select([~feasible, ~in_range], STATUSES[1:], default=STATUSES[0])
    return {
        "ratio": ratio,
        "a_k": a_k,
        "e_k": e_k,
        "r_p": r_p,
        "r_a": r_a,
        "asc_in": asc_in,
        "desc_in": desc_in,
        "status": status,
        "case_a": case_a,
        "beta": np.where(case_a, h_a, b_star),
        "jettison": np.where(case_a, r_a, np.exp(x_j)),
    }


def nodal_study(catalogue="gtoc5", q=(1.0, 1.5, 2.0), kappa: float = KAPPA_DEFAULT) -> NodalStudy:
    """The nodal-flyby study of every asteroid of ``catalogue`` at each resonance ratio ``q``.

    Vectorised over the catalogue (one numpy pass per q); the tangency of the 1 AU circle is
    computed once per kappa.

    Parameters
    ----------
    catalogue : Catalogue, DataFrame, or str
        A :class:`esail_ocp.data.table.Catalogue`, a DataFrame with ``a_au``, ``e``, ``argp_deg``
        (and ``designation``), or what :func:`esail_ocp.data.catalogues.read_catalogue` reads:
        ``"gtoc5"``, ``"mpc"`` (the shipped files) or a path.
    q : float, str or sequence
        Resonance ratios q = T_k / T_n, numbers or ``"p:q"``, each in (0, 1000].
    kappa : float
        Thrust-law exponent, in (0, 3]; 7/6 by default, 1 as in the paper.

    Returns
    -------
    NodalStudy
    """
    kappa, qs, elements, cat, tan = _prepare(catalogue, q, kappa)
    a = elements["a_au"].to_numpy(float)
    e = elements["e"].to_numpy(float)
    argp = elements["argp_deg"].to_numpy(float)
    r_asc, r_desc = node_distances(a, e, argp)
    period_days = 2.0 * math.pi * a**1.5 * TU_DAYS
    designation = elements["designation"].to_numpy() if "designation" in elements else np.arange(len(a)).astype(str)
    frames = []
    for qv in qs:
        v = _evaluate(a, r_asc, r_desc, qv, kappa, tan)
        reachable = v["status"] == STATUSES[0]
        frames.append(
            pd.DataFrame(
                {
                    "designation": designation,
                    "q": qv,
                    "q_label": ratio_label(qv),
                    "a_au": a,
                    "e": e,
                    "argp_deg": argp,
                    "period_days": period_days,
                    "period_ratio": v["ratio"],
                    "r_asc_au": r_asc,
                    "r_desc_au": r_desc,
                    "a_k_au": v["a_k"],
                    "e_k": v["e_k"],
                    "r_p_au": v["r_p"],
                    "r_a_au": v["r_a"],
                    "asc_in_range": v["asc_in"],
                    "desc_in_range": v["desc_in"],
                    "status": v["status"],
                    "reachable": reachable,
                    "case": np.where(reachable, np.where(v["case_a"], "a", "b"), None),
                    "beta_min": np.where(reachable, v["beta"], np.nan),
                    "a0_min_mm_s2": np.where(reachable, canonical_to_mm_s2(v["beta"]), np.nan),
                    "attained": reachable & v["case_a"],
                    "jettison_au": np.where(reachable, v["jettison"], np.nan),
                }
            )
        )
    table = pd.concat(frames, ignore_index=True)
    table["status"] = pd.Categorical(table["status"], categories=STATUSES)
    return NodalStudy(
        table=table,
        q=qs,
        kappa=kappa,
        beta_star=float(tan.beta_star),
        r_t_au=tan.r_t_au,
        source=cat.source if cat is not None else "DataFrame",
        n_bodies=len(a),
        skipped_malformed=cat.skipped_malformed if cat is not None else 0,
        excluded_not_nea=cat.excluded_not_nea if cat is not None else 0,
        notice=cat.notice if cat is not None else "",
        catalogue=cat,
    )


def unreachable_counts(
    catalogue="gtoc5", q=tuple(np.round(np.arange(1.0, 10.0001, 0.05), 2)), kappa: float = KAPPA_DEFAULT
) -> pd.DataFrame:
    """Unreachable asteroids against q (Mengali et al. 2012, Fig. 17), without the per-body table.

    Returns
    -------
    pandas.DataFrame
        One row per q: ``q``, ``infeasible``, ``no_node_in_range``, ``unreachable`` (their sum), ``unreachable_percent`` (of the catalogue's NEAs),
        ``both_nodes_inside_half_au`` (the asymptote as q grows: r_p > r0 / 2 for every q),
        ``reachable`` and ``case_b_fraction`` (reachable bodies that need beta*).
    """
    kappa, qs, elements, _, tan = _prepare(catalogue, q, kappa)
    a = elements["a_au"].to_numpy(float)
    r_asc, r_desc = node_distances(a, elements["e"], elements["argp_deg"])
    half = int(np.sum((r_asc < 0.5) & (r_desc < 0.5)))
    rows = []
    for qv in qs:
        v = _evaluate(a, r_asc, r_desc, qv, kappa, tan)
        n = {name: int(np.sum(v["status"] == name)) for name in STATUSES}
        unreachable = len(a) - n["reachable"]
        rows.append(
            {
                "q": qv,
                "infeasible": n["infeasible"],
                "no_node_in_range": n["no node in range"],
                "unreachable": unreachable,
                "unreachable_percent": 100.0 * unreachable / len(a),
                "both_nodes_inside_half_au": half,
                "reachable": n["reachable"],
                "case_b_fraction": float(np.mean(~v["case_a"][v["status"] == STATUSES[0]])) if n["reachable"] else math.nan,
            }
        )
    return pd.DataFrame(rows)


def nodal_study_per_body(catalogue, q=1.0, kappa: float = KAPPA_DEFAULT) -> pd.DataFrame:
    """The same study by a loop over :func:`esail_ocp.analytic.radial.resonance`, one call per asteroid and q.

    The reference that :func:`nodal_study` is checked and benchmarked against: slow (milliseconds
    per body), use it on a few thousand bodies at most.

    Returns
    -------
    pandas.DataFrame
        ``designation``, ``q``, ``status``, ``reachable``, ``case``, ``beta_min``,
        ``a0_min_mm_s2``, ``jettison_au``, ``r_p_au``, ``r_a_au``.
    """
    qs = _check_q(q)
    elements, _ = checked_elements(catalogue)
    _check_period_ratios(elements, qs)
    r_asc, r_desc = node_distances(elements["a_au"], elements["e"], elements["argp_deg"])
    designations = elements["designation"] if "designation" in elements else pd.Series(np.arange(len(elements)).astype(str))
    rows = []
    for qv in qs:
        for k, (a, ra_node, rd_node) in enumerate(zip(elements["a_au"].to_numpy(float), r_asc, r_desc)):
            res = resonance(qv * a**1.5, kappa=kappa)
            row = {
                "designation": designations.iloc[k],
                "q": qv,
                "status": "infeasible",
                "reachable": False,
                "case": None,
                "beta_min": math.nan,
                "a0_min_mm_s2": math.nan,
                "jettison_au": math.nan,
                "r_p_au": math.nan,
                "r_a_au": math.nan,
            }
            if res.target_apsides_au is not None:
                r_p, r_a = res.target_apsides_au
                row.update(r_p_au=r_p, r_a_au=r_a)
                if not (r_p <= ra_node <= r_a or r_p <= rd_node <= r_a):
                    row["status"] = "no node in range"
                else:
                    row.update(
                        status="reachable",
                        reachable=True,
                        case=res.case,
                        beta_min=res.beta_min,
                        a0_min_mm_s2=res.a0_min_mm_s2,
                        jettison_au=res.jettison_au,
                    )
            rows.append(row)
    return pd.DataFrame(rows)
