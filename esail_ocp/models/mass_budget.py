"""E-sail mass budget: from the tether's force per length to the characteristic acceleration.

SI units throughout, on the force per length of :mod:`esail_ocp.models.physics`:

* Janhunen & Sandroos 2007 (J&S), Ann. Geophys. 25, Sect. 6: the mass budget of a single wire
  (Eqs. 16-19), :func:`wire_budget`.
* Mengali, Quarta & Janhunen 2008 (MQJ), J. Spacecr. Rockets 45: the mass model (Eqs. 5-8, its
  three coefficients one :class:`MassModel`), the acceleration (Eqs. 9-10), the optimal voltage
  and its fit (Eq. 11, Table 1), the optimal acceleration fit (Eq. 12), the tether length
  (Eq. 13) and the electron-gun power estimate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from esail_ocp import _validate
from esail_ocp.constants import ACC_UNIT_M_S2
from esail_ocp.models.physics import (
    K_FORCE,
    SolarWind,
    _positive_array,
    asymptotic_speed_m_s,
    force_per_length_at,
    force_per_length_n_m,
    oml_current_per_length_a_m,
)

#: MQJ Table 1, fit of V* [kV] against r_w [um] (Eq. 11): b0, b1, b2.
V_STAR_FIT_KV = (9.76, 0.2227, -1.319e-3)
#: MQJ Table 1, fit of a_sun (1 - eta) / a0 against r_w [um] (Eq. 12): c0, c1, c2.
A_STAR_FIT = (1.6752e-2, 0.28095, 4.568e-3)
#: MQJ defaults: multi-wire coefficient, mass-to-power ratio [kg/W], wire density [kg/m^3].
K_T_DEFAULT, BETA_DEFAULT, RHO_W_DEFAULT = 4.3, 0.25, 4000.0
#: MQJ: electron-gun efficiency in the solar-panel power estimate.
GUN_EFFICIENCY = 0.9


#: J&S Eq. (16): power per mass of the spacecraft body, 1190 W / 287 kg [W/kg].
BODY_POWER_PER_MASS_W_KG = 1190.0 / 287.0


@dataclass(frozen=True)
class WireBudget:
    """J&S Sect. 6 mass budget per unit length of a single wire, Eqs. (16)-(19) [SI]."""

    force_per_length_n_m: float
    body_mass_per_length_kg_m: float  # Eq. (17): power V0 dI/dz carried at BODY_POWER_PER_MASS
    wire_mass_per_length_kg_m: float  # Eq. (18): pi r_w^2 rho_w
    a0_m_s2: float  # Eq. (19): sail-only acceleration (no payload)

    def final_speed_m_s(self, payload_ratio: float = 0.0, kappa: float = 7.0 / 6.0) -> float:
        """Eq. (15) for a payload mass ``payload_ratio`` times the sail mass (a0 / (1 + ratio))."""
        ratio = _validate.in_range("payload_ratio", payload_ratio, 0.0, 1e6)
        return asymptotic_speed_m_s(self.a0_m_s2 / (1.0 + ratio), kappa)

    def wire_length_m(self, sail_mass_kg: float) -> float:
        """Wire length whose body + wire mass is ``sail_mass_kg``."""
        return _validate.positive("sail_mass_kg", sail_mass_kg) / (
            self.body_mass_per_length_kg_m + self.wire_mass_per_length_kg_m
        )


# Seven parameters (over the package's six): Janhunen & Sandroos 2007, section 6's budget at a voltage,
# in its physical quantities (the wind already grouped) and Eq. (8)'s own two options.
def wire_budget(
    v0_v,
    rw_m,
    wind: SolarWind = SolarWind(),
    rho_w_kg_m3: float = RHO_W_DEFAULT,
    power_per_mass_w_kg: float = BODY_POWER_PER_MASS_W_KG,
    k_force: float = K_FORCE,
    r0_m=None,
) -> WireBudget:
    """J&S Sect. 6: thrust, mass per length and acceleration of a single charged wire at 1 AU.

    Parameters
    ----------
    v0_v : float
        Wire potential [V] (J&S's example: 12 kV).
    rw_m : float
        Wire radius [m].
    wind : SolarWind
    rho_w_kg_m3 : float
        Wire density [kg/m^3].
    power_per_mass_w_kg : float
        Power system specific power, Eq. (16): 1190 W / 287 kg.
    k_force : float
        Coefficient K of Eq. (8); 0.6 K is J&S's pessimistic variant.
    r0_m : float, optional
        Sheath radius overriding Eq. (3) (J&S round it to 20 m).

    Returns
    -------
    WireBudget
    """
    n = wind.density_m3()
    force = float(force_per_length_n_m(v0_v, n, wind.te_ev, wind.v_m_s, rw_m, k_force, r0_m))
    body = float(v0_v * oml_current_per_length_a_m(v0_v, n, rw_m)) / _validate.positive(
        "power_per_mass_w_kg", power_per_mass_w_kg
    )
    wire = math.pi * _validate.positive("rw_m", rw_m) ** 2 * _validate.positive("rho_w_kg_m3", rho_w_kg_m3)
    return WireBudget(force, body, wire, force / (body + wire))


# -- Mengali, Quarta & Janhunen 2008 ----------------------------------------------------------------


@dataclass(frozen=True)
class MassModel:
    """The three coefficients of MQJ's mass model (Eqs. 5-8), MQJ's values by default.

    Parameters
    ----------
    k_t : float
        Multi-wire coefficient, the length of wire per length of tether, > 0; 4.3 for a
        four-wire Hoytether.
    beta_kg_w : float
        Mass-to-power ratio of the power system [kg/W], > 0; 0.25.
    rho_w_kg_m3 : float
        Wire density [kg/m^3], > 0; 4000.

    Examples
    --------
    >>> from esail_ocp.models.mass_budget import MassModel, acceleration_1au_m_s2
    >>> MassModel()
    MassModel(k_t=4.3, beta_kg_w=0.25, rho_w_kg_m3=4000.0)
    >>> heavier = MassModel(rho_w_kg_m3=8000.0)  # a denser wire: a lower a0 at 20 kV, 10 um
    >>> bool(acceleration_1au_m_s2(20e3, 10e-6, 0.0, heavier) < acceleration_1au_m_s2(20e3, 10e-6, 0.0))
    True
    """

    k_t: float = K_T_DEFAULT
    beta_kg_w: float = BETA_DEFAULT
    rho_w_kg_m3: float = RHO_W_DEFAULT

    def __post_init__(self) -> None:
        for name in ("k_t", "beta_kg_w", "rho_w_kg_m3"):
            object.__setattr__(self, name, _validate.positive(name, getattr(self, name)))


def body_mass_per_length_kg_m(v0_v, rw_m, mass: MassModel = MassModel(), wind: SolarWind = SolarWind()):
    """sigma_mb = 2 k_t beta n r_w sqrt(2 e^3 V^3 / m_e) = k_t beta V dI/dz [kg/m], MQJ Eq. (6)."""
    return mass.k_t * mass.beta_kg_w * v0_v * oml_current_per_length_a_m(v0_v, wind.density_m3(), rw_m)


def tether_mass_per_length_kg_m(rw_m, mass: MassModel = MassModel()):
    """sigma_mt = k_t pi rho_w r_w^2 [kg/m], MQJ Eq. (7)."""
    return mass.k_t * math.pi * mass.rho_w_kg_m3 * _validate.positive("rw_m", rw_m) ** 2


def spacecraft_mass_per_length_kg_m(v0_v, rw_m, payload_fraction, mass: MassModel = MassModel(), wind: SolarWind = SolarWind()):
    """sigma_m = (sigma_mb + sigma_mt) / (1 - eta) [kg/m], MQJ Eq. (8)."""
    eta = _validate.in_range("payload_fraction", payload_fraction, 0.0, 1.0, high_open=True)
    return (body_mass_per_length_kg_m(v0_v, rw_m, mass, wind) + tether_mass_per_length_kg_m(rw_m, mass)) / (1.0 - eta)


def acceleration_1au_m_s2(v0_v, rw_m, payload_fraction, mass: MassModel = MassModel(), wind: SolarWind = SolarWind()):
    """Characteristic acceleration a_earth = sigma_F(1 AU) / sigma_m, MQJ Eq. (10).

    Parameters
    ----------
    v0_v : float
        Tether potential [V].
    rw_m : float
        Wire radius [m].
    payload_fraction : float
        eta = m_pay / m in [0, 1).
    mass : MassModel
        Multi-wire coefficient, mass-to-power ratio [kg/W], wire density [kg/m^3].
    wind : SolarWind

    Returns
    -------
    float: a_earth [m/s^2].
    """
    return force_per_length_at(1.0, v0_v, rw_m, wind) / spacecraft_mass_per_length_kg_m(v0_v, rw_m, payload_fraction, mass, wind)


#: Interval searched for V* [kV].
V_STAR_SEARCH_KV = (0.5, 200.0)


def optimal_voltage_v(rw_m, mass: MassModel = MassModel(), wind: SolarWind = SolarWind()) -> float:
    """V* maximising the 1 AU acceleration of Eq. (10) for wire radius r_w (MQJ Fig. 4), found numerically.

    The payload fraction scales Eq. (10) by (1 - eta) only, so V* does not depend on it.

    Parameters
    ----------
    rw_m : float
        Wire radius [m].
    mass : MassModel
        As in :func:`acceleration_1au_m_s2`.
    wind : SolarWind

    Returns
    -------
    float: V* [V].

    Raises
    ------
    ValueError
        If Eq. (10) has no maximum inside ``V_STAR_SEARCH_KV``.
    """
    from scipy.optimize import minimize_scalar  # SciPy's optimiser loads in 0.3 s: only when a design is optimised

    lo, hi = V_STAR_SEARCH_KV
    result = minimize_scalar(
        lambda kv: -acceleration_1au_m_s2(kv * 1e3, rw_m, 0.0, mass, wind),
        bounds=(lo, hi),
        method="bounded",
        options={"xatol": 1e-7},
    )
    kv = float(result.x)
    if not (lo * 1.001 < kv < hi * 0.999) or not math.isfinite(result.fun):
        raise ValueError(
            f"rw_m = {rw_m!r} (with {mass!r}, {wind!r}) is out of "
            f"range: Eq. (10) has no maximum between {lo:g} and {hi:g} kV, so there is no optimal voltage"
        )
    return kv * 1e3


def optimal_voltage_fit_v(rw_um) -> np.ndarray | float:
    """MQJ Eq. (11) with Table 1: V* = b2 r_w^2 + b1 r_w + b0 (r_w in um, fitted on [5, 30] um) [V]."""
    rw = _positive_array("rw_um", rw_um)
    b0, b1, b2 = V_STAR_FIT_KV
    return (b2 * rw**2 + b1 * rw + b0) * 1e3


def optimal_acceleration_fit_m_s2(rw_um, payload_fraction) -> np.ndarray | float:
    """MQJ Eq. (12) with Table 1: a_earth = a_sun (1 - eta) / (c2 r_w^2 + c1 r_w + c0) [m/s^2]."""
    rw = _positive_array("rw_um", rw_um)
    eta = _validate.in_range("payload_fraction", payload_fraction, 0.0, 1.0, high_open=True)
    c0, c1, c2 = A_STAR_FIT
    return ACC_UNIT_M_S2 * (1.0 - eta) / (c2 * rw**2 + c1 * rw + c0)


def payload_fraction_fit(rw_um, a0_mm_s2) -> float:
    """MQJ Eq. (12) solved for eta: the payload mass fraction of an optimal-voltage E-sail.

    eta = 1 - a_earth (c2 r_w^2 + c1 r_w + c0) / a_sun; MQJ quote 72.3 % for r_w = 10 um and
    a_earth = 0.5 mm/s^2. Negative when the wires alone are too heavy for that acceleration.
    """
    rw = float(_positive_array("rw_um", rw_um))
    a0 = _validate.positive("a0_mm_s2", a0_mm_s2) * 1e-3
    c0, c1, c2 = A_STAR_FIT
    return 1.0 - a0 * (c2 * rw**2 + c1 * rw + c0) / ACC_UNIT_M_S2


def tether_length_m(payload_kg, payload_fraction, mass_per_length_kg_m) -> float:
    """Total tether length L = m_pay / (eta sigma_m) [m], MQJ Eq. (13)."""
    m_pay = _validate.positive("payload_kg", payload_kg)
    eta = _validate.in_range("payload_fraction", payload_fraction, 0.0, 1.0, low_open=True, high_open=True)
    return m_pay / (eta * _validate.positive("mass_per_length_kg_m", mass_per_length_kg_m))


def gun_power_w(v0_v, rw_m, total_length_m, k_t=K_T_DEFAULT, efficiency=GUN_EFFICIENCY, wind: SolarWind = SolarWind()) -> float:
    """Solar-panel power to run the electron gun: V I / efficiency with I = k_t (dI/dz) L (MQJ, after Eq. 13)."""
    current = (
        k_t * oml_current_per_length_a_m(v0_v, wind.density_m3(), rw_m) * _validate.positive("total_length_m", total_length_m)
    )
    return v0_v * current / _validate.in_range("efficiency", efficiency, 0.0, 1.0, low_open=True)
