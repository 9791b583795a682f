"""The nodal-flyby study of near-Earth asteroids (Mengali, Quarta & Aliasi 2012, section 6).

Three tiers: the pieces against the paper's equations worked by hand (Eq. (41), Eqs. (35)-(38)
against Table 1), the vectorised study against the package's per-body resonance analysis (an
independent search: radial.resonance bracket-and-polishes the energy-line slope on a grid), and
the paper's printed numbers on the GTOC5 list. The populations differ (the paper: NEODyS,
January 2011, "7600 bodies"; GTOC5: 7075, mostly mid-2010), so the printed counts are compared
through esail_ocp.studies.figures_nea.population_check, whose tolerance is the binomial spread of a
6.9 % thinning of the paper's population (3 sigma) plus one body for the elements' epochs; that
module's docstring gives the reasoning.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from esail_ocp import Sail, compare, solve, solve_indirect
from esail_ocp.analytic import flight_times
from esail_ocp.analytic.parking import ParkingOrbit
from esail_ocp.cli import main
from esail_ocp.missions import NodalFlybyMission, Unreachable
from esail_ocp.studies.figures import FIGURES, reproduce
from esail_ocp.studies.figures_nea import (
    PAPER_BOTH_NODES_INSIDE_HALF_AU,
    PAPER_POPULATION,
    PAPER_UNREACHABLE,
    TABLE_2_PUBLISHED,
    TABLE_2_Q,
    population_check,
)
from esail_ocp.studies.flyby import steered_flyby
from esail_ocp.studies.nea import (
    STUDY_COLUMNS,
    nodal_study,
    nodal_study_per_body,
    node_distances,
    resonant_orbits,
    unreachable_counts,
)

from helpers import NEA_FIGURES


@pytest.fixture(scope="module")
def paper_study(gtoc5):
    """The paper's setting: the 1/r law (kappa = 1), q = 1, 3:2, 2 (Table 2's columns)."""
    return nodal_study(gtoc5, q=("1", "3:2", "2", "3", "4", "5"), kappa=1.0)


# -- the pieces ---------------------------------------------------------------------------------
def test_node_distances_eq41_by_hand():
    # Eq. (41) worked by hand: a = 1, e = 0.5 gives p = 0.75; w = 0 puts the ascending node at
    # perihelion (0.75 / 1.5 = 0.5) and the descending one at aphelion (0.75 / 0.5 = 1.5);
    # w = 90 deg puts both at p; w = 180 deg swaps the first case.
    r_asc, r_desc = node_distances([1.0, 1.0, 1.0], [0.5, 0.5, 0.5], [0.0, 90.0, 180.0])
    np.testing.assert_allclose(r_asc, [0.5, 0.75, 1.5], rtol=1e-15)
    np.testing.assert_allclose(r_desc, [1.5, 0.75, 0.5], rtol=1e-15)


def test_resonant_orbits_against_table_1():
    # Mengali et al. 2012, Table 1 (r0 = 1 AU): T_k/T_0 = 2 -> r_p 0.6218, r_a 2.5530; 3:2 -> 0.6726,
    # 1.9481; 10 -> 0.5303, 8.7529. Four printed decimals: tolerance half a unit, 5e-5 (+ rounding).
    _, _, r_p, r_a = resonant_orbits([2.0, 1.5, 10.0])
    np.testing.assert_allclose(r_p, [0.6218, 0.6726, 0.5303], atol=5.1e-5)
    np.testing.assert_allclose(r_a, [2.5530, 1.9481, 8.7529], atol=5.1e-5)
    a_k, e_k, _, _ = resonant_orbits([1.0, 0.5])  # T_k <= T_0: no orbit with p = r0 (section 5)
    assert np.isnan(a_k).all() and np.isnan(e_k).all()


@pytest.mark.parametrize(
    "kappas",
    [
        pytest.param((0.5, 7.0 / 6.0, 2.5), id="3_kappas"),
        pytest.param((0.5, 1.0, 7.0 / 6.0, 1.5, 2.5), id="5_kappas", marks=pytest.mark.slow),
    ],
)
def test_vectorised_study_equals_the_per_body_resonance_analysis(gtoc5, mpc, kappas):
    """Same statuses, cases, beta_min and r_j as a loop over radial.resonance, for several kappa
    (the vectorised case test x_a <= x_t assumes the slope h(x) is unimodal: this checks it; by
    default at the two ends of the range and the package's 7/6, all five under -m slow), on a
    spread sample of both catalogues. Both are double-precision evaluations of the same closed
    form: 1e-12 relative."""
    cases = set()
    for cat, step in ((gtoc5, 97), (mpc, 613)):
        sample = cat.elements.iloc[::step].reset_index(drop=True)
        for kappa in kappas:
            fast = nodal_study(sample, q=(1.0, "3:2", 2.0, 3.0), kappa=kappa).table
            slow = nodal_study_per_body(sample, q=(1.0, "3:2", 2.0, 3.0), kappa=kappa)
            assert (fast["status"].astype(str).to_numpy() == slow["status"].to_numpy()).all()
            assert (fast["case"].fillna("-").to_numpy() == slow["case"].fillna("-").to_numpy()).all()
            cases |= set(fast["case"].dropna())
            reach = slow["reachable"].to_numpy()
            assert reach.sum() > 0.8 * len(slow)
            for column in ("beta_min", "jettison_au", "r_p_au", "r_a_au"):
                np.testing.assert_allclose(fast[column].to_numpy()[reach], slow[column].to_numpy()[reach], rtol=1e-12)
    # both cases occur, so both branches were compared
    assert cases == {"a", "b"}


def test_table_columns_and_statuses(paper_study, gtoc5):
    t = paper_study.table
    assert tuple(t.columns) == STUDY_COLUMNS
    assert len(t) == gtoc5.n_bodies * len(paper_study.q)
    assert paper_study.to_dataframe() is t
    at1 = paper_study.at("1")
    # infeasible exactly when q T_n <= T_0 (section 6): at q = 1, the bodies with a <= 1 AU
    assert ((at1["status"] == "infeasible") == (at1["a_au"] <= 1.0 + 1e-9)).all()
    unreachable = at1[~at1["reachable"]]
    assert unreachable[["beta_min", "a0_min_mm_s2", "jettison_au"]].isna().all().all()
    reach = at1[at1["reachable"]]
    assert (reach["asc_in_range"] | reach["desc_in_range"]).all()
    # beta_min never above beta* (case b is beta* itself) and a0 in mm/s^2 = beta x 5.930 (IAU values)
    assert (reach["beta_min"] <= paper_study.beta_star * (1 + 1e-12)).all()
    assert reach["a0_min_mm_s2"].to_numpy() == pytest.approx(reach["beta_min"].to_numpy() * 5.9301, rel=1e-4)
    assert (reach.loc[reach["case"] == "b", "beta_min"] == paper_study.beta_star).all()
    assert paper_study.beta_star == pytest.approx(0.203632, abs=1e-6)  # Eq. (20), kappa = 1
    # the bodies with both nodes inside r0 / 2 are unreachable for every q: r_p > r0 / 2 (Eq. (35))
    inside = paper_study.table[(paper_study.table["r_asc_au"] < 0.5) & (paper_study.table["r_desc_au"] < 0.5)]
    assert not inside["reachable"].any()
    with pytest.raises(ValueError, match="q = '7'"):
        paper_study.at("7")


def test_one_body_by_hand(gtoc5):
    """433 Eros in the GTOC5 file (line 5: a 1.45815287, e 0.222828423, w 178.757943): Eq. (41)
    and the resonant orbit at q = 1, computed here from the paper's formulas."""
    study = nodal_study(gtoc5, q=1, kappa=1.0)
    row = study.for_body("433 Eros").iloc[0]
    assert study.for_body(1).equals(study.for_body("Eros"))  # Eros is the file's second row (line 5)
    with pytest.raises(ValueError, match="body"):
        study.for_body(7075)
    with pytest.raises(ValueError, match="position"):
        nodal_study(gtoc5.elements, q=1).for_body("Eros")
    a, e, w = 1.45815287, 0.222828423, math.radians(178.757943)
    p = a * (1 - e * e)
    assert row["r_asc_au"] == pytest.approx(p / (1 + e * math.cos(w)), rel=1e-14)
    assert row["r_desc_au"] == pytest.approx(p / (1 + e * math.cos(math.pi - w)), rel=1e-14)
    a_k = a  # q = 1: T_k = T_n (Eq. (37) with r0 = 1 AU)
    assert row["r_p_au"] == pytest.approx(a_k * (1 - math.sqrt(1 - 1 / a_k)), rel=1e-13)  # Eq. (35)
    assert row["r_a_au"] == pytest.approx(a_k * (1 + math.sqrt(1 - 1 / a_k)), rel=1e-13)  # Eq. (36)
    # r_a = 2.2755 < r_t = 3.5129 (kappa = 1): case a, Eq. (39), beta_min = (E~_k + 1/2) / ln(r_a)
    assert row["case"] == "a" and row["jettison_au"] == pytest.approx(row["r_a_au"], rel=1e-14)
    assert row["beta_min"] == pytest.approx((-1 / (2 * a_k) + 0.5) / math.log(row["r_a_au"]), rel=1e-13)


# -- against the paper ---------------------------------------------------------------------------
def test_population_check_is_a_real_check():
    assert population_check(16, 16, 7075)[0]
    assert not population_check(40, 16, 7075)[0]  # far outside the thinning's spread
    assert not population_check(700, 824, 7075)[0]
    assert population_check(824, 824, PAPER_POPULATION)[0]  # the same population: exact within 1


def test_paper_counts_on_the_gtoc5_list(paper_study, gtoc5):
    """Mengali et al. 2012, text on Fig. 17: 16 NEAs with both nodes inside 0.5 AU; 824 (10.8 %)
    unreachable at q = 1, 33 (0.43 %) at q = 2."""
    assert gtoc5.n_bodies == 7075
    c1, c2 = paper_study.counts("1"), paper_study.counts("2")
    assert c1["both_nodes_inside_half_au"] == c2["both_nodes_inside_half_au"]
    assert population_check(c1["both_nodes_inside_half_au"], PAPER_BOTH_NODES_INSIDE_HALF_AU, gtoc5.n_bodies)[0]
    for q, counts in ((1.0, c1), (2.0, c2)):
        count, percent = PAPER_UNREACHABLE[q]
        ok, text = population_check(counts["unreachable"], count, gtoc5.n_bodies)
        assert ok, text
        # the percentages, a share of each population, agree to the same relative spread
        assert counts["unreachable_percent"] == pytest.approx(percent, rel=(3 * math.sqrt(count * 0.069) + 1) / count)
        assert counts["unreachable"] == counts["infeasible"] + counts["no_node_in_range"]


def test_table_2_every_cell(paper_study, gtoc5):
    """Mengali et al. 2012, Table 2, every cell, rows read by their labels (the extracted order
    0.07, 0.2, 0.1, ... is not the order of the accelerations: read in it, the q = 1 column would
    fall from 5 to 2; read by label every column rises, as a cumulative count must)."""
    printed_order = (0.07, 0.2, 0.1, 0.3, 0.4, 0.5)
    assert any(TABLE_2_PUBLISHED[b][0] < TABLE_2_PUBLISHED[a][0] for a, b in zip(printed_order, printed_order[1:]))
    labels = sorted(TABLE_2_PUBLISHED)
    for k in range(3):
        assert all(TABLE_2_PUBLISHED[a][k] <= TABLE_2_PUBLISHED[b][k] for a, b in zip(labels, labels[1:]))
    for x, printed in TABLE_2_PUBLISHED.items():
        for q, n_paper in zip(TABLE_2_Q, printed):
            ok, text = population_check(paper_study.reachable_with(x, q), n_paper, gtoc5.n_bodies)
            assert ok, f"a0 <= {x}, q = {q}: {text}"


def test_fig18_claims(paper_study):
    """Mengali et al. 2012, text on Fig. 18: beta_min and r_j increase with q, and for q > 3 nearly
    all reachable bodies need beta* (read as >= 90 %, measured here); r_j = r_a (Eq. (36)) where
    the jettison is at the aphelion."""
    qs = sorted(paper_study.q)
    for q1, q2 in zip(qs, qs[1:]):
        lo, hi = paper_study.at(q1), paper_study.at(q2)
        both = lo["reachable"].to_numpy() & hi["reachable"].to_numpy()
        assert (hi["beta_min"].to_numpy()[both] >= lo["beta_min"].to_numpy()[both] * (1 - 1e-12)).all()
        assert (hi["jettison_au"].to_numpy()[both] > lo["jettison_au"].to_numpy()[both]).all()
        assert paper_study.at(q2)["beta_min"].median() >= paper_study.at(q1)["beta_min"].median()
    fractions = {q: paper_study.counts(q)["case_b_fraction"] for q in qs}
    assert all(fractions[q] >= 0.9 for q in qs if q >= 3.0) and fractions[1.0] < 0.5
    assert all(a < b for a, b in zip(list(fractions.values()), list(fractions.values())[1:]))
    a = paper_study.table[paper_study.table["case"] == "a"]
    a_k = np.cbrt((a["q"] * 2 * math.pi * a["a_au"] ** 1.5) ** 2 / (4 * math.pi**2))  # Eq. (37), canonical
    np.testing.assert_allclose(a["jettison_au"], a_k * (1 + np.sqrt(1 - 1 / a_k)), rtol=1e-12)  # Eq. (36)


def test_unreachable_counts_fall_to_the_asymptote(gtoc5):
    table = unreachable_counts(gtoc5, q=np.round(np.arange(1.0, 20.01, 0.5), 2), kappa=1.0)
    assert (np.diff(table["unreachable"]) <= 0).all()  # Fig. 17 falls with q
    assert (table["unreachable"] >= table["both_nodes_inside_half_au"]).all()
    # as q grows r_p -> r0 / 2 and r_a -> infinity: only the bodies whose nodes are both inside
    # 0.5 AU stay, the paper's horizontal asymptote ("impossible for a set of 16 NEAs"); at q = 20,
    # r_p = 0.5004 AU and r_a is 30 AU, beyond every node of the list
    assert table["unreachable"].iloc[-1] == table["both_nodes_inside_half_au"].iloc[-1]
    same = nodal_study(gtoc5, q=(1.0, 2.0), kappa=1.0)
    assert int(table.loc[table["q"] == 1.0, "unreachable"].iloc[0]) == same.counts(1.0)["unreachable"]


def test_kappa_changes_beta_not_geometry(gtoc5):
    """The thrust law changes beta_min and r_j, not which bodies are reachable: the node test
    involves only the coast orbit (p = r0, period q T_n)."""
    one, seven = nodal_study(gtoc5, q=(1, 2), kappa=1.0), nodal_study(gtoc5, q=(1, 2))
    assert (one.table["status"] == seven.table["status"]).all()
    # beta* at kappa = 7/6 by brute force: Eq. (17)-(20) generalised, beta* = sup over x > 0 of
    # (1 - e^-x)^2 / (2 g(x)), g(x) = (e^((1 - kappa) x) - 1) / (1 - kappa), on a fine grid
    x = np.linspace(1e-4, 15.0, 2_000_001)
    g = np.expm1(-x / 6.0) / (-1.0 / 6.0)
    assert seven.kappa == pytest.approx(7 / 6) and seven.beta_star == pytest.approx(
        np.max((-np.expm1(-x)) ** 2 / (2 * g)), rel=1e-9
    )
    assert not (one.table["beta_min"].dropna() == seven.table["beta_min"].dropna()).all()


def test_mpc_population_summary(mpc):
    study = nodal_study(mpc, q=(1, "3:2", 2), kappa=1.0)
    s = study.summary([0.1, 0.5])
    assert s["n_bodies"] == 40871 and s["excluded_not_nea"] == 3 and s["skipped_malformed"] == 0  # data README
    assert [x["q"] for x in s["studies"]] == [1.0, 1.5, 2.0]
    for entry in s["studies"]:
        assert entry["unreachable"] + entry["reachable"] == 40871
        assert [c["a0_max_mm_s2"] for c in entry["reachable_with_a0"]] == [0.1, 0.5]
        assert entry["reachable_with_a0"][0]["count"] <= entry["reachable_with_a0"][1]["count"]
    assert "Minor Planet Center" in s["notice"]
    json.dumps(s)  # JSON-ready


def test_study_input_is_checked(gtoc5):
    with pytest.raises(ValueError, match="q"):
        nodal_study(gtoc5, q="3:0")
    with pytest.raises(ValueError, match="q"):
        nodal_study(gtoc5, q=())
    with pytest.raises(ValueError, match="distinct"):
        nodal_study(gtoc5, q=(1, "1"))
    with pytest.raises(ValueError, match="q = 5000"):
        nodal_study(gtoc5, q=5000)
    with pytest.raises(ValueError, match="q = None"):
        nodal_study(gtoc5, q=None)
    assert nodal_study(gtoc5, q=np.int64(2)).q == (2.0,)
    with pytest.raises(ValueError, match="no rows"):
        nodal_study(pd.DataFrame({"a_au": [], "e": [], "argp_deg": []}))
    with pytest.raises(ValueError, match="argp_deg = nan"):
        nodal_study(pd.DataFrame({"a_au": [1.5], "e": [0.1], "argp_deg": [math.nan]}))
    with pytest.raises(ValueError, match="a_au = 'x'"):
        nodal_study(pd.DataFrame({"a_au": ["x"], "e": [0.1], "argp_deg": [0.0]}))
    with pytest.raises(ValueError, match="q T_n / T_0"):  # beyond the resonance analysis' range
        nodal_study(pd.DataFrame({"designation": ["far"], "a_au": [1e300], "e": [0.1], "argp_deg": [0.0]}), q=1)
    with pytest.raises(ValueError, match="kappa"):
        nodal_study(gtoc5, kappa=0.0)
    with pytest.raises(ValueError, match="missing columns"):
        nodal_study(pd.DataFrame({"a_au": [1.5]}))
    with pytest.raises(ValueError, match="row 1"):
        nodal_study(pd.DataFrame({"a_au": [1.5, 1.2], "e": [0.1, 1.2], "argp_deg": [0.0, 0.0]}))
    with pytest.raises(ValueError, match="catalogue"):
        nodal_study(42)
    with pytest.raises(ValueError, match="a0_max_mm_s2"):
        nodal_study(gtoc5, q=1).reachable_with(-1.0, 1)


# -- beyond the paper: the steered minimum-time flyby -----------------------------------------------
def test_steered_flyby_of_eros_direct_and_indirect(gtoc5):
    """433 Eros, q = 1, a0 = 1 mm/s^2, alpha_max = 20 deg (kappa = 7/6). No paper gives this: the
    check is the package's independent one, direct against indirect to <= 1e-4 relative (the
    plain direct method's accuracy), and the re-simulated final-state error <= 1e-6 (canonical)."""
    flight = steered_flyby("433 Eros", 1, Sail(a0_mm_s2=1.0, alpha_max_deg=20.0), catalogue=gtoc5)
    assert flight.success and len(flight.attempts) == 2  # both nodes, 1.783 and 1.133 AU, in reach
    for attempt in flight.attempts:
        assert attempt.status == "optimal" and attempt.indirect_status == "optimal", attempt.hint
        assert abs(attempt.relative_difference_tf) <= 1e-4
        assert attempt.final_state_error <= 1e-6
    assert flight.best.tf_days == min(a.tf_days for a in flight.attempts)
    # the arrival: at the node's distance, with the resonant orbit's energy (Eqs. (34), (41))
    xf = flight.indirect.x[:, -1]
    assert xf[0] == pytest.approx(flight.best.node_au, abs=1e-9)
    assert 0.5 * (xf[2] ** 2 + xf[3] ** 2) - 1 / xf[0] == pytest.approx(-0.5 / 1.45815287, abs=1e-9)
    # steering beats the radial-thrust minimum: 1 mm/s^2 is below the radial a0_min (1.21 mm/s^2)
    assert flight.radial.a0_min_mm_s2 > 1.0
    d = flight.to_dict()
    assert d["best_node"] == flight.best.node and d["tf_days"] == flight.tf_days
    assert len(flight.to_dataframe()) == flight.direct.t.size
    json.dumps(d)


def test_nodal_flyby_mission_checks_and_guess():
    with pytest.raises(ValueError, match="ratio"):
        NodalFlybyMission(ratio=1.0, node_au=1.2)
    with pytest.raises(ValueError, match="node_au"):
        NodalFlybyMission(ratio=1.5, node_au=-1.0)
    with pytest.raises(ValueError, match="e0"):
        NodalFlybyMission(ratio=1.5, node_au=1.2, orbit=ParkingOrbit(1.0, 0.1))
    mission = NodalFlybyMission(ratio=1.5, node_au=1.6)
    psi = mission.terminal_constraints(np.array([1.6, 0.3, 0.1, math.sqrt(2 / 1.6 - 1 / mission.a_k_au - 0.01)]))
    assert psi[0] == 0.0 and psi[1] == pytest.approx(0.0, abs=1e-15)
    # a sail far too weak meets neither node by the guess, and says why, with the radial minimum
    with pytest.raises(Unreachable, match="radial thrust"):
        NodalFlybyMission(ratio=1.5, node_au=0.6).initial_guess(Sail(a0_mm_s2=0.05, alpha_max_deg=0.0))
    weak = solve(NodalFlybyMission(ratio=1.5, node_au=0.6), Sail(a0_mm_s2=0.05, alpha_max_deg=0.0))
    assert weak.status == "unreachable" and "mm/s^2" in weak.hint
    with pytest.raises(ValueError, match="alpha_max_deg"):
        steered_flyby("433 Eros", 1, Sail(1.0, 0.0))
    with pytest.raises(ValueError, match="e = 1.5"):
        steered_flyby(pd.Series({"a_au": 1.5, "e": 1.5, "argp_deg": 0.0}), 1, Sail(1.0, 20.0))
    with pytest.raises(ValueError, match="missing columns"):
        steered_flyby(pd.Series({"a_au": 1.5}), 1, Sail(1.0, 20.0))
    # below T_0 a radial-only sail cannot lower the energy: infeasible, as the paper says
    with pytest.raises(Unreachable, match="infeasible"):
        NodalFlybyMission(ratio=0.9, node_au=0.9).initial_guess(Sail(a0_mm_s2=1.0, alpha_max_deg=0.0))


def test_steered_flyby_below_one_year_lowers_the_energy(gtoc5):
    """99942 Apophis (GTOC5 line 409: a = 0.9223399 AU) at q = 1: q T_n < T_0, which the paper
    calls infeasible for radial thrust; a steered sail lowers its energy by retrograde thrust.
    Direct and indirect agree to <= 1e-4, re-simulated final-state error <= 1e-6."""
    flight = steered_flyby("Apophis", 1, Sail(a0_mm_s2=1.0, alpha_max_deg=20.0), catalogue=gtoc5)
    assert flight.period_ratio == pytest.approx(0.9223399**1.5, rel=1e-12) and flight.period_ratio < 1.0
    assert not flight.radial.reachable  # the paper's radial analysis: infeasible
    assert flight.success
    for attempt in flight.attempts:
        assert attempt.status == "optimal" and attempt.indirect_status == "optimal"
        assert abs(attempt.relative_difference_tf) <= 1e-4 and attempt.final_state_error <= 1e-6
    xf = flight.indirect.x[:, -1]
    assert 0.5 * (xf[2] ** 2 + xf[3] ** 2) - 1 / xf[0] == pytest.approx(-0.5 / 0.9223399, abs=1e-9)  # Eq. (34), a_k = a_n


def test_radial_thrust_flyby_time_is_the_quadrature():
    """With alpha_max = 0 and a0 above the radial minimum, the minimum-time flyby thrusts until the
    resonant orbit's energy, where the energy line of Eq. (14) (generalised to kappa) reaches
    E~_k, then coasts on that orbit to the node: its time is the quadrature of the radial motion
    (Mengali et al. 2012, Eqs. (1) and (7)) plus the Keplerian coast. The indirect solution is
    integrated to 1e-12, so it must match the quadrature to ~1e-9; the plain direct one to its
    mesh accuracy, 1e-5 on the default mesh."""
    a = 1.45815287  # Eros, GTOC5 line 5; q = 1, its ascending node (Eq. (41))
    mission = NodalFlybyMission(ratio=a**1.5, node_au=1.782950663)
    sail = Sail(a0_mm_s2=2.0, alpha_max_deg=0.0)
    orbit, k, beta = ParkingOrbit(), sail.kappa, sail.a0
    gap = 0.5 - 0.5 / mission.a_k_au  # E~_k - E~0 (Eq. (34))
    r_j = math.exp(math.log1p((1 - k) * gap / beta) / (1 - k))  # g(x_j) = gap / beta
    t_quad = flight_times.powered_time_days(beta, r_j, orbit, k) + flight_times.coast_time_days(
        r_j, mission.node_au, -0.5 / mission.a_k_au, orbit
    )
    direct = solve(mission, sail)
    assert direct.success, direct.hint
    indirect = solve_indirect(mission, sail, direct)
    assert indirect.success, indirect.message
    assert indirect.tf_days == pytest.approx(t_quad, rel=1e-9)
    assert direct.tf_days == pytest.approx(t_quad, rel=1e-5)
    assert abs(compare(direct, indirect).relative_difference_tf) <= 1e-4
    assert direct.verification.final_state_error <= 1e-6


# -- figures, command line, benchmark --------------------------------------------------------------


@pytest.mark.parametrize("name", NEA_FIGURES)
def test_nea_figures_reproduce_with_their_checks(name, tmp_path):
    result = reproduce(name, tmp_path)
    assert result.ok, result.summary
    assert result.figure_path.stat().st_size > 10_000 and len(pd.read_csv(result.table_path)) == len(result.table)
    fig = FIGURES[name].draw(result.table, FIGURES[name].parameters)
    axes = [ax for ax in fig.axes if ax.axison]
    if name == "mqa2012-table2":
        assert not axes and "paper q = 1" in result.table
        assert "within the population's reach: True" in result.summary
    else:
        assert axes and all(ax.get_xlabel() and ax.get_ylabel() and ax.get_legend() for ax in axes)
    if name == "mqa2012-fig17":
        assert "paper 824" in result.summary and "paper 16" in result.summary


def test_nea_figure_on_the_mpc_population(tmp_path):
    result = reproduce("mqa2012-table2", tmp_path, parameters={"catalogue": "mpc"})
    assert result.ok and "mpc, 40871 NEAs" in result.summary and "paper" not in " ".join(result.table.columns)
    with pytest.raises(ValueError, match="catalogue"):
        reproduce("mqa2012-fig17", tmp_path, parameters={"catalogue": "nowhere.json"})
    with pytest.raises(ValueError, match="q"):
        reproduce("mqa2012-fig18", tmp_path, parameters={"q": ("1", "x")})


def test_cli_nea_json(capsys, tmp_path):
    out = tmp_path / "nea.csv"
    assert main(["nea", "--kappa", "1", "--q", "1", "3:2", "2", "--a0-max-mm-s2", "0.3", "0.5", "--json", "--out", str(out)]) == 0
    s = json.loads(capsys.readouterr().out)
    assert {"n_bodies", "skipped_malformed", "excluded_not_nea", "studies"} <= set(s)
    assert s["n_bodies"] == 7075
    entry = s["studies"][0]
    assert {"q", "infeasible", "unreachable", "both_nodes_inside_half_au", "reachable", "reachable_with_a0"} <= set(entry)
    # the counts are the study's (Table 2 at kappa = 1: 16 and 82 at q = 1 on this list, checked
    # against the paper in test_table_2_every_cell)
    study = nodal_study("gtoc5", q=(1, "3:2", 2), kappa=1.0)
    for got, q in zip(s["studies"], study.q):
        assert got["reachable_with_a0"] == [{"a0_max_mm_s2": x, "count": study.reachable_with(x, q)} for x in (0.3, 0.5)]
        assert got["unreachable"] == study.counts(q)["unreachable"]
    assert [e["q"] for e in s["studies"]] == [1.0, 1.5, 2.0]
    table = pd.read_csv(out)
    assert len(table) == 3 * 7075 and set(table["status"]) <= {"reachable", "infeasible", "no node in range"}


def test_cli_nea_one_body_and_parquet(capsys, tmp_path):
    pytest.importorskip("pyarrow")
    out = tmp_path / "nea.parquet"
    assert main(["nea", "--catalogue", "mpc", "--name", "Eros", "--q", "1", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "433 Eros" in text and "case a" in text and "Minor Planet Center" in text
    assert len(pd.read_parquet(out)) == 40871


@pytest.mark.parametrize(
    "args, needle",
    [
        (["--q", "3:0"], "q = '3:0'"),
        (["--q", "0"], "q = '0'"),
        (["--q", "nan"], "q = 'nan'"),
        (["--kappa", "-1"], "kappa"),
        (["--catalogue", "/nowhere/x.json"], "nowhere"),
        (["--name", "No Such Asteroid"], "No Such Asteroid"),
        (["--a0-mm-s2", "1.0"], "--name"),
        (["--a0-max-mm-s2", "0"], "a0-max-mm-s2"),
        (["--out", "/nowhere/t.csv"], "nowhere"),
        (["--out", "t.txt"], "t.txt"),
        (["--name", "433", "--a0-mm-s2", "1", "--propulsion", "esail-huo", "--alpha-max-deg", "20"], "--alpha-max-deg = 20.0"),
        (["--name", "433", "--a0-mm-s2", "1", "--pitch-max-deg", "30"], "--pitch-max-deg = 30.0"),
    ],
)
def test_cli_nea_bad_input_exit_2(args, needle, capsys):
    assert main(["nea", *args]) == 2
    err = capsys.readouterr().err
    assert needle in err and len(err.strip().splitlines()) == 1


def test_reproduce_catalogue_option(capsys, tmp_path):
    assert main(["reproduce", "mqa2012-fig17", "--out", str(tmp_path), "--catalogue", "mpc"]) == 0
    assert "mpc, 40871 NEAs" in capsys.readouterr().out
    assert main(["reproduce", "mqa2012-table1", "--out", str(tmp_path), "--catalogue", "mpc"]) == 2
    assert "near-Earth-asteroid figures only" in capsys.readouterr().err


def test_benchmark_quick():
    """Small, always-run version of benchmarks/bench_nea.py: the vectorised study >= 50x faster than
    the per-body loop over the same bodies, with identical answers."""
    from pathlib import Path

    script = Path(__file__).resolve().parents[1] / "benchmarks" / "bench_nea.py"
    proc = subprocess.run([sys.executable, str(script), "--quick"], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    result = json.loads(proc.stdout.strip().splitlines()[-1])
    assert result["ok"] and result["speedup"] >= 50.0 and result["same_status"] and result["same_case"]
    assert result["mpc_bodies"] == 40871 and result["mpc_whole_s"] > 0.0


def test_cli_nea_steered_flyby_with_the_attitude_model(capsys):
    """nea --propulsion esail-huo: 433 Eros at q = 1, 1 mm/s^2, under the attitude model (Huo et
    al. 2018). The ascending node is confirmed by the indirect solution (1e-4, docs/method.md
    section 10; measured 2.0e-7) and slower than under the 20-deg cone model, whose set contains
    the attitude model's; alpha_max_deg null in the JSON."""
    import json

    argv = ["nea", "--name", "433 Eros", "--q", "1", "--a0-mm-s2", "1", "--json"]
    assert main([*argv, "--propulsion", "esail-huo"]) == 1  # the descending node's indirect check fails
    huo = json.loads(capsys.readouterr().out)["steered"][0]
    descending = next(a for a in huo["attempts"] if a["node"] == "descending")
    assert descending["status"] == "optimal" and descending["indirect_status"] == "failed"
    assert main(argv) == 0
    cone = json.loads(capsys.readouterr().out)["steered"][0]
    assert huo["propulsion"] == "esail-huo" and huo["alpha_max_deg"] is None and cone["alpha_max_deg"] == 20.0
    ascending = next(a for a in huo["attempts"] if a["node"] == "ascending")
    assert ascending["indirect_status"] == "optimal" and abs(ascending["relative_difference_tf"]) <= 1e-4
    assert ascending["tf_days"] > next(a for a in cone["attempts"] if a["node"] == "ascending")["tf_days"]
