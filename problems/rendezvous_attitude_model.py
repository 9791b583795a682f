"""Earth-Mars rendezvous under the E-sail's attitude model (Huo, Mengali & Quarta 2018) at 0.5 mm/s^2.

The thrust follows from the sail plane's orientation (docs/method.md, section 19): at most
a_c = 0.5 mm/s^2 at zero pitch, at most 19.47 deg off the Sun line. Below about 0.6 mm/s^2 the
flight time grows steeply as the transfer winds further round the Sun (0.78 revolutions at
1 mm/s^2, 1.39 at 0.5). The script walks the family down from 1 mm/s^2, each step started from
the last refined solution, refined, and checked by the indirect solution shot from it. At
0.5 mm/s^2 the plain direct solve on its default mesh coasts a second time near 50 days, where
the extremal's switching function comes within 1 % of zero: the refinement removes that coast.
The script draws the thrust angle, the sail's pitch and the switching function of both. No paper
gives these numbers: each step is checked against its own indirect solution.

Run: ``python problems/rendezvous_attitude_model.py [figure.png]``
"""

from __future__ import annotations

import sys

import numpy as np

from esail_ocp import HuoSail, Rendezvous, Solution, solve, solve_indirect
from esail_ocp.direct.refine import refine
from esail_ocp.indirect.costates import costates_from_direct
from esail_ocp.models.polar import PLANAR_POLAR

#: No published value: each step is compared with its indirect solution.
REFERENCE = None
#: a_c [mm/s^2] of the walk from 1 mm/s^2 down to the mission's 0.5.
CONTINUATION_A0_MM_S2 = (1.0, 0.8, 0.65, 0.55, 0.52, 0.5)


def setup(a0_mm_s2: float = 0.5) -> tuple[Rendezvous, HuoSail]:
    """The paper's Earth-Mars rendezvous with the attitude model at a_c = ``a0_mm_s2`` (0.5 mm/s^2)."""
    return Rendezvous.to_target("mars"), HuoSail(a0_mm_s2=a0_mm_s2)


def continued_family(mission: Rendezvous, steps_a0_mm_s2=CONTINUATION_A0_MM_S2) -> list:
    """The family down the a_c steps: at each, the plain direct solve started from the last
    step's refined solution (the first from the mission's own guess), its refinement, and the
    indirect solution shot from the refinement: [(a_c, plain, refined, indirect)]."""
    out, previous = [], None
    for a0 in steps_a0_mm_s2:
        plain = solve(mission, HuoSail(a0), guess=previous)
        if not plain.success:
            out.append((a0, plain, None, None))
            break
        refined = refine(plain)
        indirect = solve_indirect(refined if refined.success else plain)
        out.append((a0, plain, refined, indirect))
        previous = refined if refined.success else plain
    return out


def _with_switching(solution: Solution):
    """The direct solution's table with the switching function of its costate estimate."""
    df = solution.to_dataframe()
    estimate = costates_from_direct(solution)
    mid = np.flatnonzero(~solution.is_node)
    _, _, switching = solution.sail.control_law().control(PLANAR_POLAR.primer(solution.x[:, mid], estimate.lam))
    df["switching_function"] = np.interp(df["t_days"], solution.t_days[mid], switching)
    return df


def _gap(solution, indirect) -> str:
    ok = solution is not None and solution.success and indirect is not None and indirect.success
    return f"{(solution.tf_days - indirect.tf_days) / indirect.tf_days:+.1e}" if ok else "-"


def main(plot_path: str | None = None, steps_a0_mm_s2=CONTINUATION_A0_MM_S2):
    """Walk the family, print it, optionally draw the last step; return the last step's refined
    solution (0.5 mm/s^2 by default)."""
    mission, sail = setup(steps_a0_mm_s2[-1])
    family = continued_family(mission, steps_a0_mm_s2)
    a0, _, refined, indirect = family[-1]
    if refined is None or not refined.success or a0 != sail.a0_mm_s2:
        raise RuntimeError(f"Earth-Mars at {sail.a0_mm_s2:g} mm/s^2: the walk stopped at {a0:g} mm/s^2")
    print(f"Earth-Mars, attitude model, the family from {steps_a0_mm_s2[0]:g} to {sail.a0_mm_s2:g} mm/s^2")
    print("  a_c [mm/s^2]  plain [days]   refined [days]  revolutions  coast arcs [days]     refined - indirect")
    for a_c, p, r, i in family:
        ok = r is not None and r.success
        coasts = ", ".join(f"{s:.1f}-{e:.1f}" for s, e in r.coast_arcs_days) if ok else "-"
        plain = f"{p.tf_days:.4f}" if p.success else p.status
        refined_text = f"{r.tf_days:.4f}" if ok else ("-" if r is None else r.status)
        revolutions = f"{mission.state_model.revolutions(r.x):.3f}" if ok else "-"
        print(f"  {a_c:<12g}  {plain:<13}  {refined_text:<14}  {revolutions:<11}  {coasts:<20}  {_gap(r, i)}")
    default = solve(mission, sail)  # the mission's own first guess, default mesh
    print(
        f"  at {sail.a0_mm_s2:g} mm/s^2 from the mission's own guess on the default mesh: {default.tf_days:.4f} days, "
        f"coast arcs {', '.join(f'{s:.1f}-{e:.1f}' for s, e in default.coast_arcs_days)} "
        f"({_gap(default, indirect)} from the indirect solution)"
    )
    if plot_path:
        plot(default, refined, indirect, plot_path)
    return refined


def plot(default: Solution, refined, indirect, path: str) -> None:
    """Thrust angle, pitch and switching function of the plain default-mesh solve and of the
    refined solution (its switching function the indirect solution's)."""
    from esail_ocp.plotting import plot_attitude_history, save_figure

    histories = []
    if default.success:
        histories.append((f"plain direct, default mesh, {default.tf_days:.2f} days", _with_switching(default)))
    df = refined.to_dataframe()
    if indirect is not None and indirect.success:
        table = indirect.to_dataframe().drop_duplicates("t_days")  # a switch is sampled on both sides
        df["switching_function"] = np.interp(df["t_days"], table["t_days"], table["switching_function"])
    else:
        df["switching_function"] = np.nan
    histories.append((f"refined = indirect, {refined.tf_days:.2f} days", df))
    title = f"Earth-Mars, E-sail attitude model (Huo et al. 2018), a_c = {refined.sail.a0_mm_s2:g} mm/s²"
    save_figure(plot_attitude_history(histories, title=title), path)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
