"""Minimum flight time against target-orbit radius, Mengali, Quarta & Janhunen 2008, Fig. 13.

Circle-to-circle rendezvous from 1 AU to r_f in [1.1, 4] AU with a0 = 0.5 mm/s^2 and
alpha_max = 30 deg (kappa = 7/6). The paper gives the curve only as a figure, so every point is
checked by the indirect (Pontryagin) solution instead, and the curve must increase with r_f.

Longer transfers wind more, and the minimum-time problem has several local optima (families
with one, two or three coast arcs and different revolution counts). A plain solve finds one of
them; between about 2.6 and 3.1 AU it is not the fastest. So every point keeps each family alive:

1. the plain solve of the point, refined (:func:`esail_ocp.refine.refine`);
2. for every family found at the previous point: continuation with that family's switching
   structure imposed (:func:`esail_ocp.refine.continue_refined`), from its trajectory mapped onto
   the new target radius (:func:`scaled_guess`);

each candidate is confirmed by the indirect solver, and the fastest confirmed one is the point's
answer. ``main`` returns a :class:`Fig13Result` with every candidate.

Run: ``python problems/rendezvous_fig13.py [figure.png [candidates.csv]]`` (about 4 minutes on
2 cores); the exit status is 1 unless every point is confirmed and the curve increases.
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from esail_ocp import Guess, Rendezvous, Sail, solve, solve_indirect
from esail_ocp.refine import RefinedSolution, continue_refined, refine

#: Target radii [AU]: the paper's range in steps of 0.1 AU.
RF_AU = tuple(round(1.1 + 0.1 * k, 1) for k in range(30))
#: No published numbers (Fig. 13 is a plot): each point is checked against the indirect solution.
REFERENCE = None
#: Refined direct and indirect flight times must agree to this (issue 6).
CONFIRM_REL_TF = 1e-7
#: Families followed at most (the slowest are dropped).
MAX_FAMILIES = 3
#: IPOPT iterations allowed to a continuation candidate: a family that has ceased to exist
#: should fail quickly, not after the default 3000 iterations.
CONTINUATION_MAX_ITER = 400


def setup() -> tuple[tuple, Sail]:
    """The target radii and the sail of Fig. 13."""
    return RF_AU, Sail(a0_mm_s2=0.5, alpha_max_deg=30.0)


def scaled_guess(previous: RefinedSolution, rf_au: float) -> Guess:
    """``previous``'s trajectory mapped onto a rendezvous with ``rf_au``.

    The radius is stretched affinely so that r0 stays and r_f moves; the flight time scales by
    the ratio of the missions' flight-time estimates; the polar angle (the revolutions) is kept;
    v_theta keeps its ratio to the local circular speed.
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
    """One local optimum tried at one point."""

    rf_au: float
    source: str  # "plain" or "continuation of <family>"
    refined: RefinedSolution
    indirect: object  # IndirectSolution or None
    seconds: float

    @property
    def confirmed(self) -> bool:
        i = self.indirect
        return (
            self.refined.success
            and i is not None
            and i.success
            and abs(self.refined.tf_days - i.tf_days) <= CONFIRM_REL_TF * i.tf_days
        )

    def row(self) -> dict:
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
class Fig13Result:
    """Every candidate of every point, and the curve of the fastest confirmed ones."""

    candidates: tuple = field(repr=False)
    rf_au: tuple = ()

    def best(self) -> dict:
        """r_f -> the fastest confirmed candidate (None where no candidate was confirmed)."""
        out = {}
        for rf in self.rf_au:
            confirmed = [c for c in self.candidates if c.rf_au == rf and c.confirmed]
            out[rf] = min(confirmed, key=lambda c: c.refined.tf_days) if confirmed else None
        return out

    @property
    def monotone(self) -> bool:
        """The fastest confirmed flight time increases with r_f."""
        tf = [c.refined.tf_days for c in self.best().values() if c is not None]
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


def solve_point(rf_au: float, sail: Sail, families: list) -> list:
    """The candidates at one point: the refined plain solve and the continuation of each family."""
    mission = Rendezvous(rf_au=rf_au)
    candidates = []
    t0 = time.perf_counter()
    plain = solve(mission, sail)
    if plain.success:
        refined = refine(plain)
        candidates.append(Candidate(rf_au, "plain", refined, _confirm(mission, sail, refined), time.perf_counter() - t0))
    for k, family in enumerate(families):
        t0 = time.perf_counter()
        refined = continue_refined(family, mission, guess=scaled_guess(family, rf_au),
                                   ipopt_options={"max_iter": CONTINUATION_MAX_ITER})
        # a family that merged into one already found needs no second indirect check
        if refined.success and any(c.refined.success and abs(c.refined.tf_days - refined.tf_days) <= 1e-6 * refined.tf_days
                                   for c in candidates):
            continue
        candidates.append(Candidate(rf_au, f"continuation of family {k}", refined, _confirm(mission, sail, refined),
                                    time.perf_counter() - t0))
    return candidates


def run(rf_values=RF_AU, sail: Sail | None = None, verbose: bool = True) -> Fig13Result:
    """Solve every point in order, carrying the families from one to the next."""
    sail = setup()[1] if sail is None else sail
    families, candidates = [], []
    for rf in rf_values:
        found = solve_point(rf, sail, families)
        candidates.extend(found)
        good = sorted((c for c in found if c.confirmed), key=lambda c: c.refined.tf_days)
        families = [c.refined for c in good][:MAX_FAMILIES]
        if verbose:
            for c in found:
                r = c.row()
                print(f"      {c.source}: refinement {r['refined_status']}, tf {r['tf_days']}, indirect {r['indirect_status']}, "
                      f"{c.seconds:.1f} s", flush=True)
            best = f"{good[0].refined.tf_days:9.3f} days ({good[0].source})" if good else "NO CONFIRMED CANDIDATE"
            others = ", ".join(f"{c.refined.tf_days:.1f}" for c in good[1:])
            print(f"  r_f = {rf:.2f} AU: {best}" + (f"; other families {others}" if others else ""), flush=True)
    return Fig13Result(candidates=tuple(candidates), rf_au=tuple(rf_values))


def figure_of_merit(result: Fig13Result) -> float:
    """The flight time to the farthest orbit, days."""
    return float(result.best()[result.rf_au[-1]].refined.tf_days)


def main(figure_path: str | None = None, rf_values=RF_AU) -> Fig13Result:
    """Solve the curve, print it with its checks, optionally draw it; return the result."""
    rfs, sail = setup()
    print(f"Minimum-time rendezvous 1 AU -> r_f, a0 = {sail.a0_mm_s2:g} mm/s^2, alpha_max = {sail.alpha_max_deg:g} deg "
          "(Mengali et al. 2008, Fig. 13)")
    result = run(rf_values, sail)
    best = result.best()
    confirmed = [c for c in best.values() if c is not None]
    if confirmed:
        worst = max(abs(c.row()["rel_difference"]) for c in confirmed)
        print(f"  {len(confirmed)} of {len(best)} points confirmed by the indirect solver (largest relative "
              f"difference {worst:.1e}); flight time increasing with r_f: {result.monotone}")
    if figure_path:
        plot(result, figure_path)
    return result


def plot(result: Fig13Result, path: str) -> None:
    """Flight time against r_f: every confirmed family, the fastest joined."""
    from esail_ocp.plotting import plot_flight_time_curve, save_figure

    fig = plot_flight_time_curve(result.to_dataframe())
    fig.axes[0].set_title("E-sail, a0 = 0.5 mm/s², alpha_max = 30 deg (Mengali et al. 2008, Fig. 13)", fontsize=10)
    save_figure(fig, path)


if __name__ == "__main__":
    # python problems/rendezvous_fig13.py [figure.png [candidates.csv]]
    outcome = main(sys.argv[1] if len(sys.argv) > 1 else None)
    if len(sys.argv) > 2:
        from esail_ocp.io import write_csv

        write_csv(outcome.to_dataframe(), sys.argv[2])
    sys.exit(0 if outcome.success else 1)
