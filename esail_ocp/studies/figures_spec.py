"""One reproducible figure, as the registry (:data:`esail_ocp.studies.figures.FIGURES`) holds it:
what each paper's module (:mod:`esail_ocp.studies.figures_mengali2008`,
:mod:`esail_ocp.studies.figures_js2007`, :mod:`esail_ocp.studies.figures_mqa2012`) declares.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Mapping

#: The papers' names, as the figures' titles give them.
MQJ_2008 = "Mengali, Quarta & Janhunen 2008"
MQA_2012 = "Mengali, Quarta & Aliasi 2012"


@dataclass(frozen=True)
class FigureSpec:
    """One reproducible figure.

    ``build(parameters, execution)`` returns ``(table, ok, summary)`` (``execution``, an
    :class:`esail_ocp.options.Execution`, says where its solves run); ``draw(table, parameters)``
    returns the matplotlib figure. ``parameters`` are the defaults, which
    :func:`esail_ocp.studies.figures.reproduce` lets a caller override (a coarser grid, another
    cone angle).

    Attributes
    ----------
    name : str
        The name ``esail-ocp reproduce`` takes.
    title : str
        What the figure shows, with the paper and its figure number.
    parameters : mapping
        The defaults of the figure's parameters.
    build : callable
        (parameters, execution) -> (table, ok, summary).
    draw : callable
        (table, parameters) -> matplotlib figure.
    note : str
        Which choices are the package's (axis ranges the text does not state).
    """

    name: str
    title: str
    parameters: Mapping
    build: Callable = field(repr=False)
    draw: Callable = field(repr=False)
    note: str = ""
