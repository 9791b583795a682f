"""The papers' figures as reproducible tables: ``esail-ocp reproduce NAME``.

Each entry of :data:`FIGURES` builds the table behind one published figure (a sweep, a solve,
or the closed-form analysis) and draws it with the paper's axes and units
(:mod:`esail_ocp.plotting`). :func:`reproduce` writes ``DIR/NAME.png`` and ``DIR/NAME.csv``.

The names: ``fig8a`` ... ``fig13`` are the first paper's (Mengali, Quarta & Janhunen 2008, the
rendezvous); ``js2007-fig1`` is Janhunen & Sandroos 2007's; ``mqa2012-*`` are Mengali, Quarta &
Aliasi 2012's (radial thrust, the 1/r law, kappa = 1, as in that paper; its section 6, the
near-Earth asteroids, in :mod:`esail_ocp.studies.figures_nea`). Every solved point is
checked independently: by the indirect solver for the rendezvous figures, against the paper's
printed numbers for the closed-form ones, and :attr:`Reproduction.ok` says whether every check
passed.

The papers' figures are missing from their text extractions, so axis ranges the text does not
state are chosen here, and each entry's ``note`` says which.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Mapping

import numpy as np
import pandas as pd

from esail_ocp.constants import R_MARS_AU, R_VENUS_AU
from esail_ocp.studies import figures_nea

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
#: The sail of the paper's Figs. 9-11: (a0 [mm/s^2], alpha_max [deg]).
PAPER_TRANSFER = (0.5, 20.0)
#: Refined direct and indirect flight times must agree to this for a rendezvous to be confirmed (docs/refinement.md).
CONFIRM_REL_TF = 1e-7
#: A plain direct solve and its indirect check must agree to this (the direct method's accuracy
#: on 201 nodes, measured by benchmarks/bench_indirect.py: within 7e-5 over its 14 cases).
SWEEP_REL_TF = 1e-4


@dataclass(frozen=True)
class Reproduction:
    """A reproduced figure: where it was written, the table behind it, and its checks.

    Attributes
    ----------
    name : str
    figure_path, table_path : Path
    table : pandas.DataFrame
        What the CSV holds.
    ok : bool
        Every point solved and every independent check passed.
    summary : str
        The checks in one or two lines, with the paper's values where it prints any.
    """

    name: str
    figure_path: Path
    table_path: Path
    table: pd.DataFrame = field(repr=False)
    ok: bool
    summary: str

    def to_dataframe(self) -> pd.DataFrame:
        """The table behind the figure."""
        return self.table


@dataclass(frozen=True)
class FigureSpec:
    """One reproducible figure.

    ``build(parameters, backend, workers, progress)`` returns ``(table, ok, summary)``; ``draw(table,
    parameters)`` returns the matplotlib figure. ``parameters`` are the defaults, which
    :func:`reproduce` lets a caller override (a coarser grid, another cone angle).
    """

    name: str
    title: str
    parameters: Mapping
    build: Callable = field(repr=False)
    draw: Callable = field(repr=False)
    note: str = ""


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
    def build(p, backend, workers, progress=False):
        from esail_ocp.studies.sweep import sweep

        grid = {"rf_au": [rf_au], "alpha_max_deg": list(p["alpha_max_deg"]), "a0_mm_s2": list(p["a0_mm_s2"])}
        table = sweep(grid, indirect=True, backend=backend, workers=workers, progress=progress)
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


def _transfer_table(p, backend, workers, progress=False):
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


def _model_comparison_table(p, backend, workers, progress=False):
    """Flight times of Earth-Mars and Earth-Venus under the cone model (each half-angle) and the
    attitude model (Huo et al. 2018, a0 = a_c) on Fig. 8's a0 grid, each point refined and
    checked by the indirect solver shot from the refinement; ``tf_best_days`` is the refined
    flight time (the plain one where the refinement failed) and ``days_added`` the attitude
    model's less the cone model's."""
    from esail_ocp.studies.sweep import sweep

    common = dict(indirect=True, refine=True, backend=backend, workers=workers, progress=progress)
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
def _fig12_table(p, backend, workers, progress=False):
    from esail_ocp.missions import Rendezvous
    from esail_ocp.studies.propulsion import crossover_acceleration
    from esail_ocp.studies.sweep import sweep

    common = dict(indirect=True, backend=backend, workers=workers, progress=progress)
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
            bracket_mm_s2=change[0],
            xtol_mm_s2=p["crossover_xtol_mm_s2"],
            known={float(a): (float(esail_tf[a]), float(solar_tf[a])) for a in change[0]},  # the sweep's own ends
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
def _fig13_table(p, backend, workers, progress=False):
    from esail_ocp.models.esail import Sail
    from esail_ocp.studies.families import follow_families
    from esail_ocp.studies.sweep import sweep

    curve = follow_families(p["rf_au"], Sail(float(p["a0_mm_s2"]), float(p["alpha_max_deg"])), progress=progress)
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
        indirect=True,
        backend=backend,
        workers=workers,
        progress=progress,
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


# -- Janhunen & Sandroos 2007, Fig. 1 ------------------------------------------------------------------
def _js_fig1_table(p, backend, workers, progress=False):
    from esail_ocp.models.physics import SolarWind, force_per_length_n_m

    wind = SolarWind()
    rows = []
    for te in p["te_ev"]:
        v0 = np.asarray(p["v0_kv"], dtype=float)
        force = force_per_length_n_m(v0 * 1e3, wind.density_m3(), float(te), wind.v_m_s, float(p["rw_um"]) * 1e-6)
        rows.append(pd.DataFrame({"te_ev": float(te), "v0_kv": v0, "force_nN_m": np.asarray(force) * 1e9}))
    table = pd.concat(rows, ignore_index=True)
    rw_um = float(p["rw_um"])
    at = float(force_per_length_n_m(15e3, wind.density_m3(), 12.0, wind.v_m_s, rw_um * 1e-6)) * 1e9
    ok = bool(np.isfinite(table["force_nN_m"]).all())
    summary = f"dF/dz at 15 kV, 12 eV, r_w = {rw_um:g} um: {at:.1f} nN/m"
    if rw_um == 10.0:  # Janhunen & Sandroos 2007, abstract: (5 +- 1) x 10^-8 N/m at 15 kV, r_w = 10 um
        ok = ok and 40.0 <= at <= 60.0
        summary += " (paper: (5 +- 1) x 10^-8 N/m = 50 +- 10 nN/m)"
    return table, ok, summary


def _draw_js_fig1(table, p):
    from esail_ocp.plotting import CurveStyle, plot_curves

    return plot_curves(
        table,
        "v0_kv",
        "force_nN_m",
        "te_ev",
        style=CurveStyle(
            xlabel="V0 [kV]",
            ylabel="dF/dz [nN/m]",
            group_label="T_e = {:g} eV",
            styles=("-k", ":k", "--k"),
            title=(
                f"Janhunen & Sandroos 2007, Fig. 1: force per unit length, Eq. (8)\n"
                f"n0 = 7.3 cm⁻³, v = 400 km/s, r_w = {float(p['rw_um']):g} µm"
            ),
        ),
    )


# -- Mengali, Quarta & Aliasi 2012: Figs. 4, 7, 8 and Table 1 (kappa = 1) -------------------------------
def _mqa_fig4_table(p, backend, workers, progress=False):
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


def _mqa_fig7_table(p, backend, workers, progress=False):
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


def _mqa_fig8_table(p, backend, workers, progress=False):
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


def _mqa_table1_table(p, backend, workers, progress=False):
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


_MQJ = "Mengali, Quarta & Janhunen 2008"
_MQA = "Mengali, Quarta & Aliasi 2012"

#: Every reproducible figure, by name.
FIGURES: dict[str, FigureSpec] = {
    spec.name: spec
    for spec in (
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
        FigureSpec(
            "js2007-fig1",
            "Janhunen & Sandroos 2007, Fig. 1: tether force per unit length against voltage",
            {"te_ev": (12.0, 6.0, 24.0), "v0_kv": tuple(np.round(np.linspace(0.5, 40.0, 80), 3)), "rw_um": 10.0},
            _js_fig1_table,
            _draw_js_fig1,
            note="voltage axis 0.5-40 kV chosen (not in the text)",
        ),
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
}


#: Valid range of every figure parameter: (low, high, low_open, high_open), in the parameter's unit.
PARAMETER_RANGES = {
    "a0_mm_s2": (0.0, math.inf, True, False),
    "alpha_max_deg": (0.0, 90.0, False, True),
    "rf_au": (0.0, math.inf, True, False),
    "kappa": (0.0, math.inf, True, False),
    "te_ev": (0.0, math.inf, True, False),
    "v0_kv": (0.0, math.inf, True, False),
    "rw_um": (0.0, math.inf, True, False),
    "p0_au": (0.0, math.inf, True, False),
    "e0": (0.0, 1.0, False, True),
    "theta0_deg": (-math.inf, math.inf, False, False),
    "beta_fraction": (0.0, 1.0, True, True),
    "solar_alpha_max_deg": (0.0, 90.0, True, False),
    "solar_rf_au": (0.0, math.inf, True, False),
    "a0_max_mm_s2": (0.0, math.inf, True, False),
    "crossover_xtol_mm_s2": (0.0, math.inf, True, False),
}


def _check_catalogue(label: str, value) -> str:
    """``"gtoc5"``, ``"mpc"`` (the shipped catalogues) or the path of an existing file."""
    from esail_ocp.data.catalogues import SHIPPED

    if isinstance(value, (str, Path)) and (str(value) in SHIPPED or Path(value).is_file()):
        return str(value)
    raise ValueError(
        f"{label} = {value!r} is out of range: must be one of {sorted(SHIPPED)} or the path of an existing catalogue file"
    )


def check_parameters(name: str, parameters: Mapping | None) -> dict:
    """The figure's parameters with ``parameters`` overriding them, each checked.

    A parameter whose default is a tuple takes a non-empty sequence of distinct values, any
    other a single value; numbers must lie in :data:`PARAMETER_RANGES`, resonance ratios (``ratio``,
    ``q``) be what :func:`esail_ocp.analytic.radial.parse_ratio` reads, and a ``catalogue`` be ``"gtoc5"``,
    ``"mpc"`` or an existing file.

    Raises
    ------
    ValueError
        Naming the parameter, its value and the valid range.
    """
    from esail_ocp import _validate
    from esail_ocp.analytic.radial import parse_ratio

    spec = FIGURES[name]
    parameters = {} if parameters is None else parameters
    if not isinstance(parameters, Mapping):
        raise ValueError(f"parameters = {parameters!r} is out of range: must be a mapping of parameter name to value(s)")
    unknown = sorted(set(parameters) - set(spec.parameters))
    if unknown:
        raise ValueError(f"parameters {unknown} are not known for {name}: must be among {sorted(spec.parameters)}")
    out = {}
    for key, default in spec.parameters.items():
        value = parameters.get(key, default)
        label = f"parameters[{key!r}]"

        def check(v):
            if key in ("ratio", "q"):
                parse_ratio(str(v))  # raises naming the ratio
                return str(v)
            if key == "catalogue":
                return _check_catalogue(label, v)
            low, high, low_open, high_open = PARAMETER_RANGES[key]
            return _validate.in_range(label, v, low, high, low_open=low_open, high_open=high_open)

        if isinstance(default, tuple):
            if isinstance(value, (str, bytes, Mapping)) or not hasattr(value, "__iter__"):
                raise ValueError(f"{label} = {value!r} is out of range: must be a non-empty sequence of values")
            values = tuple(check(v) for v in value)
            if not values or len(set(values)) != len(values):
                raise ValueError(f"{label} = {value!r} is out of range: must be a non-empty sequence of distinct values")
            out[key] = values
        else:
            out[key] = check(value)
    return out


def reproduce(
    name: str,
    out_dir: str | Path,
    backend: str = "processes",
    workers: int | None = None,
    parameters: Mapping | None = None,
    progress: bool = False,
) -> Reproduction:
    """Write ``out_dir/NAME.png`` and the table behind it, ``out_dir/NAME.csv``.

    Parameters
    ----------
    name : str
        A key of :data:`FIGURES` (``esail-ocp reproduce --list``).
    out_dir : str or Path
        An existing folder. Each file is written whole or not at all, and the table only once
        the figure has been written.
    backend, workers
        Where the sweeps run (:func:`esail_ocp.studies.sweep.sweep`; the default ``"processes"`` needs
        the ``if __name__ == "__main__":`` guard in a script); unused by the other figures.
    parameters : mapping, optional
        Overrides of the figure's defaults (``FIGURES[name].parameters``), e.g. a coarser grid
        ``{"a0_mm_s2": (0.5, 1.0)}``; checked by :func:`check_parameters`.
    progress : bool
        A progress bar (tqdm, on stderr) over the points of a sweep or the radii of Fig. 13.

    Returns
    -------
    Reproduction

    Raises
    ------
    ValueError
        For an unknown name, a folder that does not exist, or a parameter out of range.
    RuntimeError
        When a figure's solve failed and there is nothing to draw (IPOPT's status in the message).
    """
    from esail_ocp import _validate
    from esail_ocp.io import check_output_path, write_csv
    from esail_ocp.plotting import save_figure
    from esail_ocp.studies.sweep import BACKENDS

    if name not in FIGURES:
        raise ValueError(f"name = {name!r} is not known: must be one of {sorted(FIGURES)}")
    out_dir = Path(out_dir)
    if not out_dir.is_dir():
        raise ValueError(f"out_dir = {str(out_dir)!r} is out of range: must be an existing folder")
    if backend not in BACKENDS:
        raise ValueError(f"backend = {backend!r} is not known: must be one of {list(BACKENDS)}")
    if workers is not None:
        workers = _validate.integer_at_least("workers", workers, 1)
    params = check_parameters(name, parameters)
    png = check_output_path("out_dir", out_dir / f"{name}.png")
    csv = check_output_path("out_dir", out_dir / f"{name}.csv")
    table, ok, summary = FIGURES[name].build(params, backend, workers, bool(progress))
    save_figure(FIGURES[name].draw(table, params), png)  # drawn before anything is written
    try:
        write_csv(table, csv)
    except BaseException:  # the pair is written together or not at all
        png.unlink(missing_ok=True)
        raise
    return Reproduction(name=name, figure_path=png, table_path=csv, table=table, ok=bool(ok), summary=summary)
