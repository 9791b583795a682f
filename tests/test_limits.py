"""Limits on what a user can ask for, and budgets on the loops that answer.

A request beyond a limit (a mesh too large to build, an orbit through the Sun, an acceleration no
sail has) is refused with a ValueError naming the parameter, its value and the valid range before
any solve starts, so these tests take milliseconds. A loop that reaches its budget (the
refinement's passes, its wall time, its mesh) ends with a status that says which budget.
"""

from __future__ import annotations

import time

import pytest

from esail_ocp import (
    EscapeMission,
    FlybyOptions,
    InclinationOptions,
    KeplerOrbit,
    OrbitTransfer,
    ParkingOrbit,
    RefineOptions,
    Rendezvous,
    Sail,
    SolveOptions,
    solve,
)
from esail_ocp._validate import PERIHELION_FLOOR_AU
from esail_ocp.direct import refine as refine_module
from esail_ocp.direct.radial import solve_escape
from esail_ocp.direct.refine import TIME_BUDGET_MESSAGE, refine
from esail_ocp.missions.planar import DistanceMission, NodalFlybyMission
from esail_ocp.models.esail import MAX_A0_MM_S2
from esail_ocp.models.esail_huo import HuoSail
from esail_ocp.models.solar_sail import SolarSail
from esail_ocp.options import MAX_NODES, REFINE_MAX_TIME_S
from esail_ocp.studies.propulsion import CrossoverSearch

# --- the mesh ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "make",
    [
        lambda n: SolveOptions(nodes=n),
        lambda n: FlybyOptions(nodes=n),
        lambda n: InclinationOptions(nodes=n),
        lambda n: solve_escape(nodes=n),
    ],
    ids=["SolveOptions", "FlybyOptions", "InclinationOptions", "solve_escape"],
)
def test_a_mesh_beyond_max_nodes_is_refused_wherever_a_node_count_is_given(make):
    # ten million nodes reached 6.3 GB in 22 s without an end
    with pytest.raises(ValueError, match=r"^nodes = 10000000 is out of range: must be an integer in \[11, 4001\]"):
        make(10_000_000)
    with pytest.raises(ValueError, match=r"^nodes = 4002 "):
        make(MAX_NODES + 1)


def test_the_mesh_range_ends_at_max_nodes():
    assert SolveOptions(nodes=MAX_NODES).nodes == MAX_NODES == 4001
    with pytest.raises(ValueError, match="MAX_NODES"):
        SolveOptions(nodes=MAX_NODES + 1)


def test_the_refinement_never_grows_a_mesh_beyond_the_solver_ceiling():
    # a multi-phase interval costs what a single-phase one does: one ceiling for both
    assert refine_module.MAX_INTERVALS <= MAX_NODES - 1


# --- the perihelion floor ---------------------------------------------------------------------


def test_the_floor_is_the_suns_radius():
    # IAU 2015 Resolution B3 nominal solar radius 695,700 km over the IAU 2012 au, 149,597,870.7 km
    assert PERIHELION_FLOOR_AU == pytest.approx(695_700.0 / 149_597_870.7, rel=1e-12)
    just_clear, just_inside = 1.001 * PERIHELION_FLOOR_AU, 0.999 * PERIHELION_FLOOR_AU
    assert Rendezvous(rf_au=just_clear).rf_au == just_clear
    assert KeplerOrbit(1.0, 1.0 - just_clear).e == 1.0 - just_clear
    assert ParkingOrbit(1.0, 1.0 - just_clear).e0 == 1.0 - just_clear
    for make in (lambda: Rendezvous(rf_au=just_inside), lambda: KeplerOrbit(1.0, 1.0 - just_inside)):
        with pytest.raises(ValueError, match="PERIHELION_FLOOR_AU"):
            make()


@pytest.mark.parametrize(
    "make, name, value",
    [
        (lambda: KeplerOrbit(1.5, 0.9999, 1.0, 0.0, 0.0), "e", "0.9999"),  # perihelion 1.5e-4 AU
        (lambda: KeplerOrbit(0.001, 0.0), "a_au", "0.001"),  # a circle inside the Sun
        (lambda: OrbitTransfer(KeplerOrbit(1.5, 0.9999, 1.0)), "e", "0.9999"),
        (lambda: EscapeMission(ParkingOrbit(1.0, 0.9999)), "e0", "0.9999"),  # perihelion 1e-4 AU
        (lambda: ParkingOrbit(a_au=0.002), "a_au", "0.002"),
        (lambda: Rendezvous(rf_au=1e-9), "rf_au", "1e-09"),
        (lambda: Rendezvous(rf_au=1.5, r0_au=0.004), "r0_au", "0.004"),
        (lambda: DistanceMission(distance_au=1e-3), "distance_au", "0.001"),
        (lambda: NodalFlybyMission(node_au=1e-3), "node_au", "0.001"),
    ],
    ids=["elements", "elements-a", "transfer", "escape-e0", "parking-a", "rf_au", "r0_au", "distance", "node"],
)
def test_a_problem_inside_the_sun_is_refused_naming_the_parameter(make, name, value):
    with pytest.raises(ValueError, match=rf"^{name} = {value} is out of range: .*PERIHELION_FLOOR_AU = 0.00465047 AU"):
        make()


def test_a_dive_is_never_aimed_inside_the_sun():
    # a parking orbit at 0.02 AU: the mission's own radius floor (a tenth of it) is inside the Sun
    mission = EscapeMission(ParkingOrbit(a_au=0.02))
    with pytest.raises(ValueError, match=r"^perihelion_au = 0.003 is out of range: must be in \(0.00465047, 0.02\)"):
        mission.dive_guess(Sail(1.0, 20.0), 0.003)


# --- the acceleration -------------------------------------------------------------------------


@pytest.mark.parametrize(
    "make",
    [lambda a0: Sail(a0, 20.0), lambda a0: SolarSail(a0), lambda a0: HuoSail(a0)],
    ids=["esail", "solar", "huo"],
)
def test_an_acceleration_beyond_any_sail_is_refused(make):
    # 1e308 ended in Diverging_Iterates (and, in nea, 84 lines of numpy warnings)
    with pytest.raises(ValueError, match=r"^a0_mm_s2 = 1e\+308 is out of range: must be in \(0, 100\] mm/s\^2"):
        make(1e308)
    assert make(MAX_A0_MM_S2).a0_mm_s2 == 100.0


def test_searches_over_a0_stay_within_the_sails_range():
    with pytest.raises(ValueError, match=r"^bracket_mm_s2 = \(0.5, 500.0\) is out of range"):
        CrossoverSearch(bracket_mm_s2=(0.5, 500.0))


# --- the refinement's budgets -----------------------------------------------------------------


def test_refine_options_refuse_a_bad_time_budget():
    for bad in (0.0, -1.0, float("inf"), float("nan")):
        with pytest.raises(ValueError, match="^max_time_s = "):
            RefineOptions(max_time_s=bad)
    assert RefineOptions().max_time_s == REFINE_MAX_TIME_S


def test_refinement_stops_between_passes_when_its_time_budget_is_spent(mars_solution):
    # IPOPT's own clock lifted (the caller's options win): the budget is checked before each pass
    options = RefineOptions(tolerance=1e-11, max_time_s=1e-3, ipopt_options={"max_wall_time": 1e6})
    stopped = refine(mars_solution, options)
    assert stopped.status == "failed" and stopped.message == TIME_BUDGET_MESSAGE
    assert len(stopped.steps) == 1 and stopped.steps[0].message == "Solve_Succeeded"
    assert "max_time_s = 0.001 s" in stopped.hint and stopped.tf_days is None
    assert stopped.plain is mars_solution and mars_solution.success


def test_refinement_stops_inside_a_pass_when_its_time_budget_is_spent(mars_solution):
    stopped = refine(mars_solution, RefineOptions(tolerance=1e-11, max_time_s=1e-3))
    assert stopped.status == "failed" and stopped.message == TIME_BUDGET_MESSAGE
    assert [s.message for s in stopped.steps] == ["Maximum_WallTime_Exceeded"]


@pytest.mark.slow
def test_the_runaway_refinement_ends_within_its_budget():
    # Earth to 2.34 AU at 2.62 mm/s^2, 34.9 deg, tolerance 1e-11 ran 464 s on a mesh allowed to
    # grow to 6000 intervals; the local error stalls near 1.6e-10 (measured: 27 s, stopped when
    # the mesh would need 4813 intervals)
    t0 = time.perf_counter()
    answer = solve(Rendezvous(rf_au=2.34), Sail(2.62, 34.9), SolveOptions(refine=RefineOptions(tolerance=1e-11)))
    elapsed = time.perf_counter() - t0
    assert answer.plain.success and answer.status == "failed"
    assert "MAX_INTERVALS = 4000" in answer.hint or "max_time_s" in answer.hint
    assert max(step.intervals for step in answer.steps) <= refine_module.MAX_INTERVALS
    assert elapsed < REFINE_MAX_TIME_S
