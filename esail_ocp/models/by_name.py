"""The propulsion models by name, as the command line and the studies' tables name them.

:data:`PROPULSIONS` lists the names and :func:`make_sail` builds the model of one: the E-sail's
cone model (:class:`esail_ocp.models.esail.Sail`; Mengali, Quarta & Janhunen 2008), its attitude
model (:class:`esail_ocp.models.esail_huo.HuoSail`; Huo et al. 2018) and the flat solar sail,
ideal or with the JPL square sail's optics (:class:`esail_ocp.models.solar_sail.SolarSail`). The
module loads no solver, so that the command line checks a sail before it imports one.
"""

from __future__ import annotations

from esail_ocp.models.esail import KAPPA_DEFAULT, Sail
from esail_ocp.models.esail_huo import HuoSail
from esail_ocp.models.solar_sail import IDEAL_OPTICS, JPL_SQUARE_SAIL, SolarSail

#: Names of the propulsion systems (``esail-ocp rendezvous --propulsion``).
PROPULSIONS = ("esail", "esail-huo", "solar-ideal", "solar-optical")


def make_sail(
    propulsion: str,
    a0_mm_s2: float,
    alpha_max_deg: float | None = None,
    kappa: float = KAPPA_DEFAULT,
    pitch_max_deg: float | None = None,
):
    """The sail of ``propulsion``: ``"esail"``, ``"esail-huo"``, ``"solar-ideal"`` or ``"solar-optical"``.

    Parameters
    ----------
    propulsion : str
        ``"esail"`` (the cone model, :class:`esail_ocp.Sail`), ``"esail-huo"`` (the attitude
        model, :class:`esail_ocp.HuoSail`), ``"solar-ideal"`` or ``"solar-optical"`` (a solar
        sail, perfectly reflecting or with the JPL square sail's optics).
    a0_mm_s2 : float
        The E-sail's acceleration at 1 AU (the attitude model's at zero pitch, a_c) or the solar
        sail's characteristic acceleration [mm/s^2].
    alpha_max_deg : float, optional
        The E-sail's thrust cone ([0, 90), 20 when not given); the attitude model's cone is its
        own, so it refuses one (``ValueError``). For a solar sail, the limit on its normal's cone
        angle ([0, 90], 20 when not given).
    kappa : float
        The E-sail models' thrust exponent (a solar sail's thrust falls as 1/r^2).
    pitch_max_deg : float, optional
        The attitude model's pitch limit (none by default); for a solar sail, the same limit as
        ``alpha_max_deg`` by its other name.

    Returns
    -------
    Sail, HuoSail or SolarSail
        The propulsion model.

    Examples
    --------
    >>> from esail_ocp import make_sail
    >>> make_sail("esail", 0.5).alpha_max_deg  # the papers' 20-deg cone by default
    20.0
    >>> type(make_sail("solar-optical", 1.0)).__name__
    'SolarSail'
    >>> make_sail("esail-huo", 1.0, 20.0)
    Traceback (most recent call last):
    ...
    ValueError: alpha_max_deg = 20.0 is out of range for propulsion 'esail-huo': ...
    """
    if propulsion not in PROPULSIONS:
        raise ValueError(f"propulsion = {propulsion!r} is not known: must be one of {list(PROPULSIONS)}")
    if propulsion == "esail-huo":
        if alpha_max_deg is not None:
            raise ValueError(
                f"alpha_max_deg = {alpha_max_deg!r} is out of range for propulsion 'esail-huo': its thrust cone is its own "
                "(asin(1/3) = 19.47 deg at most); give no alpha_max_deg, and limit the sail's pitch with pitch_max_deg"
            )
        return HuoSail(a0_mm_s2, pitch_max_deg, kappa=kappa)
    if propulsion == "esail":
        if pitch_max_deg is not None:
            raise ValueError(
                f"pitch_max_deg = {pitch_max_deg!r} is out of range for propulsion 'esail': the cone model has no pitch; "
                "its thrust cone is alpha_max_deg"
            )
        return Sail(a0_mm_s2, 20.0 if alpha_max_deg is None else alpha_max_deg, kappa=kappa)
    if alpha_max_deg is not None and pitch_max_deg is not None and alpha_max_deg != pitch_max_deg:
        raise ValueError(
            f"alpha_max_deg = {alpha_max_deg!r} and pitch_max_deg = {pitch_max_deg!r} disagree: for a solar sail both name "
            "the limit on its normal's angle from the Sun line; give one"
        )
    limit = next((v for v in (pitch_max_deg, alpha_max_deg) if v is not None), 20.0)
    return SolarSail(a0_mm_s2, limit, IDEAL_OPTICS if propulsion == "solar-ideal" else JPL_SQUARE_SAIL)
