"""Shared fixtures: the paper's two cases are solved once per test session (once per xdist worker)."""

from __future__ import annotations

import atexit
import os
import shutil
import tempfile

os.environ.setdefault("MPLBACKEND", "Agg")  # end-to-end tests draw figures; no screen here
# The tests never read or fill the user's solver cache: each worker starts from an empty one of its
# own (inherited by the notebooks and command-line runs it starts). The cache's own tests use
# temporary directories of their own.
_CACHE = tempfile.mkdtemp(prefix="esail_ocp-test-cache-")
os.environ["ESAIL_OCP_CACHE_DIR"] = _CACHE
atexit.register(shutil.rmtree, _CACHE, ignore_errors=True)  # a few hundred MB: not left behind
# Notebooks with a quick variant (notebooks/02_rendezvous.ipynb) run it; the whole notebook runs
# under -m slow (tests/test_end_to_end.py::test_notebook_executes_in_full).
os.environ.setdefault("ESAIL_OCP_QUICK", "1")

import pytest  # noqa: E402 -- after the environment above is set

from esail_ocp import Rendezvous, Sail, solve  # noqa: E402

PAPER_SAIL = dict(a0_mm_s2=0.5, alpha_max_deg=20.0)

#: The default run's longest tests, longest first, with their time on an idle 2-core machine
#: (measured alone; ``pytest --durations=30`` shows the current ones). The run is spread over the
#: cores by pytest-xdist, one test at a time (``-n auto --maxschedchunk 1`` in pyproject.toml);
#: starting the long ones first lets the workers finish together instead of one of them starting a
#: long test near the end. Only the order changes: a name missing here runs in collection order, a
#: name here that no longer exists is ignored.
LONGEST_FIRST = (
    "test_end_to_end.py::test_notebook_executes[02_rendezvous]",  # ~330 s
    "test_figures.py::test_sweep_figures_on_a_coarse_grid[fig12]",  # ~170 s
    "test_end_to_end.py::test_sweep_benchmark_quick",  # ~120 s
    "test_solar_sail.py::test_crossover_at_20_deg",  # ~95 s
    "test_indirect.py::test_multiple_shooting_extremal_is_adopted_when_the_single_shot_fails",  # ~75 s
    "test_solar_sail.py::test_min_time_keeps_the_fastest_start",  # ~65 s
    "test_properties.py::test_rendezvous_solve_is_finite_or_failed",  # ~55 s
    "test_end_to_end.py::test_notebook_executes[03_radial_missions]",  # ~50 s
    "test_figures.py::test_sweep_figures_on_a_coarse_grid[fig13]",  # ~50 s
    "test_solar_sail.py::test_feathered_arc_of_an_optical_sail",  # ~40 s
    "test_solar_sail.py::test_parking_orbit_missions_with_a_solar_sail[optical]",  # ~35 s
    "test_end_to_end.py::test_notebook_executes[06_near_earth_asteroids]",  # ~35 s
    "test_solar_sail.py::test_sweep_over_propulsion",  # ~30 s
    "test_end_to_end.py::test_readme_python_examples",  # ~30 s
    "test_solar_sail.py::test_parking_orbit_missions_with_a_solar_sail[ideal]",  # ~27 s
    "test_properties.py::test_refinement_is_finite_or_failed",  # ~25 s
    "test_indirect.py::test_garbage_guess_fails_cleanly",  # ~24 s
)


def pytest_collection_modifyitems(config, items):
    rank = {name: k for k, name in enumerate(LONGEST_FIRST)}

    def key(item):
        name = item.nodeid.split("/")[-1]  # "test_file.py::test_name[param]", wherever pytest was started
        return rank.get(name, len(rank))

    items.sort(key=key)  # stable: every other test keeps its collection order


@pytest.fixture(scope="session")
def mars_solution():
    return solve(Rendezvous.to_target("mars"), Sail(**PAPER_SAIL))


@pytest.fixture(scope="session")
def venus_solution():
    return solve(Rendezvous.to_target("venus"), Sail(**PAPER_SAIL))
