"""A sweep's grid: its points in snake order, and the problem of each rendezvous point.

What :func:`esail_ocp.studies.sweep.sweep` runs, apart from running it: the command line checks
every point of a grid here (each point's mission and sail are built, so a bad value is refused)
before it loads the solver and starts the sweep.
"""

from __future__ import annotations

from typing import Mapping, Sequence

from esail_ocp.missions.rendezvous import Rendezvous
from esail_ocp.models.by_name import make_sail
from esail_ocp.models.esail import KAPPA_DEFAULT, Sail

#: Parameters understood by :func:`rendezvous_problem`.
RENDEZVOUS_PARAMETERS = ("propulsion", "a0_mm_s2", "alpha_max_deg", "pitch_max_deg", "kappa", "rf_au", "r0_au")


def rendezvous_problem(point: Mapping) -> tuple[Rendezvous, Sail]:
    """(mission, sail) of a rendezvous sweep point; missing parameters take the paper's values.

    ``propulsion`` is ``"esail"`` (default), ``"esail-huo"``, ``"solar-ideal"`` or
    ``"solar-optical"`` (:func:`esail_ocp.models.by_name.make_sail`, whose defaults apply to
    a missing ``alpha_max_deg`` or ``pitch_max_deg``); ``kappa`` is the E-sails' only.
    """
    unknown = sorted(set(point) - set(RENDEZVOUS_PARAMETERS))
    if unknown:
        raise ValueError(f"parameters = {unknown} are not known: must be among {list(RENDEZVOUS_PARAMETERS)}")
    mission = Rendezvous(rf_au=point.get("rf_au", 1.52368), r0_au=point.get("r0_au", 1.0))
    sail = make_sail(
        point.get("propulsion", "esail"),
        point.get("a0_mm_s2", 0.5),
        point.get("alpha_max_deg"),
        kappa=point.get("kappa", KAPPA_DEFAULT),
        pitch_max_deg=point.get("pitch_max_deg"),
    )
    return mission, sail


def snake_order(grid: Mapping[str, Sequence]) -> list[dict]:
    """Every point of the grid, ordered so that consecutive points differ in one parameter by one step.

    The last parameter varies fastest and reverses direction each time an earlier one steps
    (a boustrophedon), so a continuation never jumps across the grid.
    """
    names = list(grid)
    values = [list(grid[n]) for n in names]
    if not names or any(len(v) == 0 for v in values):
        raise ValueError(f"grid = {dict(grid)!r} is out of range: must name at least one parameter, each with values")
    points: list[tuple] = [()]
    for vals in values:
        extended = []
        for k, prefix in enumerate(points):
            extended.extend(prefix + (v,) for v in (vals if k % 2 == 0 else vals[::-1]))
        points = extended
    return [dict(zip(names, p)) for p in points]


def distinct(values: Sequence) -> list:
    """``values`` without repeats (the first of each kept; 1 and 1.0 are one value)."""
    seen, out = set(), []
    for v in values:
        try:
            k = v if isinstance(v, str) else float(v)
        except (TypeError, ValueError):
            k = repr(v)  # refused later, where the point's input is checked
        if k not in seen:
            seen.add(k)
            out.append(v)
    return out


__all__ = ["RENDEZVOUS_PARAMETERS", "distinct", "rendezvous_problem", "snake_order"]
