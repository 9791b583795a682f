"""The steered minimum-time nodal flyby of one near-Earth asteroid, beyond Mengali, Quarta &
Aliasi 2012.

Their section 6 (:mod:`esail_ocp.studies.nea`) asks which asteroids radial thrust can reach at
a node in period resonance; :func:`steered_flyby` solves the minimum-time version with a steered
sail (alpha_max > 0) at a given a0, direct and indirect: arrive at r = r_node with the energy of
the resonant orbit, each node in range tried (one task each, :mod:`esail_ocp.studies.tasks`),
the faster kept.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import pandas as pd

from esail_ocp import _validate
from esail_ocp.analytic.radial import ratio_label, resonance
from esail_ocp.data.catalogues import Catalogue, read_catalogue
from esail_ocp.options import Execution, SolveOptions, check_nodes
from esail_ocp.studies.nea import checked_elements, node_distances, parse_q
from esail_ocp.studies.tasks import run_tasks


@dataclass(frozen=True)
class NodeAttempt:
    """One node tried by :func:`steered_flyby`.

    Attributes
    ----------
    node : str
        ``"ascending"`` or ``"descending"``.
    node_au : float
        Its Sun distance, Eq. (41).
    status : str
        The direct solve's status (``"optimal"``, ``"failed"``, ``"unreachable"``).
    tf_days : float or None
        The direct flight time.
    indirect_status : str or None
        ``"optimal"`` or ``"failed"``; None when the indirect check was not run.
    relative_difference_tf : float or None
        (indirect - direct) / direct flight time, as :attr:`esail_ocp.Comparison.relative_difference_tf`.
    final_state_error : float or None
        Largest terminal-constraint residual of the re-simulated direct control (canonical).
    hint : str
        Why the attempt failed, where it did.
    """

    node: str
    node_au: float
    status: str
    tf_days: float | None
    indirect_status: str | None
    relative_difference_tf: float | None
    final_state_error: float | None
    hint: str = ""

    def to_dict(self) -> dict:
        return dict(self.__dict__)


@dataclass(frozen=True)
class SteeredFlyby:
    """The minimum-time nodal flyby of one asteroid with a steered sail (alpha_max > 0).

    Attributes
    ----------
    designation : str
        The asteroid's designation.
    q : float
        The resonance ratio T_k / T_n.
    period_ratio : float
        q T_n / T_0.
    sail
        The :class:`esail_ocp.models.esail.Sail`.
    radial : RadialResult
        The paper's radial-thrust answer for the same orbit (beta_min, r_j), for comparison.
    attempts : tuple of NodeAttempt
        Each node in range, solved direct and indirect.
    best : NodeAttempt or None
        The fastest attempt whose direct solve converged.
    direct, indirect
        The best node's :class:`~esail_ocp.solution.Solution` and
        :class:`~esail_ocp.indirect.IndirectSolution` (None when nothing converged).
    elapsed_s : float
        Wall time of the whole study [s].

    Examples
    --------
    Built by :func:`steered_flyby` (a direct and an indirect solve per node, skipped here):

    >>> from esail_ocp import Sail, steered_flyby
    >>> flyby = steered_flyby("433 Eros", 1, Sail(1.0, 20.0))  # doctest: +SKIP
    >>> flyby.success, sorted(a.node for a in flyby.attempts)  # doctest: +SKIP
    (True, ['ascending', 'descending'])
    >>> sorted(flyby.to_dict())[:3]  # doctest: +SKIP
    ['a0_mm_s2', 'alpha_max_deg', 'attempts']
    """

    designation: str
    q: float
    period_ratio: float
    sail: object
    radial: object = field(repr=False)
    attempts: tuple
    best: NodeAttempt | None
    direct: object = field(repr=False)
    indirect: object = field(repr=False)
    elapsed_s: float = 0.0

    @property
    def success(self) -> bool:
        return self.best is not None

    @property
    def tf_days(self) -> float | None:
        return None if self.best is None else self.best.tf_days

    def to_dict(self) -> dict:
        """JSON-ready summary (the trajectories are in :meth:`to_dataframe`)."""
        return {
            "designation": self.designation,
            "q": self.q,
            "q_label": ratio_label(self.q),
            "period_ratio": self.period_ratio,
            "propulsion": self.sail.propulsion,
            "a0_mm_s2": self.sail.a0_mm_s2,
            # the attitude model's cone is its own, not an input: null
            "alpha_max_deg": None if self.sail.propulsion == "esail-huo" else self.sail.alpha_max_deg,
            "pitch_max_deg": getattr(self.sail, "pitch_max_deg", None),
            "kappa": self.sail.kappa,
            "radial_a0_min_mm_s2": self.radial.a0_min_mm_s2,
            "radial_jettison_au": self.radial.jettison_au,
            "best_node": None if self.best is None else self.best.node,
            "tf_days": self.tf_days,
            "attempts": [a.to_dict() for a in self.attempts],
            "elapsed_s": self.elapsed_s,
        }

    def to_dataframe(self) -> pd.DataFrame:
        """The best node's direct time histories (:meth:`Solution.to_dataframe`)."""
        if self.direct is None:
            raise ValueError(f"no solution to tabulate: no node converged ({[a.hint for a in self.attempts]})")
        return self.direct.to_dataframe()


@dataclass(frozen=True)
class FlybyOptions:
    """How :func:`steered_flyby` solves each node.

    Parameters
    ----------
    indirect : bool
        Also solve each node by the indirect method (default).
    nodes : int, optional
        Mesh points of the direct solve (automatic by default; in [11, 4001], :func:`esail_ocp.options.check_nodes`).

    Examples
    --------
    >>> from esail_ocp import FlybyOptions
    >>> FlybyOptions(nodes=101).indirect
    True
    """

    indirect: bool = True
    nodes: int | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.indirect, bool):
            raise ValueError(f"indirect = {self.indirect!r} is out of range: must be True or False")
        if self.nodes is not None:
            object.__setattr__(self, "nodes", check_nodes(self.nodes))


def steered_flyby(
    body,
    q,
    sail,
    *,
    catalogue="gtoc5",
    options: FlybyOptions | None = None,
    execution: Execution | None = None,
) -> SteeredFlyby:
    """Minimum-time nodal flyby of one asteroid with a steered E-sail, direct and indirect.

    From the 1 AU circle, arrive at r = r_node with the energy of the orbit of period q T_n
    (:class:`esail_ocp.missions.NodalFlybyMission`; angular momentum and polar angle free). Each
    node (Eq. (41)) that some coast orbit of that energy can pass is tried, and the fastest
    converged one is kept. Every direct solve is re-simulated (``final_state_error``) and, with
    ``options.indirect``, checked by the Pontryagin shooting seeded from its costate estimates.

    Parameters
    ----------
    body : str or pandas.Series
        A designation (the rule of :mod:`esail_ocp.data.catalogues`: ``"433 Eros"``, ``"433"``,
        ``"Eros"``, ``"2002 AT15"``) looked up in ``catalogue``, or a row with ``a_au``, ``e``,
        ``argp_deg`` (and ``designation``).
    q : float or str
        Resonance ratio T_k / T_n; q T_n may be below T_0 (one year): the steered sail then lowers
        its energy by retrograde thrust (with radial thrust alone the paper calls it infeasible).
    sail : Sail or HuoSail
        The E-sail: the cone model (:class:`esail_ocp.Sail`, its cone in (0, 90); with 0 the
        paper's radial analysis applies) or the attitude model (Huo et al. 2018,
        :class:`esail_ocp.models.esail_huo.HuoSail`, its a_c the acceleration), e.g. from
        :func:`esail_ocp.models.by_name.make_sail` (whose cone is 20 deg when not given).
    catalogue : str or Catalogue
        Where ``body`` is looked up when it is a designation: ``"gtoc5"`` (default), ``"mpc"``, a
        path (:func:`esail_ocp.data.catalogues.read_catalogue`) or a catalogue read.
    options : FlybyOptions, optional
        The indirect check (on by default) and the direct mesh.
    execution : Execution, optional
        Where the nodes are solved, one task each (:func:`esail_ocp.studies.tasks.run_tasks`;
        default serially).

    Returns
    -------
    SteeredFlyby
        Every node tried and the fastest, with the paper's radial answer beside it.

    Examples
    --------
    A 1:1 resonance flyby of Eros (a direct and an indirect solve per node, skipped here):

    >>> from esail_ocp import Sail, steered_flyby
    >>> flyby = steered_flyby("433 Eros", 1, Sail(1.0, 20.0))  # doctest: +SKIP
    >>> flyby.best.status  # doctest: +SKIP
    'optimal'

    The flyby is a steered E-sail's (alpha_max > 0; with 0, the paper's radial analysis):

    >>> steered_flyby("433 Eros", 1, Sail(1.0, 0.0))
    Traceback (most recent call last):
    ...
    ValueError: alpha_max_deg = 0.0 is out of range: ...
    """
    options = FlybyOptions() if options is None else options
    execution = Execution() if execution is None else execution
    if execution.out is not None:
        raise ValueError(f"out = {str(execution.out)!r} is out of range: a steered flyby writes no table (give none)")
    propulsion = getattr(sail, "propulsion", None)
    if propulsion not in ("esail", "esail-huo"):
        raise ValueError(f"sail = {sail!r} is out of range: must be an E-sail ('esail' or 'esail-huo'), not {propulsion!r}")
    if propulsion == "esail":
        _validate.in_range("alpha_max_deg", sail.alpha_max_deg, 0.0, 90.0, low_open=True, high_open=True)
    qv = parse_q(q)
    if isinstance(body, str):
        cat = catalogue if isinstance(catalogue, Catalogue) else read_catalogue(catalogue)
        row = cat.get(body)
    elif isinstance(body, pd.Series):
        row = body
    else:
        raise ValueError(f"body = {body!r} is out of range: must be a designation or a catalogue row")
    checked, _ = checked_elements(pd.DataFrame([row]).reset_index(drop=True))  # a_au, e, argp_deg present and in range
    a, e, argp = (float(checked[c].iloc[0]) for c in ("a_au", "e", "argp_deg"))
    name = str(row.get("designation", body if isinstance(body, str) else "asteroid"))
    ratio = qv * a**1.5
    if abs(ratio - 1.0) <= 1e-9:
        raise ValueError(
            f"q = {q!r} is out of range for {name}: q T_n / T_0 = {ratio:.9g} must differ from 1 (the parking orbit's own period)"
        )
    started = time.perf_counter()
    radial_answer = resonance(ratio, kappa=sail.kappa)
    a_k = ratio ** (2.0 / 3.0)
    r_asc, r_desc = (float(v) for v in node_distances(a, e, argp))
    results: list = []
    tasks = []
    for label, r_node in (("ascending", r_asc), ("descending", r_desc)):
        if r_node > 2.0 * a_k:  # no orbit of energy -1/(2 a_k) goes beyond its aphelion bound 2 a_k
            attempt = NodeAttempt(
                label,
                r_node,
                "unreachable",
                None,
                None,
                None,
                None,
                f"the node at {r_node:.4g} AU lies beyond 2 a_k = {2 * a_k:.4g} AU, farther than any orbit of that energy",
            )
            results.append((attempt, None, None))
            continue
        results.append(None)
        tasks.append((len(results) - 1, label, r_node, ratio, sail, options))

    def record(k: int, result) -> None:
        results[tasks[k][0]] = result

    run_tasks(_fly_node, [t[1:] for t in tasks], record, execution, "nodes")
    attempts, best, best_pair = [], None, (None, None)
    for attempt, direct, ind in results:
        attempts.append(attempt)
        if attempt.tf_days is not None and (best is None or attempt.tf_days < best.tf_days):
            best, best_pair = attempt, (direct, ind)
    return SteeredFlyby(
        name, qv, ratio, sail, radial_answer, tuple(attempts), best, best_pair[0], best_pair[1], time.perf_counter() - started
    )


def _fly_node(task: tuple) -> tuple:
    """One node of :func:`steered_flyby`: its attempt, direct solution and indirect one (None where not solved)."""
    from esail_ocp.direct import solve
    from esail_ocp.indirect import solve_indirect
    from esail_ocp.missions import NodalFlybyMission
    from esail_ocp.verification.comparison import compare

    label, r_node, ratio, sail, options = task
    mission = NodalFlybyMission(ratio=ratio, node_au=r_node)
    direct = solve(mission, sail, SolveOptions(nodes=options.nodes))
    if not direct.success:
        return NodeAttempt(label, r_node, direct.status, None, None, None, None, direct.hint or str(direct.message)), None, None
    ind, rel, ind_status = None, None, None
    if options.indirect:
        ind = solve_indirect(mission, sail, direct)
        ind_status = "optimal" if ind.success else "failed"
        rel = compare(direct, ind).relative_difference_tf if ind.success else None
    attempt = NodeAttempt(
        label,
        r_node,
        direct.status,
        direct.tf_days,
        ind_status,
        rel,
        direct.verification.final_state_error,
        "" if ind is None or ind.success else str(ind.message),
    )
    return attempt, direct, ind


__all__ = ["FlybyOptions", "NodeAttempt", "SteeredFlyby", "steered_flyby"]
