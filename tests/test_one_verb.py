"""One verb: ``solve(mission, sail, options=None)`` answers every mission kind from the starts the
mission supplies, at least as well as the specialised entry points it replaced. The 3D orbit
transfer and the dated window are checked in tests/test_dated.py, beside the fixtures that
solve them."""

from __future__ import annotations

import pytest

from esail_ocp import EscapeMission, Rendezvous, Sail, solve
from esail_ocp.direct.multistart import StartResult
from esail_ocp.missions.base import MissionBase
from esail_ocp.missions.starts import GuessStart
from esail_ocp.options import SolveOptions


def test_circle_to_circle_is_one_start_and_the_papers_answer(mars_solution):
    """Earth-Mars at 0.5 mm/s^2, 20 deg (Mengali et al. 2008, "Numerical Simulations": 587 days,
    given to the day): one start, the mission's own first guess, so no list of starts."""
    mission = Rendezvous.to_target("mars")
    assert [s.start for s in mission.starts(mars_solution.sail)] == ["first guess"]
    assert mars_solution.starts == ()
    assert mars_solution.tf_days == pytest.approx(587.0, abs=0.5)


def test_steered_escape_starts_from_the_spiral_and_the_dive():
    """Escape from the 1 AU circle at 1 mm/s^2, 20 deg: the spiral start (docs/method.md, section
    20: 1223.83 days, to the table's 0.01 days) and the dive to 0.7 AU; the verb keeps the dive,
    and is at least as fast as the dive's specialised call before it,
    ``solve(mission, sail, guess=mission.dive_guess(sail, 0.7))`` (to the NLP's 1e-9)."""
    mission, sail = EscapeMission(), Sail(1.0, 20.0)
    solution = solve(mission, sail)
    assert solution.success, solution.hint
    spiral, dive = solution.starts
    assert isinstance(spiral, StartResult) and spiral.start == "first guess" and dive.start == "dive to 0.7 AU"
    assert spiral.tf_days == pytest.approx(1223.83, abs=0.01)
    specialised = solve(mission, sail, guess=mission.dive_guess(sail, 0.7))
    assert solution.tf_days <= specialised.tf_days * (1.0 + 1e-9) and solution.tf_days < 0.6 * spiral.tf_days
    assert solution.tf_days == dive.tf_days  # the fastest start kept ...
    assert solution.verification is not None  # ... and re-simulated
    assert solution.to_dict()["starts"][1]["start"] == "dive to 0.7 AU"


def test_a_radial_escape_has_no_dive():
    """alpha_max = 0: radial thrust cannot turn retrograde, so the spiral is the only start."""
    assert [s.start for s in EscapeMission().starts(Sail(1.0, 0.0))] == ["first guess"]


def test_options_are_checked_where_they_are_made():
    with pytest.raises(ValueError, match="options = "):
        solve(Rendezvous.to_target("mars"), Sail(0.5, 20.0), {"nodes": 81})
    with pytest.raises(ValueError, match="multi_start = 'no'"):
        SolveOptions(multi_start="no")
    with pytest.raises(ValueError, match="verify = 1"):
        SolveOptions(verify=1)
    with pytest.raises(ValueError, match="ipopt_options = "):
        SolveOptions(ipopt_options=[("max_iter", 3)])


def test_a_user_written_mission_supplies_its_own_starts(mars_solution):
    """A mission derived from MissionBase that overrides ``starts``: the driver solves each, keeps
    the faster and lists both (here the paper's own guess, and the same guess with its flight
    time stretched, which converges to the same 587-day optimum)."""
    base = Rendezvous.to_target("mars")
    sail = mars_solution.sail

    class TwoStarts(MissionBase):
        state_model = base.state_model
        radius_floor_au = base.radius_floor_au

        def check_sail(self, sail):
            base.check_sail(sail)

        def initial_state(self):
            return base.initial_state()

        def target_vector(self):
            return base.target_vector()

        def terminal_constraints(self, xf, target=None):
            return base.terminal_constraints(xf, target)

        def initial_guess(self, sail):
            return base.initial_guess(sail)

        def terminal_miss(self, xf):
            return base.terminal_miss(xf)

        def to_dict(self):
            return base.to_dict()

        def starts(self, sail, reference=None):
            guess = base.initial_guess(sail)
            stretched = type(guess)(tf=1.2 * guess.tf, s=guess.s, x=guess.x, u=guess.u)
            return [GuessStart("own", self), GuessStart("stretched", self, stretched)]

    solution = solve(TwoStarts(), sail)
    assert [s.start for s in solution.starts] == ["own", "stretched"]
    assert all(s.status == "optimal" for s in solution.starts)
    assert solution.tf_days == min(s.tf_days for s in solution.starts)
    assert solution.tf_days == pytest.approx(mars_solution.tf_days, rel=1e-6)  # the same optimum, the NLP's tolerance
    single = solve(TwoStarts(), sail, SolveOptions(multi_start=False, verify=False))
    assert single.starts == () and single.tf_days == pytest.approx(solution.starts[0].tf_days, rel=1e-12)
    assert single.verification is None and solution.verification is not None  # re-simulated unless asked not to
