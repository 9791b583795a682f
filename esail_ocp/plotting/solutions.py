"""Figures of one solution: its trajectory, its controls against time, and its comparison with
the indirect solution.

The rendezvous (Mengali et al. 2008, Figs. 9-11), the three-dimensional and the dated transfers,
the energy plane and the trajectories of the radial missions (Mengali et al. 2012), the attitude
model's histories (Huo et al. 2018) and the direct-indirect comparison (the switching function of
docs/method.md, Eq. (28)).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from esail_ocp.constants import TU_DAYS
from esail_ocp.plotting._figure import figure_axes
from esail_ocp.solution import Solution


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

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from esail_ocp import Rendezvous, Sail, solve
    >>> sol = solve(Rendezvous.to_target("mars"), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0))
    >>> from esail_ocp import plot_rendezvous
    >>> fig = plot_rendezvous(sol)
    >>> len(fig.axes)  # the trajectory; thrust angle, throttle and sail rate
    4
    >>> plt.close(fig)
    """
    df = solution.to_dataframe()
    m = solution.mission
    fig = plt.figure(figsize=(12, 6), layout="constrained")
    grid = fig.add_gridspec(3, 2, width_ratios=[1.1, 1.0])
    ax_traj = fig.add_subplot(grid[:, 0])
    ax_alpha = fig.add_subplot(grid[0, 1])
    ax_thr = fig.add_subplot(grid[1, 1], sharex=ax_alpha)
    ax_rate = fig.add_subplot(grid[2, 1], sharex=ax_alpha)

    theta, x, y = _draw_transfer(ax_traj, df, m.r0_au, m.rf_au)
    # Thrust direction every few samples, in the inertial frame.
    step = max(1, len(df) // 30)
    sel = slice(0, None, step)
    a_r, a_t = df["accel_r_mm_s2"].to_numpy(), df["accel_theta_mm_s2"].to_numpy()
    ax_x = a_r * np.cos(theta) - a_t * np.sin(theta)
    ax_y = a_r * np.sin(theta) + a_t * np.cos(theta)
    ax_traj.quiver(x[sel], y[sel], ax_x[sel], ax_y[sel], color="C3", width=0.003, label="thrust direction")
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


def plot_transfer_3d(solution: Solution):
    """A three-dimensional transfer (:class:`esail_ocp.OrbitTransfer`) and its control history.

    Parameters
    ----------
    solution : Solution
        A successful solve of an orbit-to-orbit transfer.

    Returns
    -------
    matplotlib.figure.Figure
        Left, the trajectory in 3D with the departure and target orbits (thrust arcs solid,
        coast arcs dashed); right, against time: the osculating inclination, the thrust's
        out-of-plane angle asin(u_hat . h_hat), the cone angle (from the Sun line) with its bound,
        and the throttle, coast arcs shaded.

    Examples
    --------
    Earth to Mars's orbit in three dimensions (a solve of about half a minute, skipped here):

    >>> from esail_ocp import OrbitTransfer, Sail, planet, plot_transfer_3d, solve
    >>> sol = solve(OrbitTransfer(planet("mars")), Sail(1.0, 30.0))  # doctest: +SKIP
    >>> len(plot_transfer_3d(sol).axes)  # the 3D trajectory and four histories  # doctest: +SKIP
    5
    """
    df = solution.to_dataframe()
    m = solution.mission
    fig = plt.figure(figsize=(13, 6.5), layout="constrained")
    grid = fig.add_gridspec(4, 2, width_ratios=[1.15, 1.0])
    ax3 = fig.add_subplot(grid[:, 0], projection="3d")
    axes = [fig.add_subplot(grid[0, 1])]
    axes += [fig.add_subplot(grid[k, 1], sharex=axes[0]) for k in (1, 2, 3)]
    f = np.linspace(0.0, 2.0 * np.pi, 361)
    orbits = [(m.departure, "departure orbit", "C2")]
    if m.arrival == "orbit":
        orbits.append((m.target, "target orbit", "C4"))
    for orbit, label, color in orbits:
        states = orbit.state(f)
        ax3.plot(states[0], states[1], states[2], color=color, lw=0.9, ls=":", label=f"{label} ({orbit.name or 'elements'})")
    x, y, z = (df[c].to_numpy() for c in ("x_au", "y_au", "z_au"))
    thrusting = df["throttle"].to_numpy() >= 0.5
    ax3.plot(
        np.where(thrusting, x, np.nan),
        np.where(thrusting, y, np.nan),
        np.where(thrusting, z, np.nan),
        color="C0",
        lw=2,
        label="thrust arc",
    )
    ax3.plot(
        np.where(~thrusting, x, np.nan),
        np.where(~thrusting, y, np.nan),
        np.where(~thrusting, z, np.nan),
        color="C1",
        lw=2,
        ls="--",
        label="coast arc",
    )
    ax3.plot([0], [0], [0], marker="*", color="gold", ms=12, ls="none", label="Sun")
    ax3.set(xlabel="x [AU]", ylabel="y [AU]", zlabel="z [AU]")
    ax3.set_title(
        f"{m.name}: {solution.tf_days:.1f} days\n"
        f"a0 = {solution.sail.a0_mm_s2:g} mm/s$^2$, alpha_max = {solution.sail.alpha_max_deg:g} deg"
    )
    ax3.legend(loc="upper left", fontsize=7)
    t = df["t_days"]
    axes[0].plot(t, df["inclination_deg"], color="C4")
    axes[0].set_ylabel("inclination\n[deg]")
    axes[1].plot(t, df["out_of_plane_deg"], color="C3")
    axes[1].axhline(0.0, color="0.6", lw=0.8, ls=":")
    axes[1].set_ylabel("out-of-plane\nangle [deg]")
    axes[2].plot(t, df["alpha_deg"], color="C0")
    axes[2].axhline(solution.sail.alpha_max_deg, color="0.6", lw=0.8, ls=":")
    axes[2].set(ylim=(-2.0, 1.15 * solution.sail.alpha_max_deg + 2.0), ylabel="cone angle\n[deg]")
    axes[3].plot(t, df["throttle"], color="C1")
    axes[3].set(ylim=(-0.05, 1.05), ylabel="throttle", xlabel="time [days]")
    axes[0].set_title("control history (angles undefined while coasting)")
    for start, end in solution.coast_arcs_days:
        for ax in axes:
            ax.axvspan(start, end, color="C1", alpha=0.1)
    return fig


def _draw_transfer(ax, df, r0_au: float, rf_au: float):
    """Departure and target orbits, the transfer (thrust solid, coast dashed) and the Sun on ``ax``.

    Returns the samples' polar angle [rad] and x, y [AU].
    """
    phi = np.linspace(0.0, 2.0 * np.pi, 361)
    for radius, label, color in ((r0_au, "departure orbit", "C2"), (rf_au, "target orbit", "C4")):
        ax.plot(radius * np.cos(phi), radius * np.sin(phi), color=color, lw=0.8, ls=":", label=f"{label} ({radius:g} AU)")
    theta = np.radians(df["theta_deg"].to_numpy())
    x, y = df["r_au"].to_numpy() * np.cos(theta), df["r_au"].to_numpy() * np.sin(theta)
    thrusting = df["throttle"].to_numpy() >= 0.5
    ax.plot(x, y, color="C0", lw=0.6, alpha=0.5)
    ax.plot(np.where(thrusting, x, np.nan), np.where(thrusting, y, np.nan), color="C0", lw=2, label="thrust arc")
    ax.plot(np.where(~thrusting, x, np.nan), np.where(~thrusting, y, np.nan), color="C1", lw=2, ls="--", label="coast arc")
    ax.plot([0], [0], marker="*", color="gold", ms=14, ls="none", label="Sun")
    ax.set_aspect("equal")
    ax.set(xlabel="x [AU]", ylabel="y [AU]")
    return theta, x, y


def plot_comparison(comparison):
    """Costates, switching function and trajectory difference of a direct-indirect comparison.

    Parameters
    ----------
    comparison : esail_ocp.verification.comparison.Comparison
        A planar direct solution compared with its indirect one (:func:`esail_ocp.compare`).

    Returns
    -------
    matplotlib.figure.Figure
        Top, the extremal's costates (lines) and the direct solution's defect-multiplier
        estimates (dots); middle, the switching function of Eq. (28) with coast arcs shaded
        (indirect) and marked (direct); bottom, the distance between the two trajectories.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from esail_ocp import Rendezvous, Sail, solve
    >>> sol = solve(Rendezvous.to_target("mars"), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0))
    >>> from esail_ocp import compare, plot_comparison, solve_indirect
    >>> fig = plot_comparison(compare(sol, solve_indirect(sol)))
    >>> len(fig.axes)  # costates, switching function, trajectory difference
    3
    >>> plt.close(fig)
    """
    ind, est = comparison.indirect, comparison.costates
    fig, (ax_lam, ax_s, ax_d) = plt.subplots(3, 1, figsize=(9, 8), sharex=True, layout="constrained")
    t_i = ind.t_days
    t_e = est.t * TU_DAYS
    for k, (name, color) in enumerate((("lambda_r", "C0"), ("lambda_theta", "C4"), ("lambda_vr", "C1"), ("lambda_vtheta", "C2"))):
        ax_lam.plot(t_i, ind.lam[k], color=color, label=f"{name} (indirect)")
        ax_lam.plot(t_e[::2], est.lam[k, ::2], ".", color=color, ms=4)
    ax_lam.plot([], [], ".", color="0.3", label="direct estimate (defect multipliers)")
    ax_lam.set_ylabel("costates [canonical]")
    ax_lam.legend(fontsize=7, ncol=2)
    ax_lam.set_title(
        f"{ind.mission.name}, a0 = {ind.sail.a0_mm_s2:g} mm/s$^2$, alpha_max = {ind.sail.alpha_max_deg:g} deg\n"
        f"tf direct {comparison.tf_direct_days:.3f} d, indirect {comparison.tf_indirect_days:.3f} d "
        f"(relative {comparison.relative_difference_tf:.1e})"
    )
    ax_s.plot(t_i, ind.switching, color="C0", label="switching function S (indirect)")
    ax_s.axhline(0.0, color="0.4", lw=0.8)
    for start, end in comparison.coast_arcs_indirect_days:
        ax_s.axvspan(start, end, color="C1", alpha=0.15, label="coast (indirect)")
    for start, end in comparison.coast_arcs_direct_days:
        for edge in (start, end):
            ax_s.axvline(edge, color="C3", ls="--", lw=1.0, label="coast ends (direct)")
    handles, labels = ax_s.get_legend_handles_labels()
    unique = dict(zip(labels, handles))
    ax_s.legend(unique.values(), unique.keys(), fontsize=7)
    ax_s.set_ylabel("S = lambda_v . (cos a, sin a)")
    ax_d.semilogy(comparison.t_days, np.maximum(comparison.position_difference_km, 1e-6), color="C2")
    ax_d.set_ylabel("|r_direct - r_indirect| [km]")
    ax_d.set_xlabel("time [days]")
    return fig


def plot_energy_plane(result, beta: float | None = None, ax=None):
    """The energy plane of Mengali et al. 2012 (as Figs. 1, 9, 11, 13 and 16).

    Parameters
    ----------
    result : esail_ocp.analytic.radial.RadialResult
        An analytic radial-mission result (:func:`esail_ocp.analytic.radial.escape`, ``distance`` or
        ``resonance``); its parking orbit, kappa and tangency are drawn.
    beta : float, optional
        Slope of the energy line to draw; by default the result's ``beta_min``.
    ax : matplotlib Axes, optional
        Where to draw; by default a new figure.

    Returns
    -------
    matplotlib.figure.Figure
        The well boundary E~_w(x) (Eq. (15)) with the forbidden region below it shaded, the energy
        line (Eq. (14), curved for kappa != 1) from P0, the tangency point Pt, and, where they
        exist, the target orbit's segment Pp-Pa, the jettison point Pj and the points Pa, Pb where
        a line below beta* meets the well.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from esail_ocp import plot_energy_plane
    >>> from esail_ocp.analytic import radial
    >>> fig = plot_energy_plane(radial.distance(1.524, kappa=1.0))  # closed form: reach Mars's distance
    >>> fig.axes[0].get_title()
    'distance, kappa = 1, case ...'
    >>> plt.close(fig)
    """
    from esail_ocp.analytic.well import aphelion, energy_line, well_energy

    orbit, kappa, tan = result.orbit, result.kappa, result.tangency
    fig, ax = figure_axes(ax, (7, 5))
    beta = result.beta_min if beta is None else beta
    x_hi = max(2.0, 1.3 * (tan.x_t or 2.0))
    if result.jettison_au:
        x_hi = max(x_hi, 1.15 * np.log(result.jettison_au / orbit.r0_au))
    x_lo = -0.75 if result.mission == "distance" and result.target.get("distance_au", 2) < orbit.r0_au else -0.1
    x = np.linspace(x_lo, x_hi, 800)
    well = well_energy(x, orbit)
    floor = min(well.min(), orbit.energy0) - 0.1
    ax.plot(x, well, color="k", lw=1.5, label=r"well boundary $\tilde{\mathcal{E}}_w$ (Eq. 15)")
    ax.fill_between(x, floor, well, color="0.85", label="forbidden region")
    e0 = orbit.energy0
    ax.plot([0.0], [e0], "o", color="C0")
    ax.annotate(r"$P_0$", (0.0, e0), textcoords="offset points", xytext=(-14, 6))
    if tan.x_t is not None:
        ax.plot([tan.x_t], [tan.energy_t], "s", color="C3")
        ax.annotate(r"$P_t$", (tan.x_t, tan.energy_t), textcoords="offset points", xytext=(4, -14))
        xs = np.linspace(0.0, x_hi, 400)
        ax.plot(
            xs,
            energy_line(xs, tan.beta_star, orbit, kappa),
            color="C3",
            lw=0.8,
            ls="--",
            label=rf"$\beta^* = {tan.beta_star:.6f}$",
        )
    if beta is not None and (tan.x_t is None or abs(beta - tan.beta_star) > 1e-12 * tan.beta_star):
        x_end = x_hi
        r_a = aphelion(beta, orbit, kappa)
        if r_a is not None:
            x_end = np.log(r_a / orbit.r0_au)
            e_a = well_energy(x_end, orbit)
            ax.plot([x_end], [e_a], "^", color="C0")
            ax.annotate(r"$P_a$", (x_end, e_a), textcoords="offset points", xytext=(4, 6))
            xs_b = np.linspace(x_end, x_hi, 400)
            F = energy_line(xs_b, beta, orbit, kappa) - well_energy(xs_b, orbit)
            k = np.flatnonzero((F[:-1] < 0) & (F[1:] >= 0))
            if k.size:
                xb = xs_b[k[0]]
                ax.plot([xb], [well_energy(xb, orbit)], "v", color="C0")
                ax.annotate(r"$P_b$", (xb, well_energy(xb, orbit)), textcoords="offset points", xytext=(4, -14))
                ax.plot(xs_b, energy_line(xs_b, beta, orbit, kappa), color="C0", lw=0.8, ls=":")
        xs = np.linspace(0.0, x_end, 400)
        ax.plot(xs, energy_line(xs, beta, orbit, kappa), color="C0", lw=1.5, label=rf"energy line, $\beta = {beta:.6f}$")
    if result.target_energy is not None and result.target_apsides_au is not None:
        xp, xa = (np.log(r / orbit.r0_au) for r in result.target_apsides_au)
        ax.plot([xp, xa], [result.target_energy] * 2, color="C2", lw=2, label="target Keplerian orbit")
        for xv, name in ((xp, r"$P_p$"), (xa, r"$P_a$")):
            ax.annotate(name, (xv, result.target_energy), textcoords="offset points", xytext=(2, 6), color="C2")
    if result.jettison_au:
        xj = np.log(result.jettison_au / orbit.r0_au)
        ej = energy_line(xj, result.beta_min, orbit, kappa) if result.beta_min else None
        if ej is not None:
            ax.plot([xj], [ej], "D", color="C1", label=f"jettison, r = {result.jettison_au:.4g} AU")
    ax.axhline(0.0, color="0.5", lw=0.6)
    ax.set_xlim(x_lo, x_hi)
    ax.set_ylim(floor, max(0.15, 0.1 + (result.target_energy or 0.0)))
    ax.set_xlabel(r"$\tilde r = \log(r / r_0)$")
    ax.set_ylabel(r"$\tilde{\mathcal{E}} = \mathcal{E} / (\mu_\odot / r_0)$")
    ax.set_title(f"{result.mission}, kappa = {kappa:g}, case {result.case}")
    ax.legend(loc="lower right", fontsize=8)
    return fig


def plot_radial_trajectory(solution, ax=None, label: str | None = None):
    """Trajectory in the ecliptic plane (as Mengali et al. 2012, Figs. 2, 3, 5, 10, 12, 14, 15).

    Parameters
    ----------
    solution : RadialDirectSolution, Solution or IndirectSolution
        Any result with time-ordered canonical states; a radial direct solution draws its powered
        phase solid and its coast dashed, the others draw thrust arcs solid.
    ax : matplotlib Axes, optional
        Where to draw (several trajectories on one axes); by default a new figure.
    label : str, optional
        The legend's label of the thrust arcs (default ``"thrust on"``).

    Returns
    -------
    matplotlib.figure.Figure
        The trajectory, the parking orbit and the Sun, axes of equal scale.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from esail_ocp import plot_radial_trajectory
    >>> from esail_ocp.direct import radial as radial_direct
    >>> fig = plot_radial_trajectory(radial_direct.solve_distance(1.524, kappa=1.0), label="to 1.524 AU")
    >>> [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    ['to 1.524 AU', 'coast', 'parking orbit']
    >>> plt.close(fig)
    """
    fig, ax = figure_axes(ax, (6, 6))
    x = np.asarray(solution.x)
    if hasattr(solution, "phase"):
        thrusting = np.asarray(solution.phase) == 0
        r0 = solution.orbit.r0_au
    else:
        thrusting = np.asarray(solution.throttle) >= 0.5
        r0 = float(x[0, 0])
    px, py = x[0] * np.cos(x[1]), x[0] * np.sin(x[1])
    on = np.where(thrusting, 1.0, np.nan)
    off = np.where(~thrusting, 1.0, np.nan)
    # bridge the samples where the phase changes, so the curve is continuous
    edges = np.flatnonzero(np.diff(thrusting.astype(int)) != 0)
    off[edges] = 1.0
    ax.plot(px * on, py * on, color="C0", lw=1.5, label=label or "thrust on")
    ax.plot(px * off, py * off, color="C0", lw=1.2, ls="--", label="coast")
    phi = np.linspace(0.0, 2.0 * np.pi, 361)
    ax.plot(r0 * np.cos(phi), r0 * np.sin(phi), color="C2", lw=0.8, ls=":", label="parking orbit")
    ax.plot([0.0], [0.0], "o", color="orange", ms=8)
    ax.plot([px[0]], [py[0]], "o", color="C2", ms=4)
    ax.set_aspect("equal")
    ax.set_xlabel("x [AU]")
    ax.set_ylabel("y [AU]")
    ax.legend(loc="upper right", fontsize=8)
    return fig


def plot_attitude_history(histories, title: str = ""):
    """Thrust angle, the sail's pitch and the switching function against time, one line per
    trajectory, for the attitude model (Huo et al. 2018): the pitch is the sail normal's angle
    from the Sun line, the thrust angle the acceleration's.

    Parameters
    ----------
    histories : sequence of (label, DataFrame)
        Each DataFrame with ``t_days``, ``alpha_deg``, ``pitch_deg`` and ``switching_function``
        (NaN where there is none), e.g. a solution's ``to_dataframe()``.
    title : str
        The figure's title.

    Returns
    -------
    matplotlib Figure
        Thrust angle, pitch and the normalised switching function, one above the other.

    Examples
    --------
    Here from a made-up history (a solution's table in practice):

    >>> import matplotlib.pyplot as plt
    >>> import pandas as pd
    >>> from esail_ocp import plot_attitude_history
    >>> history = pd.DataFrame({"t_days": [0.0, 100.0, 200.0], "alpha_deg": [19.0, 10.0, -19.0],
    ...                         "pitch_deg": [54.0, 20.0, -54.0], "switching_function": [1.0, 0.2, -1.0]})
    >>> fig = plot_attitude_history([("attitude model", history)], title="Earth-Mars")
    >>> len(fig.axes)
    3
    >>> plt.close(fig)
    """
    fig, (ax_a, ax_p, ax_s) = plt.subplots(3, 1, figsize=(8, 8), sharex=True, layout="constrained")
    for label, df in histories:
        (line,) = ax_a.plot(df["t_days"], df["alpha_deg"], label=label)
        ax_p.plot(df["t_days"], df["pitch_deg"], color=line.get_color(), label=label)
        s = np.asarray(df["switching_function"], dtype=float)
        if np.isfinite(s).any():
            ax_s.plot(df["t_days"], s / np.nanmax(np.abs(s)), color=line.get_color(), label=label)
    ax_a.axhline(np.degrees(np.arcsin(1.0 / 3.0)), color="0.5", ls=":", lw=1, label="asin(1/3) = 19.47 deg")
    ax_p.axhline(np.degrees(np.arctan(np.sqrt(2.0))), color="0.5", ls=":", lw=1, label="arctan(sqrt 2) = 54.74 deg")
    ax_s.axhline(0.0, color="0.5", lw=0.8)
    ax_a.set(ylabel="thrust angle alpha [deg]", title=title)
    ax_p.set(ylabel="sail pitch psi [deg]")
    ax_s.set(xlabel="time [days]", ylabel="switching function S / max|S| [-]")
    for ax in (ax_a, ax_p, ax_s):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    return fig


def _coast_spans(df) -> list:
    """(start, end) days of the coast runs of a trajectory table (throttle below 1/2)."""
    coasting = df["throttle"].to_numpy() < 0.5
    t = df["t_days"].to_numpy()
    spans, start = [], None
    for k, c in enumerate(coasting):
        if c and start is None:
            start = t[k]
        elif not c and start is not None:
            spans.append((start, t[k]))
            start = None
    if start is not None:
        spans.append((start, t[-1]))
    return spans


def plot_control_history(df, alpha_max_deg: float, title: str = ""):
    """Thrust angle, throttle and radius against time (Mengali et al. 2008, Fig. 9).

    Parameters
    ----------
    df : pandas.DataFrame
        A trajectory table (``Solution.to_dataframe()``): ``t_days``, ``alpha_deg``,
        ``throttle``, ``r_au``.
    alpha_max_deg : float
        The cone bound, drawn as dotted lines.
    title : str
        The top axes' title.

    Returns
    -------
    matplotlib Figure
        The three histories, one above the other, coast arcs shaded.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from esail_ocp import Rendezvous, Sail, solve
    >>> sol = solve(Rendezvous.to_target("mars"), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0))
    >>> from esail_ocp import plot_control_history
    >>> fig = plot_control_history(sol.to_dataframe(), alpha_max_deg=20.0)
    >>> [ax.get_ylabel() for ax in fig.axes]
    ['alpha [deg]', 'tau', 'r [AU]']
    >>> plt.close(fig)
    """
    fig, (ax_a, ax_t, ax_r) = plt.subplots(3, 1, figsize=(7, 7), sharex=True, layout="constrained")
    t = df["t_days"]
    ax_a.plot(t, df["alpha_deg"], color="C0", label="thrust cone angle alpha")
    for bound in (alpha_max_deg, -alpha_max_deg):
        ax_a.axhline(bound, color="0.5", lw=0.8, ls=":")
    ax_a.plot([], [], color="0.5", lw=0.8, ls=":", label=f"|alpha| = alpha_max = {alpha_max_deg:g} deg")
    ax_a.set_ylabel("alpha [deg]")
    ax_t.plot(t, df["throttle"], color="C1", label="switching parameter tau (1 on, 0 coast)")
    ax_t.set_ylim(-0.05, 1.05)
    ax_t.set_ylabel("tau")
    ax_r.plot(t, df["r_au"], color="C2", label="Sun-spacecraft distance")
    ax_r.set_ylabel("r [AU]")
    ax_r.set_xlabel("time [days]")
    for start, end in _coast_spans(df):
        for ax in (ax_a, ax_t, ax_r):
            ax.axvspan(start, end, color="C1", alpha=0.12)
    ax_a.axvspan(np.nan, np.nan, color="C1", alpha=0.12, label="coast arc")
    for ax in (ax_a, ax_t, ax_r):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="best")
    ax_a.set_title(title, fontsize=10)
    return fig


def plot_transfer_orbit(df, r0_au: float, rf_au: float, title: str = ""):
    """The transfer in the ecliptic plane, thrust arcs solid, coast arcs dashed (Mengali et al. 2008, Fig. 10).

    Parameters
    ----------
    df : pandas.DataFrame
        A trajectory table with ``r_au``, ``theta_deg`` and ``throttle``.
    r0_au, rf_au : float
        Departure and target orbit radii, drawn as dotted circles.
    title : str
        The axes' title.

    Returns
    -------
    matplotlib Figure
        The transfer, both orbits, the Sun, the departure and the arrival.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from esail_ocp import Rendezvous, Sail, solve
    >>> sol = solve(Rendezvous.to_target("mars"), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0))
    >>> from esail_ocp import plot_transfer_orbit
    >>> fig = plot_transfer_orbit(sol.to_dataframe(), sol.mission.r0_au, sol.mission.rf_au, title="Earth-Mars")
    >>> fig.axes[0].get_title()
    'Earth-Mars'
    >>> plt.close(fig)
    """
    fig, ax = plt.subplots(figsize=(6.5, 6.5), layout="constrained")
    _, x, y = _draw_transfer(ax, df, r0_au, rf_au)
    ax.plot([x[0]], [y[0]], "o", color="C2", ms=5, label="departure")
    ax.plot([x[-1]], [y[-1]], "s", color="C4", ms=5, label="arrival")
    ax.set_title(title)
    ax.title.set_fontsize(10)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    return fig


def plot_sail_rate(df, title: str = ""):
    """The sail's inertial angular rate against time (Mengali et al. 2008, Fig. 11).

    Parameters
    ----------
    df : pandas.DataFrame
        A trajectory table with ``t_days``, ``sail_rate_deg_day`` and ``throttle``.
    title : str
        The axes' title.

    Returns
    -------
    matplotlib Figure
        The rate against time, coast arcs shaded.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from esail_ocp import Rendezvous, Sail, solve
    >>> sol = solve(Rendezvous.to_target("mars"), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0))
    >>> from esail_ocp import plot_sail_rate
    >>> fig = plot_sail_rate(sol.to_dataframe())
    >>> fig.axes[0].get_ylabel()
    'sail angular rate [deg/day]'
    >>> plt.close(fig)
    """
    fig, ax = plt.subplots(figsize=(7, 4), layout="constrained")
    ax.plot(df["t_days"], df["sail_rate_deg_day"], color="C2", label="d(theta + alpha)/dt (thrust direction, inertial)")
    for k, (start, end) in enumerate(_coast_spans(df)):
        ax.axvspan(start, end, color="C1", alpha=0.12, label="coast arc (no thrust direction)" if k == 0 else None)
    ax.set(xlabel="time [days]", ylabel="sail angular rate [deg/day]", title=title)
    ax.title.set_fontsize(10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def plot_dated_transfer(solution: Solution, title: str = "", ax=None):
    """A dated transfer seen from the ecliptic's pole: the trajectory, both bodies' orbits and
    where each body is at departure and at arrival.

    Parameters
    ----------
    solution : Solution
        A converged solution of a :class:`esail_ocp.missions.dated.BodyTransfer` (its mission
        carries its dates).
    title : str
        The axes' title; by default the mission's name and flight time.
    ax : matplotlib Axes, optional
        Where to draw; by default a new figure.

    Returns
    -------
    matplotlib Figure
        The trajectory and the bodies' orbits in the ecliptic plane.

    Examples
    --------
    A dated Earth-Mars transfer (a solve of minutes, skipped here):

    >>> from esail_ocp import Sail, body_transfer, plot_dated_transfer, solve
    >>> sol = solve(body_transfer("earth", "mars", "2030-01-01", window_days=365), Sail(1.0, 20.0))  # doctest: +SKIP
    >>> plot_dated_transfer(sol).axes[0].get_xlabel()  # doctest: +SKIP
    'x [AU] (ecliptic J2000)'
    """
    from esail_ocp.missions.ephemeris import ephemeris_state

    mission = solution.mission
    fig, ax = figure_axes(ax, (6.5, 6.5))
    x = np.asarray(mission.state_model.to_cartesian(solution.x), dtype=float)
    t0 = mission.solved_departure_days
    t1 = t0 + solution.tf_days
    for body, color in ((mission.origin, "C0"), (mission.target, "C1")):
        period = 360.0 / body.mean_motion
        orbit = ephemeris_state(body.vector(), t0 + np.linspace(0.0, period, 361))
        ax.plot(orbit[0], orbit[1], "-", color=color, lw=0.8, label=f"{body.name}'s orbit")
        at = ephemeris_state(body.vector(), np.array([t0, t1]))
        ax.plot(at[0, 0], at[1, 0], "o", color=color, mfc="none", ms=8)
        ax.plot(at[0, 1], at[1, 1], "s", color=color, ms=6)
    ax.plot(x[0], x[1], "-", color="k", lw=1.2, label="E-sail")
    ax.plot([], [], "o", color="0.3", mfc="none", label=f"bodies at departure, {mission.departure_date()[:10]}")
    ax.plot([], [], "s", color="0.3", label=f"bodies at arrival, {mission.arrival_date()[:10]}")
    ax.plot(0.0, 0.0, "*", color="orange", ms=10)
    ax.set(xlabel="x [AU] (ecliptic J2000)", ylabel="y [AU]", title=title or f"{mission.name}: {solution.tf_days:.1f} days")
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    return fig
