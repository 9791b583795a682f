"""Janhunen & Sandroos 2007's Fig. 1, reproduced: the tether's force per unit length against its
voltage (their Eq. (8), :func:`esail_ocp.models.physics.force_per_length_n_m`), checked against
the value their abstract prints. The registry is :mod:`esail_ocp.studies.figures`.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from esail_ocp.studies.figures_spec import FigureSpec


def _js_fig1_table(p, execution):
    from esail_ocp.models.physics import SolarWind, force_per_length_n_m

    wind = SolarWind()
    rows = []
    for te in p["te_ev"]:
        v0 = np.asarray(p["v0_kv"], dtype=float)
        force = force_per_length_n_m(v0 * 1e3, wind.density_m3(), float(te), wind.v_m_s, float(p["rw_um"]) * 1e-6)
        rows.append(pd.DataFrame({"te_ev": float(te), "v0_kv": v0, "force_nN_m": np.asarray(force) * 1e9}))
    table = pd.concat(rows, ignore_index=True)
    rw_um = float(p["rw_um"])
    at = float(force_per_length_n_m(15e3, wind.density_m3(), 12.0, wind.v_m_s, rw_um * 1e-6)) * 1e9
    ok = bool(np.isfinite(table["force_nN_m"]).all())
    summary = f"dF/dz at 15 kV, 12 eV, r_w = {rw_um:g} um: {at:.1f} nN/m"
    if rw_um == 10.0:  # Janhunen & Sandroos 2007, abstract: (5 +- 1) x 10^-8 N/m at 15 kV, r_w = 10 um
        ok = ok and 40.0 <= at <= 60.0
        summary += " (paper: (5 +- 1) x 10^-8 N/m = 50 +- 10 nN/m)"
    return table, ok, summary


def _draw_js_fig1(table, p):
    from esail_ocp.plotting import CurveStyle, plot_curves

    return plot_curves(
        table,
        "v0_kv",
        "force_nN_m",
        "te_ev",
        style=CurveStyle(
            xlabel="V0 [kV]",
            ylabel="dF/dz [nN/m]",
            group_label="T_e = {:g} eV",
            styles=("-k", ":k", "--k"),
            title=(
                f"Janhunen & Sandroos 2007, Fig. 1: force per unit length, Eq. (8)\n"
                f"n0 = 7.3 cm⁻³, v = 400 km/s, r_w = {float(p['rw_um']):g} µm"
            ),
        ),
    )


#: Janhunen & Sandroos 2007's reproducible figure.
SPECS = (
    FigureSpec(
        "js2007-fig1",
        "Janhunen & Sandroos 2007, Fig. 1: tether force per unit length against voltage",
        {"te_ev": (12.0, 6.0, 24.0), "v0_kv": tuple(np.round(np.linspace(0.5, 40.0, 80), 3)), "rw_um": 10.0},
        _js_fig1_table,
        _draw_js_fig1,
        note="voltage axis 0.5-40 kV chosen (not in the text)",
    ),
)
