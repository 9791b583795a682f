"""The papers' figures as reproducible tables: ``esail-ocp reproduce NAME``.

Each entry builds the table behind one published figure (a sweep, :mod:`esail_ocp.sweep`), and
:mod:`esail_ocp.plotting` draws it with the paper's axes and units. Available so far: the first
paper's Figs. 8a and 8b (Mengali, Quarta & Janhunen 2008: minimum-time circle-to-circle
rendezvous with Mars and Venus against a0, for alpha_max = 20, 25, 30 and 35 deg), each point
checked by the indirect solver. The other figures of issue 7 are still to come.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from .constants import R_MARS_AU, R_VENUS_AU
from .sweep import sweep

#: a0 values of Fig. 8 [mm/s^2]: 12 points over the paper's axis, 0.5 to 6.
FIG8_A0_MM_S2 = (0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 6.0)
#: Cone half-angles of Fig. 8 [deg].
FIG8_ALPHA_MAX_DEG = (20.0, 25.0, 30.0, 35.0)


@dataclass(frozen=True)
class Figure:
    """One reproducible figure: what it shows and the sweep behind it."""

    name: str
    title: str
    rf_au: float

    def table(self, backend: str = "processes", workers: int | None = None) -> pd.DataFrame:
        """The sweep behind the figure, one row per point, with the indirect check."""
        grid = {"rf_au": [self.rf_au], "alpha_max_deg": list(FIG8_ALPHA_MAX_DEG), "a0_mm_s2": list(FIG8_A0_MM_S2)}
        return sweep(grid, indirect=True, backend=backend, workers=workers)


FIGURES = {
    "fig8a": Figure("fig8a", "Mengali et al. 2008, Fig. 8a: minimum-time Earth-Mars rendezvous", R_MARS_AU),
    "fig8b": Figure("fig8b", "Mengali et al. 2008, Fig. 8b: minimum-time Earth-Venus rendezvous", R_VENUS_AU),
}


def reproduce(name: str, out_dir: str | Path, backend: str = "processes", workers: int | None = None) -> tuple[Path, Path, pd.DataFrame]:
    """Write ``out_dir/NAME.png`` and the table behind it, ``out_dir/NAME.csv``.

    Returns
    -------
    (figure path, table path, table)
    """
    from .io import check_output_path, write_csv
    from .plotting import plot_sweep_curves, save_figure

    if name not in FIGURES:
        raise ValueError(f"NAME = {name!r} is not known: must be one of {sorted(FIGURES)}")
    out_dir = Path(out_dir)
    if not out_dir.is_dir():
        raise ValueError(f"--out = {str(out_dir)!r} is out of range: must be an existing folder")
    png, csv = check_output_path("--out", out_dir / f"{name}.png"), check_output_path("--out", out_dir / f"{name}.csv")
    figure = FIGURES[name]
    table = figure.table(backend=backend, workers=workers)
    write_csv(table, csv)
    save_figure(plot_sweep_curves(table, x="a0_mm_s2", group="alpha_max_deg", title=figure.title), png)
    return png, csv, table
