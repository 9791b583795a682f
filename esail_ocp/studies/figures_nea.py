"""Mengali, Quarta & Aliasi 2012, section 6: Figs. 17 and 18 and Table 2, on a real NEA catalogue.

The builders of ``esail-ocp reproduce mqa2012-fig17 | mqa2012-fig18 | mqa2012-table2``
(declared in :mod:`esail_ocp.studies.figures_mqa2012`, registered in
:data:`esail_ocp.studies.figures.FIGURES`). Each runs :mod:`esail_ocp.studies.nea` on the catalogue
named by the ``catalogue`` parameter: ``"gtoc5"`` (the default, the list closest to the paper's
population) or ``"mpc"`` (today's), or a path.

The paper's population is not at hand. It used the NEODyS catalogue of 14 January 2011, "7600
bodies"; the GTOC5 list has 7075, mostly at a mid-2010 epoch. For a count n_paper of the paper,
the bodies missing from the GTOC5 list are taken as a random thinning of the paper's population,
a fraction f = 1 - 7075 / 7600 = 6.9 %: the GTOC5 count is then expected to be n_paper (1 - f),
with the binomial spread sqrt(n_paper f (1 - f)). A count is within the population's reach when
it lies within three such standard deviations of that, plus one body for the different epochs of
the elements (a body near a threshold crosses it). That is a statement about the populations, not
a fitted tolerance, and :func:`population_check` applies it to every printed number.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

#: Mengali et al. 2012, section 6: the NEODyS population of January 2011 "consists of 7600 bodies".
PAPER_POPULATION = 7600
#: Mengali et al. 2012, text on Fig. 17: unreachable asteroids at q = 1 and q = 2, (count, percent).
PAPER_UNREACHABLE = {1.0: (824, 10.8), 2.0: (33, 0.43)}
#: Mengali et al. 2012, text on Fig. 17: "a nodal flyby mission is impossible for a set of 16 NEAs"
#: (both nodes inside r0 / 2 = 0.5 AU).
PAPER_BOTH_NODES_INSIDE_HALF_AU = 16
#: Mengali et al. 2012, Table 2: reachable NEAs with a0_min <= x [mm/s^2], for q = 1, 3:2, 2.
#: The extracted table prints the rows 0.07, 0.2, 0.1, 0.3, 0.4, 0.5; the counts are cumulative
#: (a_earth <= x), so each column must rise with x, and it does when the rows are read by their
#: labels (0.1 -> 2, 0, 0; 0.2 -> 5, 2, 0), not in the printed order (5 before 2). They are read by
#: their labels here.
TABLE_2_PUBLISHED = {
    0.07: (1, 0, 0),
    0.1: (2, 0, 0),
    0.2: (5, 2, 0),
    0.3: (19, 7, 1),
    0.4: (45, 15, 2),
    0.5: (88, 25, 3),
}
#: The resonance ratios of Table 2's columns.
TABLE_2_Q = ("1", "3:2", "2")
#: Mengali et al. 2012, text on Fig. 18: "for q > 3 nearly all of the asteroids population is
#: reachable with an E-sail of beta_min = beta*"; "nearly all" is read as at least 90 %.
NEARLY_ALL = 0.9


def population_check(n_package: int, n_paper: int, n_bodies: int, paper_population: int = PAPER_POPULATION) -> tuple[bool, str]:
    """Is a count on a smaller catalogue within reach of the paper's count on its population?

    The module docstring gives the reasoning: expected n_paper (1 - f), f = 1 - n_bodies /
    paper_population, spread sqrt(n_paper f (1 - f)); allowed: 3 spreads + 1 body.

    Returns
    -------
    (ok, text) : tuple
    """
    f = max(0.0, 1.0 - n_bodies / paper_population)
    expected = n_paper * (1.0 - f)
    sigma = math.sqrt(n_paper * f * (1.0 - f))
    bound = 3.0 * sigma + 1.0
    ok = abs(n_package - expected) <= bound
    return ok, f"{n_package} (paper {n_paper}; expected {expected:.1f} +- {bound:.1f} on {n_bodies} of {paper_population} bodies)"


def _is_paper_setting(p, study) -> bool:
    return float(p["kappa"]) == 1.0 and p["catalogue"] == "gtoc5"


def _catalogue_label(study) -> str:
    return f"{study.source}, {study.n_bodies} NEAs"


def fig17_table(p, execution=None):
    """Unreachable asteroids against q, with the paper's q = 1 and 2 and its asymptote."""
    from esail_ocp.data.catalogues import read_catalogue
    from esail_ocp.studies.nea import unreachable_counts

    catalogue = read_catalogue(p["catalogue"])
    table = unreachable_counts(catalogue, q=p["q"], kappa=float(p["kappa"]))
    table.insert(0, "catalogue", catalogue.source)
    table.insert(1, "kappa", float(p["kappa"]))
    table = table.sort_values("q", ignore_index=True)
    n = catalogue.n_bodies
    falling = bool(np.all(np.diff(table["unreachable"]) <= 0))
    floor = bool((table["unreachable"] >= table["both_nodes_inside_half_au"]).all())
    half = int(table["both_nodes_inside_half_au"].iloc[0])
    parts = [
        f"{_catalogue_label(catalogue)}: unreachable falls with q: {falling}; never below the "
        f"{half} bodies with both nodes inside 0.5 AU: {floor}; at q = {table['q'].iloc[-1]:g}: {int(table['unreachable'].iloc[-1])}"
    ]
    ok = falling and floor
    if _is_paper_setting(p, catalogue):
        good, text = population_check(half, PAPER_BOTH_NODES_INSIDE_HALF_AU, n)
        ok &= good
        parts.append(f"both nodes inside 0.5 AU {text}")
        for q, (count, percent) in PAPER_UNREACHABLE.items():
            row = table[np.isclose(table["q"], q)]
            if row.empty:
                continue
            good, text = population_check(int(row["unreachable"].iloc[0]), count, n)
            ok &= good
            parts.append(f"q = {q:g}: unreachable {text}, {float(row['unreachable_percent'].iloc[0]):.2f} % (paper {percent} %)")
    return table, bool(ok), "; ".join(parts)


def draw_fig17(table, p):
    """Fig. 17 from :func:`fig17_table`'s table."""
    from esail_ocp.plotting import plot_unreachable_curve

    return plot_unreachable_curve(
        table,
        title=(
            f"Mengali et al. 2012, Fig. 17: unreachable NEAs against q, "
            f"{table['catalogue'].iloc[0]}, kappa = {float(p['kappa']):g}"
        ),
    )


#: Cumulative percentages at which Fig. 18's curves are tabulated.
FIG18_PERCENT = tuple(np.round(np.linspace(0.0, 100.0, 201), 2))


def fig18_table(p, execution=None):
    """beta_min and r_j against the cumulative percent of reachable asteroids, one curve per q."""
    from esail_ocp.analytic.well import work
    from esail_ocp.data.catalogues import read_catalogue
    from esail_ocp.studies.nea import nodal_study

    catalogue = read_catalogue(p["catalogue"])
    study = nodal_study(catalogue, q=p["q"], kappa=float(p["kappa"]))
    t = study.table
    rows = []
    for q in sorted(study.q):
        reach = t[np.isclose(t["q"], q) & t["reachable"]]
        beta = np.sort(reach["beta_min"].to_numpy())
        r_j = np.sort(reach["jettison_au"].to_numpy())
        pct = np.asarray(FIG18_PERCENT)
        empty = len(reach) == 0  # e.g. q = 1 on a list of Atens only: a curve of nothing, drawn as such
        rows.append(
            pd.DataFrame(
                {
                    "catalogue": study.source,
                    "kappa": study.kappa,
                    "q": q,
                    "reachable": len(reach),
                    "cumulative_percent": pct,
                    "beta_min": np.nan if empty else np.quantile(beta, pct / 100.0, method="inverted_cdf"),
                    "jettison_au": np.nan if empty else np.quantile(r_j, pct / 100.0, method="inverted_cdf"),
                    "case_b_fraction": np.nan if empty else float((reach["case"] == "b").mean()),
                }
            )
        )
    table = pd.concat(rows, ignore_index=True)
    # every body reachable at consecutive q: its beta_min and r_j must not fall as q grows (the
    # rows of each q hold the catalogue in the same order)
    qs = sorted(study.q)
    per_q = {q: t[np.isclose(t["q"], q)] for q in qs}
    rising_beta = rising_rj = True
    for q1, q2 in zip(qs[:-1], qs[1:]):
        lo, hi = per_q[q1], per_q[q2]
        both = lo["reachable"].to_numpy() & hi["reachable"].to_numpy()
        rising_beta &= bool(np.all(hi["beta_min"].to_numpy()[both] >= lo["beta_min"].to_numpy()[both] * (1.0 - 1e-12)))
        rising_rj &= bool(np.all(hi["jettison_au"].to_numpy()[both] > lo["jettison_au"].to_numpy()[both]))
    # r_j = r_a where the jettison is at the aphelion (case a), with r_a from the paper's own
    # Eqs. (36)-(37) in T_k = q T_n, written apart from the study's formulas; and at every r_j
    # the energy line of beta_min (Eq. (14), any kappa) has reached the resonant orbit's energy
    reach = t[t["reachable"]]
    case_a = reach[reach["case"] == "a"]
    T_k = case_a["q"] * 2.0 * math.pi * case_a["a_au"] ** 1.5  # canonical: mu = 1, r0 = 1 AU
    a_k = np.cbrt(T_k**2 / (4.0 * math.pi**2))
    r_a_eq36 = a_k * (1.0 + np.sqrt(1.0 - 1.0 / a_k))
    at_aphelion = float(np.max(np.abs(case_a["jettison_au"] - r_a_eq36) / r_a_eq36)) if len(case_a) else 0.0
    energy_gap = (
        float(np.max(np.abs(-0.5 + reach["beta_min"] * work(np.log(reach["jettison_au"]), study.kappa) + 0.5 / reach["a_k_au"])))
        if len(reach)
        else 0.0
    )
    fractions = {q: float((per_q[q][per_q[q]["reachable"]]["case"] == "b").mean()) for q in qs if per_q[q]["reachable"].any()}
    nobody = [q for q in qs if not per_q[q]["reachable"].any()]
    high = {q: f for q, f in fractions.items() if q >= 3.0}
    nearly_all = bool(high) and all(f >= NEARLY_ALL for f in high.values())
    ok = rising_beta and rising_rj and at_aphelion <= 1e-12 and energy_gap <= 1e-12 and (nearly_all or not high)
    summary = (
        f"{_catalogue_label(study)}: every body's beta_min and r_j rise with q: {rising_beta}, {rising_rj}; "
        f"r_j = r_a (Eq. (36)) for every case-a body (largest relative difference {at_aphelion:.1e}); the energy line of "
        f"beta_min reaches the orbit's energy at r_j (largest gap {energy_gap:.1e}); share of the reachable bodies that "
        f"need beta* ({study.beta_star:.6f}): "
        + ", ".join(f"q = {q:g}: {f:.1%}" for q, f in fractions.items())
        + (f"; no reachable body at q = {', '.join(f'{q:g}' for q in nobody)}" if nobody else "")
        + (f" (paper: nearly all for q > 3; read as >= {NEARLY_ALL:.0%}: {nearly_all})" if high else "")
    )
    return table, bool(ok), summary


def draw_fig18(table, p):
    """Fig. 18, panels (a) beta_min and (b) r_j, from :func:`fig18_table`'s table."""
    from esail_ocp.plotting import plot_cumulative_curves, subplots

    fig, (ax_b, ax_r) = subplots(
        1,
        2,
        figsize=(11, 4.2),
        title=(
            f"Mengali et al. 2012, Fig. 18: nodal flyby from the 1 AU circle, {table['catalogue'].iloc[0]}, kappa = {float(p['kappa']):g}"
        ),
    )
    plot_cumulative_curves(table, "beta_min", ylabel="beta_min", title="(a) dimensionless characteristic acceleration", ax=ax_b)
    plot_cumulative_curves(table, "jettison_au", ylabel="jettison distance r_j [AU]", title="(b) jettison distance", ax=ax_r)
    return fig


def table2_table(p, execution=None):
    """Reachable asteroids with a0_min <= x for each q, beside the paper's Table 2."""
    from esail_ocp.data.catalogues import read_catalogue
    from esail_ocp.studies.nea import nodal_study

    catalogue = read_catalogue(p["catalogue"])
    study = nodal_study(catalogue, q=p["q"], kappa=float(p["kappa"]))
    paper = _is_paper_setting(p, catalogue)
    rows, ok, worst = [], True, []
    for x in p["a0_max_mm_s2"]:
        row = {"a0_max_mm_s2": float(x)}
        for label, q in zip(p["q"], study.q):
            n = study.reachable_with(float(x), q)
            row[f"q = {label}"] = n
            printed = TABLE_2_PUBLISHED.get(float(x))
            if paper and printed is not None and str(label) in TABLE_2_Q:
                n_paper = printed[TABLE_2_Q.index(str(label))]
                good, text = population_check(n, n_paper, catalogue.n_bodies)
                row[f"paper q = {label}"] = n_paper
                ok &= good
                if not good:
                    worst.append(f"a0 <= {x:g}, q = {label}: {text}")
        rows.append(row)
    table = pd.DataFrame(rows)
    count_columns = [c for c in table.columns if c.startswith("q = ")]
    rising = bool((table.sort_values("a0_max_mm_s2")[count_columns].diff().fillna(0) >= 0).all().all())
    ok &= rising
    summary = f"{_catalogue_label(catalogue)}: counts rise with a0 in every column: {rising}"
    if paper:
        compared = sum(1 for c in table.columns if c.startswith("paper"))
        summary += (
            f"; every cell against the paper's Table 2 (rows read by their labels) within the population's reach: "
            f"{not worst}" + (f" ({'; '.join(worst)})" if worst else "") + f" [{compared} columns compared]"
        )
    return table, bool(ok), summary


def draw_table2(table, p):
    """Table 2 as a figure, from :func:`table2_table`'s table."""
    from esail_ocp.plotting import plot_table

    return plot_table(
        table,
        title=(
            f"Mengali et al. 2012, Table 2: reachable NEAs with a0_min <= a0_max, {p['catalogue']}, kappa = {float(p['kappa']):g}"
        ),
        float_format="{:g}",
    )
