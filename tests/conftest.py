"""Shared fixtures: the paper's two cases are solved once per test session (once per xdist worker),
directly, indirectly and refined; the shipped NEA catalogues, read once per test module. Shared
constants and checks that are not fixtures are in tests/helpers.py."""

from __future__ import annotations

import atexit
import os
import shutil
import tempfile

os.environ.setdefault("MPLBACKEND", "Agg")  # end-to-end tests draw figures; no screen here
# The tests never read or fill the user's solver cache: the run starts from an empty one of its
# own, made by the first process (pytest itself, or the only one with -n 0) and inherited by the
# xdist workers it starts and the notebooks and command-line runs they start, so a problem shape is
# usually built once per run (two workers may both build one before either has written it). The first process deletes it at the end. The cache's own tests use
# temporary directories of their own.
if os.environ.get("PYTEST_XDIST_WORKER") and os.environ.get("ESAIL_OCP_TEST_CACHE"):
    _CACHE = os.environ["ESAIL_OCP_TEST_CACHE"]
else:
    _CACHE = tempfile.mkdtemp(prefix="esail_ocp-test-cache-")
    os.environ["ESAIL_OCP_TEST_CACHE"] = _CACHE
    atexit.register(shutil.rmtree, _CACHE, ignore_errors=True)  # a few hundred MB: not left behind
os.environ["ESAIL_OCP_CACHE_DIR"] = _CACHE
# Notebooks with a quick variant (notebooks/02_rendezvous.ipynb, 03_radial_missions.ipynb,
# 04_direct_vs_indirect.ipynb, 06_near_earth_asteroids.ipynb) run it; the whole notebook runs
# under -m slow (tests/test_end_to_end.py::test_notebook_executes_in_full).
os.environ.setdefault("ESAIL_OCP_QUICK", "1")

import pytest  # noqa: E402 -- after the environment above is set

from esail_ocp import Rendezvous, Sail, solve, solve_indirect  # noqa: E402

PAPER_SAIL = dict(a0_mm_s2=0.5, alpha_max_deg=20.0)

#: The default run's longest tests, longest first, with their time in a default run on 2 cores
#: (``pytest --durations=30`` shows the current ones). The run is spread over the
#: cores by pytest-xdist, one test at a time (``-n auto --maxschedchunk 1`` in pyproject.toml);
#: starting the long ones first lets the workers finish together instead of one of them starting a
#: long test near the end. Only the order changes: a name missing here runs in collection order, a
#: name here that no longer exists is ignored.
LONGEST_FIRST = (
    "test_end_to_end.py::test_targets_benchmark_quick",  # ~85 s (three back-ends)
    "test_end_to_end.py::test_notebook_executes[02_rendezvous]",  # ~60 s
    "test_docs.py::test_page_python_blocks_run[docs/guide/dated.md]",  # ~40 s
    "test_dated.py::test_the_command_line_reports_a_dated_transfer_as_json_quick",  # ~45 s (the full one, with --scan, is slow)
    "test_figures.py::test_sweep_figures_on_a_coarse_grid[fig12]",  # ~38 s
    "test_end_to_end.py::test_notebook_executes[03_radial_missions]",  # ~35 s
    "test_figures.py::test_sweep_figures_on_a_coarse_grid[fig13]",  # ~24 s
    "test_end_to_end.py::test_notebook_executes[06_near_earth_asteroids]",  # ~20 s
    "test_properties.py::test_refinement_is_finite_or_failed",  # ~10 s
    "test_end_to_end.py::test_fig13_script_quick",  # ~16 s
    "test_figures.py::test_sweep_figures_on_a_coarse_grid[fig8a]",  # ~16 s
    "test_end_to_end.py::test_notebook_executes[05_refinement]",  # ~15 s
    "test_docs.py::test_site_quick_build",  # ~12 s
    "test_end_to_end.py::test_sweep_benchmark_quick",  # ~14 s
    "test_sweep.py::test_stopped_sweep_resumes_without_loss_or_duplicates[processes]",  # ~14 s
    "test_end_to_end.py::test_benchmark_quick",  # ~14 s
    "test_sweep.py::test_dask_local_cluster_gives_the_serial_table",  # ~14 s
    "test_sweep.py::test_reproduce_fig8b",  # ~13 s
    "test_solar_sail.py::test_a_bounded_cone_is_respected",  # ~13 s
)


def pytest_runtest_teardown(item, nextitem):
    """Write the solvers a test built (queued by esail_ocp.cache.store_later) before the next test,
    so the other worker and the subprocesses load them instead of building them again."""
    from esail_ocp import cache

    cache.flush()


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


# The paper cases' indirect extremals (seeded from the plain solutions) and refinements, shared by
# tests/test_indirect.py, test_pmp.py and test_refine.py, which would otherwise each solve them again.
@pytest.fixture(scope="session")
def mars_indirect(mars_solution):
    return solve_indirect(mars_solution.mission, mars_solution.sail, mars_solution)


@pytest.fixture(scope="session")
def venus_indirect(venus_solution):
    return solve_indirect(venus_solution.mission, venus_solution.sail, venus_solution)


@pytest.fixture(scope="session")
def mars_refined(mars_solution):
    from esail_ocp.direct.refine import refine

    return refine(mars_solution)


@pytest.fixture(scope="session")
def venus_refined(venus_solution):
    from esail_ocp.direct.refine import refine

    return refine(venus_solution)


@pytest.fixture(scope="session")
def mars_refined_indirect(mars_solution, mars_refined):
    """The indirect extremal seeded from the refined Earth-Mars solution."""
    return solve_indirect(mars_solution.mission, mars_solution.sail, mars_refined)


# The shipped catalogues, for tests/test_catalogues.py and test_nea.py (test_catalogues.py times its
# own read of mpc instead).
@pytest.fixture(scope="module")
def gtoc5():
    from esail_ocp.data.catalogues import read_catalogue

    return read_catalogue("gtoc5")


@pytest.fixture(scope="module")
def mpc():
    from esail_ocp.data.catalogues import read_catalogue

    return read_catalogue("mpc")


def copy_tracked_tree(dest):
    """Copy the repository's files as a clone has them (tracked, or new and not ignored) to
    ``dest``: builds run there, so they never write into the source tree that other test workers
    read, and they see only what a clone would."""
    import subprocess
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    listed = subprocess.run(
        ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"], cwd=root, check=True, capture_output=True
    ).stdout.decode()
    dest = Path(dest)
    for name in filter(None, listed.split("\0")):
        source = root / name
        if source.is_file():  # a file deleted but not yet staged is listed and absent
            target = dest / name
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, target)
    return dest


@pytest.fixture
def tracked_tree(tmp_path):
    """A copy of the repository's tracked files in a temporary folder (:func:`copy_tracked_tree`)."""
    return copy_tracked_tree(tmp_path / "tree")
