"""Figures of a solution. The only module of the package that imports matplotlib."""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib

if os.environ.get("MPLBACKEND") is None and not os.environ.get("DISPLAY"):
    matplotlib.use("Agg")  # headless machines and CI: no screen, no GUI backend

import matplotlib.pyplot as plt
import numpy as np

from .io import check_output_path, write_atomic
from .solution import Solution


def check_figure_path(name: str, path: str | os.PathLike) -> Path:
    """Raise ``ValueError`` unless ``path`` is writable and its suffix a format matplotlib writes."""
    path = check_output_path(name, path)
    formats = plt.figure().canvas.get_supported_filetypes()
    plt.close("all")
    if path.suffix.lstrip(".").lower() not in formats:
        raise ValueError(f"{name} = {str(path)!r}: unknown figure format {path.suffix!r}: must be one of {sorted(formats)}")
    return path


def plot_rendezvous(solution: Solution):
    """Trajectory in the ecliptic plane and control history (Mengali et al. 2008, Figs. 9-11).

    Parameters
    ----------
    solution : Solution
        A successful solve (``to_dataframe`` raises for a failed one).

    Returns
    -------
    matplotlib.figure.Figure
        Left, the transfer with the departure and target orbits, thrust arcs solid and coast
        arcs dashed, thrust direction arrows; right, thrust angle, throttle and the sail's
        inertial angular rate against time, coast arcs shaded.
    """
    df = solution.to_dataframe()
    m = solution.mission
    fig = plt.figure(figsize=(12, 6), layout="constrained")
    grid = fig.add_gridspec(3, 2, width_ratios=[1.1, 1.0])
    ax_traj = fig.add_subplot(grid[:, 0])
    ax_alpha = fig.add_subplot(grid[0, 1])
    ax_thr = fig.add_subplot(grid[1, 1], sharex=ax_alpha)
    ax_rate = fig.add_subplot(grid[2, 1], sharex=ax_alpha)

    phi = np.linspace(0.0, 2.0 * np.pi, 361)
    for radius, label, color in ((m.r0_au, "departure orbit", "C2"), (m.rf_au, "target orbit", "C4")):
        ax_traj.plot(radius * np.cos(phi), radius * np.sin(phi), color=color, lw=0.8, ls=":", label=label)
    theta = np.radians(df["theta_deg"].to_numpy())
    x, y = df["r_au"] * np.cos(theta), df["r_au"] * np.sin(theta)
    thrusting = df["throttle"].to_numpy() >= 0.5
    ax_traj.plot(x, y, color="C0", lw=0.6, alpha=0.5)
    ax_traj.plot(np.where(thrusting, x, np.nan), np.where(thrusting, y, np.nan), color="C0", lw=2, label="thrust arc")
    ax_traj.plot(np.where(~thrusting, x, np.nan), np.where(~thrusting, y, np.nan), color="C1", lw=2, ls="--", label="coast arc")
    # Thrust direction every few samples, in the inertial frame.
    step = max(1, len(df) // 30)
    sel = slice(0, None, step)
    a_r, a_t = df["accel_r_mm_s2"].to_numpy(), df["accel_theta_mm_s2"].to_numpy()
    ax_x = a_r * np.cos(theta) - a_t * np.sin(theta)
    ax_y = a_r * np.sin(theta) + a_t * np.cos(theta)
    ax_traj.quiver(x[sel], y[sel], ax_x[sel], ax_y[sel], color="C3", width=0.003, label="thrust direction")
    ax_traj.plot([0], [0], marker="*", color="gold", ms=14, ls="none")
    ax_traj.set_aspect("equal")
    ax_traj.set_xlabel("x [AU]")
    ax_traj.set_ylabel("y [AU]")
    ax_traj.set_title(
        f"{m.name}: {solution.tf_days:.1f} days\n"
        f"a0 = {solution.sail.a0_mm_s2:g} mm/s$^2$, alpha_max = {solution.sail.alpha_max_deg:g} deg, "
        f"kappa = {solution.sail.kappa:.4g}"
    )
    ax_traj.legend(loc="upper left", fontsize=8)

    t = df["t_days"]
    ax_alpha.plot(t, df["alpha_deg"], color="C0")
    for bound in (solution.sail.alpha_max_deg, -solution.sail.alpha_max_deg):
        ax_alpha.axhline(bound, color="0.6", lw=0.8, ls=":")
    ax_alpha.set_ylabel("alpha [deg]")
    ax_alpha.set_title("control history (alpha undefined while coasting)")
    ax_thr.plot(t, df["throttle"], color="C1")
    ax_thr.set_ylim(-0.05, 1.05)
    ax_thr.set_ylabel("throttle tau")
    ax_rate.plot(t, df["sail_rate_deg_day"], color="C2")
    ax_rate.set_ylabel("sail inertial\nrate [deg/day]")
    ax_rate.set_xlabel("time [days]")
    for start, end in solution.coast_arcs_days:
        for ax in (ax_alpha, ax_thr, ax_rate):
            ax.axvspan(start, end, color="C1", alpha=0.1)
    return fig


def save_figure(fig, path: str | os.PathLike, dpi: int = 120) -> None:
    """Save ``fig`` to ``path`` atomically and close it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    path : str or PathLike
        Destination; the format follows the suffix (png, pdf, svg, ...).
    dpi : int
        Resolution of raster formats.
    """
    try:
        write_atomic(path, lambda p: fig.savefig(p, dpi=dpi))
    finally:
        plt.close(fig)
