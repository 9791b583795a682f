"""What every figure of :mod:`esail_ocp.plotting` shares: the check of a figure's path, saving
a figure (atomically, then closing it), a figure of several axes with its title, and the axes a
plot draws on (its own figure, or the caller's axes).

None of it selects a backend or closes a figure it did not make.
"""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib.pyplot as plt
from matplotlib.figure import Figure

from esail_ocp.io import check_output_path, write_atomic


def figure_axes(ax, figsize: tuple):
    """(figure, axes): a new figure of ``figsize`` when ``ax`` is None, else ``ax`` and its figure."""
    if ax is None:
        return plt.subplots(figsize=figsize, layout="constrained")
    return ax.figure, ax


def check_figure_path(name: str, path: str | os.PathLike) -> Path:
    """Raise ``ValueError`` unless ``path`` is writable and its suffix a format matplotlib writes.

    Parameters
    ----------
    name : str
        What the path is, named in the error message.
    path : str or PathLike
        Where a figure is to be written.

    Returns
    -------
    Path
        ``path``, checked.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from esail_ocp import check_figure_path
    >>> folder = Path(tempfile.mkdtemp())
    >>> check_figure_path("out", folder / "figure.svg").name
    'figure.svg'
    >>> check_figure_path("out", folder / "figure.docx")
    Traceback (most recent call last):
    ...
    ValueError: out = '...figure.docx': unknown figure format '.docx': must be one of [...]
    """
    path = check_output_path(name, path)
    formats = Figure().canvas.get_supported_filetypes()  # a figure outside pyplot: nothing to close
    if path.suffix.lstrip(".").lower() not in formats:
        raise ValueError(f"{name} = {str(path)!r}: unknown figure format {path.suffix!r}: must be one of {sorted(formats)}")
    return path


def save_figure(fig, path: str | os.PathLike, dpi: int = 120) -> None:
    """Save ``fig`` to ``path`` atomically and close it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (closed once saved, or if saving fails).
    path : str or PathLike
        Destination; the format follows the suffix (png, pdf, svg, ...).
    dpi : int
        Resolution of raster formats.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from esail_ocp import save_figure, subplots
    >>> fig, _ = subplots(1, 1, (4, 3))
    >>> path = Path(tempfile.mkdtemp()) / "empty.png"
    >>> save_figure(fig, path)
    >>> path.is_file()
    True
    """
    try:
        write_atomic(path, lambda p: fig.savefig(p, dpi=dpi))
    finally:
        plt.close(fig)


def subplots(rows: int, cols: int, figsize: tuple, title: str = ""):
    """A figure of ``rows`` x ``cols`` axes with a figure title: for the papers' multi-panel figures.

    Parameters
    ----------
    rows, cols : int
        The grid of axes.
    figsize : tuple of float
        The figure's (width, height) [inches].
    title : str
        The figure's title (none when empty).

    Returns
    -------
    tuple
        (figure, axes), as :func:`matplotlib.pyplot.subplots` returns them.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from esail_ocp import subplots
    >>> fig, axes = subplots(1, 2, (8, 3), title="two panels")
    >>> axes.shape, fig.get_suptitle()
    ((2,), 'two panels')
    >>> plt.close(fig)
    """
    fig, axes = plt.subplots(rows, cols, figsize=figsize, layout="constrained")
    if title:
        fig.suptitle(title, fontsize=10)
    return fig, axes
