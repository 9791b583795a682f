"""Minimum time along a parameter with several local optima: every solution family carried along.

Longer rendezvous transfers wind more, and the minimum-time problem has several local optima
(families with one, two or three coast arcs and different revolution counts). A plain solve
finds one of them; on Mengali, Quarta & Janhunen 2008, Fig. 13 (r_f in [1.1, 4] AU,
a0 = 0.5 mm/s^2, alpha_max = 30 deg) it is not the fastest between about 2.6 and 3.1 AU. So
:func:`follow_families` keeps each family alive from one target radius to the next:

1. the plain solve of the point, refined (:func:`esail_ocp.direct.refine.refine`);
2. for every family found at the previous point: continuation with that family's switching
   structure imposed (:func:`esail_ocp.direct.refine.continue_refined`), from its trajectory mapped onto
   the new target radius (:func:`scaled_guess`);

each candidate is confirmed by the indirect solver, and the fastest confirmed one is the point's
answer. The result, :class:`FamilyCurve`, holds every candidate.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np
import pandas as pd

from esail_ocp import _validate
from esail_ocp.direct import solve
from esail_ocp.direct.refine import continue_refined, refine
from esail_ocp.direct.refined import RefinedSolution
from esail_ocp.indirect import IndirectSolution, solve_indirect
from esail_ocp.missions import Guess, Rendezvous
from esail_ocp.models.esail import Sail
from esail_ocp.options import RefineOptions

#: Refined direct and indirect flight times must agree to this for a candidate to count (docs/refinement.md).
CONFIRM_REL_TF = 1e-7
#: Families followed at most (the slowest are dropped).
MAX_FAMILIES = 3
#: IPOPT iterations allowed to a continuation candidate: a family that has ceased to exist
#: should fail quickly, not after the default 3000 iterations.
CONTINUATION_MAX_ITER = 400
#: Candidates closer than this (relative flight time) are one optimum found twice.
SAME_OPTIMUM_REL_TF = 1e-6


def scaled_guess(previous: RefinedSolution, rf_au: float) -> Guess:
    """``previous``'s trajectory mapped onto a rendezvous with ``rf_au``.

    The radius is stretched affinely so that r0 stays and r_f moves; the flight time scales by
    the ratio of the missions' flight-time estimates; the polar angle (the revolutions) is kept;
    v_theta keeps its ratio to the local circular speed.

    Parameters
    ----------
    previous : RefinedSolution
        A converged solution of a neighbouring target radius.
    rf_au : float
        The new target radius [AU].

    Returns
    -------
    Guess
    """
    g = previous.as_guess()
    r0, rf_old = previous.mission.r0_au, previous.mission.rf_au
    k = (rf_au - r0) / (rf_old - r0)
    r = r0 + (g.x[0] - r0) * k
    sail = previous.sail
    ratio = Rendezvous(rf_au=rf_au, r0_au=r0).flight_time_estimate(sail) / previous.mission.flight_time_estimate(sail)
    v_theta = g.x[3] * np.sqrt(g.x[0] / r)
    return Guess(tf=g.tf * ratio, s=g.s, x=np.vstack([r, g.x[1], g.x[2] * k / ratio, v_theta]), u=g.u)


@dataclass(frozen=True)
class Candidate:
    """One local optimum tried at one point.

    Attributes
    ----------
    rf_au : float
        Target radius [AU].
    source : str
        ``"plain"`` (the refined plain solve) or ``"continuation of family <k>"``.
    refined : RefinedSolution
    indirect : IndirectSolution or None
        The indirect check, None when the refinement failed.
    seconds : float
        Wall time of the candidate's solves.
    """

    rf_au: float
    source: str
    refined: RefinedSolution
    indirect: IndirectSolution | None
    seconds: float

    @property
    def confirmed(self) -> bool:
        """Refined, and its flight time agrees with the indirect solution to :data:`CONFIRM_REL_TF`."""
        i = self.indirect
        return (
            self.refined.success
            and i is not None
            and i.success
            and abs(self.refined.tf_days - i.tf_days) <= CONFIRM_REL_TF * i.tf_days
        )

    def row(self) -> dict:
        """The candidate as one table row."""
        r, i = self.refined, self.indirect
        ok = r.success
        return {
            "rf_au": self.rf_au,
            "source": self.source,
            "refined_status": r.status,
            "tf_days": r.tf_days,
            "revolutions": float(abs(r.x[1, -1] - r.x[1, 0]) / (2 * math.pi)) if ok else math.nan,
            "coast_arcs": len(r.coast_arcs_days) if ok else None,
            "structure": " | ".join(a.label for a in r.arcs) if ok else "",
            "indirect_status": None if i is None else i.status,
            "tf_indirect_days": None if i is None else i.tf_days,
            "rel_difference": (r.tf_days - i.tf_days) / i.tf_days if ok and i is not None and i.success else math.nan,
            "confirmed": self.confirmed,
            "final_state_error": r.verification.final_state_error if ok else math.nan,
            "seconds": self.seconds,
        }


@dataclass(frozen=True)
class FamilyCurve:
    """Every candidate of every point, and the curve of the fastest confirmed ones.

    Attributes
    ----------
    candidates : tuple of Candidate
        In the order they were solved.
    rf_au : tuple of float
        The target radii [AU], in the order they were solved.
    """

    candidates: tuple[Candidate, ...] = field(repr=False)
    rf_au: tuple[float, ...] = ()

    def best(self) -> dict:
        """r_f -> the fastest confirmed candidate (None where no candidate was confirmed)."""
        out = {}
        for rf in self.rf_au:
            confirmed = [c for c in self.candidates if c.rf_au == rf and c.confirmed]
            out[rf] = min(confirmed, key=lambda c: c.refined.tf_days) if confirmed else None
        return out

    @property
    def monotone(self) -> bool:
        """The fastest confirmed flight time increases with r_f (in whatever order the radii were solved)."""
        best = self.best()
        tf = [best[rf].refined.tf_days for rf in sorted(best) if best[rf] is not None]
        return all(b > a for a, b in zip(tf[:-1], tf[1:]))

    @property
    def success(self) -> bool:
        """Every point has a confirmed candidate, and the curve increases with r_f."""
        return all(c is not None for c in self.best().values()) and self.monotone

    def to_dataframe(self) -> pd.DataFrame:
        """One row per candidate; ``best`` marks the answer of each point."""
        best = {id(c) for c in self.best().values() if c is not None}
        return pd.DataFrame([{**c.row(), "best": id(c) in best} for c in self.candidates])


def _confirm(mission, sail, refined: RefinedSolution):
    if not refined.success:
        return None
    return solve_indirect(mission, sail, refined)


def solve_point(rf_au: float, sail: Sail, families: Sequence[RefinedSolution], r0_au: float = 1.0) -> list[Candidate]:
    """The candidates at one point: the refined plain solve and the continuation of each family.

    Parameters
    ----------
    rf_au : float
        Target radius [AU].
    sail : Sail
    families : sequence of RefinedSolution
        The families to continue, from a neighbouring radius.
    r0_au : float
        Departure radius [AU].

    Returns
    -------
    list of Candidate
        A continuation that lands on an optimum already found is left out.
    """
    mission = Rendezvous(rf_au=rf_au, r0_au=r0_au)
    candidates = []
    t0 = time.perf_counter()
    plain = solve(mission, sail)
    if plain.success:
        refined = refine(plain)
        candidates.append(Candidate(rf_au, "plain", refined, _confirm(mission, sail, refined), time.perf_counter() - t0))
    for k, family in enumerate(families):
        t0 = time.perf_counter()
        refined = continue_refined(
            family,
            mission,
            guess=scaled_guess(family, rf_au),
            options=RefineOptions(tolerance=family.tolerance, ipopt_options={"max_iter": CONTINUATION_MAX_ITER}),
        )
        # a family that merged into one already found needs no second indirect check
        if refined.success and any(
            c.refined.success and abs(c.refined.tf_days - refined.tf_days) <= SAME_OPTIMUM_REL_TF * refined.tf_days
            for c in candidates
        ):
            continue
        candidates.append(
            Candidate(rf_au, f"continuation of family {k}", refined, _confirm(mission, sail, refined), time.perf_counter() - t0)
        )
    return candidates


def follow_families(
    rf_values: Sequence[float],
    sail: Sail,
    *,
    r0_au: float = 1.0,
    max_families: int = MAX_FAMILIES,
    verbose: bool = False,
    progress: bool = False,
) -> FamilyCurve:
    """Minimum-time rendezvous 1 AU -> each of ``rf_values``, every local-optimum family carried along.

    Parameters
    ----------
    rf_values : sequence of float
        Target orbit radii [AU], in the order they are solved (each point continues the
        families of the previous one, so neighbours should be close).
    sail : Sail
    r0_au : float
        Departure orbit radius [AU].
    max_families : int
        Families carried from one point to the next, the fastest confirmed ones.
    verbose : bool
        Print every candidate and each point's answer.
    progress : bool
        A progress bar (tqdm, on stderr) over the radii.

    Returns
    -------
    FamilyCurve
    """
    if not isinstance(sail, Sail):
        raise ValueError(f"sail = {sail!r} is out of range: must be an esail_ocp.Sail")
    if isinstance(rf_values, (str, bytes)) or not hasattr(rf_values, "__iter__"):
        raise ValueError(f"rf_values = {rf_values!r} is out of range: must be a sequence of target radii [AU]")
    rf_values = tuple(rf_values)
    if not rf_values or len(set(rf_values)) != len(rf_values):
        raise ValueError(f"rf_values = {rf_values!r} is out of range: must hold at least one target radius, none twice")
    for rf in rf_values:
        Rendezvous(rf_au=rf, r0_au=r0_au)  # raises ValueError naming a bad radius
    rf_values = tuple(float(rf) for rf in rf_values)
    max_families = _validate.integer_at_least("max_families", max_families, 0)
    bar = None
    if progress:
        from esail_ocp.studies.tasks import progress_bar

        bar = progress_bar(len(rf_values), "reproduce", "r_f")
    families, candidates = [], []
    for rf in rf_values:
        found = solve_point(rf, sail, families, r0_au=r0_au)
        candidates.extend(found)
        good = sorted((c for c in found if c.confirmed), key=lambda c: c.refined.tf_days)
        families = [c.refined for c in good][:max_families]
        if verbose:
            for c in found:
                r = c.row()
                print(
                    f"      {c.source}: refinement {r['refined_status']}, tf {r['tf_days']}, indirect {r['indirect_status']}, "
                    f"{c.seconds:.1f} s",
                    flush=True,
                )
            best = f"{good[0].refined.tf_days:9.3f} days ({good[0].source})" if good else "NO CONFIRMED CANDIDATE"
            others = ", ".join(f"{c.refined.tf_days:.1f}" for c in good[1:])
            print(f"  r_f = {rf:.2f} AU: {best}" + (f"; other families {others}" if others else ""), flush=True)
        if bar is not None:
            bar.update(1)
    if bar is not None:
        bar.close()
    return FamilyCurve(candidates=tuple(candidates), rf_au=rf_values)
