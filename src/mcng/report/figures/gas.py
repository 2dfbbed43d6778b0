"""Figures of the gases: the paper's Figure 2 (prototypes as octagons), entropy during
training, and the magnification exponent measured against theory."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence

import numpy as np
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from mcng.report.figures.octagon import draw_octagon


def _grid_shape(n: int) -> tuple[int, int]:
    """Rows and columns of a near-square grid of ``n`` cells, wider than tall (30 → 5 × 6)."""
    cols = math.ceil(math.sqrt(n))
    return math.ceil(n / cols), cols


def draw_prototypes(
    ax: Axes,
    prototypes: np.ndarray,
    field_azimuths_deg: Sequence[float],
    field_widths_deg: Sequence[float],
) -> None:
    """Draw every prototype as an octagon on a grid, labelled with its unit index."""
    rows, cols = _grid_shape(len(prototypes))
    for unit, values in enumerate(prototypes):
        r, c = divmod(unit, cols)
        centre = (2.6 * c, -2.8 * r)
        draw_octagon(ax, values, field_azimuths_deg, field_widths_deg, center=centre,
                     label=str(unit))
    ax.set_xlim(-1.3, 2.6 * (cols - 1) + 1.3)
    ax.set_ylim(-2.8 * (rows - 1) - 1.7, 1.3)
    ax.set_aspect("equal")
    ax.axis("off")


def figure_prototypes(
    prototypes_by_net: Mapping[str, np.ndarray],
    field_azimuths_deg: Sequence[float],
    field_widths_deg: Sequence[float],
    scenario_axes_fn: Callable[[Axes], None] | None = None,
) -> Figure:
    """The paper's Figure 2: one panel per net with its prototypes as numbered octagons.

    If ``scenario_axes_fn`` is given it draws the scenario into the first panel (the paper's
    upper left).  Units are numbered by their index in ``prototypes_`` (0-based, as in the
    winner labels).  Dark triangles are obstacles, light ones free space.
    """
    if not prototypes_by_net:
        raise ValueError("prototypes_by_net is empty")
    n_panels = len(prototypes_by_net) + (scenario_axes_fn is not None)
    cols = 2 if n_panels <= 4 else 3
    rows = math.ceil(n_panels / cols)
    fig = Figure(figsize=(5.0 * cols, 4.6 * rows), layout="constrained")
    axes = list(fig.subplots(rows, cols, squeeze=False).ravel())
    if scenario_axes_fn is not None:
        scenario_axes_fn(axes[0])
        axes[0].set_title("scenario")
        axes = axes[1:]
    for ax, (name, prototypes) in zip(axes, prototypes_by_net.items(), strict=False):
        draw_prototypes(ax, np.asarray(prototypes), field_azimuths_deg, field_widths_deg)
        ax.set_title(f"{name} ({len(prototypes)} units)")
    for ax in axes[len(prototypes_by_net):]:
        ax.axis("off")
    return fig


def figure_entropy_traces(traces: Mapping[str, np.ndarray], n_units: int) -> Figure:
    """Winner entropy over training steps for each net (arrays (k, 2): step, entropy),
    with the maximum H_max = ln N."""
    fig = Figure(figsize=(6.0, 4.0), layout="constrained")
    ax = fig.subplots()
    for name, trace in traces.items():
        trace = np.asarray(trace, dtype=float).reshape(-1, 2)
        ax.plot(trace[:, 0], trace[:, 1], marker=".", label=name)
    h_max = math.log(n_units)
    ax.axhline(h_max, color="0.3", linestyle="--", linewidth=1,
               label=f"$H_{{max}} = \\ln {n_units} = {h_max:.3f}$")
    ax.set_xlabel("training step")
    ax.set_ylabel("winner entropy $H$ (nats)")
    ax.legend(loc="lower right")
    ax.grid(alpha=0.3)
    return fig


def figure_magnification(table: pd.DataFrame) -> Figure:
    """Measured α' (mean ± spread over seeds) against the theory α(m+1): one row of panels
    per input dimension, one column per control rule (side by side); rows of different λ_f,
    N or steps are drawn as separate series."""
    dims = sorted(table["dim"].unique())
    controls = list(dict.fromkeys(table["control"])) if "control" in table else [None]
    fig = Figure(figsize=(4.6 * len(controls), 3.6 * len(dims)), layout="constrained")
    axes = fig.subplots(len(dims), len(controls), squeeze=False, sharey="row")
    series_keys = [k for k in ("lambda_final", "n_units", "steps") if k in table.columns]
    for row_axes, dim in zip(axes, dims, strict=True):
        for ax, control in zip(row_axes, controls, strict=True):
            rows = table[table["dim"] == dim]
            if control is not None:
                rows = rows[rows["control"] == control]
            _draw_exponents(ax, rows, dim, series_keys)
            ax.set_title(f"{dim}-D ramp density" + (f", {control} rule" if control else ""))
    return fig


def _draw_exponents(ax: Axes, rows: pd.DataFrame, dim: int, series_keys: list[str]) -> None:
    if len(rows):
        m_grid = np.linspace(min(rows["m"].min(), 0.0), rows["m"].max(), 50)
        ax.plot(m_grid, dim / (dim + 2) * (m_grid + 1), color="0.3", linestyle="--",
                label=r"theory $\alpha(m+1)$")
    groups = rows.groupby(series_keys) if series_keys else [((), rows)]
    for key, group in groups:
        key = key if isinstance(key, tuple) else (key,)
        label = ", ".join(f"{k}={v:g}" for k, v in zip(series_keys, key, strict=True))
        spread = group["alpha_std"] if "alpha_std" in group else None
        ax.errorbar(group["m"], group["alpha_measured"], yerr=spread, marker="o",
                    linestyle="none", capsize=3, label=label or "measured")
    ax.axhline(1.0, color="0.7", linewidth=0.8)
    ax.set_xlabel("control exponent $m$")
    ax.set_ylabel(r"magnification exponent $\alpha'$")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
