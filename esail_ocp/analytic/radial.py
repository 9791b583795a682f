"""Purely radial thrust: the missions' minimum accelerations, in closed form.

Mengali, Quarta & Aliasi 2012 ("A graphical approach to electric sail mission design with radial
thrust") answer three missions of an E-sail with outward radial thrust on the energy plane
(:mod:`esail_ocp.analytic.well`: the energy line E~(x) = E~0 + b g(x), the well boundary E~_w(x) and
F = E~ - E~_w, x = log(r / r0)), for any thrust-law exponent kappa, a0 (1 AU / r)^kappa:

* escape (section 3): the energy line must clear the well, so the minimum acceleration is beta*
  (Eqs. (17)-(21)), an infimum; the jettison distance follows from Eqs. (24)-(25);
* reaching a Keplerian orbit of energy E~_k with the sail jettisoned once (sections 4-5), a Sun
  distance (:func:`distance`) or a period ratio (:func:`resonance`): the target orbit has the
  parking orbit's semilatus rectum, so it is the horizontal segment E~ = E~_k between its
  perihelion and aphelion x_a. If x_a <= x_t the cheapest energy line ends on the well at x_a
  (Eqs. (28), (32), (39)); otherwise the slope cannot go below b*, and that value is an infimum,
  approached as the flight time grows without bound (Eqs. (29), (33), (40); docs/method.md,
  section 9);
* how the thrust-on motion behaves for a given beta (section 3.1, :func:`motion`).

The parking orbit is :class:`esail_ocp.analytic.parking.ParkingOrbit`; the flight times are by
quadrature (:mod:`esail_ocp.analytic.flight_times`), the trajectories integrated numerically
(:mod:`esail_ocp.analytic.trajectory`). Everything here is plain numpy/scipy: no CasADi, no plotting.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from fractions import Fraction

import pandas as pd
from scipy.integrate import IntegrationWarning

from esail_ocp import _validate
from esail_ocp.analytic.flight_times import _leg_time
from esail_ocp.analytic.parking import ParkingOrbit
from esail_ocp.analytic.well import (
    V_INF_MAX_KM_S,
    X_MAX,
    Tangency,
    _gap0,
    _kappa,
    _max_ratio,
    _target_energy_vinf,
    _x_for_work,
    aphelion,
    beta_from_slope,
    escape_distance,
    radial_acceleration,
    slope,
    tangency,
    work,
)
from esail_ocp.constants import TU_DAYS, canonical_to_mm_s2, mm_s2_to_canonical
from esail_ocp.models.esail import KAPPA_DEFAULT

#: Largest period ratio accepted (the target's aphelion stays within exp(X_MAX) r0).
RATIO_MAX = 1e6


def parse_ratio(ratio) -> float:
    """A period ratio T_k / T_0 given as a number (1.5) or a string ("3:2", "1.5").

    Raises
    ------
    ValueError
        If ``ratio`` is not a finite positive number or a ``"p:q"`` pair of positive integers.
    """
    if isinstance(ratio, str):
        text = ratio.strip()
        if ":" in text:
            parts = text.split(":")
            try:
                p, q = (int(s) for s in parts)
            except ValueError:
                raise ValueError(f"ratio = {ratio!r} is malformed: must be 'p:q' with positive integers, or a number") from None
            if len(parts) != 2 or p <= 0 or q <= 0:
                raise ValueError(f"ratio = {ratio!r} is out of range: p and q in 'p:q' must be positive integers")
            return p / q
        try:
            value = float(text)
        except ValueError:
            raise ValueError(f"ratio = {ratio!r} is malformed: must be 'p:q' with positive integers, or a number") from None
        return _validate.positive("ratio", value)
    return _validate.positive("ratio", ratio)


def ratio_label(ratio: float) -> str:
    """``"3:2"`` for 1.5, ``"3"`` for 3.0: the closest fraction with a small denominator."""
    frac = Fraction(ratio).limit_denominator(12)
    if abs(float(frac) - ratio) > 1e-9:
        return f"{ratio:g}"
    return f"{frac.numerator}" if frac.denominator == 1 else f"{frac.numerator}:{frac.denominator}"


# -- the three missions ---------------------------------------------------------------------------
@dataclass(frozen=True)
class RadialResult:
    """The analytic answer to a radial-thrust mission: minimum acceleration and jettison point.

    Attributes
    ----------
    mission : str
        ``"escape"``, ``"distance"`` or ``"resonance"``.
    target : dict
        ``{"v_inf_km_s": ...}``, ``{"distance_au": ...}`` or ``{"ratio": ...}``.
    kappa : float
        Thrust-law exponent.
    orbit : ParkingOrbit
        The parking orbit the sail is switched on in.
    reachable : bool
        False when no outward radial thrust reaches the target; ``reason`` says why and the
        figures of merit are None.
    reason : str
        Why the target is unreachable, or how the answer should be read.
    case : str
        The paper's case: ``"a"``, ``"b"``, ``"c (r_a <= r_t)"``, ``"c (r_a > r_t)"`` for a
        distance (section 4), ``"a"``/``"b"`` for a resonance (section 5, Table 1),
        ``"tangency"`` (or ``"asymptotic"``) for an escape; ``"unreachable"``.
    beta_min : float or None
        Minimum dimensionless characteristic acceleration, a0 over mu_sun / (1 AU)^2 (Eq. (5)).
    attained : bool
        True when beta_min is reached in finite time; False when it is an infimum (the energy line
        is tangent to the well, or the target lies beyond r_t): every beta above it works, beta_min
        itself never does.
    jettison_au : float or None
        The earliest Sun distance at which the sail can be jettisoned with the target still reached
        (for an infimum, the limit as beta -> beta_min); None when unreachable, and for an
        ``"asymptotic"`` escape, where the sail must thrust for ever.
    target_energy : float or None
        Dimensionless energy E~ the coast orbit needs (the horizontal segment of Figs. 13 and 16).
    target_apsides_au : tuple or None
        (perihelion, aphelion) of the target Keplerian orbit (Eqs. (35)-(36)), when it is closed.
    tangency : Tangency
        beta*, r_t and E~_t for this parking orbit.
    powered_days, coast_days : float or None
        Thrust-on time to the jettison point and Keplerian coast time to the target, by
        quadrature, when the minimum is attained.

    Examples
    --------
    Reaching 1.524 AU with radial thrust from the 1 AU circle (Mengali et al. 2012, kappa = 1:
    beta = 0.140291, case (a): the sail jettisoned at the target itself):

    >>> from esail_ocp.analytic import radial
    >>> result = radial.distance(1.524, kappa=1.0)
    >>> result.reachable, result.case, round(result.beta_min, 5)
    (True, 'a', 0.14029)
    """

    mission: str
    target: dict
    kappa: float
    orbit: ParkingOrbit
    reachable: bool
    reason: str
    case: str
    beta_min: float | None
    attained: bool
    jettison_au: float | None
    target_energy: float | None
    target_apsides_au: tuple | None
    tangency: Tangency = field(repr=False)
    powered_days: float | None = None
    coast_days: float | None = None

    @property
    def a0_min_mm_s2(self) -> float | None:
        """beta_min in mm/s^2 (Eq. (5) with the IAU mu_sun and AU)."""
        return None if self.beta_min is None else float(canonical_to_mm_s2(self.beta_min))

    @property
    def flight_days(self) -> float | None:
        if self.powered_days is None:
            return None
        return self.powered_days + (self.coast_days or 0.0)

    def to_dict(self) -> dict:
        """JSON-ready summary."""
        tan = self.tangency
        return {
            "mission": self.mission,
            "case": self.case,
            "kappa": self.kappa,
            "parking_orbit": self.orbit.to_dict(),
            **self.target,
            "reachable": self.reachable,
            "reason": self.reason,
            "beta_min": self.beta_min,
            "a0_min_mm_s2": self.a0_min_mm_s2,
            "attained": self.attained,
            "jettison_au": self.jettison_au,
            "target_energy": self.target_energy,
            "target_perihelion_au": None if self.target_apsides_au is None else self.target_apsides_au[0],
            "target_aphelion_au": None if self.target_apsides_au is None else self.target_apsides_au[1],
            "beta_star": tan.beta_star,
            "r_t_au": tan.r_t_au,
            "energy_t": tan.energy_t,
            "powered_days": self.powered_days,
            "coast_days": self.coast_days,
            "flight_days": self.flight_days,
        }

    def to_dataframe(self) -> pd.DataFrame:
        """One row: :meth:`to_dict` with the parking orbit flattened."""
        d = self.to_dict()
        orbit = d.pop("parking_orbit")
        return pd.DataFrame([{**orbit, **d}])


@dataclass(frozen=True)
class _Asked:
    """A mission as asked: its name, target, thrust-law exponent and parking orbit, with that orbit's tangency."""

    mission: str
    target: dict
    kappa: float
    orbit: ParkingOrbit
    tangency: Tangency


def _unreachable(asked: _Asked, reason: str) -> RadialResult:
    return RadialResult(
        asked.mission,
        asked.target,
        asked.kappa,
        asked.orbit,
        False,
        reason,
        "unreachable",
        None,
        False,
        None,
        None,
        None,
        asked.tangency,
    )


def _require_circular(orbit: ParkingOrbit, mission: str) -> None:
    if not orbit.is_circular:
        raise ValueError(
            f"e0 = {orbit.e0!r} is out of range for a {mission} mission: must be 0 (the analysis of "
            "Mengali et al. 2012, sections 4-5, starts from a circular parking orbit; escape accepts any e0)"
        )


def escape(orbit: ParkingOrbit | None = None, kappa: float = KAPPA_DEFAULT, v_inf_km_s: float = 0.0) -> RadialResult:
    """Minimum acceleration to escape from the Sun with the thrust always on (section 3).

    beta_min = beta* (Eqs. (19)-(20), Fig. 7) for any V_inf: the energy line must clear the well,
    after which the energy grows without bound (kappa <= 1). It is an infimum: at beta* the
    spacecraft creeps towards the unstable circular orbit r_t for ever. ``jettison_au`` is the
    distance of Eq. (24) (V_inf = 0) or Eq. (25) in the limit beta -> beta*.
    """
    orbit = orbit or ParkingOrbit()
    kappa = _kappa(kappa)
    v_inf = _validate.in_range("v_inf_km_s", v_inf_km_s, 0.0, V_INF_MAX_KM_S)
    target = {"v_inf_km_s": v_inf}
    tan = tangency(orbit, kappa)
    e_target = _target_energy_vinf(v_inf, orbit)
    b_star = slope(tan.beta_star, orbit, kappa)
    if tan.x_t is None:
        # kappa > 1 and the finite total work decides: b (kappa - 1)^-1 must cover the energy gap
        b_needed = (e_target - orbit.energy0) * (kappa - 1.0)
        beta = beta_from_slope(max(b_needed, b_star), orbit, kappa)
        return RadialResult(
            "escape",
            target,
            kappa,
            orbit,
            True,
            "infimum: the energy reaches the target only as r -> infinity",
            "asymptotic",
            beta,
            False,
            None,
            e_target,
            None,
            tan,
        )
    x_j = _x_for_work((e_target - orbit.energy0) / b_star, kappa)
    if x_j is None:
        b_needed = (e_target - orbit.energy0) * (kappa - 1.0)
        return RadialResult(
            "escape",
            target,
            kappa,
            orbit,
            True,
            "infimum: the finite total thrust work decides; the energy reaches the target only as r -> infinity",
            "asymptotic",
            beta_from_slope(b_needed, orbit, kappa),
            False,
            None,
            e_target,
            None,
            tan,
        )
    return RadialResult(
        "escape",
        target,
        kappa,
        orbit,
        True,
        "infimum: at beta* the spacecraft approaches the unstable circular orbit r_t for ever; any beta above it escapes",
        "tangency",
        tan.beta_star,
        False,
        orbit.r0_au * math.exp(x_j),
        e_target,
        None,
        tan,
    )


def _to_keplerian(asked: _Asked, gap: float, root: float, x_target: float | None, inward: bool) -> RadialResult:
    """Reach the coast orbit (parking angular momentum) whose energy is E~0 + gap, then x_target.

    ``root`` = sqrt(1 + 2 c E~_target), passed in by the caller in a form that keeps its digits for
    targets close to the parking orbit. The cheapest energy line ends on the well at the target's
    aphelion x_a if no slope through the well at a smaller x is steeper (case a, attained);
    otherwise the steepest such slope M (the tangency, beta* in the paper) is an infimum, and the
    line of slope M reaches the target energy at the jettison point (Eqs. (33), (40)).
    """
    mission, target, kappa, orbit, tan = asked.mission, asked.target, asked.kappa, asked.orbit, asked.tangency
    e_target = orbit.energy0 + gap
    # apsides of the target orbit: E~_w(x) = e_target is a quadratic in y = exp(-x) (Eq. (15))
    x_a = -math.log((1.0 - root) / orbit.c)
    apsides = (orbit.r0_au * orbit.c / (1.0 + root), orbit.r0_au * orbit.c / (1.0 - root))
    h_a = gap / float(work(x_a, kappa))
    M, x_m = _max_ratio(orbit, kappa, x_a)
    if x_m == x_a or h_a >= M * (1.0 - 1e-12):
        beta = beta_from_slope(h_a, orbit, kappa)  # Eqs. (28), (32), (39)
        case = "c (r_a <= r_t)" if inward else "a"
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", IntegrationWarning)  # targets within ~1e-6 of r0
            powered = _leg_time(0.0, x_a, h_a, orbit, kappa) * TU_DAYS
            coast = 0.0
            if x_target is not None and x_target < x_a:
                coast = _leg_time(x_target, x_a, 0.0, orbit, 1.0, gap) * TU_DAYS
        return RadialResult(
            mission,
            target,
            kappa,
            orbit,
            True,
            "minimum attained: the energy line ends on the well at the target aphelion",
            case,
            beta,
            True,
            apsides[1],
            e_target,
            apsides,
            tan,
            powered,
            coast,
        )
    x_j = _x_for_work(gap / M, kappa)
    case = "c (r_a > r_t)" if inward else "b"
    if x_j is None:
        return _unreachable(
            asked,
            "the finite total thrust work of the kappa > 1 law cannot supply the target energy",
        )
    return RadialResult(
        mission,
        target,
        kappa,
        orbit,
        True,
        "infimum: the target lies beyond the tangency r_t, so the energy line must clear the well there; every larger beta works, this one never does",
        case,
        beta_from_slope(M, orbit, kappa),
        False,
        orbit.r0_au * math.exp(x_j),
        e_target,
        apsides,
        tan,
    )


def distance(distance_au: float, orbit: ParkingOrbit | None = None, kappa: float = KAPPA_DEFAULT) -> RadialResult:
    """Minimum acceleration to reach the Sun distance R, one jettison allowed (section 4).

    Case a, 0 < log(R / r0) <= x_t: Eq. (28). Case b, beyond r_t: beta* (Eq. (29)), an infimum.
    Case c, r0 / 2 < R < r0: reach the Keplerian orbit with perihelion R (Eqs. (30)-(33)).
    R <= r0 / 2 is unreachable (Eq. (30)): the coast keeps the parking angular momentum, so its
    perihelion p0 / (1 + e) exceeds r0 / 2 for any closed orbit.
    """
    orbit = orbit or ParkingOrbit()
    _require_circular(orbit, "distance")
    kappa = _kappa(kappa)
    R = _validate.sun_distance("distance_au", distance_au)
    target = {"distance_au": R}
    tan = tangency(orbit, kappa)
    r0 = orbit.r0_au
    if abs(R - r0) <= 1e-9 * r0 or R > r0 * math.exp(X_MAX):
        raise ValueError(
            f"distance_au = {distance_au!r} is out of range: must differ from the parking radius {r0:g} AU by more "
            f"than 1e-9 of it, and be at most {r0 * math.exp(X_MAX):.3g} AU"
        )
    asked = _Asked("distance", target, kappa, orbit, tan)
    if R <= 0.5 * r0:
        return _unreachable(
            asked,
            f"unreachable: outward radial thrust keeps the angular momentum, so no coast orbit has its perihelion at or below r0/2 = {0.5 * r0:g} AU (Eq. (30))",
        )
    X = math.log(R / r0)
    gap = -float(_gap0(X, orbit))  # E~_R - E~0, Eq. (27) minus -1/2, kept to full precision
    root = abs(math.expm1(-X))  # sqrt(1 + 2 E~_R) = |1 - exp(-X)| on a circle (c = 1)
    return _to_keplerian(asked, gap, root, X, inward=X < 0)


def resonance(ratio, orbit: ParkingOrbit | None = None, kappa: float = KAPPA_DEFAULT) -> RadialResult:
    """Minimum acceleration to reach the Keplerian orbit of period ratio T_k / T_0 (section 5).

    The target orbit has the parking orbit's semilatus rectum, a_k = ratio^(2/3) r0 (Eq. (37)),
    E~_k = -r0 / (2 a_k) (Eq. (34)). Case a (aphelion within r_t): Eq. (39), jettison at the
    aphelion; case b: beta* (an infimum), jettison at Eq. (40). A ratio <= 1 is unreachable:
    outward thrust only adds energy, and ratio 1 is the parking orbit itself.
    """
    orbit = orbit or ParkingOrbit()
    _require_circular(orbit, "resonance")
    kappa = _kappa(kappa)
    q = parse_ratio(ratio)
    target = {"ratio": q, "ratio_label": ratio_label(q)}
    tan = tangency(orbit, kappa)
    asked = _Asked("resonance", target, kappa, orbit, tan)
    if q <= 1.0 + 1e-9:
        return _unreachable(
            asked,
            f"unreachable: ratio = {q:g} <= 1; outward radial thrust only raises the energy, so the period can only grow (ratio 1 is the parking orbit)",
        )
    if q > RATIO_MAX:
        raise ValueError(f"ratio = {ratio!r} is out of range: must be at most {RATIO_MAX:g}")
    # E~_k = -r0 / (2 a_k) with a_k = ratio^(2/3) r0 (Eqs. (34), (37)); the gap to E~0 = -1/2 and
    # sqrt(1 + 2 E~_k) = e_k (Eq. (38)) written to keep their digits for ratios near 1
    one_minus = -math.expm1(-(2.0 / 3.0) * math.log(q))  # 1 - r0 / a_k
    return _to_keplerian(asked, 0.5 * one_minus, math.sqrt(one_minus), None, inward=False)


def motion(beta: float, orbit: ParkingOrbit | None = None, kappa: float = KAPPA_DEFAULT) -> dict:
    """How the thrust-on motion behaves for a given beta (section 3.1, cases a-c).

    Returns a dict with ``case`` (``"escape"`` beta > beta*, ``"tangent"`` beta = beta*,
    ``"bounded"`` beta < beta*), ``escape_au`` (Eq. (24)), ``aphelion_au`` and
    ``aphelion_accel`` (r'' at the aphelion, canonical, Fig. 4(b)).
    """
    orbit = orbit or ParkingOrbit()
    beta = _validate.positive("beta", beta)
    kappa = _kappa(kappa)
    tan = tangency(orbit, kappa)
    rel = (beta - tan.beta_star) / tan.beta_star
    if abs(rel) < 1e-12:
        return {"case": "tangent", "escape_au": None, "aphelion_au": tan.r_t_au, "aphelion_accel": 0.0}
    if rel > 0:
        return {"case": "escape", "escape_au": escape_distance(beta, orbit, kappa), "aphelion_au": None, "aphelion_accel": None}
    r_a = aphelion(beta, orbit, kappa)
    return {
        "case": "bounded",
        "escape_au": None,
        "aphelion_au": r_a,
        "aphelion_accel": float(radial_acceleration(r_a, beta, orbit, kappa)),
    }


def a0_to_beta(a0_mm_s2: float) -> float:
    """Characteristic acceleration [mm/s^2] to the paper's beta (Eq. (5))."""
    return float(mm_s2_to_canonical(_validate.positive("a0_mm_s2", a0_mm_s2)))
