"""Mengali, Quarta & Aliasi 2012's figures, reproduced: radial thrust with the 1/r law (kappa = 1,
as in that paper), Figs. 4, 7, 8 and Table 1 from the closed-form analysis
(:mod:`esail_ocp.analytic.radial`), each checked against the paper's printed numbers; and its
section 6, the near-Earth asteroids (Figs. 17-18, Table 2), built by
:mod:`esail_ocp.studies.figures_nea`. The registry is :mod:`esail_ocp.studies.figures`.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from esail_ocp.studies import figures_nea
from esail_ocp.studies.figures_spec import MQA_2012 as _MQA
from esail_ocp.studies.figures_spec import FigureSpec

#: Mengali, Quarta & Aliasi 2012, Table 1, as printed: T_k/T_0 -> (r_p/r0, r_a/r0,
#: beta_min r0/r_earth, r_j/r0, case). Drawn beside the package's values.
TABLE_1_PUBLISHED = {
    "2": (0.6218, 2.5530, 0.1974, 2.5530, "a"),
    "3": (0.5812, 3.5790, 0.2036, 3.5786, "b"),
    "4": (0.5629, 4.4768, 0.2036, 4.3972, "b"),
    "5": (0.5521, 5.2959, 0.2036, 5.0313, "b"),
    "6": (0.5450, 6.0589, 0.2036, 5.5388, "b"),
    "7": (0.5398, 6.7788, 0.2036, 5.9560, "b"),
    "8": (0.5359, 7.4641, 0.2036, 6.3063, "b"),
    "9": (0.5328, 8.1207, 0.2036, 6.6056, "b"),
    "10": (0.5303, 8.7529, 0.2036, 6.8648, "b"),
    "3:2": (0.6726, 1.9481, 0.1776, 1.9481, "a"),
    "5:2": (0.5966, 3.0874, 0.2027, 3.0874, "a"),
    "7:2": (0.5706, 4.0398, 0.2036, 4.0159, "b"),
    "9:2": (0.5569, 4.8945, 0.2036, 4.7330, "b"),
    "4:3": (0.7053, 1.7175, 0.1613, 1.7175, "a"),
    "5:3": (0.6505, 2.1609, 0.1873, 2.1609, "a"),
    "7:3": (0.6035, 2.9149, 0.2017, 2.9149, "a"),
    "10:3": (0.5738, 3.8891, 0.2036, 3.8769, "b"),
}
#: Table 1 prints four decimals: half a unit of the last digit, and a little for rounding.
TABLE_1_TOLERANCE = 5.1e-5


def _mqa_fig4_table(p, execution):
    from esail_ocp.analytic import parking, radial, well

    orbit, kappa = parking.ParkingOrbit(), float(p["kappa"])
    b_star = well.tangency(orbit, kappa).beta_star
    rows = []
    for f in p["beta_fraction"]:
        m = radial.motion(float(f) * b_star, orbit, kappa)
        rows.append(
            {
                "kappa": kappa,
                "beta": float(f) * b_star,
                "beta_over_beta_star": float(f),
                "aphelion_r0": m["aphelion_au"],
                "aphelion_accel": m["aphelion_accel"],
            }
        )
    table = pd.DataFrame(rows)
    r_a = well.aphelion(0.9 * b_star, orbit, kappa)
    ok = bool(table["aphelion_r0"].notna().all() and (table["aphelion_accel"] < 0).all())
    return (
        table,
        ok,
        (
            f"beta* = {b_star:.6f} (paper, kappa = 1: 0.203632); r_a at 0.9 beta* = {r_a:.4f} r0 "
            f"(paper: about 2.06); r'' at r_a negative throughout: {ok}"
        ),
    )


def _draw_mqa_fig4(table, p):
    from esail_ocp.plotting import plot_aphelion_curves

    return plot_aphelion_curves(
        table, title=f"Mengali et al. 2012, Fig. 4: circular parking orbit, beta < beta*, kappa = {float(p['kappa']):g}"
    )


def _mqa_fig7_table(p, execution):
    from esail_ocp.analytic import parking, well

    kappa, p0 = float(p["kappa"]), float(p["p0_au"])
    rows = []
    for e0 in p["e0"]:
        for th in p["theta0_deg"]:
            tan = well.tangency(parking.ParkingOrbit(p0 / (1.0 - float(e0) ** 2), float(e0), float(th)), kappa)
            rows.append({"p0_au": p0, "e0": float(e0), "theta0_deg": float(th), "beta_star": tan.beta_star, "r_t_tilde": tan.x_t})
    table = pd.DataFrame(rows)
    rising = all(
        bool(np.all(np.diff(g.sort_values("theta0_deg")["beta_star"]) >= -1e-12)) for e0, g in table.groupby("e0") if e0 > 0
    )
    return (
        table,
        bool(rising and table["beta_star"].notna().all()),
        f"beta* rises with theta0 for every e0 > 0 (paper, text after Fig. 7): {rising}",
    )


def _draw_mqa_fig7(table, p):
    from esail_ocp.plotting import CurveStyle, plot_curves, subplots

    fig, (ax_b, ax_x) = subplots(
        1,
        2,
        figsize=(11, 4.2),
        title=(
            f"Mengali et al. 2012, Fig. 7: escape from an elliptic orbit, p0 = {float(p['p0_au']):g} AU, kappa = {float(p['kappa']):g}"
        ),
    )
    common = dict(group_label="e0 = {:g}", styles=("-k", "--k", "-.k", ":k"))
    plot_curves(
        table,
        "theta0_deg",
        "beta_star",
        "e0",
        style=CurveStyle(
            xlabel="initial polar angle theta0 [deg]",
            ylabel="beta*",
            title="(a) dimensionless characteristic acceleration",
            **common,
        ),
        ax=ax_b,
    )
    plot_curves(
        table,
        "theta0_deg",
        "r_t_tilde",
        "e0",
        style=CurveStyle(
            xlabel="initial polar angle theta0 [deg]",
            ylabel="r~_t = ln(r_t / r0)",
            title="(b) non-Keplerian orbit dimensionless radius",
            **common,
        ),
        ax=ax_x,
    )
    return fig


def _mqa_fig8_table(p, execution):
    from esail_ocp.analytic import well

    kappa = float(p["kappa"])
    rows = []
    for p0 in p["p0_au"]:
        for e0 in p["e0"]:
            beta, theta0 = well.beta_star_min(float(p0) / (1.0 - float(e0) ** 2), float(e0), kappa)
            rows.append(
                {
                    "p0_au": float(p0),
                    "e0": float(e0),
                    "beta_star_min": beta,
                    "theta0_min_deg": theta0,
                    "beta_p0": beta * float(p0),
                    "eq26": -0.2036 * float(e0) + 0.2036,
                }
            )  # Eq. (26)
    table = pd.DataFrame(rows)
    table["eq26_rel_error"] = (table["eq26"] - table["beta_p0"]) / table["beta_p0"]
    within = table[table["e0"] <= 0.5]
    worst = float(within["eq26_rel_error"].abs().max()) if len(within) else math.nan
    at_perihelion = bool((table["theta0_min_deg"] == 0.0).all())
    return (
        table,
        bool(table["beta_star_min"].notna().all()) and at_perihelion,
        (
            f"minimum at theta0 = 0 (the perihelion) everywhere: {at_perihelion} (paper: yes); largest |Eq. (26) - exact| "
            f"/ exact for e0 <= 0.5: {worst:.2%} (paper: below 0.6 %; its own Mercury value, 0.449, also disagrees "
            f"with Eq. (26), see docs/guide/radial.md)"
        ),
    )


def _draw_mqa_fig8(table, p):
    from esail_ocp.plotting import CurveStyle, plot_curves

    fig = plot_curves(
        table,
        "e0",
        "beta_star_min",
        "p0_au",
        style=CurveStyle(
            xlabel="parking orbit eccentricity e0",
            ylabel="beta*_min",
            group_label="p0 = {:g} AU",
            styles=("-k", "--k", "-.k", ":k"),
            title=f"Mengali et al. 2012, Fig. 8: minimum beta* to escape, kappa = {float(p['kappa']):g}",
        ),
    )
    ax = fig.axes[0]
    for p0, g in table.groupby("p0_au"):
        ax.plot(g["e0"], g["eq26"] / p0, "o", ms=2.5, color="C3", label="Eq. (26) / p0" if p0 == table["p0_au"].iloc[0] else None)
    ax.legend(fontsize=8)
    return fig


def _mqa_table1_table(p, execution):
    from esail_ocp.analytic import radial

    rows = []
    for ratio in (str(r) for r in p["ratio"]):
        res = radial.resonance(ratio, kappa=float(p["kappa"]))
        r_p, r_a = res.target_apsides_au
        row = {
            "T_k/T_0": ratio,
            "r_p/r0": r_p,
            "r_a/r0": r_a,
            "beta_min": res.beta_min,
            "r_j/r0": res.jettison_au,
            "case": res.case,
        }
        if ratio in TABLE_1_PUBLISHED and float(p["kappa"]) == 1.0:
            printed = TABLE_1_PUBLISHED[ratio]
            row.update(
                {
                    "paper r_p/r0": printed[0],
                    "paper r_a/r0": printed[1],
                    "paper beta_min": printed[2],
                    "paper r_j/r0": printed[3],
                    "paper case": printed[4],
                }
            )
            row["max |diff|"] = max(abs(a - b) for a, b in zip((r_p, r_a, res.beta_min, res.jettison_au), printed[:4]))
        rows.append(row)
    table = pd.DataFrame(rows)
    if "max |diff|" not in table:
        return table, True, "nothing to compare with: Table 1 prints kappa = 1 and the ratios " + ", ".join(TABLE_1_PUBLISHED)
    worst = float(table["max |diff|"].max())
    same_case = bool((table["case"] == table["paper case"]).all())
    ok = worst <= TABLE_1_TOLERANCE and same_case
    return (
        table,
        ok,
        (
            f"largest |ours - Table 1| over {len(table)} rows: {worst:.1e} (Table 1 prints 4 decimals, "
            f"bound {TABLE_1_TOLERANCE:g}); same case everywhere: {same_case}"
        ),
    )


def _draw_mqa_table1(table, p):
    from esail_ocp.plotting import plot_table

    shown = table[[c for c in ("T_k/T_0", "r_p/r0", "r_a/r0", "beta_min", "r_j/r0", "case", "max |diff|") if c in table]].copy()
    if "max |diff|" in shown:  # below the printed digits: shown in full
        shown["max |diff|"] = [f"{v:.1e}" for v in shown["max |diff|"]]
    return plot_table(shown, title="Mengali et al. 2012, Table 1: resonant orbits (max |diff|: against the printed table)")


#: Mengali, Quarta & Aliasi 2012's reproducible figures and tables, in the order ``esail-ocp reproduce --list`` gives them.
SPECS = (
    FigureSpec(
        "mqa2012-fig4",
        f"{_MQA}, Fig. 4: aphelion distance and radial acceleration there, beta < beta*",
        {"kappa": 1.0, "beta_fraction": tuple(np.round(np.linspace(0.01, 0.99, 99), 4))},
        _mqa_fig4_table,
        _draw_mqa_fig4,
    ),
    FigureSpec(
        "mqa2012-fig7",
        f"{_MQA}, Fig. 7: beta* and r_t against theta0, elliptic parking orbits",
        {"kappa": 1.0, "p0_au": 1.0, "e0": (0.0, 0.1, 0.3, 0.5), "theta0_deg": tuple(range(0, 181, 5))},
        _mqa_fig7_table,
        _draw_mqa_fig7,
        note="p0 = 1 AU and e0 in {0, 0.1, 0.3, 0.5} chosen (not in the text)",
    ),
    FigureSpec(
        "mqa2012-fig8",
        f"{_MQA}, Fig. 8: minimum beta* to escape against p0 and e0, with Eq. (26)",
        {"kappa": 1.0, "p0_au": (0.5, 1.0, 1.5), "e0": tuple(np.round(np.linspace(0.0, 0.9, 19), 3))},
        _mqa_fig8_table,
        _draw_mqa_fig8,
        note="p0 values chosen (not in the text)",
    ),
    FigureSpec(
        "mqa2012-table1",
        f"{_MQA}, Table 1: reaching a resonant orbit, next to the printed values",
        {"kappa": 1.0, "ratio": tuple(TABLE_1_PUBLISHED)},
        _mqa_table1_table,
        _draw_mqa_table1,
    ),
    FigureSpec(
        "mqa2012-fig17",
        f"{_MQA}, Fig. 17: unreachable near-Earth asteroids against the resonance ratio q",
        {"kappa": 1.0, "catalogue": "gtoc5", "q": tuple(f"{q:g}" for q in np.round(np.arange(1.0, 10.0001, 0.05), 2))},
        figures_nea.fig17_table,
        figures_nea.draw_fig17,
        note="GTOC5 NEA list (7075 bodies) for the paper's NEODyS 2011 population; --catalogue mpc for today's; q in [1, 10]",
    ),
    FigureSpec(
        "mqa2012-fig18",
        f"{_MQA}, Fig. 18: beta_min and jettison distance of the reachable NEAs, one curve per q",
        {"kappa": 1.0, "catalogue": "gtoc5", "q": ("1", "3:2", "2", "3", "4", "5")},
        figures_nea.fig18_table,
        figures_nea.draw_fig18,
        note="q values chosen (not in the text); --catalogue mpc",
    ),
    FigureSpec(
        "mqa2012-table2",
        f"{_MQA}, Table 2: reachable NEAs against a0 and q, next to the printed values",
        {
            "kappa": 1.0,
            "catalogue": "gtoc5",
            "q": figures_nea.TABLE_2_Q,
            "a0_max_mm_s2": tuple(figures_nea.TABLE_2_PUBLISHED),
        },
        figures_nea.table2_table,
        figures_nea.draw_table2,
        note="rows read by their labels; --catalogue mpc",
    ),
)
