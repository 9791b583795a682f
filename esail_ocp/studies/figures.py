"""The registry of the papers' reproducible figures and :func:`reproduce`: ``esail-ocp reproduce NAME``.

Each entry of :data:`FIGURES` (declared by its paper's module:
:mod:`esail_ocp.studies.figures_mengali2008`, :mod:`esail_ocp.studies.figures_js2007`,
:mod:`esail_ocp.studies.figures_mqa2012`) builds the table behind one published figure (a sweep, a solve,
or the closed-form analysis) and draws it with the paper's axes and units
(:mod:`esail_ocp.plotting`). :func:`reproduce` writes ``DIR/NAME.png`` and ``DIR/NAME.csv``.

The names: ``fig8a`` ... ``fig13`` are the first paper's (Mengali, Quarta & Janhunen 2008, the
rendezvous); ``js2007-fig1`` is Janhunen & Sandroos 2007's; ``mqa2012-*`` are Mengali, Quarta &
Aliasi 2012's (radial thrust, the 1/r law, kappa = 1, as in that paper; its section 6, the
near-Earth asteroids, in :mod:`esail_ocp.studies.figures_nea`). Every solved point is
checked independently: by the indirect solver for the rendezvous figures, against the paper's
printed numbers for the closed-form ones, and :attr:`Reproduction.ok` says whether every check
passed.

The papers' figures are missing from their text extractions, so axis ranges the text does not
state are chosen here, and each entry's ``note`` says which.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping

import pandas as pd

from esail_ocp.options import Execution
from esail_ocp.studies import figures_js2007, figures_mengali2008, figures_mqa2012
from esail_ocp.studies.figures_spec import FigureSpec


@dataclass(frozen=True)
class Reproduction:
    """A reproduced figure: where it was written, the table behind it, and its checks.

    Attributes
    ----------
    name : str
        The figure's name, a key of :data:`FIGURES`.
    figure_path, table_path : Path
        The PNG and the CSV written.
    table : pandas.DataFrame
        What the CSV holds.
    ok : bool
        Every point solved and every independent check passed.
    summary : str
        The checks in one or two lines, with the paper's values where it prints any.

    Examples
    --------
    Returned by :func:`reproduce`; Fig. 4 of Mengali, Quarta & Aliasi 2012 is closed form:

    >>> import tempfile
    >>> from esail_ocp import reproduce
    >>> figure = reproduce("mqa2012-fig4", tempfile.mkdtemp(), parameters={"beta_fraction": (0.5, 0.9)})
    >>> figure.ok, figure.figure_path.name, figure.table_path.suffix
    (True, 'mqa2012-fig4.png', '.csv')
    >>> len(figure.to_dataframe())  # one row per beta
    2
    """

    name: str
    figure_path: Path
    table_path: Path
    table: pd.DataFrame = field(repr=False)
    ok: bool
    summary: str

    def to_dataframe(self) -> pd.DataFrame:
        """The table behind the figure."""
        return self.table


#: Every reproducible figure, by name: each paper's, in the papers' order.
FIGURES: dict[str, FigureSpec] = {
    spec.name: spec for module in (figures_mengali2008, figures_js2007, figures_mqa2012) for spec in module.SPECS
}
#: Where a reproduction's solves run by default: a sweep's chains spread over every core.
DEFAULT_EXECUTION = Execution(backend="processes")


#: Valid range of every figure parameter: (low, high, low_open, high_open), in the parameter's unit.
PARAMETER_RANGES = {
    "a0_mm_s2": (0.0, math.inf, True, False),
    "alpha_max_deg": (0.0, 90.0, False, True),
    "rf_au": (0.0, math.inf, True, False),
    "kappa": (0.0, math.inf, True, False),
    "te_ev": (0.0, math.inf, True, False),
    "v0_kv": (0.0, math.inf, True, False),
    "rw_um": (0.0, math.inf, True, False),
    "p0_au": (0.0, math.inf, True, False),
    "e0": (0.0, 1.0, False, True),
    "theta0_deg": (-math.inf, math.inf, False, False),
    "beta_fraction": (0.0, 1.0, True, True),
    "solar_alpha_max_deg": (0.0, 90.0, True, False),
    "solar_rf_au": (0.0, math.inf, True, False),
    "a0_max_mm_s2": (0.0, math.inf, True, False),
    "crossover_xtol_mm_s2": (0.0, math.inf, True, False),
}


def _check_catalogue(label: str, value) -> str:
    """``"gtoc5"``, ``"mpc"`` (the shipped catalogues) or the path of an existing file."""
    from esail_ocp.data.catalogues import SHIPPED

    if isinstance(value, (str, Path)) and (str(value) in SHIPPED or Path(value).is_file()):
        return str(value)
    raise ValueError(
        f"{label} = {value!r} is out of range: must be one of {sorted(SHIPPED)} or the path of an existing catalogue file"
    )


def check_parameters(name: str, parameters: Mapping | None) -> dict:
    """The figure's parameters with ``parameters`` overriding them, each checked.

    A parameter whose default is a tuple takes a non-empty sequence of distinct values, any
    other a single value; numbers must lie in :data:`PARAMETER_RANGES`, resonance ratios (``ratio``,
    ``q``) be what :func:`esail_ocp.analytic.radial.parse_ratio` reads, and a ``catalogue`` be ``"gtoc5"``,
    ``"mpc"`` or an existing file.

    Raises
    ------
    ValueError
        Naming the parameter, its value and the valid range.
    """
    from esail_ocp import _validate
    from esail_ocp.analytic.radial import parse_ratio

    spec = FIGURES[name]
    parameters = {} if parameters is None else parameters
    if not isinstance(parameters, Mapping):
        raise ValueError(f"parameters = {parameters!r} is out of range: must be a mapping of parameter name to value(s)")
    unknown = sorted(set(parameters) - set(spec.parameters))
    if unknown:
        raise ValueError(f"parameters {unknown} are not known for {name}: must be among {sorted(spec.parameters)}")
    out = {}
    for key, default in spec.parameters.items():
        value = parameters.get(key, default)
        label = f"parameters[{key!r}]"

        def check(v):
            if key in ("ratio", "q"):
                parse_ratio(str(v))  # raises naming the ratio
                return str(v)
            if key == "catalogue":
                return _check_catalogue(label, v)
            low, high, low_open, high_open = PARAMETER_RANGES[key]
            return _validate.in_range(label, v, low, high, low_open=low_open, high_open=high_open)

        if isinstance(default, tuple):
            if isinstance(value, (str, bytes, Mapping)) or not hasattr(value, "__iter__"):
                raise ValueError(f"{label} = {value!r} is out of range: must be a non-empty sequence of values")
            values = tuple(check(v) for v in value)
            if not values or len(set(values)) != len(values):
                raise ValueError(f"{label} = {value!r} is out of range: must be a non-empty sequence of distinct values")
            out[key] = values
        else:
            out[key] = check(value)
    return out


def reproduce(
    name: str,
    out_dir: str | Path,
    *,
    parameters: Mapping | None = None,
    execution: Execution | None = None,
) -> Reproduction:
    """Write ``out_dir/NAME.png`` and the table behind it, ``out_dir/NAME.csv``.

    Parameters
    ----------
    name : str
        A key of :data:`FIGURES` (``esail-ocp reproduce --list``).
    out_dir : str or Path
        An existing folder. Each file is written whole or not at all, and the table only once
        the figure has been written.
    parameters : mapping, optional
        Overrides of the figure's defaults (``FIGURES[name].parameters``), e.g. a coarser grid
        ``{"a0_mm_s2": (0.5, 1.0)}``; checked by :func:`check_parameters`.
    execution : Execution, optional
        Where the sweeps run (:func:`esail_ocp.studies.sweep.sweep`); by default
        :data:`DEFAULT_EXECUTION`, on a process pool (which needs the
        ``if __name__ == "__main__":`` guard in a script); unused by the other figures. Its
        ``progress``: a progress bar (tqdm, on stderr) over the points of a sweep or the radii of
        Fig. 13. It takes no ``out``: the files are ``out_dir``'s.

    Returns
    -------
    Reproduction
        The files written, the table and whether every check passed.

    Raises
    ------
    ValueError
        For an unknown name, a folder that does not exist, or a parameter out of range.
    RuntimeError
        When a figure's solve failed and there is nothing to draw (IPOPT's status in the message).

    Examples
    --------
    Fig. 4 of Mengali, Quarta & Aliasi 2012 (closed form) on two of its points:

    >>> import tempfile
    >>> from esail_ocp import reproduce
    >>> figure = reproduce("mqa2012-fig4", tempfile.mkdtemp(), parameters={"beta_fraction": (0.5, 0.9)})
    >>> figure.ok, figure.summary.split(";")[0]  # the paper's beta* for kappa = 1
    (True, 'beta* = 0.203632 (paper, kappa = 1: 0.203632)')
    """
    from esail_ocp.io import check_output_path, write_csv
    from esail_ocp.plotting import save_figure

    execution = DEFAULT_EXECUTION if execution is None else execution
    if name not in FIGURES:
        raise ValueError(f"name = {name!r} is not known: must be one of {sorted(FIGURES)}")
    out_dir = Path(out_dir)
    if not out_dir.is_dir():
        raise ValueError(f"out_dir = {str(out_dir)!r} is out of range: must be an existing folder")
    if execution.out is not None:
        raise ValueError(f"out = {str(execution.out)!r} is out of range: a reproduction writes to out_dir (give no out)")
    params = check_parameters(name, parameters)
    png = check_output_path("out_dir", out_dir / f"{name}.png")
    csv = check_output_path("out_dir", out_dir / f"{name}.csv")
    table, ok, summary = FIGURES[name].build(params, execution)
    save_figure(FIGURES[name].draw(table, params), png)  # drawn before anything is written
    try:
        write_csv(table, csv)
    except BaseException:  # the pair is written together or not at all
        png.unlink(missing_ok=True)
        raise
    return Reproduction(name=name, figure_path=png, table_path=csv, table=table, ok=bool(ok), summary=summary)
