"""How to solve, as objects: the options of a direct solve, its refinement, the indirect check,
and where many solves run.

Every option has its default here, once, and is checked here, once (``ValueError`` naming the
option, its value and the valid range), so that the solvers take an options object instead of
long keyword lists threaded from call to call (rockit's transcription objects and dymos's
declared options are the models). The objects are frozen: derive a variant with
:func:`dataclasses.replace` or the ``with_`` helpers.

>>> from esail_ocp.options import RefineOptions, SolveOptions
>>> options = SolveOptions(nodes=81, refine=RefineOptions(tolerance=1e-8))
>>> options.nodes, options.refine.tolerance
(81, 1e-08)
"""

from __future__ import annotations

from dataclasses import dataclass, field
from numbers import Integral
from pathlib import Path
from types import MappingProxyType
from typing import Mapping

from esail_ocp import _validate

#: The refinement's default local-error tolerance (canonical units) and its accepted range.
REFINE_TOLERANCE = 1e-9
REFINE_TOLERANCE_RANGE = (1e-11, 1e-3)
#: Multi-phase solves the refinement makes before giving up (its budget of passes).
REFINE_MAX_ITERATIONS = 25
#: Wall time, seconds, a refinement may take (its time budget), and the largest budget accepted.
#: The papers' cases refine in 0.3-1.6 s with 2-5 multi-phase solves (docs/refinement.md); a
#: refinement still going after 300 s has lost its way (Earth to 2.34 AU at 2.62 mm/s^2, 34.9 deg,
#: tolerance 1e-11 ran 464 s). It is checked before each multi-phase solve, and IPOPT stops a
#: solve itself at it (max_wall_time), so a refinement ends within about twice the budget.
REFINE_MAX_TIME_S = 300.0
REFINE_MAX_TIME_RANGE_S = (1e-3, 86_400.0)
#: The shooting converges when the largest residual component is below this (canonical).
INDIRECT_TOLERANCE = 1e-10
#: Newton iterations per shooting attempt.
INDIRECT_MAX_ITERATIONS = 40
#: Density of the indirect solution's returned histories (samples per day).
INDIRECT_SAMPLES_PER_DAY = 2.0
#: Fewest mesh points accepted (intervals + 1).
MIN_NODES = 11
#: The radial-thrust collocation's default bound on its powered phase, days (10 years).
DEFAULT_MAX_POWERED_DAYS = 3652.5
#: Most mesh points accepted (intervals + 1): twice the automatic mesh's largest
#: (:data:`esail_ocp.direct.solver.MAX_AUTO_NODES`, 2001), so a spiral of up to 100 revolutions
#: can still be asked for explicitly. Measured (2-core machine, 10 IPOPT iterations): the Earth-Mars
#: rendezvous builds in 1.9 s on 2001 nodes and 20 s on 8001 (0.35 and 1.3 s per iteration, 257
#: and 533 MB); a 3D transfer builds in 3.5 s on 2001 nodes and 25 s on 4001 (0.5 and 2.8 s per
#: iteration, 453 and 746 MB), so one solve of ~100 iterations on 4001 nodes takes minutes and the
#: cost grows faster than the mesh. Ten million nodes reached 6.3 GB in 22 s without an end.
MAX_NODES = 4001
#: Where many solves run (:class:`Execution`).
BACKENDS = ("serial", "processes", "dask")


def check_nodes(value, name: str = "nodes") -> int:
    """``value`` if it is a mesh size, an integer in [:data:`MIN_NODES`, :data:`MAX_NODES`]
    (``ValueError`` naming ``name`` otherwise): every option that takes a node count checks it so.

    >>> check_nodes(101)
    101
    >>> check_nodes(10_000_000)
    Traceback (most recent call last):
    ...
    ValueError: nodes = 10000000 is out of range: must be an integer in [11, 4001] (MAX_NODES: the cost of a solve grows faster than the mesh)
    """
    if isinstance(value, bool) or not isinstance(value, Integral) or not MIN_NODES <= value <= MAX_NODES:
        raise ValueError(
            f"{name} = {value!r} is out of range: must be an integer in [{MIN_NODES}, {MAX_NODES}] "
            "(MAX_NODES: the cost of a solve grows faster than the mesh)"
        )
    return int(value)


def _frozen_mapping(name: str, value) -> Mapping | None:
    """A read-only copy of an options mapping (None stays None)."""
    if value is None:
        return None
    if not isinstance(value, Mapping):
        raise ValueError(f"{name} = {value!r} is out of range: must be a mapping of option names to values, or None")
    return MappingProxyType(dict(value))


@dataclass(frozen=True)
class RefineOptions:
    """How :func:`esail_ocp.direct.refine.refine` refines a direct solution (docs/refinement.md).

    Parameters
    ----------
    tolerance : float
        Largest per-interval local error accepted, canonical units (AU, AU/TU, rad), in
        [1e-11, 1e-3].
    max_iterations : int
        Multi-phase solves before giving up (>= 1): the budget of passes.
    ipopt_options : mapping, optional
        IPOPT options of the multi-phase solves, over the refinement's own.
    max_time_s : float
        Wall-time budget [s], in [0.001, 86400] (:data:`REFINE_MAX_TIME_S` by default): no
        multi-phase solve starts after it, and IPOPT stops one that reaches it
        (``max_wall_time``). Reaching it ends the refinement with ``status == "failed"`` and
        ``message == "Refinement_Time_Budget_Exceeded"``.

    Examples
    --------
    >>> from esail_ocp import RefineOptions
    >>> RefineOptions().tolerance
    1e-09
    >>> RefineOptions(tolerance=1.0)
    Traceback (most recent call last):
    ...
    ValueError: tolerance = 1.0 is out of range: must be in [1e-11, 0.001]
    """

    tolerance: float = REFINE_TOLERANCE
    max_iterations: int = REFINE_MAX_ITERATIONS
    ipopt_options: Mapping | None = None
    max_time_s: float = REFINE_MAX_TIME_S

    def __post_init__(self) -> None:
        object.__setattr__(self, "tolerance", _validate.in_range("tolerance", self.tolerance, *REFINE_TOLERANCE_RANGE))
        object.__setattr__(self, "max_iterations", _validate.integer_at_least("max_iterations", self.max_iterations, 1))
        object.__setattr__(self, "ipopt_options", _frozen_mapping("ipopt_options", self.ipopt_options))
        object.__setattr__(self, "max_time_s", _validate.in_range("max_time_s", self.max_time_s, *REFINE_MAX_TIME_RANGE_S))


@dataclass(frozen=True)
class IndirectOptions:
    """How :func:`esail_ocp.solve_indirect` shoots on the necessary conditions.

    Parameters
    ----------
    tolerance : float
        Convergence threshold on the largest residual component (canonical), in (0, 1e-3].
    max_iterations : int
        Newton iterations per attempt (>= 1).
    samples_per_day : float
        Density of the returned histories (> 0); every event time is included.

    Examples
    --------
    >>> from esail_ocp import IndirectOptions
    >>> IndirectOptions(tolerance=1e-9).max_iterations
    40
    """

    tolerance: float = INDIRECT_TOLERANCE
    max_iterations: int = INDIRECT_MAX_ITERATIONS
    samples_per_day: float = INDIRECT_SAMPLES_PER_DAY

    def __post_init__(self) -> None:
        object.__setattr__(self, "tolerance", _validate.in_range("tolerance", self.tolerance, 0.0, 1e-3, low_open=True))
        object.__setattr__(self, "max_iterations", _validate.integer_at_least("max_iterations", self.max_iterations, 1))
        object.__setattr__(self, "samples_per_day", _validate.positive("samples_per_day", self.samples_per_day))


@dataclass(frozen=True)
class SolveOptions:
    """How :func:`esail_ocp.solve` solves a mission by direct collocation.

    Parameters
    ----------
    nodes : int, optional
        Mesh points, in [11, 4001] (:data:`MIN_NODES`, :data:`MAX_NODES`); the mesh has
        ``nodes - 1`` uniform intervals. By default the solver chooses
        (:data:`esail_ocp.DEFAULT_NODES`, or 40 intervals per revolution about the Sun).
    method : str
        Transcription, a key of :data:`esail_ocp.transcriptions.TRANSCRIPTIONS`.
    ipopt_options : mapping, optional
        IPOPT options over the solver's defaults, e.g. ``{"max_iter": 50}``.
    verbose : bool
        Print IPOPT's iteration log.
    retries : bool
        When IPOPT fails, try again by the solver's retry policy.
    dual_warm_start : bool
        Use a neighbouring Solution's multipliers (given as the guess) when its NLP has the same
        shape; False warm-starts the primal variables only.
    multi_start : bool
        Solve from every start the mission supplies and keep the fastest (default); False solves
        from the mission's first start only, a local search (the answer says so).
    verify : bool
        Re-simulate the answer (``Solution.verification``; default). False skips it, for a caller
        that checks the answer otherwise (the miss is then not reported).
    refine : RefineOptions, optional
        Refine the answer kept to its switching structure (:func:`esail_ocp.direct.refine.refine`).

    Examples
    --------
    >>> from esail_ocp import SolveOptions
    >>> SolveOptions().method
    'hermite-simpson'
    >>> SolveOptions(nodes=5)
    Traceback (most recent call last):
    ...
    ValueError: nodes = 5 is out of range: must be an integer in [11, 4001] (MAX_NODES: the cost of a solve grows faster than the mesh)
    """

    nodes: int | None = None
    method: str = "hermite-simpson"
    ipopt_options: Mapping | None = None
    verbose: bool = False
    retries: bool = True
    dual_warm_start: bool = True
    multi_start: bool = True
    verify: bool = True
    refine: RefineOptions | None = None

    def __post_init__(self) -> None:
        if self.nodes is not None:
            object.__setattr__(self, "nodes", check_nodes(self.nodes))
        if not isinstance(self.method, str):
            raise ValueError(f"method = {self.method!r} is out of range: must be a transcription's name")
        object.__setattr__(self, "ipopt_options", _frozen_mapping("ipopt_options", self.ipopt_options))
        for name in ("verbose", "retries", "dual_warm_start", "multi_start", "verify"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{name} = {getattr(self, name)!r} is out of range: must be True or False")
        if self.refine is not None and not isinstance(self.refine, RefineOptions):
            raise ValueError(f"refine = {self.refine!r} is out of range: must be a RefineOptions or None")

    def with_ipopt(self, **ipopt) -> SolveOptions:
        """These options with ``ipopt`` under the caller's own IPOPT options (the caller's win)."""
        return SolveOptions(**{**self.__dict__, "ipopt_options": {**ipopt, **(self.ipopt_options or {})}})


@dataclass(frozen=True)
class Execution:
    """Where and how many solves run: a sweep, a departure scan, a many-target search, the NEA
    study or a reproduction (one task runner under them all, :func:`esail_ocp.studies.tasks.run_tasks`).

    Parameters
    ----------
    backend : {"serial", "processes", "dask"}
        One process, a process pool on this machine, or Dask (a LocalCluster, or ``scheduler``).
    workers : int, optional
        Processes or Dask workers (default: every core).
    scheduler : str, optional
        With ``backend="dask"``: a running scheduler's address (``"tcp://host:8786"``).
    progress : bool
        Show a progress bar (tqdm).
    out : str or Path, optional
        A table file written as points finish and read back to resume a stopped run.

    Examples
    --------
    >>> from esail_ocp import Execution
    >>> Execution(backend="processes", workers=2).workers
    2
    >>> Execution(backend="gpu")
    Traceback (most recent call last):
    ...
    ValueError: backend = 'gpu' is out of range: must be one of ['serial', 'processes', 'dask']
    """

    backend: str = "serial"
    workers: int | None = None
    scheduler: str | None = None
    progress: bool = False
    out: str | Path | None = field(default=None)

    def __post_init__(self) -> None:
        if self.backend not in BACKENDS:
            raise ValueError(f"backend = {self.backend!r} is out of range: must be one of {list(BACKENDS)}")
        if self.workers is not None:
            object.__setattr__(self, "workers", _validate.integer_at_least("workers", self.workers, 1))
        if self.scheduler is not None and self.backend != "dask":
            raise ValueError(f"scheduler = {self.scheduler!r} is out of range: it applies only with backend='dask'")
        if not isinstance(self.progress, bool):
            raise ValueError(f"progress = {self.progress!r} is out of range: must be True or False")
