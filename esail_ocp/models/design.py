"""An E-sail described by its hardware: tether, voltage and payload, and the sail it makes.

Mengali, Quarta & Janhunen 2008 (MQJ), J. Spacecr. Rockets 45, Eqs. (5)-(13): from the wire
radius, the tether's potential (or the optimal one, V*) and the payload (its mass fraction, or
its mass with the tether length) to every figure of the design, on the mass budget of
:mod:`esail_ocp.models.mass_budget` and the force of :mod:`esail_ocp.models.physics`; and the
:class:`esail_ocp.Sail` or :class:`esail_ocp.HuoSail` it flies as, with the 7/6 thrust law or
the full-physics law of Eq. (1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from esail_ocp import _validate
from esail_ocp.models.mass_budget import (
    GUN_EFFICIENCY,
    MassModel,
    body_mass_per_length_kg_m,
    optimal_voltage_v,
    tether_length_m,
    tether_mass_per_length_kg_m,
)
from esail_ocp.models.physics import FullPhysicsLaw, SolarWind, force_per_length_at, oml_current_per_length_a_m


@dataclass(frozen=True)
class SailDesign:
    """An E-sail described by its hardware, MQJ's mass model (Eqs. 5-13).

    Parameters
    ----------
    wire_radius_um : float
        Radius of each wire of the tether [um]; MQJ fit [5, 30] um.
    voltage_kv : float or "optimal"
        Tether potential [kV], or ``"optimal"`` for V* maximising a0 (MQJ Fig. 4).
    payload_fraction : float, optional
        eta = m_pay / m in [0, 1). Give it, or ``payload_kg`` with ``tether_length_km``.
    payload_kg : float, optional
        Payload mass; with ``payload_fraction`` it fixes the tether length (Eq. 13).
    tether_length_km : float, optional
        Total tether length; with ``payload_kg`` it fixes eta (Eq. 13 solved for eta).
    tethers : int
        Number of tethers the total length is split into (100 in MQJ's example).
    mass : MassModel
        Multi-wire coefficient (4.3 for a four-wire Hoytether), mass-to-power ratio (0.25 kg/W)
        and wire density (4000 kg/m^3), MQJ's values by default.
    wind : SolarWind
        Solar-wind conditions (MQJ's by default).
    """

    wire_radius_um: float
    voltage_kv: float | str = "optimal"
    payload_fraction: float | None = None
    payload_kg: float | None = None
    tether_length_km: float | None = None
    tethers: int = 100
    mass: MassModel = MassModel()
    wind: SolarWind = SolarWind()

    def __post_init__(self) -> None:
        _validate.positive("wire_radius_um", self.wire_radius_um)
        if self.voltage_kv != "optimal":
            _validate.positive("voltage_kv", self.voltage_kv)
        _validate.integer_at_least("tethers", self.tethers, 1)
        if not isinstance(self.mass, MassModel):
            raise ValueError(f"mass = {self.mass!r} is out of range: must be a MassModel")
        if self.payload_fraction is not None:
            _validate.in_range("payload_fraction", self.payload_fraction, 0.0, 1.0, high_open=True)
            if self.tether_length_km is not None:
                raise ValueError(
                    f"tether_length_km = {self.tether_length_km!r} is out of range with payload_fraction given: "
                    "must be None (Eq. (13) then fixes the length from payload_kg)"
                )
        else:
            if self.payload_kg is None or self.tether_length_km is None:
                raise ValueError(
                    f"payload_fraction = None is out of range with payload_kg = {self.payload_kg!r}, tether_length_km = "
                    f"{self.tether_length_km!r}: give payload_fraction, or payload_kg together with tether_length_km"
                )
        if self.payload_kg is not None:
            _validate.positive("payload_kg", self.payload_kg)
            if self.payload_fraction == 0.0:
                raise ValueError(
                    f"payload_fraction = 0.0 is out of range with payload_kg = {self.payload_kg!r}: must be > 0 "
                    "(no payload mass fits in a sail with no payload fraction)"
                )
        if self.tether_length_km is not None:
            _validate.positive("tether_length_km", self.tether_length_km)
        if not isinstance(self.wind, SolarWind):
            raise ValueError(f"wind = {self.wind!r} is out of range: must be a SolarWind")
        # V* once (a numerical maximisation), and every derived figure checked finite
        object.__setattr__(self, "_voltage_v", self._solve_voltage())
        object.__setattr__(self, "_summary", self._compute_summary())

    @property
    def wire_radius_m(self) -> float:
        return self.wire_radius_um * 1e-6

    def _solve_voltage(self) -> float:
        if self.voltage_kv == "optimal":
            return optimal_voltage_v(self.wire_radius_m, self.mass, self.wind)
        return float(self.voltage_kv) * 1e3

    @property
    def voltage_v(self) -> float:
        """The tether potential [V] (V* when ``voltage_kv == "optimal"``)."""
        return self._voltage_v

    def _dry_mass_per_length(self, v: float) -> float:
        """sigma_mb + sigma_mt [kg/m], MQJ Eqs. (6)-(7)."""
        return float(
            body_mass_per_length_kg_m(v, self.wire_radius_m, self.mass, self.wind)
            + tether_mass_per_length_kg_m(self.wire_radius_m, self.mass)
        )

    def _payload_ratio(self) -> float | None:
        """q = m_pay / (dry mass) = eta / (1 - eta) when the payload mass and length are given."""
        if self.payload_fraction is not None:
            return None
        return self.payload_kg / (self._dry_mass_per_length(self.voltage_v) * self.tether_length_km * 1e3)

    @property
    def eta(self) -> float:
        """Payload fraction: given, or from Eq. (13) with the payload mass and tether length."""
        return self._summary["payload_fraction"]

    def summary(self) -> dict:
        """Every figure of the design, mission units, JSON-ready."""
        return dict(self._summary)

    def _compute_summary(self) -> dict:
        v = self.voltage_v
        dry = self._dry_mass_per_length(v)
        q = self._payload_ratio()
        if q is None:
            eta = float(self.payload_fraction)
            sigma_m = dry / (1.0 - eta)  # Eq. (8)
        else:
            # m_pay = eta sigma_m L with sigma_m = dry / (1 - eta): eta = q / (1 + q), sigma_m = dry (1 + q)
            eta, sigma_m = q / (1.0 + q), dry * (1.0 + q)
        force = float(force_per_length_at(1.0, v, self.wire_radius_m, self.wind))  # Eq. (1) at 1 AU
        a0 = force / sigma_m  # Eq. (10)
        if self.tether_length_km is not None:
            length = self.tether_length_km * 1e3
        elif self.payload_kg is not None and eta > 0:
            length = tether_length_m(self.payload_kg, eta, sigma_m)  # Eq. (13)
        else:
            length = None
        current = (
            None
            if length is None
            else self.mass.k_t * float(oml_current_per_length_a_m(v, self.wind.density_m3(), self.wire_radius_m)) * length
        )
        out = {
            "wire_radius_um": self.wire_radius_um,
            "voltage_kv": v / 1e3,
            "payload_fraction": eta,
            "force_per_length_nN_m": force * 1e9,
            "mass_per_length_mg_m": sigma_m * 1e6,
            "a0_mm_s2": a0 * 1e3,
            "total_tether_length_km": None if length is None else length / 1e3,
            "tether_length_each_km": None if length is None else length / 1e3 / self.tethers,
            "total_mass_kg": None if length is None else sigma_m * length,
            "current_ma": None if current is None else current * 1e3,
            "power_w": None if current is None else v * current / GUN_EFFICIENCY,
        }
        bad = {k: x for k, x in out.items() if x is not None and not math.isfinite(x)}
        if bad or not 0.0 <= eta < 1.0 or not out["a0_mm_s2"] > 0.0:
            raise ValueError(
                f"payload_kg = {self.payload_kg!r}, tether_length_km = {self.tether_length_km!r}, payload_fraction = "
                f"{self.payload_fraction!r} are out of range: the design has no finite figures ({bad or {'payload_fraction': eta}})"
            )
        return out

    @property
    def a0_mm_s2(self) -> float:
        """Characteristic acceleration at 1 AU [mm/s^2], MQJ Eq. (10)."""
        return self._summary["a0_mm_s2"]

    def sail(self, alpha_max_deg: float, *, full_physics: bool = False):
        """The :class:`esail_ocp.Sail` of this design: a0 from Eq. (10), the 7/6 law of Eq. (4) or,
        with ``full_physics``, :class:`FullPhysicsLaw` (Eq. 1 with n(r), T_e(r))."""
        from esail_ocp.models.esail import Sail

        law = FullPhysicsLaw(self.voltage_v, self.wire_radius_m, self.wind) if full_physics else None
        return Sail(self.a0_mm_s2, alpha_max_deg, law=law)

    def attitude_sail(self, pitch_max_deg: float | None = None, *, full_physics: bool = False):
        """The :class:`esail_ocp.HuoSail` of this design (the thrust from the sail's attitude, Huo
        et al. 2018).

        Parameters
        ----------
        pitch_max_deg : float, optional
            The sail's pitch limit [deg], in (0, 90]; none by default.
        full_physics : bool
            The thrust law of Eq. (1) with n(r), T_e(r) instead of the 7/6 law, as :meth:`sail`.

        Returns
        -------
        HuoSail
            a_c, its acceleration at zero pitch, is Eq. (10)'s a0: the sail facing the Sun.
        """
        from esail_ocp.models.esail_huo import HuoSail

        law = FullPhysicsLaw(self.voltage_v, self.wire_radius_m, self.wind) if full_physics else None
        return HuoSail(self.a0_mm_s2, pitch_max_deg, law=law)
