"""E-sail plasma physics: from a charged tether in the solar wind to its thrust per length.

Two sources, SI units throughout (temperatures in eV where the name says so):

* Janhunen & Sandroos 2007 (J&S), Ann. Geophys. 25: the shielded potential of a charged wire
  (Eqs. 2-3), proton stopping distance (Eq. 7), force per unit length (Eq. 8, K = 3.09), OML
  electron current (Eq. 9), trapped-electron density and heating time (Eqs. 11-13), the
  effective radius of an N-wire tether (Appendix A) and the asymptotic radial speed (Eq. 15,
  Appendix C).
* Mengali, Quarta & Janhunen 2008 (MQJ), J. Spacecr. Rockets 45: solar-wind density and
  temperature versus distance (Eqs. 2-3), the force per length (Eq. 1, which is J&S Eq. 8 with
  r0 = 2 Debye lengths written out: 6.18 = 2 K) and its 7/6 approximation (Eq. 4), and the
  thrust law of Eq. (1) with distance (:class:`FullPhysicsLaw`).

The mass budget built on this force (J&S Eqs. 16-19, MQJ Eqs. 5-13) is
:mod:`esail_ocp.models.mass_budget`; a whole design, :mod:`esail_ocp.models.design`.

Physical constants are CODATA (scipy.constants); the papers print rounded values, which is
where some printed numbers differ from the ones computed here (see the tests). This module
imports neither CasADi's Opti nor matplotlib.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np
from scipy import constants as sc

from esail_ocp import _validate
from esail_ocp.constants import ACC_UNIT_M_S2, AU_M

E = sc.e  # elementary charge [C]
M_E = sc.m_e  # electron mass [kg]
M_P = sc.m_p  # proton mass [kg]
EPS0 = sc.epsilon_0  # vacuum permittivity [F/m]

#: J&S Eq. (6)/(8): dimensionless coefficient from their test-particle Monte Carlo runs.
K_FORCE = 3.09


@dataclass(frozen=True)
class SolarWind:
    """Solar-wind conditions at 1 AU and their radial scaling (MQJ Eqs. 2-3).

    Parameters
    ----------
    n_cm3 : float
        Electron density at 1 AU [cm^-3]; 7.3 (MQJ, J&S).
    te_ev : float
        Electron temperature at 1 AU [eV]; 12 (MQJ, J&S).
    v_km_s : float
        Solar-wind speed [km/s], taken constant with distance; 400 (MQJ, J&S).
    """

    n_cm3: float = 7.3
    te_ev: float = 12.0
    v_km_s: float = 400.0

    def __post_init__(self) -> None:
        for name in ("n_cm3", "te_ev", "v_km_s"):
            object.__setattr__(self, name, _validate.positive(name, getattr(self, name)))

    def density_m3(self, r_au=1.0):
        """n(r) = n_earth (1 AU / r)^2 [m^-3], MQJ Eq. (2)."""
        return self.n_cm3 * 1e6 * _positive_array("r_au", r_au) ** -2

    def temperature_ev(self, r_au=1.0):
        """T_e(r) = T_e,earth (1 AU / r)^(1/3) [eV], MQJ Eq. (3)."""
        return self.te_ev * _positive_array("r_au", r_au) ** (-1.0 / 3.0)

    @property
    def v_m_s(self) -> float:
        return self.v_km_s * 1e3

    @property
    def dynamic_pressure_pa(self) -> float:
        """m_p n v^2 at 1 AU (J&S Sect. 1: about 2 nPa)."""
        return M_P * self.density_m3() * self.v_m_s**2


def _positive_array(name: str, value) -> np.ndarray | float:
    """``value`` as float/ndarray if every entry is finite and > 0, else ValueError."""
    arr = np.asarray(value, dtype=float)
    if arr.size == 0 or not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise ValueError(f"{name} = {value!r} is out of range: must be finite and > 0")
    return float(arr) if arr.ndim == 0 else arr


def debye_length_m(n_m3, te_ev):
    """Electron Debye length sqrt(eps0 T_e / (n e^2)) [m]."""
    n = _positive_array("n_m3", n_m3)
    te = _positive_array("te_ev", te_ev)
    return np.sqrt(EPS0 * te * E / (n * E**2))


def sheath_radius_m(n_m3, te_ev):
    """r0 = 2 lambda_De [m], J&S Eq. (3)."""
    return 2.0 * debye_length_m(n_m3, te_ev)


def potential_v(r_m, v0_v, r0_m, rw_m):
    """Shielded wire potential V(r) = V0 ln[1 + (r0/r)^2] / ln[1 + (r0/r_w)^2], J&S Eq. (2)."""
    r = _positive_array("r_m", r_m)
    v0, rw, r0 = _check_wire(v0_v, rw_m, _validate.positive("r0_m", r0_m))
    return v0 * np.log1p((r0 / r) ** 2) / np.log1p((r0 / rw) ** 2)


def _check_wire(v0_v, rw_m, r0_m):
    v0 = _positive_array("v0_v", v0_v)
    rw = _validate.positive("rw_m", rw_m)
    r0 = np.asarray(r0_m, dtype=float)
    if np.any(r0 <= rw):
        raise ValueError(f"rw_m = {rw_m!r} is out of range: must be below the sheath radius r0 = {r0_m!r} m")
    return v0, rw, r0


def stopping_distance_m(v0_v, n_m3, te_ev, v_m_s, rw_m, r0_m=None):
    """Proton stopping distance r_s = r0 / sqrt(exp[m_p v^2 ln(r0/r_w) / (e V0)] - 1), J&S Eq. (7).

    ``r0_m`` overrides the sheath radius of Eq. (3) (J&S's own examples round it to 20 m).
    """
    r0 = sheath_radius_m(n_m3, te_ev) if r0_m is None else _positive_array("r0_m", r0_m)
    v0, rw, r0 = _check_wire(v0_v, rw_m, r0)
    v = _validate.positive("v_m_s", v_m_s)
    exponent = M_P * v**2 / (E * v0) * np.log(r0 / rw)
    _check_exponent(exponent, v0_v)
    return r0 / np.sqrt(np.expm1(exponent))


#: Beyond this exponent in Eqs. (7)-(8) exp() overflows and the force is 0 to double precision.
MAX_EXPONENT = 700.0


def _check_exponent(exponent, v0_v) -> None:
    if np.any(np.asarray(exponent) > MAX_EXPONENT):
        raise ValueError(
            f"v0_v = {v0_v!r} is out of range: too low for the solar-wind protons (exponent "
            f"m_p v^2 ln(r0/r_w) / (e V0) above {MAX_EXPONENT:g}; the sail gives no thrust)"
        )


# Seven parameters (over the package's six): Janhunen & Sandroos 2007, Eq. (8), in its own physical
# quantities, the plasma's given as arrays along the distance, so no 1-AU SolarWind can stand for them.
def force_per_length_n_m(v0_v, n_m3, te_ev, v_m_s, rw_m, k_force: float = K_FORCE, r0_m=None):
    """Thrust per unit tether length dF/dz = K m_p n v^2 r_s [N/m], J&S Eq. (8) = MQJ Eq. (1).

    Parameters
    ----------
    v0_v : float or ndarray
        Wire potential [V].
    n_m3, te_ev : float or ndarray
        Solar-wind electron density [m^-3] and electron temperature [eV].
    v_m_s : float
        Solar-wind speed [m/s].
    rw_m : float
        Wire radius (or effective radius of a multi-wire tether, Appendix A) [m].
    k_force : float
        J&S's coefficient K (3.09); J&S Sect. 5 suggest a factor ~0.6 as the uncertainty.
    r0_m : float, optional
        Sheath radius overriding Eq. (3).
    """
    v = _validate.positive("v_m_s", v_m_s)
    n = _positive_array("n_m3", n_m3)
    k_force = _validate.positive("k_force", k_force)
    return k_force * M_P * n * v**2 * stopping_distance_m(v0_v, n, te_ev, v, rw_m, r0_m)


def oml_current_per_length_a_m(v0_v, n_m3, rw_m):
    """Electron current gathered per unit wire length dI/dz = e n sqrt(2 e V0 / m_e) 2 r_w, J&S Eq. (9).

    (J&S Eq. B2 prints sqrt(e V0 / m_e), a typo: its own v_max = sqrt(2 e V0 / m_e), and only
    the factor 2 reproduces their 4.4 mg/m of Eq. (17).)
    """
    v0 = _positive_array("v0_v", v0_v)
    rw = _validate.positive("rw_m", rw_m)
    n = _positive_array("n_m3", n_m3)
    return E * n * np.sqrt(2.0 * E * v0 / M_E) * 2.0 * rw


def trapped_electron_density_m3(v0_v, n_m3, te_ev, rw_m):
    """Electron density near the wire n_ew = n0 e V0 / (2 T_e ln(r0/r_w)), J&S Eq. (11)."""
    r0 = sheath_radius_m(n_m3, te_ev)
    v0, rw, r0 = _check_wire(v0_v, rw_m, r0)
    return _positive_array("n_m3", n_m3) * v0 / (2.0 * _positive_array("te_ev", te_ev) * np.log(r0 / rw))


def trapped_electrons_per_length(v0_v, n_m3, te_ev, rw_m):
    """dN/dz = n_ew pi r0^2 [1/m], J&S Eq. (12)."""
    r0 = sheath_radius_m(n_m3, te_ev)
    return trapped_electron_density_m3(v0_v, n_m3, te_ev, rw_m) * math.pi * r0**2


def heating_doubling_time_s(v0_v, rw_m, r0_m, eta: float):
    """Time to double the trapped electrons' temperature with heating power eta x gun power.

    tau = (pi/4) (1/eta) (r0^2 / r_w) sqrt(m_e / (2 e V0)) / ln(r0 / r_w), J&S Eq. (13).
    """
    v0, rw, r0 = _check_wire(v0_v, rw_m, _validate.positive("r0_m", r0_m))
    eta = _validate.positive("eta", eta)
    return math.pi / 4.0 / eta * r0**2 / rw * np.sqrt(M_E / (2.0 * E * v0)) / np.log(r0 / rw)


def effective_radius_m(rw_m, spacing_m, wires: int):
    """Effective radius of N parallel wires at mutual distance h: r_w^(1/N) h^(1 - 1/N), J&S Eq. (A7)."""
    rw = _validate.positive("rw_m", rw_m)
    h = _validate.positive("spacing_m", spacing_m)
    n = _validate.integer_at_least("wires", wires, 1)
    if n > 1 and h <= rw:
        raise ValueError(f"spacing_m = {spacing_m!r} is out of range: must exceed rw_m = {rw_m!r}")
    return rw ** (1.0 / n) * h ** (1.0 - 1.0 / n)


def asymptotic_speed_m_s(a0_m_s2, kappa: float = 7.0 / 6.0, r0_m: float = AU_M, g0_m_s2: float = ACC_UNIT_M_S2):
    """Final radial speed of a sail thrusting radially from a circular orbit of radius r0.

    v_f = sqrt((2 a0 / (kappa - 1) - g0) r0), J&S Eq. (15) and Appendix C (12 a0 for kappa = 7/6).

    Raises ``ValueError`` unless the sail actually escapes: Eq. (15) is real for a0 > g0/12, but
    with x = r0/r the energy integral (C3) is 1/2 rdot^2 / r0 = a0 (1 - x^(kappa-1)) / (kappa-1)
    - g0 (1 - x)^2 / 2, which must stay positive for all x in (0, 1): for kappa = 7/6 that needs
    a0 > 0.2274 g0 (about 1.35 mm/s^2 at 1 AU), not J&S's a0 > g0/12.
    """
    a0 = _validate.positive("a0_m_s2", a0_m_s2)
    kappa = _validate.positive("kappa", kappa)
    if kappa <= 1.0:
        raise ValueError(f"kappa = {kappa!r} is out of range: must be > 1 for a finite asymptotic speed")
    r0 = _validate.positive("r0_m", r0_m)
    g0 = _validate.positive("g0_m_s2", g0_m_s2)
    x = np.linspace(0.0, 1.0, 20001)[:-1]
    energy = a0 * (1.0 - x ** (kappa - 1.0)) / (kappa - 1.0) - 0.5 * g0 * (1.0 - x) ** 2
    if np.any(energy[1:] <= 0.0):
        raise ValueError(
            f"a0_m_s2 = {a0_m_s2!r} is out of range: a radially thrusting sail with kappa = {kappa:g} turns "
            f"back before escaping (needs a0 above about {_escape_threshold(kappa) * g0:.4g} m/s^2)"
        )
    return math.sqrt((2.0 * a0 / (kappa - 1.0) - g0) * r0)


def _escape_threshold(kappa: float) -> float:
    """Smallest a0 / g0 for which the radial-thrust energy integral stays positive (bisection)."""
    x = np.linspace(0.0, 1.0, 20001)[1:-1]
    lo, hi = 0.0, 10.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if np.all(mid * (1.0 - x ** (kappa - 1.0)) / (kappa - 1.0) - 0.5 * (1.0 - x) ** 2 > 0):
            hi = mid
        else:
            lo = mid
    return hi


# -- Mengali, Quarta & Janhunen 2008: the force at a Sun distance -----------------------------------


def force_per_length_at(r_au, v0_v, rw_m, wind: SolarWind = SolarWind()):
    """MQJ Eq. (1) with n(r), T_e(r) of Eqs. (2)-(3): thrust per length at Sun distance r.

    Parameters
    ----------
    r_au : float or ndarray
        Sun distance [AU], > 0.
    v0_v : float
        Tether potential [V].
    rw_m : float
        Wire radius [m].
    wind : SolarWind
        Conditions at 1 AU.

    Returns
    -------
    float or ndarray: sigma_F [N/m].
    """
    return force_per_length_n_m(v0_v, wind.density_m3(r_au), wind.temperature_ev(r_au), wind.v_m_s, rw_m)


def force_per_length_approx_at(r_au, v0_v, rw_m, wind: SolarWind = SolarWind()):
    """MQJ Eq. (4) (J&S Eq. 14): sigma_F(1 AU) (1 AU / r)^(7/6), neglecting r inside the logarithm [N/m]."""
    return force_per_length_at(1.0, v0_v, rw_m, wind) * _positive_array("r_au", r_au) ** (-7.0 / 6.0)


@dataclass(frozen=True)
class FullPhysicsLaw:
    """Thrust law a(r) / a0 = sigma_F(r) / sigma_F(1 AU) from MQJ Eq. (1) with Eqs. (2)-(3).

    With n ~ r^-2 and T_e ~ r^-1/3 the sheath radius grows as r0 ~ r^(5/6), so

        ratio(r) = r^(-7/6) sqrt(exp(c L1) - 1) / sqrt(exp(c (L1 + (5/6) ln r)) - 1),

    c = m_p v^2 / (e V), L1 = ln(r0(1 AU) / r_w): the 7/6 law of Eq. (4) times the correction
    from the logarithm that Eq. (4) neglects. Works on floats, numpy arrays and CasADi symbols,
    so it can drive every solver through ``Sail(law=...)``.
    """

    voltage_v: float
    wire_radius_m: float
    wind: SolarWind = SolarWind()

    def __post_init__(self) -> None:
        object.__setattr__(self, "voltage_v", _validate.positive("voltage_v", self.voltage_v))
        object.__setattr__(self, "wire_radius_m", _validate.positive("wire_radius_m", self.wire_radius_m))
        if not isinstance(self.wind, SolarWind):
            raise ValueError(f"wind = {self.wind!r} is out of range: must be a SolarWind")
        r0 = sheath_radius_m(self.wind.density_m3(), self.wind.te_ev)
        _check_wire(self.voltage_v, self.wire_radius_m, r0)
        # Eq. (1) must stay finite out to 100 AU (the solvers' largest distance)
        c = M_P * self.wind.v_m_s**2 / (E * self.voltage_v)
        _check_exponent(c * (math.log(r0 / self.wire_radius_m) + 5.0 / 6.0 * math.log(100.0)), self.voltage_v)

    def ratio(self, r):
        c = M_P * self.wind.v_m_s**2 / (E * self.voltage_v)
        l1 = math.log(float(sheath_radius_m(self.wind.density_m3(), self.wind.te_ev)) / self.wire_radius_m)
        lib = ca if isinstance(r, (ca.SX, ca.MX, ca.DM)) else np
        return r ** (-7.0 / 6.0) * math.sqrt(math.expm1(c * l1)) / lib.sqrt(lib.exp(c * (l1 + 5.0 / 6.0 * lib.log(r))) - 1.0)
