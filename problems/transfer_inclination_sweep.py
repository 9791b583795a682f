"""Minimum flight time against the inclination of a 1 AU circular target, by continuation.

From the 1 AU circle in the ecliptic to a 1 AU circle inclined by i = 2, 4, ..., 30 deg, with
a0 = 1 mm/s^2 and alpha_max = 30 deg: a pure plane change. The first inclination scans the
departure longitudes and keeps its distinct local optima; every next one continues each of them
and keeps the fastest (:func:`esail_ocp.studies.inclination.inclination_sweep`). No paper gives
the curve, so every point is checked by the indirect solution, and the flight time must increase
with the inclination (a larger turn of the orbit normal needs a larger velocity change:
Edelbaum's (pi / 2) v Delta i).

Run: ``python problems/transfer_inclination_sweep.py [figure.png [table.csv]]``; the exit status
is 1 unless every point is confirmed and the curve increases.
"""

from __future__ import annotations

import sys

from esail_ocp.missions.transfer import DEFAULT_DEPARTURE_LONGITUDES_DEG
from esail_ocp.models.esail import Sail
from esail_ocp.studies.inclination import InclinationOptions, InclinationSweep, inclination_sweep

#: The target's inclinations [deg].
INCLINATIONS_DEG = tuple(float(i) for i in range(2, 31, 2))
#: No published curve: each point is checked against the indirect solution.
REFERENCE = None


def setup() -> tuple[tuple, float, float]:
    """The inclinations, a0 [mm/s^2] and alpha_max [deg]."""
    return INCLINATIONS_DEG, 1.0, 30.0


def main(
    figure_path: str | None = None, inclinations_deg=INCLINATIONS_DEG, longitudes_deg=DEFAULT_DEPARTURE_LONGITUDES_DEG
) -> InclinationSweep:
    """Sweep, print the table with its checks, optionally draw; return the sweep."""
    _, a0, alpha_max = setup()
    print(f"Plane change of the 1 AU circle, a0 = {a0:g} mm/s^2, alpha_max = {alpha_max:g} deg")
    options = InclinationOptions(longitudes_deg=longitudes_deg, verbose=True)
    sweep = inclination_sweep(inclinations_deg, Sail(a0, alpha_max), options=options)
    table = sweep.to_dataframe()
    columns = ["inclination_deg", "tf_days", "indirect_tf_days", "relative_difference_tf", "departure_longitude_deg", "start"]
    print(table[columns].to_string(index=False))
    print(f"  every point confirmed by the indirect solution: {sweep.all_confirmed}; increasing: {sweep.increasing}")
    if figure_path:
        plot(sweep, figure_path)
    return sweep


def plot(sweep: InclinationSweep, path: str) -> None:
    """Flight time against inclination, direct and indirect."""
    from esail_ocp.plotting import plot_inclination_sweep, save_figure

    title = f"E-sail plane change of the 1 AU circle, a0 = {sweep.a0_mm_s2:g} mm/s², alpha_max = {sweep.alpha_max_deg:g} deg"
    save_figure(plot_inclination_sweep(sweep.to_dataframe(), title=title), path)


if __name__ == "__main__":
    outcome = main(sys.argv[1] if len(sys.argv) > 1 else None)
    if len(sys.argv) > 2:
        from esail_ocp.io import write_csv

        write_csv(outcome.to_dataframe(), sys.argv[2])
    sys.exit(0 if outcome.success else 1)
