"""Benchmark: the Earth-Mars rendezvous solved cold, against rockit and against the previous main.

Times the paper's case (a0 = 0.5 mm/s^2, alpha_max = 20 deg) at esail_ocp's default mesh, and in
the same run:

* the same problem posed in rockit (rockit-meco) with DirectCollocation and MultipleShooting at the
  same number of intervals, the same dynamics function, IPOPT with the same tolerance and the same
  initial guess. esail_ocp's runs start from an empty solver cache with nothing built in the
  process; accuracy is measured against the same Hermite-Simpson problem on a mesh four times as
  fine, and the speed-up counts only at equal or better accuracy in tf;
* ``solve`` in a new process with the solver cache filled by an earlier process, against IPOPT's
  own time (``t_wall_total``): the overhead of everything else (loading the solver, packing,
  re-simulation), with its breakdown;
* the previous main (``PREVIOUS_MAIN``, checked out in a git worktree, its hash printed) and this
  tree, each solving cold in new processes, alternately.

Each figure is a median of ``--repeats`` runs; esail_ocp's cold solve and the two rockit methods
run in turn, round after round, so that the machine's changing load falls on all three alike. The
last line is one JSON object.

    python benchmarks/bench_rendezvous.py              # full run (needs the bench extra)
    python benchmarks/bench_rendezvous.py --quick      # one repeat each, no worktree, for the tests
    python benchmarks/bench_rendezvous.py --no-rockit  # without the rockit peer
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import casadi as ca
import numpy as np

from esail_ocp import DEFAULT_NODES, Rendezvous, Sail, cache, solve
from esail_ocp.constants import TU_DAYS
from esail_ocp.direct import core
from esail_ocp.direct.core import IPOPT_DEFAULTS
from esail_ocp.models.esail import control_set_constraints
from esail_ocp.models.polar import polar_dynamics
from esail_ocp.options import SolveOptions
from esail_ocp.verification import resimulation

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _previous_main import PREVIOUS_MAIN, compare_with_previous  # noqa: E402 -- the benchmarks' shared helper

#: Targets: speed-up over the faster rockit method at equal or better accuracy; a new process's
#: whole solve over IPOPT's own time (cache filled by an earlier process); IPOPT iterations.
TARGET_SPEEDUP = 30.0
TARGET_COLD_OVERHEAD = 1.5
TARGET_ITERATIONS = 30


def esail_ocp_run(mission: Rendezvous, sail: Sail) -> tuple[float, float, float]:
    """One cold solve (an empty solver cache, nothing built in this process); (seconds, tf_days,
    seconds of writing the cache entries it queued, which a process does when it ends)."""
    with tempfile.TemporaryDirectory() as empty:
        os.environ[cache.ENV_VAR] = empty
        core.clear_memory()
        resimulation._FLIGHTS.clear()  # the compiled re-simulation too: nothing built in this process
        t0 = time.perf_counter()
        solution = solve(mission, sail, SolveOptions(nodes=DEFAULT_NODES))
        elapsed = time.perf_counter() - t0
        t1 = time.perf_counter()
        cache.flush()
        write_s = time.perf_counter() - t1
    if not solution.success:
        raise RuntimeError(f"esail_ocp failed: {solution.message}")
    return elapsed, solution.tf_days, write_s


#: Run in a new process: import, then one solve of Earth-Mars; prints its timings as JSON.
NEW_PROCESS_SOLVE = """
import json, time
from esail_ocp import Rendezvous, Sail, solve
t0 = time.perf_counter()
solution = solve(Rendezvous.to_target("mars"), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0))  # DEFAULT_NODES: the same call in both trees
total = time.perf_counter() - t0
print(json.dumps({"total_s": total, "iterations": solution.iterations, "tf_days": solution.tf_days,
                  "timings": getattr(solution, "timings", {})}))
"""


def new_process_solve(env: dict, pythonpath: str | None = None) -> dict:
    """:data:`NEW_PROCESS_SOLVE` in a fresh interpreter (``pythonpath`` first on its path)."""
    env = {**os.environ, **env}
    if pythonpath is not None:
        env["PYTHONPATH"] = pythonpath
    out = subprocess.run(
        [sys.executable, "-c", NEW_PROCESS_SOLVE], capture_output=True, text=True, env=env, check=True, cwd=pythonpath or None
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def cold_overhead(repeats: int) -> dict:
    """``solve`` in a new process with the cache filled by an earlier one, against IPOPT's own time."""
    with tempfile.TemporaryDirectory() as folder:
        env = {cache.ENV_VAR: folder}
        new_process_solve(env)  # fills the cache
        runs = [new_process_solve(env) for _ in range(repeats)]
    ratios = [r["total_s"] / r["timings"]["ipopt_s"] for r in runs]
    median = statistics.median(ratios)
    run = runs[ratios.index(median)] if median in ratios else runs[0]
    return {"ratio": median, "run": run}


def rockit_run(mission: Rendezvous, sail: Sail, method: str, intervals: int) -> tuple[float, float]:
    """The same problem in rockit; returns (seconds, tf_days)."""
    import rockit

    t0 = time.perf_counter()
    guess = mission.initial_guess(sail, n=intervals + 1)
    ocp = rockit.Ocp(T=rockit.FreeTime(guess.tf))
    x = ca.vertcat(*[ocp.state() for _ in range(4)])
    u = ca.vertcat(*[ocp.control() for _ in range(2)])
    ocp.set_der(x, polar_dynamics(x, u, sail.acceleration))
    ocp.subject_to(ocp.at_t0(x) == mission.initial_state())
    ocp.subject_to(ca.vertcat(*mission.terminal_constraints(ocp.at_tf(x))) == 0)
    for g in control_set_constraints(u[0], u[1], np.tan(sail.alpha_max)):
        ocp.subject_to(g <= 0)
    ocp.add_objective(ocp.T)
    # The guess as a function of time (rockit 0.6.7's DirectCollocation fails on array guesses).
    t_grid = (guess.s * guess.tf).tolist()
    for k in range(4):
        ocp.set_initial(x[k], ca.interpolant(f"gx{k}", "linear", [t_grid], guess.x[k])(ocp.t))
    for k in range(2):
        ocp.set_initial(u[k], ca.interpolant(f"gu{k}", "linear", [t_grid], guess.u[k])(ocp.t))
    ipopt = {f"ipopt.{k}": v for k, v in IPOPT_DEFAULTS.items()}
    ocp.solver("ipopt", {"expand": True, "print_time": False, **ipopt})
    if method == "dc":
        ocp.method(rockit.DirectCollocation(N=intervals))
    else:
        ocp.method(rockit.MultipleShooting(N=intervals))
    sol = ocp.solve()
    elapsed = time.perf_counter() - t0
    _, tf = sol.sample(ocp.T, grid="control")
    return elapsed, float(np.atleast_1d(tf)[-1]) * TU_DAYS


def interleaved(runs: dict, repeats: int) -> dict:
    """``repeats`` rounds of every run in ``runs`` (name -> callable returning a tuple whose first
    item is seconds), one after the other within each round, so that a change in the machine's
    load during the benchmark falls on every contender alike; name -> list of its results."""
    results = {name: [] for name in runs}
    for _ in range(repeats):
        for name, run in runs.items():
            results[name].append(run())
    return results


def median_of(results: list, item: int = 0) -> float:
    return statistics.median(r[item] for r in results)


def main() -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--quick", action="store_true", help="one repeat, no previous-main worktree, for the test suite")
    parser.add_argument("--no-rockit", action="store_true", help="skip the rockit peer")
    parser.add_argument("--previous", default=PREVIOUS_MAIN, help="the commit to compare with (default %(default)s)")
    args = parser.parse_args()
    repeats = 1 if args.quick else args.repeats
    saved_cache = os.environ.get(cache.ENV_VAR)

    mission, sail = Rendezvous.to_target("mars"), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0)
    intervals = DEFAULT_NODES - 1
    print(f"Earth-Mars, a0 = 0.5 mm/s^2, alpha_max = 20 deg, {intervals} intervals, medians of {repeats} runs")
    rockit_available = not args.no_rockit
    if rockit_available:
        try:
            import rockit  # noqa: F401
        except ImportError:
            print("  rockit not installed (pip install '.[bench]'); peer comparison skipped")
            rockit_available = False
    runs = {"esail_ocp": lambda: esail_ocp_run(mission, sail)}
    if rockit_available:
        runs["rockit_dc"] = lambda: rockit_run(mission, sail, "dc", intervals)
        runs["rockit_ms"] = lambda: rockit_run(mission, sail, "ms", intervals)
    # The first solve in a process also loads CasADi's IPOPT plugin; it is reported, not counted.
    first_s, _, _ = runs["esail_ocp"]()
    # esail_ocp and the two rockit methods in turn, round after round: their medians see the same machine.
    results = interleaved(runs, repeats)
    esail_s, esail_tf, write_s = median_of(results["esail_ocp"]), results["esail_ocp"][-1][1], median_of(results["esail_ocp"], 2)
    print(f"  (first solve in this process, including loading the IPOPT plugin: {first_s:.3f} s)")
    print(f"  esail_ocp Hermite-Simpson, cold (empty cache): {esail_s:7.3f} s   tf = {esail_tf:.4f} days")
    print(f"    and writing the solver cache entries it queued (done when a process ends; not in the above): {write_s:.3f} s")
    if saved_cache is None:
        os.environ.pop(cache.ENV_VAR, None)
    else:
        os.environ[cache.ENV_VAR] = saved_cache
    plain = solve(mission, sail, SolveOptions(nodes=DEFAULT_NODES))
    # Accuracy yardstick: the same transcription on a mesh four times as fine.
    reference = solve(mission, sail, SolveOptions(nodes=4 * intervals + 1))
    ref_tf = reference.tf_days
    error = lambda tf: abs(tf - ref_tf) / ref_tf  # noqa: E731
    print(
        f"  reference tf ({4 * intervals} Hermite-Simpson intervals) = {ref_tf:.4f} days; esail_ocp error {error(esail_tf):.1e}"
    )
    print(f"  IPOPT iterations: {plain.iterations} (target <= {TARGET_ITERATIONS})")
    result = {
        "esail_ocp_s": esail_s,
        "esail_ocp_tf_days": esail_tf,
        "esail_ocp_first_solve_s": first_s,
        "esail_ocp_cache_write_s": write_s,
        "reference_tf_days": ref_tf,
        "esail_ocp_tf_rel_error": error(esail_tf),
        "intervals": intervals,
        "repeats": repeats,
        "ipopt_iterations": plain.iterations,
        "meets_iteration_target": plain.iterations <= TARGET_ITERATIONS,
    }

    overhead = cold_overhead(1 if args.quick else max(repeats, 3))
    timings = overhead["run"]["timings"]
    print(
        f"  new process, cache filled by an earlier one: solve {overhead['run']['total_s']:.3f} s over IPOPT's own "
        f"{timings['ipopt_s']:.3f} s = {overhead['ratio']:.2f} (median; target <= {TARGET_COLD_OVERHEAD})"
    )
    print("    breakdown: " + ", ".join(f"{k} {v:.4f} s" if isinstance(v, float) else f"{k} {v}" for k, v in timings.items()))
    result.update(
        cold_overhead_ratio=overhead["ratio"],
        cold_overhead_breakdown=timings,
        meets_cold_overhead_target=overhead["ratio"] <= TARGET_COLD_OVERHEAD,
    )

    result.update(speedup_vs_previous_main=None, previous_main=None)
    if not args.quick:
        print("  cold solve in a new process (empty cache), this tree against the previous main:")
        previous = compare_with_previous(
            args.previous, repeats, lambda tree, scratch: new_process_solve({cache.ENV_VAR: str(scratch)}, str(tree))["total_s"]
        )
        result.update(previous or {})

    if rockit_available:
        dc_s, dc_tf = median_of(results["rockit_dc"]), results["rockit_dc"][-1][1]
        print(f"  rockit DirectCollocation  : {dc_s:7.3f} s   tf = {dc_tf:.4f} days")
        ms_s, ms_tf = median_of(results["rockit_ms"]), results["rockit_ms"][-1][1]
        print(f"  rockit MultipleShooting   : {ms_s:7.3f} s   tf = {ms_tf:.4f} days")
        speedup = min(dc_s, ms_s) / esail_s
        with_write = min(dc_s, ms_s) / (esail_s + write_s)
        print(f"  speed-up vs the faster rockit method: {speedup:.1f}x (target >= {TARGET_SPEEDUP:g}x)")
        print(f"    counting the queued cache write too: {with_write:.1f}x")
        print(
            f"  tf relative error vs reference: esail_ocp {error(esail_tf):.1e}, "
            f"rockit DC {error(dc_tf):.1e}, rockit MS {error(ms_tf):.1e}"
        )
        result.update(
            rockit_dc_s=dc_s,
            rockit_ms_s=ms_s,
            rockit_dc_tf_days=dc_tf,
            rockit_ms_tf_days=ms_tf,
            rockit_dc_tf_rel_error=error(dc_tf),
            rockit_ms_tf_rel_error=error(ms_tf),
            speedup_vs_rockit=speedup,
            speedup_vs_rockit_with_cache_write=with_write,
            # the speed-up counts only at equal or better accuracy in tf
            meets_speedup_target=speedup >= TARGET_SPEEDUP and error(esail_tf) <= min(error(dc_tf), error(ms_tf)),
        )
    else:
        result.update(rockit_dc_s=None, rockit_ms_s=None, speedup_vs_rockit=None)
    print(json.dumps(result))
    return result


if __name__ == "__main__":
    main()
