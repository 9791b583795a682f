"""Where a multi-start solve starts: the starts a mission supplies (:meth:`MissionBase.starts`).

A minimum-time problem has local optima (docs/method.md, sections 16, 20 and 22): one solve from
one first guess proves nothing. A mission therefore says where to start, and one driver
(:func:`esail_ocp.solve`, :mod:`esail_ocp.direct.multistart`) solves every start, keeps the
best and lists them all. A start is one solve, or two: the problem with a variable held (a
well-posed problem from the start's guess), then the variable released from that solution, so
that it descends to the local optimum nearest the start. Three kinds:

- :class:`GuessStart`: one solve from a first guess (the mission's own, a solar sail's stretched
  spirals, an escape's dive towards the Sun);
- :class:`~esail_ocp.missions.transfer.LongitudeStart`: an orbit transfer's departure held at a longitude from the target's
  ascending node, then released (docs/method.md, section 16);
- :class:`~esail_ocp.missions.phasing.DateStart`: a dated mission held at a phasing date with the orbit-to-orbit optimum turned
  to depart from the origin (:func:`~esail_ocp.missions.phasing.phased_guess`), then the date released in its window
  (docs/method.md, section 22).

A start never imports the solver: it says which missions and guesses to solve, the driver solves them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

#: IPOPT iterations allowed to each solve of a transfer's start, without the solver's retries: a
#: start is one of several, and one that has not converged by then is recorded as failed rather
#: than retried for minutes (the held solves of the measured cases took at most 472 iterations,
#: the releases that converged 190; docs/method.md, section 16).
START_MAX_ITER = 500
#: IPOPT iterations allowed to each extra start of a mission with several first guesses (a solar
#: sail's stretched spirals): an extra start that fails is dropped, not rescued, and it fails
#: fast (from a poor start IPOPT can spend thousands of iterations in restoration).
EXTRA_START_MAX_ITER = 300


@dataclass(frozen=True)
class GuessStart:
    """One solve of ``mission`` from ``guess`` (None: the mission's own first guess).

    Parameters
    ----------
    start : str
        What the table of starts shows ("first guess", "stretch 2", "dive to 0.7 AU").
    mission
        The mission solved.
    guess : Guess, optional
        The first guess.
    max_iter : int, optional
        IPOPT iterations of this start, under the caller's own setting (None: the solver's).
    retries : bool
        Whether the solver's retry policy applies to this start.
    """

    start: str
    mission: object
    guess: object = field(default=None, repr=False)
    max_iter: int | None = None
    retries: bool = True

    def first(self) -> tuple:
        """(mission, guess) of the first solve."""
        return self.mission, self.guess

    def release(self, held) -> tuple | None:
        """Nothing to release: the first solve is the start's answer."""
        return None

    def found(self, solution):
        """Nothing to report beyond the flight time."""
        return None
