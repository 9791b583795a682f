"""E-sail against solar sail on the same mission: Mengali, Quarta & Janhunen 2008, Figs. 12-13.

(:func:`esail_ocp.solve` solves a solar sail, which may feather and has many local optima, from
several first guesses and keeps the fastest converged one:
:func:`esail_ocp.models.by_name.make_sail` builds either propulsion system by name);
:func:`crossover_acceleration` finds, by root finding on the flight-time difference, the
characteristic acceleration beyond which the solar sail is the faster of the two.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import Mapping

from esail_ocp import _validate
from esail_ocp.direct import solve
from esail_ocp.missions import Rendezvous
from esail_ocp.models.by_name import make_sail
from esail_ocp.models.esail import KAPPA_DEFAULT, MAX_A0_MM_S2


@dataclass(frozen=True)
class Crossover:
    """The characteristic acceleration where an E-sail and a solar sail fly a mission equally fast.

    Attributes
    ----------
    a0_mm_s2 : float or None
        The crossover (None when the bracket holds none); beyond it the solar sail is faster.
    tf_days : float or None
        The common flight time there.
    esail_alpha_max_deg, solar_alpha_max_deg : float
        The two sails' cone bounds [deg].
    solar : str
        ``"solar-ideal"`` or ``"solar-optical"``.
    evaluations : tuple of (a0_mm_s2, tf_esail_days, tf_solar_days)
        Every point the root finder tried.
    message : str
        Where the crossover is, or why none was found.

    Examples
    --------
    Returned by :func:`crossover_acceleration`; here the flight times at the bracket's ends are
    given (made up), and the E-sail is the faster at both, so no solve is needed:

    >>> from esail_ocp import CrossoverSearch, Rendezvous, crossover_acceleration
    >>> search = CrossoverSearch(bracket_mm_s2=(0.5, 0.6), known={0.5: (600.0, 650.0), 0.6: (550.0, 590.0)})
    >>> crossing = crossover_acceleration(Rendezvous.to_target("mars"), 20.0, search=search)
    >>> crossing.a0_mm_s2 is None, crossing.message
    (True, 'no crossover in a0 = [0.5, 0.6] mm/s^2: the E-sail is faster at both ends')
    >>> crossing.to_dataframe()["difference_days"].tolist()
    [-50.0, -40.0]
    """

    a0_mm_s2: float | None
    tf_days: float | None
    esail_alpha_max_deg: float
    solar_alpha_max_deg: float
    solar: str
    evaluations: tuple
    message: str

    def to_dataframe(self):
        """One row per evaluation: a0, both flight times and their difference."""
        import pandas as pd

        rows = [{"a0_mm_s2": a, "tf_esail_days": e, "tf_solar_days": s, "difference_days": e - s} for a, e, s in self.evaluations]
        return pd.DataFrame(rows).sort_values("a0_mm_s2").reset_index(drop=True)


#: Where :func:`crossover_acceleration` looks by default, a0 [mm/s^2].
DEFAULT_BRACKET_MM_S2 = (0.3, 3.0)


@dataclass(frozen=True)
class CrossoverSearch:
    """Where and how closely :func:`crossover_acceleration` looks for the crossover.

    Parameters
    ----------
    bracket_mm_s2 : (float, float)
        a0 range [mm/s^2] in which to look, within (0, MAX_A0_MM_S2]; the difference must change sign across it.
    xtol_mm_s2 : float
        Absolute tolerance of the root [mm/s^2], > 0.
    known : mapping, optional
        {a0 [mm/s^2]: (tf_esail_days, tf_solar_days)} already solved for this mission and these
        sails, e.g. by the sweep whose grid interval is the bracket: those points are not solved
        again. The flight times must be finite and positive.

    Examples
    --------
    >>> from esail_ocp import CrossoverSearch
    >>> CrossoverSearch(bracket_mm_s2=(0.5, 0.6)).xtol_mm_s2
    0.001
    >>> CrossoverSearch(bracket_mm_s2=(0.6, 0.5))
    Traceback (most recent call last):
    ...
    ValueError: bracket_mm_s2 = (0.6, 0.5) is out of range: must be (low, high) with 0 < low < high
    """

    bracket_mm_s2: tuple[float, float] = DEFAULT_BRACKET_MM_S2
    xtol_mm_s2: float = 1e-3
    known: Mapping[float, tuple[float, float]] | None = None

    def __post_init__(self) -> None:
        lo, hi = (_validate.positive("bracket_mm_s2", b) for b in self.bracket_mm_s2)
        if not lo < hi:
            raise ValueError(
                f"bracket_mm_s2 = {tuple(self.bracket_mm_s2)!r} is out of range: must be (low, high) with 0 < low < high"
            )
        if hi > MAX_A0_MM_S2:  # every a0 of the bracket must make a sail
            raise ValueError(
                f"bracket_mm_s2 = {tuple(self.bracket_mm_s2)!r} is out of range: high must be <= MAX_A0_MM_S2 = {MAX_A0_MM_S2:g}"
            )
        object.__setattr__(self, "bracket_mm_s2", (lo, hi))
        object.__setattr__(self, "xtol_mm_s2", _validate.positive("xtol_mm_s2", self.xtol_mm_s2))
        known = {}
        for a0, times in dict(self.known or {}).items():
            if not isinstance(times, (tuple, list)) or len(times) != 2:
                raise ValueError(f"known[{a0!r}] = {times!r} is out of range: must be (tf_esail_days, tf_solar_days)")
            tf_e, tf_s = (_validate.positive(f"known[{a0!r}]", tf) for tf in times)
            known[_validate.positive("known a0_mm_s2", a0)] = (tf_e, tf_s)
        object.__setattr__(self, "known", MappingProxyType(known))


def crossover_acceleration(
    mission: Rendezvous,
    esail_alpha_max_deg: float,
    *,
    solar: str = "solar-optical",
    solar_alpha_max_deg: float = 90.0,
    kappa: float = KAPPA_DEFAULT,
    search: CrossoverSearch | None = None,
) -> Crossover:
    """Root of tf_esail(a0) - tf_solar(a0) in ``search.bracket_mm_s2`` (Brent's method, scipy.optimize.brentq).

    Mengali et al. 2008 read 0.55 mm/s^2 (alpha_max = 20 deg) and 1.6 mm/s^2 (30 deg) off their
    Fig. 12 for Earth-Mars, against a solar sail with an optical force model free to orient its
    thrust (hence ``solar_alpha_max_deg = 90``).

    Parameters
    ----------
    mission : Rendezvous
        The circle-to-circle mission both sails fly.
    esail_alpha_max_deg : float
        The E-sail's cone half-angle [deg], in (0, 90).
    solar : str
        ``"solar-ideal"`` or ``"solar-optical"``.
    solar_alpha_max_deg : float
        The solar sail's cone bound [deg], in (0, 90].
    kappa : float
        The E-sail's thrust-law exponent.
    search : CrossoverSearch, optional
        The bracket (default :data:`DEFAULT_BRACKET_MM_S2`), the root's tolerance and the flight
        times already known.

    Returns
    -------
    Crossover
        ``a0_mm_s2`` is None, with the reason in ``message``, when a solve fails or the
        difference has one sign over the bracket.

    Examples
    --------
    Earth-Mars against an optical solar sail (Mengali et al. 2008, Fig. 12: about 0.55 mm/s^2 for
    a 20-deg cone; a dozen solves, skipped here):

    >>> from esail_ocp import Rendezvous, crossover_acceleration
    >>> crossing = crossover_acceleration(Rendezvous.to_target("mars"), 20.0)  # doctest: +SKIP
    >>> round(crossing.a0_mm_s2, 2)  # doctest: +SKIP
    0.55
    """
    from scipy.optimize import brentq

    if not isinstance(mission, Rendezvous):
        raise ValueError(f"mission = {mission!r} is out of range: must be a Rendezvous")
    if solar not in ("solar-ideal", "solar-optical"):
        raise ValueError(f"solar = {solar!r} is not known: must be 'solar-ideal' or 'solar-optical'")
    esail_alpha_max_deg = _validate.in_range("esail_alpha_max_deg", esail_alpha_max_deg, 0.0, 90.0, low_open=True, high_open=True)
    solar_alpha_max_deg = _validate.in_range("solar_alpha_max_deg", solar_alpha_max_deg, 0.0, 90.0, low_open=True)
    search = CrossoverSearch() if search is None else search
    lo, hi = search.bracket_mm_s2
    xtol_mm_s2 = search.xtol_mm_s2
    evaluations: list = []
    seen: dict = {}  # brentq evaluates the bracket's ends again
    for a0, (tf_e, tf_s) in search.known.items():
        evaluations.append((a0, tf_e, tf_s))
        seen[a0] = tf_e - tf_s

    class _Failed(Exception):
        pass

    def difference(a0: float) -> float:
        if a0 in seen:
            return seen[a0]
        e = solve(mission, make_sail("esail", a0, esail_alpha_max_deg, kappa))
        s = solve(mission, make_sail(solar, a0, solar_alpha_max_deg))
        if not (e.success and s.success):
            failed = e if not e.success else s
            raise _Failed(f"the solve at a0 = {a0:.6g} mm/s^2 failed: {failed.status} ({failed.message})")
        evaluations.append((a0, e.tf_days, s.tf_days))
        seen[a0] = e.tf_days - s.tf_days
        return seen[a0]

    common = dict(esail_alpha_max_deg=esail_alpha_max_deg, solar_alpha_max_deg=solar_alpha_max_deg, solar=solar)
    try:
        f_lo, f_hi = difference(lo), difference(hi)
        if f_lo * f_hi > 0:
            faster = "the E-sail" if f_lo < 0 else "the solar sail"
            return Crossover(
                None,
                None,
                evaluations=tuple(evaluations),
                message=(f"no crossover in a0 = [{lo:g}, {hi:g}] mm/s^2: {faster} is faster at both ends"),
                **common,
            )
        root = brentq(difference, lo, hi, xtol=xtol_mm_s2)
    except _Failed as exc:
        return Crossover(None, None, evaluations=tuple(evaluations), message=str(exc), **common)
    tf = next((e for a, e, _ in evaluations if a == root), None)
    return Crossover(
        float(root),
        tf,
        evaluations=tuple(evaluations),
        message=f"crossover at a0 = {root:.4f} mm/s^2 (Brent, xtol {xtol_mm_s2:g})",
        **common,
    )


@dataclass(frozen=True)
class PayloadComparison:
    """Payload mass fractions of an E-sail and a solar sail of the same characteristic acceleration.

    Mengali et al. 2008 (text after Eq. (13)): 72.3 % for an E-sail with r_w = 10 um at
    0.5 mm/s^2 (their Eq. (12)), 45.2 % for a perfectly reflecting square solar sail with a sail
    assembly loading of 10 g/m^2, "a percentage decrease of 37.5 %". The solar sail's mass
    breakdown model (their Ref. 14) is not in the text; :func:`esail_ocp.models.solar_sail.solar_payload_fraction`
    is the simplest model with the same inputs (total loading from a_c, assembly loading given).

    Attributes
    ----------
    a0_mm_s2 : float
        Characteristic acceleration of both sails [mm/s^2].
    rw_um : float
        E-sail wire radius [um].
    sail_loading_g_m2 : float
        Solar sail assembly loading [g/m^2].
    esail_payload_fraction, solar_payload_fraction : float
        Payload mass over spacecraft mass, in [0, 1).

    Examples
    --------
    >>> from esail_ocp import payload_comparison
    >>> round(payload_comparison().relative_decrease, 3)  # Mengali et al. 2008: 37.5 %
    0.375
    """

    a0_mm_s2: float
    rw_um: float
    sail_loading_g_m2: float
    esail_payload_fraction: float
    solar_payload_fraction: float

    @property
    def relative_decrease(self) -> float:
        """(eta_esail - eta_solar) / eta_esail."""
        return (self.esail_payload_fraction - self.solar_payload_fraction) / self.esail_payload_fraction

    def to_dataframe(self):
        """One row: the inputs, both fractions and the decrease."""
        import pandas as pd

        return pd.DataFrame(
            [
                {
                    "a0_mm_s2": self.a0_mm_s2,
                    "rw_um": self.rw_um,
                    "sail_loading_g_m2": self.sail_loading_g_m2,
                    "eta_esail": self.esail_payload_fraction,
                    "eta_solar": self.solar_payload_fraction,
                    "relative_decrease": self.relative_decrease,
                }
            ]
        )


def payload_comparison(a0_mm_s2: float = 0.5, rw_um: float = 10.0, sail_loading_g_m2: float = 10.0) -> PayloadComparison:
    """The paper's payload comparison at ``a0_mm_s2`` (defaults: its 0.5 mm/s^2, 10 um, 10 g/m^2).

    Parameters
    ----------
    a0_mm_s2 : float
        The characteristic acceleration of both sails [mm/s^2].
    rw_um : float
        The E-sail's wire radius [um].
    sail_loading_g_m2 : float
        The solar sail's assembly loading [g/m^2].

    Returns
    -------
    PayloadComparison
        Both payload fractions (Mengali et al. 2008, text after Eq. (13)).

    Examples
    --------
    >>> from esail_ocp import payload_comparison
    >>> comparison = payload_comparison()
    >>> round(comparison.esail_payload_fraction, 3), round(comparison.solar_payload_fraction, 3)  # the paper's 72.3 % and 45.2 %
    (0.723, 0.452)
    """
    from esail_ocp.models.mass_budget import payload_fraction_fit
    from esail_ocp.models.solar_sail import solar_payload_fraction

    return PayloadComparison(
        a0_mm_s2,
        rw_um,
        sail_loading_g_m2,
        payload_fraction_fit(rw_um, a0_mm_s2),
        solar_payload_fraction(a0_mm_s2, sail_loading_g_m2),
    )
