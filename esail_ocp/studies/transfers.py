"""Orbit-to-orbit transfers solved three ways and compared: the three-dimensional table of docs/guide/three_dimensions.md.

:func:`checked_transfer` scans the departure longitudes
(:func:`esail_ocp.direct.transfer.solve_transfer`), refines the fastest start to its switching
structure (:mod:`esail_ocp.direct.refine`) and solves the indirect problem seeded by the refined
solution's costates (:func:`esail_ocp.indirect.solve_indirect`); the plain and the refined flight
times are both compared with that one extremal, and both are re-simulated. :data:`TABLE_CASES` are
the cases of the table of docs/guide/three_dimensions.md: Mars's J2000 mean orbit, a pure 10-deg plane change of the 1 AU
circle and 433 Eros's orbit from the shipped MPC catalogue; :func:`transfer_table` solves them.
"""

from __future__ import annotations

from dataclasses import dataclass

import pandas as pd

from esail_ocp.direct.transfer import departure_longitude_deg, solve_transfer
from esail_ocp.indirect import solve_indirect
from esail_ocp.missions.orbits import KeplerOrbit, body_orbit
from esail_ocp.missions.transfer import DEFAULT_DEPARTURE_LONGITUDES_DEG, OrbitTransfer
from esail_ocp.models.esail import Sail
from esail_ocp.options import RefineOptions, SolveOptions

#: Local-error tolerance of the refinement (canonical): 1e-10, one decade below the default, so
#: that the refined flight times meet the indirect ones to well inside 1e-7 (docs/method.md,
#: section 17: Mars's orbit is 6.9e-8 away at 1e-9, 5e-9 at 1e-10).
TABLE_TOLERANCE = 1e-10


@dataclass(frozen=True)
class CheckedTransfer:
    """A transfer solved by the direct scan, refined, and checked by the indirect solution.

    Attributes
    ----------
    plain : Solution
        The fastest start of the departure scan (``plain.starts`` lists every start).
    refined : RefinedSolution or None
        Its refinement (None if the scan found nothing).
    indirect : IndirectSolution or None
        The extremal seeded by the refined solution (or by the plain one where the refinement
        failed); None if there was nothing to seed it.
    """

    plain: object
    refined: object
    indirect: object

    @property
    def success(self) -> bool:
        """The scan, the refinement and the shooting all converged."""
        return bool(self.plain.success and self.refined is not None and self.refined.success and self.indirect.success)

    def relative_difference(self, solution) -> float | None:
        """(direct - indirect) / indirect flight time of ``solution`` (None where either failed)."""
        if solution is None or not solution.success or self.indirect is None or not self.indirect.success:
            return None
        return (solution.tf_days - self.indirect.tf_days) / self.indirect.tf_days

    def row(self) -> dict:
        """One line of the table of docs/guide/three_dimensions.md."""
        plain, refined, indirect = self.plain, self.refined, self.indirect
        ok = refined is not None and refined.success
        starts = plain.starts
        return {
            "mission": plain.mission.target.name,
            "a0_mm_s2": plain.sail.a0_mm_s2,
            "alpha_max_deg": plain.sail.alpha_max_deg,
            "starts": len(starts),
            "starts_converged": sum(s.status == "optimal" for s in starts),
            "departure_longitude_deg": departure_longitude_deg(plain) if plain.success else None,
            "plain_tf_days": plain.tf_days,
            "refined_tf_days": refined.tf_days if ok else None,
            "indirect_tf_days": indirect.tf_days if indirect is not None and indirect.success else None,
            "rel_plain": self.relative_difference(plain),
            "rel_refined": self.relative_difference(refined),
            "fse_plain": plain.verification.final_state_error if plain.success else None,
            "fse_refined": refined.verification.final_state_error if ok else None,
            "arcs": " | ".join(a.label for a in refined.arcs) if ok else "",
        }

    @property
    def best(self):
        """The refined solution where the refinement converged, else the plain one."""
        return self.refined if self.refined is not None and self.refined.success else self.plain

    def summary(self, title: str) -> str:
        """The starts tried and the three answers with their differences, as printable lines."""
        row = self.row()
        lines = [
            f"{title}, a0 = {row['a0_mm_s2']:g} mm/s^2, alpha_max = {row['alpha_max_deg']:g} deg",
            self.to_dataframe().to_string(index=False),
        ]
        if not self.plain.success:
            return "\n".join(lines + [f"  no start converged: {self.plain.message}"])
        lines.append(
            f"  plain:    tf = {row['plain_tf_days']:.6f} days, departing at {row['departure_longitude_deg']:.2f} deg "
            "from the target's node"
        )
        if row["refined_tf_days"] is not None:
            lines.append(f"  refined:  tf = {row['refined_tf_days']:.7f} days, arcs {row['arcs']}")
        if row["indirect_tf_days"] is not None:
            lines.append(
                f"  indirect: tf = {row['indirect_tf_days']:.7f} days; direct - indirect: {row['rel_plain']:+.1e} plain"
                + (f", {row['rel_refined']:+.1e} refined" if row["rel_refined"] is not None else "")
                + " (relative)"
            )
        fse_refined = "" if row["fse_refined"] is None else f", {row['fse_refined']:.1e} refined"
        lines.append(f"  re-simulated final-state error: {row['fse_plain']:.1e} plain{fse_refined} (canonical)")
        return "\n".join(lines)

    def to_dataframe(self) -> pd.DataFrame:
        """Every start of the scan: held flight time, what it converged to."""
        return pd.DataFrame([s.to_dict() for s in self.plain.starts])


def checked_transfer(mission, sail, *, longitudes_deg=None, tolerance: float = TABLE_TOLERANCE) -> CheckedTransfer:
    """Scan, refine and check one transfer (module docstring).

    Parameters
    ----------
    mission : OrbitTransfer
    sail : Sail
    longitudes_deg : sequence of float, optional
        Departure longitudes of the scan (default 0, 30, ..., 330 deg).
    tolerance : float
        The refinement's local-error tolerance (canonical).

    Returns
    -------
    CheckedTransfer
    """
    longitudes = DEFAULT_DEPARTURE_LONGITUDES_DEG if longitudes_deg is None else longitudes_deg
    refined = solve_transfer(mission, sail, SolveOptions(refine=RefineOptions(tolerance=tolerance)), longitudes_deg=longitudes)
    plain = getattr(refined, "plain", None) or refined  # a scan that found nothing is returned unrefined
    if not plain.success:
        return CheckedTransfer(plain, None, None)
    refined = refined if refined is not plain else None
    seed = refined if refined is not None and refined.success else plain
    return CheckedTransfer(plain, refined, solve_indirect(seed))


#: The table of docs/guide/three_dimensions.md: (mission, sail) factories by name (the catalogue is read when asked).
TABLE_CASES = {
    "Mars J2000": (lambda: OrbitTransfer(body_orbit("mars")), lambda: Sail(0.5, 20.0)),
    "10-deg plane change": (
        lambda: OrbitTransfer(KeplerOrbit(1.0, 0.0, 10.0, name="1 AU circle at 10 deg")),
        lambda: Sail(1.0, 30.0),
    ),
    "433 Eros": (lambda: OrbitTransfer(body_orbit("433 Eros")), lambda: Sail(1.0, 30.0)),
}


def transfer_table(names=tuple(TABLE_CASES), longitudes_deg=None, verbose: bool = False) -> pd.DataFrame:
    """:func:`checked_transfer` of each case of :data:`TABLE_CASES` named, one row each
    (``verbose``: print each case's :meth:`CheckedTransfer.summary`, its starts listed)."""
    unknown = [n for n in names if n not in TABLE_CASES]
    if unknown:
        raise ValueError(f"names = {unknown!r} is out of range: must be among {list(TABLE_CASES)}")
    rows = []
    for name in names:
        mission, sail = (factory() for factory in TABLE_CASES[name])
        checked = checked_transfer(mission, sail, longitudes_deg=longitudes_deg)
        if verbose:
            print(checked.summary(name), flush=True)
        rows.append({"case": name, **checked.row()})
    return pd.DataFrame(rows)


if __name__ == "__main__":  # python -m esail_ocp.studies.transfers: the table of docs/guide/three_dimensions.md
    with pd.option_context("display.width", 250, "display.max_columns", 30):
        print(transfer_table(verbose=True).to_string(index=False))
