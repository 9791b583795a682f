"""Figures of many solutions: sweeps, the papers' parametric figures and tables, the near-Earth
asteroid counts and the departure-date scan.

Flight time against a parameter (Mengali et al. 2008, Figs. 8, 12 and 13), the thrust models
compared, one curve per parameter value as the papers draw them (Janhunen & Sandroos 2007, Fig. 1;
Mengali et al. 2012, Figs. 4, 7 and 8, Table 1), the unreachable asteroids and the cumulative
curves (Mengali et al. 2012, Figs. 17 and 18).
"""

from __future__ import annotations

from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np

from esail_ocp.plotting._figure import figure_axes, subplots


def plot_flight_time_curve(table, x: str = "rf_au", ax=None):
    """Flight time of every confirmed local optimum against a parameter, the fastest joined.

    Parameters
    ----------
    table : pandas.DataFrame
        One row per candidate with columns ``x``, ``tf_days``, ``coast_arcs``, ``confirmed`` and
        ``best`` (e.g. ``esail_ocp.studies.families.FamilyCurve.to_dataframe()``).
    x : str
        The column swept.
    ax : matplotlib Axes, optional
        Where to draw; by default a new figure.

    Returns
    -------
    matplotlib Figure
        The confirmed optima by their number of coast arcs, the fastest joined.

    Examples
    --------
    Here from a made-up table (a family curve's in practice):

    >>> import matplotlib.pyplot as plt
    >>> import pandas as pd
    >>> from esail_ocp import plot_flight_time_curve
    >>> table = pd.DataFrame({"rf_au": [1.5, 1.5, 2.0], "tf_days": [560.0, 600.0, 720.0], "coast_arcs": [1, 0, 1],
    ...                       "confirmed": [True, True, True], "best": [True, False, True]})
    >>> fig = plot_flight_time_curve(table)
    >>> len(fig.axes)
    1
    >>> plt.close(fig)
    """
    fig, ax = figure_axes(ax, (7, 4.5))
    confirmed = table[table["confirmed"]]
    for arcs, group in confirmed.groupby("coast_arcs"):
        ax.plot(group[x], group["tf_days"], "o", ms=4, mfc="none", label=f"local optimum, {int(arcs)} coast arc(s)")
    fastest = confirmed[confirmed["best"]].sort_values(x)
    ax.plot(fastest[x], fastest["tf_days"], "-", color="k", lw=1.2, label="minimum time (indirect-confirmed)")
    ax.set(xlabel="target orbit radius r_f [AU]" if x == "rf_au" else x, ylabel="flight time [days]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def plot_inclination_sweep(table, title: str = "", ax=None):
    """Flight time against the target's inclination, direct and indirect, the confirmed points marked.

    Parameters
    ----------
    table : pandas.DataFrame
        ``esail_ocp.studies.inclination.InclinationSweep.to_dataframe()``: columns
        ``inclination_deg``, ``tf_days``, ``indirect_tf_days`` and ``confirmed``.
    title : str
        The axes' title.
    ax : matplotlib Axes, optional
        Where to draw; by default a new figure.

    Returns
    -------
    matplotlib Figure
        Direct flight times joined, the confirmed indirect ones marked, the others flagged.

    Examples
    --------
    Here from a made-up table (an inclination sweep's in practice):

    >>> import matplotlib.pyplot as plt
    >>> import pandas as pd
    >>> from esail_ocp import plot_inclination_sweep
    >>> table = pd.DataFrame({"inclination_deg": [5.0, 10.0], "tf_days": [210.0, 220.0],
    ...                       "indirect_tf_days": [210.0, 220.0], "confirmed": [True, True]})
    >>> fig = plot_inclination_sweep(table, title="1 AU circles")
    >>> fig.axes[0].get_title()
    '1 AU circles'
    >>> plt.close(fig)
    """
    fig, ax = figure_axes(ax, (7, 4.5))
    ax.plot(table["inclination_deg"], table["tf_days"], "-", color="k", lw=1.2, label="direct (collocation)")
    confirmed = table[table["confirmed"]]
    ax.plot(
        confirmed["inclination_deg"], confirmed["indirect_tf_days"], "o", ms=5, mfc="none", label="indirect (shooting), confirmed"
    )
    unconfirmed = table[~table["confirmed"]]
    if len(unconfirmed):
        ax.plot(unconfirmed["inclination_deg"], unconfirmed["tf_days"], "x", color="C3", label="not confirmed")
    ax.set(xlabel="target inclination [deg]", ylabel="flight time [days]", title=title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def plot_sweep_curves(table, x: str = "a0_mm_s2", group: str = "alpha_max_deg", title: str = "", ax=None):
    """Flight time against ``x``, one curve per value of ``group``, as the papers' Fig. 8.

    Points that did not converge are left out; points the indirect solver did not confirm are
    drawn hollow. A table without the ``group`` column (a sweep of the attitude model, which has
    no cone to sweep) is one curve per ``propulsion``.

    Parameters
    ----------
    table : pandas.DataFrame
        A sweep's table (:func:`esail_ocp.studies.sweep.sweep`): ``x``, ``group`` (or
        ``propulsion``), ``status``, ``tf_days`` and, optionally, ``indirect_status``.
    x : str
        The column on the horizontal axis.
    group : str
        The column whose values make the curves.
    title : str
        The axes' title.
    ax : matplotlib Axes, optional
        Where to draw; by default a new figure.

    Returns
    -------
    matplotlib Figure
        One curve per value of ``group``.

    Examples
    --------
    Here from a made-up table (a sweep's in practice):

    >>> import matplotlib.pyplot as plt
    >>> import pandas as pd
    >>> from esail_ocp import plot_sweep_curves
    >>> table = pd.DataFrame({"a0_mm_s2": [0.5, 1.0, 0.5, 1.0], "alpha_max_deg": [20.0, 20.0, 30.0, 30.0],
    ...                       "status": ["optimal"] * 4, "tf_days": [590.0, 420.0, 560.0, 400.0]})
    >>> fig = plot_sweep_curves(table)
    >>> len(fig.axes[0].get_lines())  # one curve per cone angle
    2
    >>> plt.close(fig)
    """
    labels = {"a0_mm_s2": "a0 (acceleration at 1 AU) [mm/s²]", "alpha_max_deg": "alpha_max", "rf_au": "r_f [AU]"}
    units = {"alpha_max_deg": "deg", "rf_au": "AU", "a0_mm_s2": "mm/s²"}
    fig, ax = figure_axes(ax, (7, 4.5))
    ok = table[table["status"] == "optimal"]
    if group in ok:
        curves = [(f"{labels.get(group, group)} = {v:g} {units.get(group, '')}", c) for v, c in ok.groupby(group)]
    elif "propulsion" in ok:
        curves = [(f"propulsion {v}", c) for v, c in ok.groupby("propulsion")]
    else:
        curves = [("every point", ok)]
    for label, curve in curves:
        curve = curve.sort_values(x)
        (line,) = ax.plot(curve[x], curve["tf_days"], "-o", ms=3.5, label=label)
        if "indirect_status" in curve:
            bad = curve[curve["indirect_status"] != "optimal"]
            ax.plot(bad[x], bad["tf_days"], "o", mfc="white", color=line.get_color())
    ax.set(xlabel=labels.get(x, x), ylabel="minimum flight time [days]", title=title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def plot_model_comparison(table, title: str = ""):
    """Flight time against a0 for each E-sail thrust model (top), and the days the attitude model
    adds to each cone model (bottom), one column per target; points the indirect solver did not
    confirm are drawn hollow.

    Parameters
    ----------
    table : pandas.DataFrame
        Rows with ``target``, ``model``, ``a0_mm_s2``, ``status``, ``tf_days``, ``days_added`` and,
        optionally, ``indirect_status`` and ``tf_best_days`` (the refined flight time, drawn
        instead of ``tf_days`` when present; :func:`esail_ocp.studies.figures.reproduce` of
        ``"esail-models"``).
    title : str
        The figure's title.

    Returns
    -------
    matplotlib Figure
        Two rows of axes, one column per target.

    Examples
    --------
    Here from a made-up table:

    >>> import matplotlib.pyplot as plt
    >>> import pandas as pd
    >>> from esail_ocp import plot_model_comparison
    >>> table = pd.DataFrame({"target": ["mars"] * 4, "model": ["cone", "cone", "attitude", "attitude"],
    ...                       "a0_mm_s2": [0.5, 1.0, 0.5, 1.0], "status": ["optimal"] * 4,
    ...                       "tf_days": [590.0, 420.0, 610.0, 435.0], "days_added": [None, None, 20.0, 15.0]})
    >>> fig = plot_model_comparison(table)
    >>> len(fig.axes)  # flight times above, days added below
    2
    >>> plt.close(fig)
    """
    targets = list(dict.fromkeys(table["target"]))
    fig, axes = plt.subplots(2, len(targets), figsize=(5.5 * len(targets), 7), sharex=True, squeeze=False, layout="constrained")
    ok = table[table["status"] == "optimal"]
    tf = "tf_best_days" if "tf_best_days" in table else "tf_days"
    for j, target in enumerate(targets):
        top, bottom = axes[0, j], axes[1, j]
        for model, curve in ok[ok["target"] == target].groupby("model", sort=False):
            curve = curve.sort_values("a0_mm_s2")
            (line,) = top.plot(curve["a0_mm_s2"], curve[tf], "-o", ms=3.5, label=model)
            if "indirect_status" in curve:
                bad = curve[curve["indirect_status"] != "optimal"]
                top.plot(bad["a0_mm_s2"], bad[tf], "o", mfc="white", color=line.get_color())
            if curve["days_added"].notna().any():
                bottom.plot(
                    curve["a0_mm_s2"], curve["days_added"], "-o", ms=3.5, color=line.get_color(), label=f"against {model}"
                )
        top.set(ylabel="minimum flight time [days]", title=target)
        bottom.set(
            xlabel="a0 (acceleration at 1 AU; a_c for the attitude model) [mm/s²]",
            ylabel="days added by the attitude model [days]",
        )
        for ax in (top, bottom):
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
    if title:
        fig.suptitle(title)
    return fig


@dataclass(frozen=True)
class CurveStyle:
    """How :func:`plot_curves` labels and draws its curves.

    Parameters
    ----------
    xlabel, ylabel : str
        Axis labels, with units.
    group_label : str
        Legend label format, e.g. ``"T_e = {:g} eV"``.
    title : str
        The axes' title.
    styles : sequence of str
        Line styles, one per group in order (the papers draw in black and white); empty: solid
        lines in matplotlib's colours.

    Examples
    --------
    >>> from esail_ocp import CurveStyle
    >>> style = CurveStyle("V0 [kV]", "dF/ds [nN/m]", "T_e = {:g} eV", styles=("-k", "--k"))
    >>> style.group_label.format(12.0)
    'T_e = 12 eV'
    """

    xlabel: str
    ylabel: str
    group_label: str
    title: str = ""
    styles: tuple = ()


def plot_curves(table, x: str, y: str, group: str, *, style: CurveStyle, ax=None):
    """One line of ``y`` against ``x`` per value of ``group``: the papers' parametric figures.

    Parameters
    ----------
    table : pandas.DataFrame
        The curves' points.
    x, y, group : str
        Columns.
    style : CurveStyle
        The axis labels, the legend's label format, the title and the line styles.
    ax : matplotlib Axes, optional
        Where to draw; by default a new figure.

    Returns
    -------
    matplotlib Figure
        One line per value of ``group``, in the table's order.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> import pandas as pd
    >>> from esail_ocp import CurveStyle, plot_curves
    >>> table = pd.DataFrame({"v0_kv": [5.0, 20.0, 5.0, 20.0], "force": [100.0, 500.0, 120.0, 560.0], "te_ev": [12.0, 12.0, 24.0, 24.0]})
    >>> fig = plot_curves(table, "v0_kv", "force", "te_ev", style=CurveStyle("V0 [kV]", "dF/ds [nN/m]", "T_e = {:g} eV"))
    >>> [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    ['T_e = 12 eV', 'T_e = 24 eV']
    >>> plt.close(fig)
    """
    fig, ax = figure_axes(ax, (6.5, 4.5))
    styles = style.styles
    for k, (value, curve) in enumerate(table.groupby(group, sort=False)):
        curve = curve.sort_values(x)
        line_style = styles[k % len(styles)] if styles else "-"
        ax.plot(curve[x], curve[y], line_style, label=style.group_label.format(value))
    ax.set(xlabel=style.xlabel, ylabel=style.ylabel, title=style.title)
    ax.title.set_fontsize(10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def plot_table(table, title: str = "", float_format: str = "{:.4f}"):
    """A table as a figure (Mengali et al. 2012, Table 1), numbers formatted to the paper's digits.

    Parameters
    ----------
    table : pandas.DataFrame
        The rows and columns to show.
    title : str
        The axes' title.
    float_format : str
        The format of every float cell (``str.format``).

    Returns
    -------
    matplotlib Figure
        One axes holding the table.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> import pandas as pd
    >>> from esail_ocp import plot_table
    >>> fig = plot_table(pd.DataFrame({"T_k/T_0": ["2", "3"], "beta_min": [0.1, 0.2]}), float_format="{:.2f}")
    >>> cells = fig.axes[0].tables[0].get_celld()
    >>> cells[1, 1].get_text().get_text()  # row 0 is the header
    '0.10'
    >>> plt.close(fig)
    """
    cells = [
        [float_format.format(v) if isinstance(v, (float, np.floating)) else str(v) for v in row]
        for row in table.itertuples(index=False)
    ]
    fig, ax = plt.subplots(figsize=(min(2 + 1.1 * len(table.columns), 16), 0.6 + 0.24 * (len(table) + 1)), layout="constrained")
    ax.axis("off")
    tab = ax.table(cellText=cells, colLabels=list(table.columns), loc="center", cellLoc="center")
    tab.auto_set_font_size(False)
    tab.set_fontsize(8)
    ax.set_title(title, fontsize=10)
    return fig


def plot_aphelion_curves(table, title: str = ""):
    """Aphelion distance and the radial acceleration there against beta (Mengali et al. 2012, Fig. 4).

    Parameters
    ----------
    table : pandas.DataFrame
        ``beta``, ``aphelion_r0`` (r_a / r0) and ``aphelion_accel`` (r'' at r_a, mu_sun / r0^2).
    title : str
        The figure's title.

    Returns
    -------
    matplotlib Figure
        The two panels side by side.

    Examples
    --------
    Here from a made-up table (:func:`esail_ocp.studies.figures.reproduce`'s ``"mqa2012-fig4"`` in practice):

    >>> import matplotlib.pyplot as plt
    >>> import pandas as pd
    >>> from esail_ocp import plot_aphelion_curves
    >>> table = pd.DataFrame({"beta": [0.1, 0.2], "aphelion_r0": [1.3, 4.0], "aphelion_accel": [-0.3, -0.01]})
    >>> fig = plot_aphelion_curves(table, title="kappa = 1")
    >>> [ax.get_title() for ax in fig.axes]
    ['(a) aphelion distance', '(b) radial component of acceleration']
    >>> plt.close(fig)
    """
    fig, (ax_a, ax_b) = subplots(1, 2, figsize=(11, 4.2), title=title)
    ax_a.plot(table["beta"], table["aphelion_r0"], "-k", label="aphelion distance r_a / r0")
    ax_b.plot(table["beta"], table["aphelion_accel"], "-k", label="radial acceleration at r_a")
    ax_a.set(xlabel="dimensionless characteristic acceleration beta", ylabel="r_a / r0", title="(a) aphelion distance")
    ax_b.set(
        xlabel="dimensionless characteristic acceleration beta",
        ylabel="r'' at r_a [mu_sun / r0²]",
        title="(b) radial component of acceleration",
    )
    for ax in (ax_a, ax_b):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    return fig


def plot_propulsion_comparison(table, x: str = "a0_mm_s2", title: str = "", ax=None):
    """Minimum flight time of each propulsion system against ``x`` (Mengali et al. 2008, Fig. 12).

    Parameters
    ----------
    table : pandas.DataFrame
        Sweep rows with ``propulsion``, ``alpha_max_deg``, ``x``, ``status``, ``tf_days`` and,
        optionally, ``crossover_a0_mm_s2`` (drawn as a dotted vertical line per E-sail curve).
    x : str
        The column on the horizontal axis.
    title : str
        The axes' title.
    ax : matplotlib Axes, optional
        Where to draw; by default a new figure.

    Returns
    -------
    matplotlib Figure
        One curve per propulsion system and cone angle.

    Examples
    --------
    Here from a made-up table (a sweep's in practice):

    >>> import matplotlib.pyplot as plt
    >>> import pandas as pd
    >>> from esail_ocp import plot_propulsion_comparison
    >>> table = pd.DataFrame({"propulsion": ["esail", "esail", "solar-optical", "solar-optical"],
    ...                       "alpha_max_deg": [20.0, 20.0, 90.0, 90.0], "a0_mm_s2": [0.5, 1.0, 0.5, 1.0],
    ...                       "status": ["optimal"] * 4, "tf_days": [590.0, 420.0, 600.0, 400.0]})
    >>> fig = plot_propulsion_comparison(table)
    >>> [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    ['E-sail, alpha_max = 20 deg', 'optical solar sail, alpha_max = 90 deg']
    >>> plt.close(fig)
    """
    fig, ax = figure_axes(ax, (7, 4.5))
    names = {"esail": "E-sail", "solar-ideal": "ideal solar sail", "solar-optical": "optical solar sail"}
    ok = table[table["status"] == "optimal"]
    for (propulsion, alpha), curve in ok.groupby(["propulsion", "alpha_max_deg"], sort=False):
        curve = curve.sort_values(x)
        style = "-o" if propulsion == "esail" else "--s"
        (line,) = ax.plot(
            curve[x], curve["tf_days"], style, ms=3.5, label=f"{names.get(propulsion, propulsion)}, alpha_max = {alpha:g} deg"
        )
        crossover = curve.get("crossover_a0_mm_s2")
        if crossover is not None and crossover.notna().any():
            value = float(crossover.dropna().iloc[0])
            ax.axvline(value, color=line.get_color(), ls=":", lw=1.0, label=f"crossover {value:.2f} mm/s²")
    ax.set(xlabel="a0 (characteristic acceleration at 1 AU) [mm/s²]", ylabel="minimum flight time [days]", title=title)
    ax.title.set_fontsize(10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def plot_unreachable_curve(table, title: str = "", ax=None):
    """Unreachable asteroids against the resonance ratio q (Mengali et al. 2012, Fig. 17).

    Parameters
    ----------
    table : pandas.DataFrame
        ``q``, ``unreachable``, ``infeasible`` and ``both_nodes_inside_half_au`` (the asymptote).
    title : str
        The axes' title.
    ax : matplotlib Axes, optional
        Where to draw; by default a new figure.

    Returns
    -------
    matplotlib Figure
        Both counts on a logarithmic axis, the asymptote dashed.

    Examples
    --------
    Here from a made-up table (:func:`esail_ocp.studies.figures.reproduce`'s ``"mqa2012-fig17"`` in practice):

    >>> import matplotlib.pyplot as plt
    >>> import pandas as pd
    >>> from esail_ocp import plot_unreachable_curve
    >>> table = pd.DataFrame({"q": [1.0, 2.0], "unreachable": [900, 300], "infeasible": [800, 100],
    ...                       "both_nodes_inside_half_au": [20, 20]})
    >>> fig = plot_unreachable_curve(table)
    >>> fig.axes[0].get_yscale()
    'log'
    >>> plt.close(fig)
    """
    fig, ax = figure_axes(ax, (6.5, 4.5))
    ax.plot(table["q"], table["unreachable"], "-k", label="unreachable (infeasible + no node in range)")
    ax.plot(table["q"], table["infeasible"], ":k", label="infeasible (q T_n <= T_0)")
    ax.axhline(
        float(table["both_nodes_inside_half_au"].iloc[0]),
        color="C3",
        ls="--",
        lw=1,
        label=f"both nodes inside 0.5 AU ({int(table['both_nodes_inside_half_au'].iloc[0])})",
    )
    ax.set_yscale("log")
    ax.set(xlabel="resonance ratio q = T_k / T_n", ylabel="number of unreachable asteroids", title=title)
    ax.title.set_fontsize(10)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    return fig


def plot_cumulative_curves(table, y: str, *, ylabel: str, title: str = "", ax=None):
    """``y`` against the cumulative percent of reachable asteroids, one curve per q (Fig. 18).

    Parameters
    ----------
    table : pandas.DataFrame
        ``q``, ``cumulative_percent`` and ``y``.
    y : str
        The column on the vertical axis.
    ylabel : str
        Its label, with units.
    title : str
        The axes' title.
    ax : matplotlib Axes, optional
        Where to draw; by default a new figure.

    Returns
    -------
    matplotlib Figure
        One curve per q.

    Examples
    --------
    Here from a made-up table (:func:`esail_ocp.studies.figures.reproduce`'s ``"mqa2012-fig18"`` in practice):

    >>> import matplotlib.pyplot as plt
    >>> import pandas as pd
    >>> from esail_ocp import plot_cumulative_curves
    >>> table = pd.DataFrame({"q": [1.0, 1.0, 2.0, 2.0], "cumulative_percent": [50.0, 100.0, 50.0, 100.0],
    ...                       "beta_min": [0.05, 0.1, 0.04, 0.08]})
    >>> fig = plot_cumulative_curves(table, "beta_min", ylabel="beta_min")
    >>> len(fig.axes[0].get_lines())
    2
    >>> plt.close(fig)
    """
    from esail_ocp.analytic.radial import ratio_label

    fig, ax = figure_axes(ax, (6.5, 4.5))
    styles = ("-k", "--k", "-.k", ":k", "-C0", "--C0", "-.C0", ":C0")
    for k, (q, curve) in enumerate(table.groupby("q", sort=True)):
        ax.plot(curve["cumulative_percent"], curve[y], styles[k % len(styles)], label=f"q = {ratio_label(float(q))}")
    ax.set(xlabel="cumulative percent of reachable asteroids [%]", ylabel=ylabel, title=title)
    ax.title.set_fontsize(10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def _dates(days) -> list:
    """TDB days from J2000 as datetimes (for a date axis)."""
    from datetime import timedelta

    from esail_ocp.missions.ephemeris import J2000

    return [J2000 + timedelta(days=float(d)) for d in np.atleast_1d(days)]


def plot_departure_scan(table, reference_tf_days: float | None = None, title: str = "", ax=None):
    """Flight time against the departure date, each family of local optima, the fastest joined.

    Parameters
    ----------
    table : pandas.DataFrame
        A departure scan's table (:attr:`esail_ocp.studies.departures.DepartureScan.table`):
        ``depart_days``, ``family``, ``status``, ``tf_days``, ``best``, ``indirect_status``.
    reference_tf_days : float, optional
        The orbit-to-orbit minimum, drawn as a line (no phasing: no date does better).
    title : str
        The axes' title.
    ax : matplotlib Axes, optional
        Where to draw; by default a new figure.

    Returns
    -------
    matplotlib Figure
        Flight time against the date, one series per family.

    Examples
    --------
    Here from a made-up table (:func:`esail_ocp.studies.departures.scan_departures`'s in practice):

    >>> import matplotlib.pyplot as plt
    >>> import pandas as pd
    >>> from esail_ocp import parse_date, plot_departure_scan
    >>> days = [parse_date("2030-01-01"), parse_date("2030-01-11")]
    >>> table = pd.DataFrame({"depart_days": days, "family": [1, 1], "status": ["optimal"] * 2,
    ...                       "tf_days": [400.0, 390.0], "best": [True, True], "indirect_status": ["optimal"] * 2})
    >>> fig = plot_departure_scan(table, reference_tf_days=380.0, title="Earth-Mars")
    >>> fig.axes[0].get_title()
    'Earth-Mars'
    >>> plt.close(fig)
    """
    fig, ax = figure_axes(ax, (8, 4.5))
    ok = table[table["status"] == "optimal"]
    for number, (_, group) in enumerate(ok.groupby("family"), start=1):
        group = group.sort_values("depart_days")
        ax.plot(_dates(group["depart_days"]), group["tf_days"], ".", ms=4, label=f"family {number}")
    best = ok[ok["best"].astype(bool)].sort_values("depart_days")
    ax.plot(_dates(best["depart_days"]), best["tf_days"], "-", color="k", lw=1.0, label="fastest at each date")
    checked = ok[ok["indirect_status"] == "optimal"]
    ax.plot(_dates(checked["depart_days"]), checked["tf_days"], "o", ms=6, mfc="none", color="C3", label="indirect-confirmed")
    if reference_tf_days is not None:
        ax.axhline(reference_tf_days, ls="--", color="0.4", lw=1.0, label=f"orbit to orbit, {reference_tf_days:.1f} days")
    ax.set(xlabel="departure date (TDB)", ylabel="flight time [days]", title=title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.autofmt_xdate()
    return fig
