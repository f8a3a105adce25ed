"""Figures of the Levine swarm (`varp.swarm`). Each function takes results and returns a Figure.

- `snapshots`: particles and their velocity arrows at a few times of a run;
- `order_parameters`: P(t) and M(t) of one or more runs;
- `regime_grid`: the (C, l) grid coloured by final P and M, with the H-stability line C l^2 = 1;
- `size_scaling`: R_g and the mean nearest-neighbour distance against N.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from .metrics import radius_of_gyration
from .model import SwarmRun, angular_momentum, polarisation

REGIME_LETTER = {"mill": "M", "flock": "F", "collapse": "C", "clump": "K", "dispersed": "D"}


def _frame_indices(run, times):
    if times is None:
        return np.linspace(0, len(run.t) - 1, 4).round().astype(int)
    return np.array([int(np.argmin(np.abs(run.t - t))) for t in times])


def snapshots(run, times=None, *, window=None, arrow_length=None, title=None) -> Figure:
    """Positions and velocity arrows at the frames nearest `times` (default: four, evenly spread).

    Each panel is centred on the swarm's median position (a flock travels far) and spans `window`
    (default: 2.5 radii of gyration of the last frame, at least 2). Arrows show v_i scaled so that
    the cruising speed alpha/beta is `arrow_length` in axis units (default: 0.15 window).
    """
    idx = _frame_indices(run, times)
    cruise = run.params["alpha"] / run.params["beta"]
    if window is None:
        window = max(2.0, 2.5 * float(radius_of_gyration(run.x[-1])))
    if arrow_length is None:
        arrow_length = 0.15 * window
    fig = Figure(figsize=(3.0 * len(idx), 3.2), layout="constrained")
    axes = fig.subplots(1, len(idx), squeeze=False)[0]
    for ax, k in zip(axes, idx):
        x, v = run.x[k], run.v[k]
        centre = np.median(x, axis=0)  # robust to a few stragglers left behind by a flock
        r = x - centre
        ax.quiver(r[:, 0], r[:, 1], v[:, 0], v[:, 1], angles="xy", scale_units="xy",
                  scale=cruise / arrow_length, width=0.004, color="tab:blue")
        ax.plot(r[:, 0], r[:, 1], ".", ms=2.5, color="k")
        ax.set_xlim(-window, window)
        ax.set_ylim(-window, window)
        ax.set_aspect("equal")
        P = float(polarisation(v))
        M = float(angular_momentum(x, v))
        ax.set_title(f"t = {run.t[k]:.0f}   P = {P:.2f}   M = {M:.2f}", fontsize=9)
        ax.set_xlabel("x - centre")
    axes[0].set_ylabel("y - centre")
    if title:
        fig.suptitle(title)
    return fig


def order_parameters(runs, *, title=None) -> Figure:
    """P(t) and M(t): `runs` is a SwarmRun or a {label: SwarmRun} dict."""
    if isinstance(runs, SwarmRun):
        runs = {None: runs}
    fig = Figure(figsize=(8.0, 3.0), layout="constrained")
    ax_p, ax_m = fig.subplots(1, 2, sharey=True)
    for label, run in runs.items():
        ax_p.plot(run.t, run.polarisation(), label=label)
        ax_m.plot(run.t, run.angular_momentum(), label=label)
    ax_p.set_ylabel("polarisation P")
    ax_m.set_ylabel("angular momentum M")
    for ax in (ax_p, ax_m):
        ax.set_xlabel("t")
        ax.set_ylim(-0.02, 1.02)
        ax.grid(alpha=0.3)
    if any(label is not None for label in runs):
        ax_m.legend(fontsize=8)
    if title:
        fig.suptitle(title)
    return fig


def regime_grid(table, *, title=None) -> Figure:
    """The (C, l) grid of `varp.swarm.report.regime_grid` coloured by final P (left) and M (right).

    Each cell carries the letter of its regime (M mill, F flock, C collapse, K clump, D dispersed,
    see `varp.swarm.metrics.classify`); the dashed curve is C l^2 = 1: catastrophic below-left of it (C l^2 < 1),
    H-stable above-right.
    """
    Cs = np.sort(table["C"].unique())
    ls = np.sort(table["l"].unique())
    fig = Figure(figsize=(9.0, 3.8), layout="constrained")
    axes = fig.subplots(1, 2, sharey=True)
    edges_C = _edges(np.log(Cs))
    edges_l = _edges(ls)
    for ax, column in zip(axes, ("P", "M")):
        grid = np.full((len(ls), len(Cs)), np.nan)
        for _, row in table.iterrows():
            grid[np.searchsorted(ls, row["l"]), np.searchsorted(Cs, row["C"])] = row[column]
        mesh = ax.pcolormesh(np.exp(edges_C), edges_l, grid, vmin=0.0, vmax=1.0, cmap="viridis")
        for _, row in table.iterrows():
            shade = "k" if row[column] > 0.6 else "w"
            ax.text(row["C"], row["l"], REGIME_LETTER.get(row["regime"], "?"), ha="center",
                    va="center", fontsize=10, color=shade, fontweight="bold")
        line_l = np.linspace(edges_l[0], edges_l[-1], 200)
        label = r"$C\,l^2 = 1$: H-stable above-right, catastrophic below-left"
        ax.plot(1.0 / line_l ** 2, line_l, "r--", lw=1.5, label=label if column == "P" else None)
        ax.set_xscale("log")
        ax.set_xlim(np.exp(edges_C[0]), np.exp(edges_C[-1]))
        ax.set_ylim(edges_l[0], edges_l[-1])
        ax.set_xticks(Cs, [f"{c:g}" for c in Cs])
        ax.minorticks_off()
        ax.set_xlabel(r"$C = C_r / C_a$")
        ax.set_title(f"final {column}")
        fig.colorbar(mesh, ax=ax, shrink=0.9)
    axes[0].set_yticks(ls)
    axes[0].set_ylabel(r"$l = l_r / l_a$")
    fig.legend(loc="outside lower center", fontsize=8, frameon=False)
    if title:
        fig.suptitle(title)
    return fig


def _edges(centres):
    """Cell edges halfway between sorted centres, the outer ones mirrored."""
    centres = np.asarray(centres, dtype=float)
    if len(centres) == 1:
        return np.array([centres[0] - 0.5, centres[0] + 0.5])
    mid = (centres[1:] + centres[:-1]) / 2
    return np.concatenate([[2 * centres[0] - mid[0]], mid, [2 * centres[-1] - mid[-1]]])


def size_scaling(table, *, title=None) -> Figure:
    """R_g and mean nearest-neighbour distance against N (log-log), from `varp.swarm.report.size_scaling`.

    The dotted line is R_g proportional to sqrt(N), the growth of a swarm at fixed density.
    """
    N = table["N"].to_numpy(dtype=float)
    fig = Figure(figsize=(4.5, 3.2), layout="constrained")
    ax = fig.subplots()
    ax.loglog(N, table["Rg"], "o-", label=r"radius of gyration $R_g$")
    ax.loglog(N, table["nn"], "s-", label="mean nearest-neighbour distance")
    ax.loglog(N, table["Rg"].iloc[0] * np.sqrt(N / N[0]), "k:", label=r"$\propto\sqrt{N}$ (fixed density)")
    ax.set_xticks(N, [f"{n:g}" for n in N])
    ax.minorticks_off()
    ax.set_xlabel("N")
    ax.set_ylabel("length")
    ax.legend(fontsize=8)
    if title:
        fig.suptitle(title)
    return fig
