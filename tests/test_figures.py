"""``esail-ocp reproduce``: every figure of the papers is written, looks like the paper's, and
passes its independent checks.

Reference values and tolerances (each typed from the paper's text):
  * Mengali, Quarta & Janhunen 2008 (MQJ), "Numerical Simulations": 587 days to Mars at
    a0 = 0.5 mm/s^2, alpha_max = 20 deg (whole days; tolerance 1 day); its coast arc "about
    85 days" (read as +-5 days); "the required sail angular rate ... is always less than
    1 deg/day" (Fig. 11).
  * Janhunen & Sandroos 2007, abstract: (5 +- 1) x 10^-8 N/m at 15 kV under average solar wind
    at 1 AU (Fig. 1's 12 eV curve).
  * Mengali, Quarta & Aliasi 2012: beta* = 0.203632 (Eq. (20), six printed decimals, tolerance
    1e-6); r_a ~ 2.06 r0 at 0.9 beta* (Fig. 5 text, tolerance 0.005); beta*_min at theta0 = 0
    (text after Fig. 7); Table 1 (four printed decimals).
  * Direct against indirect (docs/method.md, section 10): 1e-4 on the default mesh, 1e-7 refined.
"""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")

import pandas as pd
import pytest

from esail_ocp.cli import main
from esail_ocp.options import Execution
from esail_ocp.studies.figures import FIGURES, reproduce

from helpers import NEA_FIGURES  # the near-Earth-asteroid figures are tested beside their study (tests/test_nea.py)

#: Figures cheap enough to reproduce at full size in the default run (a few seconds each).
QUICK = ("fig9", "fig10", "fig11", "js2007-fig1", "mqa2012-fig4", "mqa2012-fig7", "mqa2012-fig8", "mqa2012-table1")
#: Of those, the ones drawn on a smaller grid in the default run, with the same checks; full size under
#: -m slow. mqa2012-fig8: 7 of its 19 values of e0 (each point is a scan over theta0), e0 = 0 among them.
SMALLER = {"mqa2012-fig8": {"e0": (0.0, 0.15, 0.3, 0.45, 0.6, 0.75, 0.9)}}
#: The rest, with a coarse grid in the default run; full size under -m slow (fig8b: in test_sweep, the same way).
COARSE = {
    "fig8a": {"alpha_max_deg": (20.0, 35.0), "a0_mm_s2": (0.5, 1.0)},
    # spans the 20-deg crossover, found to 0.01 mm/s^2 (the check below: within the paper's 0.05)
    "fig12": {"alpha_max_deg": (20.0,), "a0_mm_s2": (0.5, 0.6), "crossover_xtol_mm_s2": 1e-2},
    "fig13": {"rf_au": (1.5, 1.6), "solar_rf_au": (1.4, 1.7)},
}


#: The E-sail models' comparison on a coarse grid (test_the_attitude_model_is_never_faster_than_its_cone).
MODELS_COARSE = {"alpha_max_deg": (math.degrees(math.asin(1.0 / 3.0)), 20.0), "a0_mm_s2": (1.0,)}


def test_every_figure_is_tested():
    assert set(QUICK) | set(COARSE) | {"fig8b", "esail-models"} | set(NEA_FIGURES) == set(FIGURES)


def test_the_attitude_model_is_never_faster_than_its_cone(tmp_path):
    """The attitude model's control set (Huo et al. 2018) lies inside the cone model's at
    alpha_max >= asin(1/3) = 19.47 deg (its thrust is at most a_c and within that cone), so on
    the same mission it cannot be faster: on Earth-Mars and Earth-Venus at 1 mm/s^2, against the
    cone at asin(1/3) exactly and at 20 deg, every point is refined and confirmed by the indirect
    solver shot from the refinement (1e-7, docs/refinement.md; or the plain solve to 1e-4, docs/
    method.md section 10), and the attitude model adds days (measured +31.0 and +37.8 on
    Earth-Mars, +20.1 and +23.4 on Earth-Venus)."""
    result = reproduce("esail-models", tmp_path, parameters=MODELS_COARSE, execution=Execution("serial"))
    assert result.ok, result.summary
    _check_looks_like_a_paper_figure("esail-models", result, tmp_path)
    added = result.table["days_added"].dropna()
    assert len(added) == 4 and (added > 0).all()


def _check_looks_like_a_paper_figure(name, reproduction, tmp_path):
    """Written, non-empty, and drawn with labelled axes (units in brackets) and a legend."""
    assert reproduction.figure_path == tmp_path / f"{name}.png" and reproduction.figure_path.stat().st_size > 10_000
    table = pd.read_csv(reproduction.table_path)
    assert len(table) == len(reproduction.table) > 0
    spec = FIGURES[name]
    fig = spec.draw(reproduction.table, {**spec.parameters})
    axes = [ax for ax in fig.axes if ax.axison]
    if name == "mqa2012-table1":  # a table: no axes, but every column of Table 1
        assert not axes
        return
    assert axes
    assert all(ax.get_xlabel() for ax in axes if not ax.get_shared_x_axes().get_siblings(ax)[1:]) and axes[-1].get_xlabel()
    for ax in axes:
        assert ax.get_ylabel()
        assert ax.get_legend() is not None and ax.get_legend().get_texts()
    # every axis names its unit, or is dimensionless by the paper's definition
    dimensionless = ("tau", "beta", "r_a / r0", "r~_t", "e0", "r'' at r_a")
    for label in [ax.get_xlabel() for ax in axes if ax.get_xlabel()] + [ax.get_ylabel() for ax in axes]:
        assert "[" in label or label.startswith(dimensionless) or "beta" in label or "eccentricity" in label, label
    assert any(ax.get_title() for ax in axes) or fig._suptitle is not None


@pytest.mark.parametrize(
    "name, parameters",
    [pytest.param(name, SMALLER.get(name), id=name) for name in QUICK]
    + [pytest.param(name, None, marks=pytest.mark.slow, id=f"{name}-full") for name in SMALLER],
)
def test_quick_figures_reproduce_and_pass_their_checks(name, parameters, tmp_path):
    result = reproduce(name, tmp_path, parameters=parameters)
    assert result.ok, result.summary
    _check_looks_like_a_paper_figure(name, result, tmp_path)
    table = result.table
    if name in ("fig9", "fig10", "fig11"):
        t = table["t_days"]
        assert t.iloc[-1] == pytest.approx(587.0, abs=1.0)  # MQJ 2008
        coasting = table["throttle"] < 0.5
        runs = (coasting != coasting.shift()).cumsum()[coasting]  # one label per run of coast samples
        arcs = [t[idx].max() - t[idx].min() for idx in runs.groupby(runs).groups.values()]
        assert len(arcs) == 1 and arcs[0] == pytest.approx(85.0, abs=5.0)  # one coast arc, "about 85 days"
        assert table["sail_rate_deg_day"].abs().max() < 1.0  # "always less than 1 deg/day"
        assert table.loc[~coasting, "alpha_deg"].abs().max() == pytest.approx(20.0, abs=1e-6)  # alpha at the cone edge
    elif name == "js2007-fig1":
        at = table[(table["te_ev"] == 12.0)]
        force_15kv = at.iloc[(at["v0_kv"] - 15.0).abs().argmin()]["force_nN_m"]
        assert 40.0 <= force_15kv <= 60.0  # (5 +- 1) x 10^-8 N/m
        # hotter electrons, wider sheath, more force (J&S text on Fig. 1), where e V0 >> k T_e
        by_te = table.pivot(index="v0_kv", columns="te_ev", values="force_nN_m")
        by_te = by_te[by_te.index >= 1.0]
        assert (by_te[24.0] > by_te[12.0]).all() and (by_te[12.0] > by_te[6.0]).all()
    elif name == "mqa2012-fig4":
        b_star = table["beta"].iloc[0] / table["beta_over_beta_star"].iloc[0]
        assert b_star == pytest.approx(0.203632, abs=1e-6)  # Eq. (20)
        at = table.iloc[(table["beta_over_beta_star"] - 0.9).abs().argmin()]
        assert at["aphelion_r0"] == pytest.approx(2.06, abs=0.005)
        assert (table["aphelion_accel"] < 0).all()  # Fig. 4(b): negative on (0, beta*)
    elif name == "mqa2012-fig8":
        assert (table["theta0_min_deg"] == 0.0).all()  # the minimum is at the perihelion
        circular = table[table["e0"] == 0.0]
        assert (circular["beta_p0"] - 0.203632).abs().max() <= 1e-6  # Eq. (20): beta* p0 for e0 = 0
    elif name == "mqa2012-table1":
        assert len(table) == 17 and table["max |diff|"].max() <= 5.1e-5  # four printed decimals


@pytest.mark.parametrize("name", sorted(COARSE))
def test_sweep_figures_on_a_coarse_grid(name, tmp_path, capsys):
    result = reproduce(name, tmp_path, parameters=COARSE[name], execution=Execution("processes", progress=True))
    assert result.ok, result.summary
    assert ("reproduce" if name == "fig13" else "sweep") in capsys.readouterr().err  # the tqdm bar
    _check_looks_like_a_paper_figure(name, result, tmp_path)
    table = result.table
    if name == "fig13":
        for propulsion, rows in table.groupby("propulsion"):
            best = rows[rows["best"].astype(bool)]
            assert len(best) == 2 and best["confirmed"].astype(bool).all(), propulsion
            assert best.sort_values("rf_au")["tf_days"].is_monotonic_increasing
    else:
        assert (table["status"] == "optimal").all() and (table["relative_difference_tf"].abs() <= 1e-4).all()
        esail = table[table.get("propulsion", pd.Series("esail", index=table.index)) == "esail"]
        paper = esail[(esail["a0_mm_s2"] == 0.5) & (esail["alpha_max_deg"] == 20.0)]["tf_days"].item()
        assert paper == pytest.approx(587.0, abs=1.0)  # MQJ 2008, Mars
        table = esail
        for _, curve in table.groupby("alpha_max_deg"):  # minimum time cannot grow with a0
            tf = curve.sort_values("a0_mm_s2")["tf_days"].to_numpy()
            assert all(b <= a * (1 + 1e-6) for a, b in zip(tf[:-1], tf[1:]))
    if name == "fig12":  # MQJ, text on Fig. 12: the optical solar sail is faster beyond ~0.55 mm/s^2 at 20 deg
        crossover = result.table["crossover_a0_mm_s2"].dropna().unique()
        assert len(crossover) == 1 and crossover[0] == pytest.approx(0.55, abs=0.05)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["fig8a", "fig12", "fig13"])
def test_sweep_figures_full_size(name, tmp_path):
    result = reproduce(name, tmp_path)
    assert result.ok, result.summary
    _check_looks_like_a_paper_figure(name, result, tmp_path)


def test_reproduce_command_line(tmp_path, capsys):
    assert main(["reproduce", "--list"]) == 0
    listed = capsys.readouterr().out
    assert all(name in listed for name in FIGURES)
    assert main(["reproduce"]) == 2 and "give a NAME" in capsys.readouterr().err
    assert main(["reproduce", "fig99", "--out", str(tmp_path)]) == 2
    assert main(["reproduce", "fig9", "--all", "--out", str(tmp_path)]) == 2
    assert main(["reproduce", "--all", "--out", str(tmp_path / "missing")]) == 2  # refused before any solve
    assert main(["reproduce", "mqa2012-fig4", "--out", str(tmp_path / "missing")]) == 2
    assert main(["reproduce", "mqa2012-table1", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "same case everywhere: True" in out and (tmp_path / "mqa2012-table1.csv").exists()


@pytest.mark.parametrize(
    "name, parameters, match",
    [
        ("fig8a", {"voltage": 3}, "voltage"),
        ("fig8a", {"a0_mm_s2": "abc"}, "a0_mm_s2"),
        ("fig8a", {"a0_mm_s2": 1.0}, "sequence"),
        ("fig8a", {"a0_mm_s2": ()}, "non-empty"),
        ("fig8a", {"a0_mm_s2": (0.5, 0.5)}, "distinct"),
        ("fig8a", {"alpha_max_deg": (-5.0, 20.0)}, r"\[0, 90\)"),
        ("fig9", {"alpha_max_deg": None}, "alpha_max_deg"),
        ("fig9", {"a0_mm_s2": float("nan")}, "a0_mm_s2"),
        ("fig13", {"rf_au": 1.5}, "rf_au"),
        ("js2007-fig1", {"te_ev": (12.0, -6.0)}, "te_ev"),
        ("mqa2012-fig4", {"kappa": 0.0}, "kappa"),
        ("mqa2012-fig4", {"beta_fraction": (0.5, 1.5)}, "beta_fraction"),
        ("mqa2012-fig7", {"e0": (1.0,)}, "e0"),
        ("mqa2012-table1", {"ratio": ("3:x",)}, "ratio"),
        ("mqa2012-table1", {"ratio": "10"}, "sequence"),
    ],
)
def test_reproduce_refuses_bad_parameters(tmp_path, name, parameters, match):
    with pytest.raises(ValueError, match=match):
        reproduce(name, tmp_path, parameters=parameters)
    assert not list(tmp_path.iterdir())  # refused before anything was written


def test_reproduce_refuses_bad_options(tmp_path):
    with pytest.raises(ValueError, match="backend"):
        reproduce("mqa2012-fig4", tmp_path, execution=Execution("threads"))
    with pytest.raises(ValueError, match="workers"):
        reproduce("mqa2012-fig4", tmp_path, execution=Execution("processes", workers=0))
    with pytest.raises(ValueError, match="out_dir"):
        reproduce("mqa2012-fig4", tmp_path / "missing")


def test_a_sweep_figure_whose_points_all_fail_is_reported_not_raised(tmp_path):
    """A sweep in which no point solved has no indirect columns; the summary must still be made."""
    from esail_ocp.studies import figures_mengali2008

    failed = pd.DataFrame(
        {"alpha_max_deg": [20.0], "a0_mm_s2": [0.5], "status": ["maxiter"], "message": ["x"], "tf_days": [float("nan")]}
    )
    ok, summary = figures_mengali2008._sweep_summary(failed)
    assert not ok and "0 of 1 points converged" in summary
    # integer resonance ratios are the printed rows "3", "4", ... and are compared with them
    result = reproduce("mqa2012-table1", tmp_path, parameters={"ratio": (3, "3:2")})
    assert result.ok and list(result.table["paper case"]) == ["b", "a"]


def test_follow_families_checks_its_input():
    from esail_ocp import Sail
    from esail_ocp.studies.families import follow_families

    with pytest.raises(ValueError, match="sail"):
        follow_families([1.5], "0.5 mm/s^2")
    with pytest.raises(ValueError, match="rf_values"):
        follow_families([], Sail(0.5, 30.0))
    with pytest.raises(ValueError, match="rf_au"):
        follow_families([1.5, -2.0], Sail(0.5, 30.0))
    with pytest.raises(ValueError, match="max_families"):
        follow_families([1.5], Sail(0.5, 30.0), max_families=-1)


def test_sweep_curves_of_a_table_without_a_cone():
    """plot_sweep_curves on an attitude-model sweep (no alpha_max_deg column): one curve per
    propulsion, labelled so; a cone sweep keeps one curve per alpha_max. The numbers are
    placeholders: only the drawing is tested."""
    from esail_ocp.plotting import plot_sweep_curves

    huo = pd.DataFrame({"propulsion": "esail-huo", "a0_mm_s2": [1.0, 2.0], "status": "optimal", "tf_days": [500.0, 450.0]})
    fig = plot_sweep_curves(huo)
    assert [t.get_text() for t in fig.axes[0].get_legend().get_texts()] == ["propulsion esail-huo"]
    cone = huo.drop(columns="propulsion").assign(alpha_max_deg=[20.0, 30.0])
    fig = plot_sweep_curves(cone)
    assert len(fig.axes[0].get_lines()) == 2


def test_a_sweep_point_is_confirmed_by_its_plain_or_its_refined_agreement():
    """The figures' check (figures_mengali2008._sweep_summary): a point whose plain solve is 5e-4 from its
    indirect solution is confirmed when its refinement is within 1e-7 of it (CONFIRM_REL_TF), not
    when the refinement is 1e-6 off; without refined columns the plain bound (1e-4) alone."""
    from esail_ocp.studies.figures_mengali2008 import _sweep_summary

    base = {"status": ["optimal"], "indirect_status": ["optimal"], "relative_difference_tf": [5e-4]}
    assert _sweep_summary(pd.DataFrame({**base, "relative_difference_refined_tf": [1e-8]}))[0]
    assert not _sweep_summary(pd.DataFrame({**base, "relative_difference_refined_tf": [1e-6]}))[0]
    assert not _sweep_summary(pd.DataFrame(base))[0]
    assert _sweep_summary(pd.DataFrame({**base, "relative_difference_tf": [5e-5]}))[0]
