"""Mengali, Quarta & Janhunen 2008's figures, reproduced: the rendezvous sweeps (Figs. 8 and 12),
the Earth-Mars transfer (Figs. 9-11), the solution families along r_f (Fig. 13), and beside
them the E-sail's two thrust models on Fig. 8's grid.

Each entry of :data:`SPECS` builds the table behind one figure (a sweep, a solve) and draws it
with the paper's axes and units (:mod:`esail_ocp.plotting`); every solved point is checked by
the indirect solver (docs/method.md, section 10; docs/refinement.md). The registry and
:func:`esail_ocp.studies.figures.reproduce` are in :mod:`esail_ocp.studies.figures`.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pandas as pd

from esail_ocp.constants import R_MARS_AU, R_VENUS_AU
from esail_ocp.studies.figures_spec import MQJ_2008 as _MQJ
from esail_ocp.studies.figures_spec import FigureSpec

#: a0 values of Fig. 8 [mm/s^2]: 12 points over the paper's axis, 0.5 to 6.
FIG8_A0_MM_S2 = (0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 6.0)
#: Cone half-angles of Fig. 8 [deg].
FIG8_ALPHA_MAX_DEG = (20.0, 25.0, 30.0, 35.0)
#: a0 values of Fig. 12 [mm/s^2] ("small values of a0"; the range is not in the text: it is
#: chosen to reach below the paper's 0.4 mm/s^2 knee and past its 1.6 mm/s^2 crossover).
FIG12_A0_MM_S2 = (0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 1.25, 1.5, 1.75, 2.0)
#: Cone half-angles of Fig. 12 [deg] (Mengali et al. 2008, text before Fig. 12).
FIG12_ALPHA_MAX_DEG = (20.0, 30.0)
#: Target radii of Fig. 13 [AU]: the paper's range, r_f in [1.1, 4], in steps of 0.1.
FIG13_RF_AU = tuple(round(1.1 + 0.1 * k, 1) for k in range(30))
#: Target radii of Fig. 13's solar-sail curve [AU]: every 0.3 AU, and 4.
FIG13_SOLAR_RF_AU = tuple(round(1.1 + 0.3 * k, 1) for k in range(10)) + (4.0,)
#: Mengali et al. 2008, text on Fig. 12: the optical solar sail is faster beyond these a0 [mm/s^2].
PAPER_CROSSOVER_MM_S2 = {20.0: 0.55, 30.0: 1.6}
#: The sail of the paper's Figs. 9-11: (a0 [mm/s^2], alpha_max [deg]).
PAPER_TRANSFER = (0.5, 20.0)
#: Refined direct and indirect flight times must agree to this for a rendezvous to be confirmed (docs/refinement.md).
CONFIRM_REL_TF = 1e-7
#: A plain direct solve and its indirect check must agree to this (the direct method's accuracy
#: on 201 nodes, measured by benchmarks/bench_indirect.py: within 7e-5 over its 14 cases).
SWEEP_REL_TF = 1e-4


# -- rendezvous sweeps: Figs. 8 and 12 ---------------------------------------------------------------
def _sweep_summary(table: pd.DataFrame) -> tuple[bool, str]:
    """(every point converged and confirmed, a line saying so). A point is confirmed when its
    indirect solution agrees with the plain direct one to SWEEP_REL_TF or, where the sweep
    refined, with the refined one to CONFIRM_REL_TF."""
    n = len(table)
    converged = int((table["status"] == "optimal").sum())
    missing = pd.Series(math.nan, index=table.index)  # columns a sweep adds only once a point has solved
    rel = table.get("relative_difference_tf", missing).astype(float)
    rel_refined = table.get("relative_difference_refined_tf", missing).astype(float)
    agrees = (rel.abs() <= SWEEP_REL_TF) | (rel_refined.abs() <= CONFIRM_REL_TF)
    confirmed = table.get("indirect_status", missing).eq("optimal") & agrees
    worst = float(rel.abs().max()) if converged else math.nan
    ok = converged == n and bool(confirmed.all())
    if rel_refined.notna().any():
        differences = (
            f"largest |relative difference in tf|: refined {float(rel_refined.abs().max()):.1e} (bound {CONFIRM_REL_TF:g}), "
            f"plain {worst:.1e} (bound {SWEEP_REL_TF:g}); a point is confirmed by either"
        )
    else:
        differences = f"largest |relative difference in tf| {worst:.1e}, bound {SWEEP_REL_TF:g}"
    return ok, f"{converged} of {n} points converged, {int(confirmed.sum())} confirmed by the indirect solver ({differences})"


def _rendezvous_sweep(rf_au: float):
    def build(p, execution):
        from esail_ocp.studies.sweep import SweepOptions, sweep

        grid = {"rf_au": [rf_au], "alpha_max_deg": list(p["alpha_max_deg"]), "a0_mm_s2": list(p["a0_mm_s2"])}
        table = sweep(grid, options=SweepOptions(indirect=True), execution=execution)
        ok, summary = _sweep_summary(table)
        return table, ok, summary

    return build


def _draw_sweep(title: str):
    def draw(table, p):
        from esail_ocp.plotting import plot_sweep_curves

        return plot_sweep_curves(table, x="a0_mm_s2", group="alpha_max_deg", title=title)

    return draw


# -- one Earth-Mars transfer: Figs. 9, 10, 11 ---------------------------------------------------------
@functools.lru_cache(maxsize=4)
def _earth_mars(a0_mm_s2: float, alpha_max_deg: float):
    """The refined minimum-time Earth-Mars transfer and its indirect check (one solve for Figs. 9-11)."""
    from esail_ocp.direct import solve
    from esail_ocp.direct.refine import refine
    from esail_ocp.indirect import solve_indirect
    from esail_ocp.missions import Rendezvous
    from esail_ocp.models.esail import Sail

    mission, sail = Rendezvous(rf_au=R_MARS_AU), Sail(a0_mm_s2, alpha_max_deg)
    plain = solve(mission, sail)
    refined = refine(plain) if plain.success else plain
    indirect = solve_indirect(mission, sail, refined) if refined.success else None
    return refined, indirect


def _transfer_table(p, execution):
    refined, indirect = _earth_mars(float(p["a0_mm_s2"]), float(p["alpha_max_deg"]))
    if not refined.success:  # nothing to draw: say why, as IPOPT said it
        raise RuntimeError(f"the Earth-Mars solve failed: {refined.status} ({refined.message})")
    table = refined.to_dataframe()
    table.insert(0, "alpha_max_deg", float(p["alpha_max_deg"]))
    table.insert(0, "a0_mm_s2", float(p["a0_mm_s2"]))
    table["x_au"] = table["r_au"] * np.cos(np.radians(table["theta_deg"]))
    table["y_au"] = table["r_au"] * np.sin(np.radians(table["theta_deg"]))
    coasts = [end - start for start, end in refined.coast_arcs_days]
    rate = float(np.nanmax(np.abs(table["sail_rate_deg_day"])))
    confirmed = (
        indirect is not None and indirect.success and abs(refined.tf_days - indirect.tf_days) <= CONFIRM_REL_TF * indirect.tf_days
    )
    ind = (
        f"indirect {indirect.tf_days:.4f} days"
        if indirect is not None and indirect.success
        else f"indirect check failed ({None if indirect is None else indirect.status})"
    )
    summary = (
        f"tf {refined.tf_days:.4f} days (refined direct), {ind}; coast arcs "
        f"{', '.join(f'{c:.1f}' for c in coasts) or 'none'} days; largest |sail rate| {rate:.3f} deg/day"
    )
    ok = bool(confirmed)
    if (float(p["a0_mm_s2"]), float(p["alpha_max_deg"])) == PAPER_TRANSFER:
        # Mengali et al. 2008, text on Figs. 9-11: one coast arc of "about 85 days" (read as
        # +-5 days) and a sail rate "always less than 1 deg/day"
        as_paper = len(coasts) == 1 and abs(coasts[0] - 85.0) <= 5.0 and rate < 1.0
        ok = ok and as_paper
        summary += (
            f" (paper: one coast arc of about 85 days, rate below 1 deg/day: {'as printed' if as_paper else 'NOT as printed'})"
        )
    return table, ok, summary


def _transfer_title(p, what: str) -> str:
    return (
        f"Mengali et al. 2008, {what}: Earth-Mars, a0 = {float(p['a0_mm_s2']):g} mm/s², "
        f"alpha_max = {float(p['alpha_max_deg']):g} deg"
    )


def _draw_fig9(table, p):
    from esail_ocp.plotting import plot_control_history

    return plot_control_history(table, float(p["alpha_max_deg"]), title=_transfer_title(p, "Fig. 9"))


def _draw_fig10(table, p):
    from esail_ocp.plotting import plot_transfer_orbit

    return plot_transfer_orbit(table, 1.0, R_MARS_AU, title=_transfer_title(p, "Fig. 10"))


def _draw_fig11(table, p):
    from esail_ocp.plotting import plot_sail_rate

    return plot_sail_rate(table, title=_transfer_title(p, "Fig. 11"))


# -- the E-sail's two thrust models on Fig. 8's grid ------------------------------------------------------
#: The cone model's half-angles beside the attitude model: its widest cone, asin(1/3) exactly (the
#: attitude model's accelerations lie inside it), and the paper's 20 deg.
MODEL_COMPARISON_CONES_DEG = (math.degrees(math.asin(1.0 / 3.0)), 20.0)


def _cone_label(alpha_max_deg: float) -> str:
    """The cone model's name in the comparison, its widest cone called by its name."""
    if abs(alpha_max_deg - MODEL_COMPARISON_CONES_DEG[0]) < 1e-9:
        return f"cone, alpha_max = asin(1/3) = {alpha_max_deg:.2f} deg"
    return f"cone, alpha_max = {alpha_max_deg:g} deg"


def _model_comparison_table(p, execution):
    """Flight times of Earth-Mars and Earth-Venus under the cone model (each half-angle) and the
    attitude model (Huo et al. 2018, a0 = a_c) on Fig. 8's a0 grid, each point refined and
    checked by the indirect solver shot from the refinement; ``tf_best_days`` is the refined
    flight time (the plain one where the refinement failed) and ``days_added`` the attitude
    model's less the cone model's."""
    from esail_ocp.studies.sweep import SweepOptions, sweep

    common = dict(options=SweepOptions(indirect=True, refine=True), execution=execution)
    parts = []
    for target, rf in (("Earth-Mars", R_MARS_AU), ("Earth-Venus", R_VENUS_AU)):
        cone = sweep({"rf_au": [rf], "alpha_max_deg": list(p["alpha_max_deg"]), "a0_mm_s2": list(p["a0_mm_s2"])}, **common)
        cone.insert(0, "model", [_cone_label(a) for a in cone["alpha_max_deg"]])
        huo = sweep({"propulsion": ["esail-huo"], "rf_au": [rf], "a0_mm_s2": list(p["a0_mm_s2"])}, **common)
        huo.insert(0, "model", "attitude (Huo et al. 2018)")
        table = pd.concat([cone, huo], ignore_index=True)
        table.insert(0, "target", target)
        table["tf_best_days"] = table["tf_refined_days"].where(table["refined_status"].eq("optimal"), table["tf_days"])
        attitude_tf = table[table["model"].str.startswith("attitude")].set_index("a0_mm_s2")["tf_best_days"]
        table["days_added"] = [
            attitude_tf.get(a0, math.nan) - tf if m.startswith("cone") else math.nan
            for m, a0, tf in zip(table["model"], table["a0_mm_s2"], table["tf_best_days"])
        ]
        parts.append(table)
    table = pd.concat(parts, ignore_index=True)
    ok, summary = _sweep_summary(table)
    added = table.dropna(subset=["days_added"])
    spans = [
        f"{target} against alpha_max {alpha:g} deg: {g['days_added'].min():+.1f} to {g['days_added'].max():+.1f} days"
        for (target, alpha), g in added.groupby(["target", "alpha_max_deg"], sort=False)
    ]
    return table, ok, summary + ("; the attitude model adds " + "; ".join(spans) if spans else "")


def _draw_model_comparison(table, p):
    from esail_ocp.plotting import plot_model_comparison

    return plot_model_comparison(table, title="E-sail thrust models: cone (Mengali et al. 2008) and attitude (Huo et al. 2018)")


# -- Fig. 12: E-sail against an optical solar sail for small a0 -------------------------------------------
def _fig12_table(p, execution):
    from esail_ocp.missions import Rendezvous
    from esail_ocp.studies.propulsion import CrossoverSearch, crossover_acceleration
    from esail_ocp.studies.sweep import SweepOptions, sweep

    common = dict(options=SweepOptions(indirect=True), execution=execution)
    esail = sweep({"rf_au": [R_MARS_AU], "alpha_max_deg": list(p["alpha_max_deg"]), "a0_mm_s2": list(p["a0_mm_s2"])}, **common)
    solar = sweep(
        {
            "propulsion": ["solar-optical"],
            "rf_au": [R_MARS_AU],
            "alpha_max_deg": [p["solar_alpha_max_deg"]],
            "a0_mm_s2": list(p["a0_mm_s2"]),
        },
        **common,
    )
    esail.insert(0, "propulsion", "esail")
    table = pd.concat([esail, solar], ignore_index=True)
    ok, summary = _sweep_summary(table)
    # Crossovers: Brent's method inside the grid interval where tf_esail - tf_solar changes sign.
    solar_tf = solar.set_index("a0_mm_s2")["tf_days"]
    table["crossover_a0_mm_s2"] = math.nan
    parts = []
    for alpha, curve in esail.groupby("alpha_max_deg"):
        diff = (curve.set_index("a0_mm_s2")["tf_days"] - solar_tf).dropna().sort_index()
        change = [
            (a, b) for a, b, fa, fb in zip(diff.index[:-1], diff.index[1:], diff.values[:-1], diff.values[1:]) if fa * fb <= 0
        ]
        paper = PAPER_CROSSOVER_MM_S2.get(float(alpha))
        paper_text = f" (paper: about {paper:g})" if paper is not None else ""
        if not change:
            parts.append(f"alpha_max {alpha:g} deg: no crossover on the grid{paper_text}")
            ok = ok and paper is None
            continue
        esail_tf = curve.set_index("a0_mm_s2")["tf_days"]
        c = crossover_acceleration(
            Rendezvous(rf_au=R_MARS_AU),
            float(alpha),
            solar_alpha_max_deg=p["solar_alpha_max_deg"],
            search=CrossoverSearch(
                bracket_mm_s2=change[0],
                xtol_mm_s2=p["crossover_xtol_mm_s2"],
                known={float(a): (float(esail_tf[a]), float(solar_tf[a])) for a in change[0]},  # the sweep's own ends
            ),
        )
        ok = ok and c.a0_mm_s2 is not None
        table.loc[(table["propulsion"] == "esail") & (table["alpha_max_deg"] == alpha), "crossover_a0_mm_s2"] = c.a0_mm_s2
        parts.append(
            f"alpha_max {alpha:g} deg: crossover {c.a0_mm_s2:.3f} mm/s^2{paper_text}"
            if c.a0_mm_s2 is not None
            else f"alpha_max {alpha:g} deg: {c.message}"
        )
    return table, ok, summary + "; " + "; ".join(parts)


def _draw_fig12(table, p):
    from esail_ocp.plotting import plot_propulsion_comparison

    return plot_propulsion_comparison(table, x="a0_mm_s2", title=f"{_MQJ}, Fig. 12: Earth-Mars, E-sail and optical solar sail")


# -- Fig. 13: every solution family along r_f ----------------------------------------------------------
def _fig13_table(p, execution):
    from esail_ocp.models.esail import Sail
    from esail_ocp.studies.families import follow_families
    from esail_ocp.studies.sweep import SweepOptions, sweep

    sail = Sail(float(p["a0_mm_s2"]), float(p["alpha_max_deg"]))
    curve = follow_families(p["rf_au"], sail, progress=execution.progress)
    table = curve.to_dataframe()
    if table.empty:  # nothing to draw: not one radius converged
        raise RuntimeError(f"no direct solve converged at any of r_f = {list(curve.rf_au)} AU")
    best = [c for c in curve.best().values() if c is not None]
    worst = max((abs(c.row()["rel_difference"]) for c in best), default=math.nan)
    summary = (
        f"E-sail: {len(best)} of {len(curve.rf_au)} radii confirmed by the indirect solver (largest |relative "
        f"difference in tf| {worst:.1e}); minimum time increasing with r_f: {curve.monotone}"
    )
    table.insert(0, "propulsion", "esail")
    solar = sweep(
        {
            "propulsion": ["solar-optical"],
            "alpha_max_deg": [p["solar_alpha_max_deg"]],
            "a0_mm_s2": [p["a0_mm_s2"]],
            "rf_au": list(p["solar_rf_au"]),
        },
        options=SweepOptions(indirect=True),
        execution=execution,
    )
    solar_ok, solar_summary = _sweep_summary(solar)
    solar = solar.assign(
        source="sweep",
        confirmed=solar["indirect_status"].eq("optimal") & (solar["relative_difference_tf"].abs() <= SWEEP_REL_TF),
        coast_arcs=0,
    )
    solar["best"] = solar["confirmed"]
    tf = solar.sort_values("rf_au")["tf_days"].to_numpy()
    rising = bool(np.all(np.diff(tf) > 0))
    table = pd.concat([table, solar], ignore_index=True)
    return (
        table,
        curve.success and solar_ok and rising,
        (f"{summary}. Optical solar sail: {solar_summary}; increasing with r_f: {rising}"),
    )


def _draw_fig13(table, p):
    from esail_ocp.plotting import plot_flight_time_curve

    esail = table[table["propulsion"] == "esail"] if "propulsion" in table else table
    fig = plot_flight_time_curve(esail)
    if "propulsion" in table:
        solar = table[(table["propulsion"] != "esail") & table["confirmed"].astype(bool)].sort_values("rf_au")
        fig.axes[0].plot(
            solar["rf_au"],
            solar["tf_days"],
            "s--",
            color="C3",
            ms=4,
            label=f"optical solar sail, alpha_max = {float(p['solar_alpha_max_deg']):g} deg (indirect-confirmed)",
        )
        fig.axes[0].legend(fontsize=8)
    fig.axes[0].set_title(
        f"Mengali et al. 2008, Fig. 13: E-sail, a0 = {float(p['a0_mm_s2']):g} mm/s², "
        f"alpha_max = {float(p['alpha_max_deg']):g} deg",
        fontsize=10,
    )
    return fig


#: Mengali, Quarta & Janhunen 2008's reproducible figures, in the order ``esail-ocp reproduce --list`` gives them.
SPECS = (
    FigureSpec(
        "fig8a",
        f"{_MQJ}, Fig. 8a: minimum-time Earth-Mars rendezvous against a0",
        {"alpha_max_deg": FIG8_ALPHA_MAX_DEG, "a0_mm_s2": FIG8_A0_MM_S2},
        _rendezvous_sweep(R_MARS_AU),
        _draw_sweep(f"{_MQJ}, Fig. 8a: Earth-Mars rendezvous"),
    ),
    FigureSpec(
        "fig8b",
        f"{_MQJ}, Fig. 8b: minimum-time Earth-Venus rendezvous against a0",
        {"alpha_max_deg": FIG8_ALPHA_MAX_DEG, "a0_mm_s2": FIG8_A0_MM_S2},
        _rendezvous_sweep(R_VENUS_AU),
        _draw_sweep(f"{_MQJ}, Fig. 8b: Earth-Venus rendezvous"),
    ),
    FigureSpec(
        "esail-models",
        "The E-sail's two thrust models on Fig. 8's grid: Earth-Mars and Earth-Venus flight times",
        {"alpha_max_deg": MODEL_COMPARISON_CONES_DEG, "a0_mm_s2": FIG8_A0_MM_S2},
        _model_comparison_table,
        _draw_model_comparison,
        note="cone model at asin(1/3) and 20 deg against the attitude model (a0 = a_c); every point refined, shot from the refinement",
    ),
    FigureSpec(
        "fig9",
        f"{_MQJ}, Fig. 9: Earth-Mars transfer, thrust angle, switching parameter and radius",
        {"a0_mm_s2": 0.5, "alpha_max_deg": 20.0},
        _transfer_table,
        _draw_fig9,
        note="panels chosen from the text (alpha, tau; r added)",
    ),
    FigureSpec(
        "fig10",
        f"{_MQJ}, Fig. 10: the Earth-Mars transfer trajectory",
        {"a0_mm_s2": 0.5, "alpha_max_deg": 20.0},
        _transfer_table,
        _draw_fig10,
    ),
    FigureSpec(
        "fig11",
        f"{_MQJ}, Fig. 11: sail angular rate in the inertial frame, Earth-Mars",
        {"a0_mm_s2": 0.5, "alpha_max_deg": 20.0},
        _transfer_table,
        _draw_fig11,
    ),
    FigureSpec(
        "fig12",
        f"{_MQJ}, Fig. 12: Earth-Mars minimum time for small a0, E-sail and optical solar sail",
        {
            "alpha_max_deg": FIG12_ALPHA_MAX_DEG,
            "a0_mm_s2": FIG12_A0_MM_S2,
            "solar_alpha_max_deg": 90.0,
            # how closely Brent's method pins the crossover down [mm/s^2]; the paper reads it to 0.05
            "crossover_xtol_mm_s2": 1e-3,
        },
        _fig12_table,
        _draw_fig12,
        note="a0 range 0.1-2 mm/s^2 chosen (not in the text); solar sail: optical model, JPL coefficients",
    ),
    FigureSpec(
        "fig13",
        f"{_MQJ}, Fig. 13: minimum time against target radius r_f in [1.1, 4] AU, E-sail and solar sail",
        {
            "rf_au": FIG13_RF_AU,
            "a0_mm_s2": 0.5,
            "alpha_max_deg": 30.0,
            "solar_rf_au": FIG13_SOLAR_RF_AU,
            "solar_alpha_max_deg": 90.0,
        },
        _fig13_table,
        _draw_fig13,
        note="E-sail: every local-optimum family followed (esail_ocp.studies.families); optical solar sail every 0.3 AU, "
        "best of several first guesses; about 6 minutes",
    ),
)
