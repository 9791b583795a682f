"""Minimum flight time against target-orbit radius, Mengali, Quarta & Janhunen 2008, Fig. 13.

Circle-to-circle rendezvous from 1 AU to r_f in [1.1, 4] AU with a0 = 0.5 mm/s^2 and
alpha_max = 30 deg (kappa = 7/6). The paper gives the curve only as a figure, so every point is
checked by the indirect (Pontryagin) solution instead, and the curve must increase with r_f.

The problem has several local optima here; :func:`esail_ocp.studies.families.follow_families` carries
every family from one radius to the next and keeps the fastest confirmed one (the same procedure
is ``esail-ocp reproduce fig13``).

Run: ``python problems/rendezvous_fig13.py [figure.png [candidates.csv]]`` (about 4 minutes on
2 cores); the exit status is 1 unless every point is confirmed and the curve increases.
"""

from __future__ import annotations

import sys

from esail_ocp import Sail
from esail_ocp.studies.families import FamilyCurve, follow_families

#: Target radii [AU]: the paper's range in steps of 0.1 AU.
RF_AU = tuple(round(1.1 + 0.1 * k, 1) for k in range(30))
#: No published numbers (Fig. 13 is a plot): each point is checked against the indirect solution.
REFERENCE = None


def setup() -> tuple[tuple, Sail]:
    """The target radii and the sail of Fig. 13."""
    return RF_AU, Sail(a0_mm_s2=0.5, alpha_max_deg=30.0)


def figure_of_merit(result: FamilyCurve) -> float:
    """The flight time to the farthest orbit, days."""
    return float(result.best()[result.rf_au[-1]].refined.tf_days)


def main(figure_path: str | None = None, rf_values=RF_AU) -> FamilyCurve:
    """Solve the curve, print it with its checks, optionally draw it; return the result."""
    rfs, sail = setup()
    print(
        f"Minimum-time rendezvous 1 AU -> r_f, a0 = {sail.a0_mm_s2:g} mm/s^2, alpha_max = {sail.alpha_max_deg:g} deg "
        "(Mengali et al. 2008, Fig. 13)"
    )
    result = follow_families(rf_values, sail, verbose=True)
    best = result.best()
    confirmed = [c for c in best.values() if c is not None]
    if confirmed:
        worst = max(abs(c.row()["rel_difference"]) for c in confirmed)
        print(
            f"  {len(confirmed)} of {len(best)} points confirmed by the indirect solver (largest relative "
            f"difference {worst:.1e}); flight time increasing with r_f: {result.monotone}"
        )
    if figure_path:
        plot(result, figure_path)
    return result


def plot(result: FamilyCurve, path: str) -> None:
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
