"""The phase core: problems built once and solved many times, and the on-disk solver cache.

Reference values here are the package's own answers computed a second way (a fresh build against
a reused one, a re-simulation by DOP853 against the compiled one): the point is that reuse and
caching never change an answer, so the expected value is the uncached computation, compared
bit for bit where the arithmetic is the same.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from esail_ocp import Rendezvous, Sail, cache, solve
from esail_ocp.direct import core
from esail_ocp.verification.resimulation import _dop853_flight

ROOT = Path(__file__).resolve().parents[1]
MARS = Rendezvous.to_target("mars")
PAPER = Sail(a0_mm_s2=0.5, alpha_max_deg=20.0)


@pytest.fixture
def cache_dir(tmp_path, monkeypatch):
    """An empty cache directory of its own, and nothing built in memory."""
    folder = tmp_path / "cache"
    monkeypatch.setenv(cache.ENV_VAR, str(folder))
    core.clear_memory()
    yield folder
    core.clear_memory()


def test_a_sweep_reuses_the_built_problem_and_gets_the_fresh_answer(cache_dir, monkeypatch):
    first = solve(MARS, PAPER)
    assert first.timings["solver_origin"] == "built"
    # a0, alpha_max and the target are parameters: the same built problem serves them all
    for sail, mission in ((Sail(0.6, 25.0), MARS), (PAPER, Rendezvous(1.6))):
        reused = solve(mission, sail)
        assert reused.success and reused.timings["solver_origin"] == "memory"
        assert reused.timings["solver_s"] == 0.0
        monkeypatch.setenv(cache.ENV_VAR, "off")
        core.clear_memory()
        fresh = solve(mission, sail)
        monkeypatch.setenv(cache.ENV_VAR, str(cache_dir))
        assert fresh.timings["solver_origin"] == "built"
        # the same NLP with the same numbers: the same iterates, bit for bit
        assert reused.tf_days == fresh.tf_days and reused.iterations == fresh.iterations


def _solver_entries():
    """The cache's entries of built plain problems (it holds compiled re-simulations too)."""
    return [(path, key) for path, key in cache.entries() if key.startswith("plain |")]


def test_a_new_process_loads_the_solver_from_disk(cache_dir):
    built = solve(MARS, PAPER)
    entries = _solver_entries()
    assert len(entries) == 1
    core.clear_memory()  # as a new process: nothing in memory
    loaded = solve(MARS, PAPER)
    assert loaded.timings["solver_origin"] == "disk"
    assert loaded.tf_days == built.tf_days and loaded.iterations == built.iterations


def test_a_corrupt_or_truncated_entry_is_rebuilt(cache_dir):
    built = solve(MARS, PAPER)
    ((entry, key),) = _solver_entries()
    whole = entry.read_bytes()
    for damaged in (whole[: len(whole) // 2], b"not a cache entry", whole[:40] + b"\x00" * 100 + whole[140:]):
        entry.write_bytes(damaged)
        assert cache.load(key) is None
        core.clear_memory()
        again = solve(MARS, PAPER)
        assert again.success and again.timings["solver_origin"] == "built"
        assert again.tf_days == built.tf_days
        cache.flush()  # the entry was queued (cache.store_later): write it now
        assert cache.load(key) is not None  # written whole again


def test_an_entry_of_another_version_is_never_read(cache_dir, monkeypatch):
    solve(MARS, PAPER)
    ((entry, key),) = _solver_entries()
    assert cache.path_for(key) == entry
    monkeypatch.setattr(cache, "__version__", "0.0.0-other")
    assert cache.path_for(key) != entry  # another version: another file name ...
    # ... and a file renamed into this version's place is refused by the key recorded inside it
    core.clear_memory()
    entry.rename(cache.path_for(key))
    assert cache.load(key) is None
    again = solve(MARS, PAPER)
    assert again.success and again.timings["solver_origin"] == "built"


def test_the_cache_can_be_switched_off_or_be_unwritable(tmp_path, monkeypatch):
    for value in ("off", "0", ""):
        monkeypatch.setenv(cache.ENV_VAR, value)
        assert cache.directory() is None
    core.clear_memory()
    assert solve(MARS, PAPER).success
    blocked = tmp_path / "a file, not a directory"
    blocked.write_text("")
    monkeypatch.setenv(cache.ENV_VAR, str(blocked))
    core.clear_memory()
    solution = solve(MARS, PAPER)  # the cache cannot be written: the solve does not care
    assert solution.success and solution.timings["solver_origin"] == "built"
    core.clear_memory()


WRITER = """
import sys
import casadi as ca
from esail_ocp import cache
x = ca.SX.sym("x")
f = ca.Function("f", [x], [ca.sin(x) * {k}])
for _ in range(30):
    cache.store("concurrent", {{"solver": f}}, {{"writer": {k}}})
"""


def test_concurrent_writers_leave_a_whole_entry(tmp_path):
    env = {**os.environ, cache.ENV_VAR: str(tmp_path)}
    procs = [subprocess.Popen([sys.executable, "-c", WRITER.format(k=k)], env=env) for k in (1, 2, 3)]
    assert all(p.wait(timeout=120) == 0 for p in procs)
    os.environ[cache.ENV_VAR], saved = str(tmp_path), os.environ.get(cache.ENV_VAR)
    try:
        functions, meta = cache.load("concurrent")
    finally:
        os.environ[cache.ENV_VAR] = saved
    k = meta["writer"]
    assert k in (1, 2, 3)
    assert float(functions["solver"](0.5)) == pytest.approx(np.sin(0.5) * k, rel=1e-15)  # one writer's whole entry
    assert not list(tmp_path.glob(".tmp-*"))  # no temporary file left behind


QUEUED = """
import concurrent.futures
import casadi as ca
from esail_ocp import cache


def job(k):
    x = ca.SX.sym("x")
    return cache.store_later(f"queued {k}", {"solver": ca.Function("f", [x], [x * k])}, {"writer": k})


if __name__ == "__main__":
    with concurrent.futures.ProcessPoolExecutor(2) as pool:
        assert all(pool.map(job, [1, 2]))
    assert job(3)  # the main process's own queue
"""


def test_queued_entries_are_written_when_a_process_or_a_worker_ends(tmp_path):
    """A solve queues its solver (cache.store_later) instead of waiting for the write; the main
    process and every multiprocessing worker write their queues when they end."""
    script = tmp_path / "queued_writers.py"
    script.write_text(QUEUED)
    folder = tmp_path / "cache"
    proc = subprocess.run(
        [sys.executable, str(script)], env={**os.environ, cache.ENV_VAR: str(folder)}, capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 0, proc.stderr
    os.environ[cache.ENV_VAR], saved = str(folder), os.environ.get(cache.ENV_VAR)
    try:
        for k in (1, 2, 3):
            functions, meta = cache.load(f"queued {k}")
            assert meta == {"writer": k} and float(functions["solver"](2.0)) == 2.0 * k
    finally:
        os.environ[cache.ENV_VAR] = saved


def test_a_queued_entry_is_dropped_when_its_directory_is_gone(tmp_path, monkeypatch):
    folder = tmp_path / "cache"
    monkeypatch.setenv(cache.ENV_VAR, str(folder))
    cache.flush()  # what earlier tests queued: only this entry is left in the queue
    x = ca.SX.sym("x")
    assert cache.store_later("gone", {"solver": ca.Function("f", [x], [x])}, {})
    folder.rmdir()  # e.g. a temporary cache directory removed before the process ends
    assert cache.flush() == 0 and not folder.exists()


def test_compiled_resimulation_matches_dop853():
    """The compiled RK4 flight and DOP853 (rtol 1e-11) fly the same control: their states agree to
    1e-8 canonical (1.5 km), far inside the paper's 100 km tolerance; the Richardson estimate is
    reported and small."""
    solution = solve(Rendezvous.to_target("venus"), PAPER)
    check = solution.verification
    assert check.integrator == "rk4" and 0.0 < check.integration_error < 1e-9
    reference = _dop853_flight(solution, 1e-11, 1e-12)
    assert np.max(np.abs(reference - check.x_integrated)) < 1e-8


def test_solve_indirect_takes_mission_and_sail_from_the_guess():
    from esail_ocp import RefinedSolution, solve_indirect

    direct = solve(Rendezvous.to_target("venus"), PAPER)
    short = solve_indirect(direct)
    named = solve_indirect(direct.mission, direct.sail, direct)
    assert short.success and short.tf_days == named.tf_days
    with pytest.raises(ValueError, match="carries no mission and sail"):
        solve_indirect(object())
    with pytest.raises(ValueError, match="takes \\(guess\\) or \\(mission, sail, guess\\)"):
        solve_indirect(direct.mission, direct.sail)
    assert issubclass(RefinedSolution, type(direct))  # what solve(..., refine=True) returns, exported


def test_a_model_or_mission_without_the_interface_is_refused_by_name():
    class OldMission:  # written against the former interface: no target_vector
        def initial_state(self):
            return MARS.initial_state()

        def terminal_constraints(self, xf):
            return MARS.terminal_constraints(xf)

    with pytest.raises(ValueError, match="target_vector"):
        solve(OldMission(), PAPER)
    with pytest.raises(ValueError, match="direct_parameters"):
        solve(MARS, object())


def test_the_shape_key_names_what_a_build_bakes_in_and_only_that():
    from esail_ocp.direct.solver import _shape_key
    from esail_ocp.missions import DistanceMission
    from esail_ocp.models.physics import FullPhysicsLaw
    from esail_ocp.models.solar_sail import JPL_SQUARE_SAIL, SolarSail

    def key(mission=MARS, sail=PAPER, nodes=101, relaxed=False):
        return _shape_key(mission, sail, nodes, "hermite-simpson", relaxed)

    # numbers that are parameters: one key
    assert key() == key(sail=Sail(3.0, 35.0, kappa=1.0)) == key(mission=Rendezvous(2.2))
    # what is baked in: another key each
    others = [
        key(mission=DistanceMission(1.524)),
        key(sail=Sail(0.5, 0.0)),  # a degenerate cone: other constraints
        key(sail=Sail(0.5, 20.0, law=FullPhysicsLaw(20e3, 10e-6))),
        key(sail=SolarSail(0.5)),
        key(sail=SolarSail(0.5, optics=JPL_SQUARE_SAIL)),
        key(sail=SolarSail(0.5, alpha_max_deg=60.0)),
        key(nodes=121),
        key(relaxed=True),
    ]
    assert len({key(), *others}) == len(others) + 1
    law = FullPhysicsLaw(20e3, 10e-6)
    assert key(sail=Sail(0.5, 20.0, law=law)) == key(sail=Sail(0.6, 25.0, law=law))
    assert key(sail=Sail(0.5, 20.0, law=law)) != key(sail=Sail(0.5, 20.0, law=FullPhysicsLaw(25e3, 10e-6)))


class _UnnamedLaw:
    """A user's law with neither a shape_key() nor a dataclass repr."""

    def __init__(self, exponent):
        self.exponent = exponent

    def ratio(self, r):
        return r ** (-self.exponent)


def test_a_law_that_cannot_be_named_is_never_reused_or_cached(cache_dir):
    first = solve(MARS, Sail(0.5, 20.0, law=_UnnamedLaw(7 / 6)))
    other = solve(MARS, Sail(0.5, 20.0, law=_UnnamedLaw(1.0)))
    assert first.success and other.success
    assert first.timings["solver_origin"] == other.timings["solver_origin"] == "built"
    assert other.tf_days != first.tf_days  # another law, another answer: nothing was reused
    assert not [key for _, key in cache.entries() if "uncached" in key]


def test_a_built_problem_refuses_missing_parameters_and_unknown_phases(cache_dir):
    from esail_ocp.direct import plain_problem

    problem = plain_problem(MARS, PAPER, 101)
    problem.solver(dict(core.IPOPT_DEFAULTS))
    with pytest.raises(ValueError, match="no value"):
        problem.parameter_vector({"t_scale": 1.0})
    with pytest.raises(ValueError, match="phase = 'coast' is not known"):
        problem.phase_initial("coast", np.linspace(0, 1, 101), None, None)
    with pytest.raises(ValueError, match="mesh"):
        problem.parameter_vector({**dict.fromkeys(problem.layout["parameters"], 0.0), "flight.mesh": np.zeros(101)})


def test_the_solver_tuning_follows_the_problem_not_the_mission_class():
    """The settings the parking-orbit missions had as class variables (their reasons in
    esail_ocp.direct.tuning) come from the structure of the problem: a free final velocity."""
    from esail_ocp import DistanceMission, EscapeMission, NodalFlybyMission, ResonanceMission
    from esail_ocp.direct.tuning import Tuning, tuning_for

    for mission in (EscapeMission(), DistanceMission(1.524), ResonanceMission("3:2"), NodalFlybyMission()):
        assert tuning_for(mission) == Tuning(10.0, 201, {"mu_strategy": "adaptive"}), mission
    assert tuning_for(MARS) == Tuning()
