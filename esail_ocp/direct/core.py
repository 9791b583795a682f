"""The phase-based direct core: one builder, one runner, one packer for every direct problem.

A direct problem is a list of phases -- each a dynamics function x' = f(x, u, p), a transcription
on a mesh of some intervals, a duration -- tied together by boundary and linkage constraints and
an objective. :class:`Builder` writes that into a CasADi Opti problem; :func:`problem` turns a
builder's work into a :class:`Problem` once per problem *shape* and keeps it (in this process,
and on disk through :mod:`esail_ocp.cache`); :meth:`Problem.solve` runs IPOPT on it for given
parameter values and a first guess and returns a :class:`Run`, from which the callers pack their
own Solution types.

What changes between solves of one shape -- the characteristic acceleration, the cone angle, the
thrust-law exponent, the target, the mesh node times, the time scale of the guess -- enters as
Opti parameters, so a sweep or a continuation builds the problem once and solves it many times.
The shape key says everything else (method, number of intervals, which constraints exist, the
IPOPT options); the caller writes it, and every number that is not a parameter must be in it.

Why IPOPT is called through ``nlpsol`` built from the Opti problem's pieces rather than through
``Opti.solve``: the built solver is then a plain CasADi Function that can be kept, serialised and
called again with new parameters and starting points, with its statistics (IPOPT's own time
included) read after every call.

Ctrl-C (SIGINT) during a solve stops it: CasADi turns the signal into a C++ exception inside
IPOPT, which IPOPT reports as ``NonIpopt_Exception_Thrown`` and CasADi returns as an ordinary
result, the Python signal consumed. :meth:`Problem.solve` watches for it
(:func:`_watching_interrupts`) and raises :class:`SolveInterrupted` instead, so that an
interrupted solve is never a failed one: never retried, never a failed start or point.
"""

from __future__ import annotations

import signal
import sys
import threading
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Callable, Iterator, Mapping

import casadi as ca
import numpy as np

from esail_ocp import cache
from esail_ocp.transcriptions import Samples, Transcription, check_mesh, get_transcription

#: IPOPT settings used unless overridden. acceptable_iter = 0 switches off IPOPT's "acceptable"
#: exit, so a solve is either converged to ``tol`` or reported as failed.
IPOPT_DEFAULTS = {"tol": 1e-10, "max_iter": 3000, "acceptable_iter": 0, "print_level": 0, "sb": "yes"}


class SolveInterrupted(KeyboardInterrupt):
    """A solve stopped by Ctrl-C (SIGINT): a KeyboardInterrupt, never a failed solve."""


#: What CasADi prints on stderr when an interrupt stops IPOPT (CasADi 3.8, ipopt_nlp.cpp), in
#: several writes, one line: the interrupt is reported once, by whoever catches SolveInterrupted.
_CASADI_INTERRUPT_WARNING = 'WARNING("KeyboardInterruptException")'


@dataclass
class _InterruptWatch:
    """What the SIGINT handler raised during a watched call (None: no interrupt)."""

    caught: BaseException | None = None


class _DroppingInterruptWarning:
    """sys.stderr during a watched call: CasADi's interrupt warning dropped, all else passed on.

    Only lines CasADi starts (``CasADi - ...``) are held until their end, so that any other
    writer's output (a progress bar's carriage returns) goes through at once.
    """

    def __init__(self, stream, watch: _InterruptWatch) -> None:
        self._stream, self._watch, self._held = stream, watch, ""

    def write(self, text: str) -> int:
        if not self._held and not text.startswith("CasADi"):
            return self._stream.write(text)
        self._held += text
        if "\n" in self._held:
            line, self._held = self._held, ""
            if not (self._watch.caught is not None and _CASADI_INTERRUPT_WARNING in line):
                self._stream.write(line)
        return len(text)

    def flush(self) -> None:
        self._stream.flush()

    def release(self) -> None:
        """Pass on a line CasADi left unfinished."""
        if self._held:
            self._stream.write(self._held)
            self._held = ""

    def __getattr__(self, name: str):
        return getattr(self._stream, name)


@contextmanager
def _watching_interrupts() -> Iterator[_InterruptWatch]:
    """Note a SIGINT that arrives during the block, however CasADi deals with it.

    The process's own SIGINT handler (Python's, raising KeyboardInterrupt) still runs and still
    stops IPOPT; what it raised is kept in the watch, because CasADi swallows it. Nothing is
    changed outside the main thread (no signal reaches another thread's solve) or where SIGINT
    is ignored or left to the system (a pool's worker: its parent stops it).
    """
    watch = _InterruptWatch()
    previous = signal.getsignal(signal.SIGINT)
    if threading.current_thread() is not threading.main_thread() or not callable(previous):
        yield watch
        return

    def handler(signum, frame) -> None:
        try:
            previous(signum, frame)
        except BaseException as exc:
            watch.caught = exc
            raise

    stderr = sys.stderr
    filtered = _DroppingInterruptWarning(stderr, watch) if stderr is not None else None
    signal.signal(signal.SIGINT, handler)
    sys.stderr = filtered
    try:
        yield watch
    finally:
        sys.stderr = stderr
        signal.signal(signal.SIGINT, previous)
        if filtered is not None:
            filtered.release()


def _raise_if_interrupted(watch: _InterruptWatch, what: str) -> None:
    """Raise the interrupt a watched CasADi call swallowed: a SolveInterrupted for a KeyboardInterrupt."""
    if watch.caught is None:
        return
    if isinstance(watch.caught, KeyboardInterrupt):
        raise SolveInterrupted(f"{what} was interrupted (SIGINT)") from None
    raise watch.caught


@dataclass
class PhaseSlot:
    """Where one phase lives in a built problem (no symbols: it survives the disk cache)."""

    name: str
    method: str
    intervals: int
    nx: int
    nu: int

    def transcription(self) -> Transcription:
        return get_transcription(self.method)(self.intervals, self.nx, self.nu)


@dataclass
class PhaseHandle:
    """The symbols of one phase while a problem is being built."""

    name: str
    transcription: Transcription
    duration: object  # MX
    mesh: ca.MX

    @property
    def x_nodes(self) -> ca.MX:
        return self.transcription.x_nodes

    @property
    def u_all(self) -> ca.MX:
        return self.transcription.u_all

    @property
    def u_nodes(self) -> ca.MX:
        return self.transcription.u_nodes


class Builder:
    """Writes a multi-phase direct problem into a CasADi Opti problem, keeping its layout.

    Variables, parameters, constraints and outputs are named; :class:`Run` reads the numbers back
    by those names. Constraints are added through :meth:`subject_to` (never ``opti.subject_to``
    directly), so that their multipliers can be found again.
    """

    def __init__(self) -> None:
        self.opti = ca.Opti()
        self._variables: list[tuple[str, ca.MX]] = []
        self._parameters: list[tuple[str, ca.MX]] = []
        self._constraints: dict[str, tuple[int, int]] = {}
        self._outputs: dict[str, object] = {}
        self._objective = None
        self.phases: list[PhaseSlot] = []
        # Rows of g so far: Opti.ng re-bakes the problem (2-3 ms each), so it is read once per constraint.
        self._ng = 0

    def variable(self, name: str, rows: int = 1, cols: int = 1) -> ca.MX:
        """A decision variable block of shape (rows, cols)."""
        v = self.opti.variable(rows, cols)
        self._variables.append((name, v))
        return v

    def parameter(self, name: str, size: int = 1) -> ca.MX:
        """A parameter column of ``size`` numbers, given a value at every solve."""
        p = self.opti.parameter(size)
        self._parameters.append((name, p))
        return p

    def subject_to(self, name: str, constraint) -> None:
        """Add ``constraint`` (an Opti constraint expression) under ``name``."""
        if name in self._constraints:
            raise ValueError(f"constraint name {name!r} is used twice")
        start = self._ng
        self.opti.subject_to(constraint)
        self._ng = int(self.opti.ng)
        self._constraints[name] = (start, self._ng)

    def output(self, name: str, expression) -> None:
        """An expression of the variables and parameters to evaluate after every solve."""
        self._outputs[name] = expression

    def minimize(self, expression) -> None:
        self._objective = expression
        self.opti.minimize(expression)

    def phase(
        self, name: str, dynamics: ca.Function, intervals: int, duration, *, method="hermite-simpson", parameters=None
    ) -> PhaseHandle:
        """Add a phase: x' = dynamics(x, u, p) transcribed by ``method`` over ``duration``.

        ``dynamics`` takes (x, u, p) with p a column (possibly 0 x 1); ``parameters`` is the MX
        column passed as p. The mesh is a parameter named ``<name>.mesh``.
        """
        cls = get_transcription(method)
        mesh = self.parameter(f"{name}.mesh", intervals + 1)
        tr = cls(intervals, dynamics.size1_in(0), dynamics.size1_in(1))
        p = ca.MX(0, 1) if parameters is None else parameters
        defects = tr.define(self.opti, dynamics, duration, p, mesh)
        for var_name, v in tr.variables:
            self._variables.append((f"{name}.{var_name}", v))
        for defect_name, expr in defects.items():
            self.subject_to(f"{name}.{defect_name}", expr == 0)
        self.phases.append(PhaseSlot(name, cls.name, intervals, tr.nx, tr.nu))
        return PhaseHandle(name, tr, duration, mesh)

    # -- the numbers side of the build --------------------------------------------------------

    def _layout(self) -> dict:
        """Offsets of every variable and parameter in the NLP's x and p (checked, not assumed)."""
        offsets, layout = 0, {"variables": {}, "parameters": {}}
        for name, v in self._variables:
            layout["variables"][name] = [offsets, v.shape[0], v.shape[1]]
            offsets += v.numel()
        if offsets != self.opti.nx:
            raise RuntimeError(f"variable layout covers {offsets} of {self.opti.nx} decision variables")
        # Opti stacks the variables in creation order; verify it once per build.
        stacked = ca.vertcat(*[ca.vec(v) for _, v in self._variables])
        probe = ca.Function("probe", [self.opti.x], [stacked])(np.arange(offsets, dtype=float))
        if not np.array_equal(np.asarray(probe, dtype=float).ravel(), np.arange(offsets, dtype=float)):
            raise RuntimeError("Opti's decision vector is not stacked in creation order")
        offset = 0
        for name, p in self._parameters:
            layout["parameters"][name] = [offset, p.numel()]
            offset += p.numel()
        layout["constraints"] = {k: list(v) for k, v in self._constraints.items()}
        layout["outputs"], offset = {}, 0
        for name, expr in self._outputs.items():
            size = int(ca.MX(expr).numel()) if not isinstance(expr, (int, float)) else 1
            layout["outputs"][name] = [offset, size]
            offset += size
        layout["phases"] = [vars(slot) for slot in self.phases]
        layout["ng"] = int(self.opti.ng)
        return layout

    def _functions(self) -> tuple[dict, dict]:
        opti = self.opti
        nlp = {"x": opti.x, "p": opti.p, "f": opti.f, "g": opti.g}
        bounds = ca.Function("bounds", [opti.p], [opti.lbg, opti.ubg])
        outputs = ca.Function(
            "outputs",
            [opti.x, opti.p],
            [ca.vertcat(*[ca.vec(e) for e in self._outputs.values()])] if self._outputs else [ca.MX(0, 1)],
        )
        return nlp, {"bounds": bounds, "outputs": outputs}


def _solver_options(options: Mapping) -> dict:
    # show_eval_warnings off: a NaN at an IPOPT trial point (r < 0 on a wild step) is handled by
    # IPOPT's own backtracking; CasADi's console warning for each one only buries the outcome.
    # calc_lam_p off: nothing reads the parameters' multipliers (Problem.solve takes x and lam_g),
    # and computing them costs a gradient evaluation after every solve.
    return {
        "print_time": False,
        "calc_lam_p": False,
        "record_time": True,
        "show_eval_warnings": False,
        **{f"ipopt.{k}": v for k, v in options.items()},
    }


def _options_key(options: Mapping) -> str:
    return repr(sorted((str(k), repr(v)) for k, v in options.items()))


class Problem:
    """A built direct problem of one shape: solved many times, built once.

    Use :func:`problem` to get one; it comes from this process's memory, from the disk cache or
    from a fresh symbolic build, in that order (``origin`` says which).
    """

    def __init__(self, key: str, define: Callable[[Builder], None]) -> None:
        self.key = key
        self._define = define
        self._builder: Builder | None = None
        self._nlp = None
        self._functions: dict[str, ca.Function] = {}
        self._solvers: dict[str, ca.Function] = {}
        self.layout: dict | None = None
        #: "built" or "disk" for the first solver of this problem; "memory" afterwards.
        self.origin = ""
        #: Seconds spent on the symbolic build, on loading from disk, and on constructing solvers.
        self.build_time_s = 0.0
        self.load_time_s = 0.0

    def _build(self) -> None:
        if self._builder is not None:
            return
        builder = Builder()
        self._define(builder)
        self._nlp, functions = builder._functions()
        layout = builder._layout()
        if self.layout is not None and layout != self.layout:
            # What was loaded from disk does not fit the problem built now (an entry written by
            # other code under the same key): forget it; this process's build is the truth.
            self._solvers.clear()
        self.layout = layout
        self._functions = functions
        self._builder = builder

    def solver(self, options: Mapping) -> tuple[ca.Function, float, str]:
        """The IPOPT solver for ``options``: (solver, seconds it took to get it, where from)."""
        okey = _options_key(options)
        if okey in self._solvers:
            return self._solvers[okey], 0.0, "memory"
        t0 = time.perf_counter()
        entry_key = f"{self.key} | ipopt {okey}"
        stored = None if UNCACHED in self.key else cache.load(entry_key)
        if stored is not None and (self.layout is None or stored[1] == self.layout):
            functions, layout = stored
            self.layout = layout
            self._functions = self._functions or {k: functions[k] for k in ("bounds", "outputs")}
            self._solvers[okey] = functions["solver"]
            elapsed = time.perf_counter() - t0
            self.load_time_s += elapsed
            return functions["solver"], elapsed, "disk"
        self._build()
        try:
            with _watching_interrupts() as watch:
                solver = ca.nlpsol("solver", "ipopt", self._nlp, _solver_options(options))
        except RuntimeError as exc:
            _raise_if_interrupted(watch, "building the IPOPT solver")
            raise ValueError(f"ipopt_options = {dict(options)!r} were rejected by CasADi/IPOPT: {exc}") from None
        _raise_if_interrupted(watch, "building the IPOPT solver")
        self._solvers[okey] = solver
        if UNCACHED not in self.key:
            cache.store_later(entry_key, {"solver": solver, **self._functions}, self.layout)
        elapsed = time.perf_counter() - t0
        self.build_time_s += elapsed
        return solver, elapsed, "built"

    # -- numbers in --------------------------------------------------------------------------

    def parameter_vector(self, values: Mapping[str, object]) -> np.ndarray:
        """The NLP's p from named values (every parameter must be given)."""
        p = np.zeros(sum(size for _, size in self.layout["parameters"].values()))
        missing = set(self.layout["parameters"]) - set(values)
        if missing:
            raise ValueError(f"parameters = {sorted(values)!r} is incomplete: {sorted(missing)} have no value")
        for name, (offset, size) in self.layout["parameters"].items():
            v = np.asarray(values[name], dtype=float).ravel(order="F")
            if v.size == 1 and size > 1:
                v = np.full(size, float(v[0]))
            if v.size != size:
                raise ValueError(f"parameter {name!r} has {v.size} values: must have {size}")
            if name.endswith(".mesh"):
                check_mesh(v, size - 1)
            p[offset : offset + size] = v
        return p

    def initial_vector(self, values: Mapping[str, object]) -> np.ndarray:
        """The NLP's starting x from named variable values (missing ones start at 0)."""
        n = sum(rows * cols for _, rows, cols in self.layout["variables"].values())
        w = np.zeros(n)
        for name, value in values.items():
            offset, rows, cols = self.layout["variables"][name]
            v = np.broadcast_to(
                np.asarray(value, dtype=float).reshape(rows, cols)
                if np.size(value) == rows * cols
                else np.asarray(value, dtype=float),
                (rows, cols),
            )
            w[offset : offset + rows * cols] = v.ravel(order="F")
        return w

    def phase_initial(self, phase: str, mesh: np.ndarray, x_guess, u_guess) -> dict:
        """Named starting values of a phase's variables from guess callables (normalised time)."""
        slot = self._slot(phase)
        tr = slot.transcription()
        names = [n for n in self.layout["variables"] if n.startswith(f"{phase}.")]
        return dict(zip(names, tr.initial_values(mesh, x_guess, u_guess)))

    def phase_control_values(self, phase: str, values: dict) -> np.ndarray:
        """The controls of a phase's named starting values (:meth:`phase_initial`) in the order of
        its ``u_all``, the samples its path constraints are written on."""
        tr = self._slot(phase).transcription()
        names = [n for n in self.layout["variables"] if n.startswith(f"{phase}.")]
        return tr.u_all_values([values[n] for n in names])

    def _slot(self, phase: str) -> PhaseSlot:
        for slot in self.layout["phases"]:
            if slot["name"] == phase:
                return PhaseSlot(**slot)
        raise ValueError(f"phase = {phase!r} is not known: must be one of {[p['name'] for p in self.layout['phases']]}")

    @property
    def ng(self) -> int:
        return int(self.layout["ng"])

    # -- the run -----------------------------------------------------------------------------

    def solve(self, parameters: Mapping[str, object], initial, options: Mapping, lam_g0: np.ndarray | None = None) -> "Run":
        """Run IPOPT from ``initial`` with the given parameter values; never raises on a failed solve.

        A solve stopped by Ctrl-C is not a failed one: it raises (module docstring).

        ``initial`` maps variable names to starting values, or is a callable taking this problem
        and returning that mapping (for :meth:`phase_initial`, which needs the layout that comes
        with the solver).

        Raises
        ------
        ValueError
            If CasADi/IPOPT rejects the options before IPOPT starts.
        SolveInterrupted
            If SIGINT (Ctrl-C) stopped IPOPT: a KeyboardInterrupt.
        """
        solver, get_s, origin = self.solver(options)
        if not self.origin:
            self.origin = origin
        p = self.parameter_vector(parameters)
        w0 = self.initial_vector(initial(self) if callable(initial) else initial)
        lbg, ubg = (np.asarray(b, dtype=float).ravel() for b in self._functions["bounds"](p))
        args = {"x0": w0, "p": p, "lbg": lbg, "ubg": ubg}
        if lam_g0 is not None and np.size(lam_g0) == lbg.size:
            args["lam_g0"] = lam_g0
        t0 = time.perf_counter()
        with _watching_interrupts() as watch:
            out = solver(**args)
        solve_s = time.perf_counter() - t0
        stats = dict(solver.stats())
        _raise_if_interrupted(watch, f"IPOPT ({stats.get('iter_count', 0)} iterations done)")
        message = str(stats.get("return_status", "unknown"))
        w = np.asarray(out["x"], dtype=float).ravel()
        outputs = np.asarray(self._functions["outputs"](w, p), dtype=float).ravel()
        return Run(
            problem=self,
            w=w,
            lam_g=np.asarray(out["lam_g"], dtype=float).ravel(),
            outputs=outputs,
            message=message,
            converged=bool(stats.get("success", False)) and message == "Solve_Succeeded",
            stats=stats,
            solver_time_s=get_s,
            solver_origin=origin,
            solve_time_s=solve_s,
            ipopt_time_s=float(stats.get("t_wall_total", solve_s)),
        )


@dataclass
class Run:
    """What one IPOPT run of a :class:`Problem` returned, readable by name.

    Attributes
    ----------
    message : str
        IPOPT's return status.
    converged : bool
        ``Solve_Succeeded`` (IPOPT's "acceptable" points are not accepted).
    solver_time_s : float
        Time to get the solver for this run: 0 when it was in memory, the load time from the disk
        cache, or the symbolic build and solver construction (``solver_origin`` says which).
    solve_time_s, ipopt_time_s : float
        Wall time of the solver call, and IPOPT's own total (``stats()["t_wall_total"]``).
    """

    problem: Problem
    w: np.ndarray
    lam_g: np.ndarray
    outputs: np.ndarray
    message: str
    converged: bool
    stats: dict
    solver_time_s: float
    solver_origin: str
    solve_time_s: float
    ipopt_time_s: float
    extra: dict = field(default_factory=dict)

    @property
    def iterations(self) -> int:
        return int(self.stats.get("iter_count", 0))

    def variable(self, name: str) -> np.ndarray:
        """A variable block's values, in its declared shape."""
        offset, rows, cols = self.problem.layout["variables"][name]
        return self.w[offset : offset + rows * cols].reshape(rows, cols, order="F")

    def output(self, name: str) -> np.ndarray | float:
        """An output's value (a float when it is a scalar)."""
        start, size = self.problem.layout["outputs"][name]
        value = self.outputs[start : start + size]
        return float(value[0]) if size == 1 else value

    def multipliers(self, constraint: str) -> np.ndarray:
        """The multipliers of the named constraint block."""
        start, stop = self.problem.layout["constraints"][constraint]
        return self.lam_g[start:stop]

    def phase_samples(self, phase: str, mesh: np.ndarray) -> Samples:
        """A phase's numbers at its collocation points (normalised time)."""
        tr = self.problem._slot(phase).transcription()
        names = [n for n in self.problem.layout["variables"] if n.startswith(f"{phase}.")]
        return tr.samples([self.variable(n) for n in names], mesh)

    def phase_defect_multipliers(self, phase: str) -> np.ndarray:
        """Multipliers of a phase's costate-carrying defect, shaped (nx, intervals)."""
        tr = self.problem._slot(phase).transcription()
        return tr.defect_multipliers(self.multipliers(f"{phase}.{tr.costate_defect}"))


#: A shape key containing this is never written to or read from the disk cache (a problem
#: whose shape cannot be named reliably, e.g. a user's thrust law without a ``shape_key``).
UNCACHED = "uncached "

#: Built problems of this process, by shape key.
_PROBLEMS: dict[str, Problem] = {}
#: At most this many shapes are kept in memory (a sweep over meshes would otherwise grow it).
MAX_PROBLEMS = 64


def problem(key: str, define: Callable[[Builder], None]) -> Problem:
    """The built problem of shape ``key``; ``define(builder)`` writes it when it must be built.

    ``key`` must name everything that ``define`` bakes into the problem as a number or a
    structure (rather than an Opti parameter): two problems with one key are one problem.
    """
    found = _PROBLEMS.pop(key, None)
    if found is not None:
        _PROBLEMS[key] = found  # the most recently used last: evicted last
        return found
    if len(_PROBLEMS) >= MAX_PROBLEMS:
        _PROBLEMS.pop(next(iter(_PROBLEMS)))
    made = Problem(key, define)
    _PROBLEMS[key] = made
    return made


def clear_memory() -> None:
    """Forget every built problem of this process (the disk cache is untouched)."""
    _PROBLEMS.clear()
