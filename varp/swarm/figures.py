"""Figures of the Levine swarm (`varp.swarm`). Each function takes results and returns a Figure.

- `snapshots`: particles and their velocity arrows at a few times of a run;
- `order_parameters`: P(t) and M(t) of one or more runs;
- `phase_diagram`: the (C, l) diagram, each cell's majority regime, with the H-stability line C l^2 = 1;
- `h_stability`: R_g and the mean nearest-neighbour distance against N, with the fitted R_g ~ N^gamma;
- `mill_scaling`: the mill's M, P and ring radii against N, with a rigid ring's radii.
"""

from __future__ import annotations

import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

from ..figures import OKABE_ITO, PAGE_WIDTH, styled, titled
from .metrics import radius_of_gyration, summarise
from .model import SwarmRun, angular_momentum, polarisation


SOURCE = "data/swarm_claims.csv"


def _frame_indices(run, times):
    if times is None:
        return np.linspace(0, len(run.t) - 1, 4).round().astype(int)
    return np.array([int(np.argmin(np.abs(run.t - t))) for t in times])


@styled
def snapshots(run, times=None, *, window=None, arrow_length=None, title=None, limits=None, claims=None) -> Figure:
    """Positions and velocity arrows at the frames nearest `times` (default: four, evenly spread).

    Each panel is centred on the swarm's median position (a flock travels far) and spans `window`
    (default: the larger of 2.5 radii of gyration of the last frame and the first frame's own extent,
    at least 2, so the start box is not clipped). Arrows show v_i scaled so that the cruising speed
    alpha/beta is `arrow_length` in axis units (default: 0.15 window). With `limits`
    (`varp.swarm.setups.regime_limits`) the title ends with the regime the run ends in
    (`varp.swarm.metrics.classify`), and the arrows take that regime's colour. With `claims` (a claims
    table) a header gives each claim's verdict under the title.

    >>> from varp.swarm.model import LEVINE
    >>> x = np.arange(3.0)[:, None, None] + np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]])
    >>> run = SwarmRun(t=np.array([0.0, 1.0, 2.0]), x=x, v=np.ones_like(x), params=LEVINE)
    >>> fig = snapshots(run, times=[0.0, 2.0], title="a flock")
    >>> [ax.get_title() for ax in fig.axes]
    ['t = 0\\nP = 1.00, M = 0.00', 't = 2\\nP = 1.00, M = 0.00']
    """
    idx = _frame_indices(run, times)
    cruise = run.params["alpha"] / run.params["beta"]
    if window is None:
        first = run.x[idx[0]] - np.median(run.x[idx[0]], axis=0)
        window = max(2.0, 2.5 * float(radius_of_gyration(run.x[-1])), 1.08 * float(np.abs(first).max()))
    if arrow_length is None:
        arrow_length = 0.15 * window
    regime = summarise(run, limits)["regime"] if limits is not None else None
    colour = REGIME_COLOUR.get(regime, OKABE_ITO["blue"])
    fig = Figure(figsize=(PAGE_WIDTH, 2.35), layout="constrained")
    full = (title or "") + (f" — ends as a {regime} (by the regime rule)" if regime else "")
    body = titled(fig, full, claims, SOURCE, body_height=2.3)
    axes = body.subplots(1, len(idx), squeeze=False)[0]
    for ax, k in zip(axes, idx):
        x, v = run.x[k], run.v[k]
        centre = np.median(x, axis=0)  # robust to a few stragglers left behind by a flock
        r = x - centre
        ax.quiver(r[:, 0], r[:, 1], v[:, 0], v[:, 1], angles="xy", scale_units="xy",
                  scale=cruise / arrow_length, width=0.005, color=colour)
        ax.plot(r[:, 0], r[:, 1], ".", ms=2.0, color="k")
        ax.set_xlim(-window, window)
        ax.set_ylim(-window, window)
        ax.set_aspect("equal")
        P = float(polarisation(v))
        M = float(angular_momentum(x, v))
        ax.set_title(f"t = {run.t[k]:.0f}\nP = {P:.2f}, M = {M:.2f}")
        ax.set_xlabel("x - centre")
    axes[0].set_ylabel("y - centre")
    return fig


@styled
def order_parameters(runs, *, title=None, claims=None) -> Figure:
    """P(t) and M(t): `runs` is a SwarmRun or a {label: SwarmRun} dict; a label that names a regime
    gets that regime's colour (the same in every figure of the swarm).

    >>> from varp.swarm.model import LEVINE
    >>> x = np.arange(3.0)[:, None, None] + np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]])
    >>> fig = order_parameters({"flock": SwarmRun(t=np.arange(3.0), x=x, v=np.ones_like(x), params=LEVINE)})
    >>> [ax.get_ylabel() for ax in fig.axes], fig.axes[0].lines[0].get_ydata().tolist()
    (['polarisation P', 'angular momentum M'], [1.0, 1.0, 1.0])
    """
    if isinstance(runs, SwarmRun):
        runs = {None: runs}
    fig = Figure(figsize=(PAGE_WIDTH, 2.6), layout="constrained")
    body = titled(fig, title, claims, SOURCE, body_height=2.5)
    ax_p, ax_m = body.subplots(1, 2, sharey=True)
    for k, (label, run) in enumerate(runs.items()):
        colour = REGIME_COLOUR.get(label, f"C{k}")
        style = ("-", "--", ":", "-.")[k % 4]
        ax_p.plot(run.t, run.polarisation(), ls=style, color=colour, label=label)
        ax_m.plot(run.t, run.angular_momentum(), ls=style, color=colour, label=label)
    ax_p.set_ylabel("polarisation P")
    ax_m.set_ylabel("angular momentum M")
    for ax in (ax_p, ax_m):
        ax.set_xlabel("t")
        ax.set_ylim(-0.02, 1.02)
        ax.grid(alpha=0.3)
    if any(label is not None for label in runs):
        ax_m.legend()
    return fig


#: The colour of each regime, in every figure of the swarm (Okabe and Ito's colour-blind-safe palette).
REGIME_COLOUR = {"collapse": OKABE_ITO["purple"], "clump": OKABE_ITO["sky"], "mill": OKABE_ITO["vermillion"],
                 "flock": OKABE_ITO["green"], "dispersed": "#d9d9d9"}


def _log_edges(centres):
    """Cell edges of log-spaced centres: geometric midpoints, the outer ones mirrored in log."""
    return np.exp(_edges(np.log(np.asarray(centres, dtype=float))))


@styled
def phase_diagram(table, *, title=None, claims=None) -> Figure:
    """The (C, l) diagram of `varp.studies.swarm_scans.phase_diagram` on log-spaced continuous axes.

    Each cell is coloured by its majority regime; a dot marks the cells that were run (the others
    were filled from a uniform block round them), its size the share of seeds that agree. The dashed
    curve is the H-stability boundary C l^2 = 1 of D'Orsogna et al. (2-D): catastrophic below-left,
    H-stable above-right.

    >>> import pandas as pd
    >>> cells = pd.DataFrame({"C": [0.5, 0.5, 2.0, 2.0], "l": [0.2, 0.8, 0.2, 0.8], "computed": [1, 1, 1, 0],
    ...                       "regime": ["collapse", "flock", "mill", "dispersed"], "share": [1.0, 1.0, 0.67, 1.0]})
    >>> [t.get_text() for t in phase_diagram(cells).legends[0].get_texts()][-1]
    'run (3 of 4 cells; size: majority share)'
    """
    Cs = np.sort(table["C"].unique())
    ls = np.sort(table["l"].unique())
    regimes = [r for r in REGIME_COLOUR if r in set(table["regime"])]
    code = {r: k for k, r in enumerate(REGIME_COLOUR)}
    grid = np.full((len(ls), len(Cs)), np.nan)
    for C, l, regime in zip(table["C"], table["l"], table["regime"]):
        grid[np.searchsorted(ls, l), np.searchsorted(Cs, C)] = code[regime]
    fig = Figure(figsize=(PAGE_WIDTH, 4.6), layout="constrained")
    body = titled(fig, title, claims, SOURCE, body_height=4.4)
    ax = body.subplots()
    cmap = ListedColormap(list(REGIME_COLOUR.values()))
    ax.pcolormesh(_log_edges(Cs), _log_edges(ls), grid, cmap=cmap, vmin=-0.5, vmax=len(REGIME_COLOUR) - 0.5)
    run = table[table["computed"].astype(bool)]
    ax.scatter(run["C"], run["l"], s=14 * run["share"] ** 2, c="k", lw=0)
    line_l = np.geomspace(_log_edges(ls)[0], _log_edges(ls)[-1], 200)
    ax.plot(1.0 / line_l ** 2, line_l, "k--", lw=1.6)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(_log_edges(Cs)[[0, -1]])
    ax.set_ylim(_log_edges(ls)[[0, -1]])
    ticks = [t for t in (0.1, 0.15, 0.2, 0.3, 0.5, 0.7, 1.0) if ls[0] <= t <= ls[-1] * 1.05]
    ax.set_yticks(ticks, [f"{t:g}" for t in ticks])
    ax.set_yticks([], minor=True)
    ax.set_xlabel(r"$C = C_r / C_a$")
    ax.set_ylabel(r"$\ell = \ell_r / \ell_a$")
    handles = [Patch(color=REGIME_COLOUR[r], label=r) for r in regimes]
    handles += [Line2D([], [], color="k", ls="--", label=r"$C\,\ell^2 = 1$ (H-stable above-right)"),
                Line2D([], [], color="k", marker="o", ls="", ms=3,
                       label=f"run ({int(run.shape[0])} of {len(table)} cells; size: majority share)")]
    body.legend(handles=handles, loc="outside lower center", ncols=3, frameon=False)
    return fig


def _edges(centres):
    """Cell edges halfway between sorted centres, the outer ones mirrored."""
    centres = np.asarray(centres, dtype=float)
    if len(centres) == 1:
        return np.array([centres[0] - 0.5, centres[0] + 0.5])
    mid = (centres[1:] + centres[:-1]) / 2
    return np.concatenate([[2 * centres[0] - mid[0]], mid, [2 * centres[-1] - mid[-1]]])


@styled
def h_stability(scan, fits, *, title=None, claims=None) -> Figure:
    """R_g (of the bound part) and the mean nearest-neighbour distance against N, log-log, for the
    cells of `SwarmReport.h_stability`: every seed a dot, the medians joined, the fitted R_g ~ N^gamma
    (with its 95 % interval in the legend), and the sqrt(N) of growth at fixed density (dotted).

    >>> import pandas as pd
    >>> scan = pd.DataFrame({"cell": "a", "N": [10, 10, 40, 40], "Rg": [1.0, 1.2, 2.0, 2.4],
    ...                      "nn": [0.5, 0.5, 0.4, 0.4], "C": 2.0, "l": 0.25, "C_l2": 0.125})
    >>> fits = pd.DataFrame({"gamma": [0.5], "gamma_low": [0.1], "gamma_high": [0.9]}, index=["a"])
    >>> print(h_stability(scan, fits).legends[0].get_texts()[0].get_text())
    $C$ = 2, $\\ell$ = 0.25 ($C\\ell^2$ = 0.125): $\\gamma$ = 0.50 [0.10, 0.90]
    """
    fig = Figure(figsize=(PAGE_WIDTH, 4.4), layout="constrained")
    body = titled(fig, title, claims, SOURCE, body_height=4.2)
    ax_r, ax_n = body.subplots(1, 2, sharex=True)
    N_all = np.sort(scan["N"].unique()).astype(float)
    for k, (cell, t) in enumerate(scan.groupby("cell", sort=False)):
        colour, marker = f"C{k}", "os^Dv"[k % 5]      # a marker beside the colour for each cell
        f = fits.loc[cell]
        med = t.groupby("N")[["Rg", "nn"]].median()
        label = f"$C$ = {t['C'].iloc[0]:g}, $\\ell$ = {t['l'].iloc[0]:g} ($C\\ell^2$ = {t['C_l2'].iloc[0]:.3g})"
        ax_r.plot(t["N"], t["Rg"], marker, color=colour, alpha=0.4, ms=3, mew=0)
        ax_r.plot(med.index, med["Rg"], "-", marker=marker, color=colour, lw=1, ms=4)
        fit = np.exp(np.mean(np.log(t["Rg"]) - f["gamma"] * np.log(t["N"]))) * N_all ** f["gamma"]
        ax_r.plot(N_all, fit, "--", color=colour, lw=1,
                  label=f"{label}: $\\gamma$ = {f['gamma']:.2f} [{f['gamma_low']:.2f}, {f['gamma_high']:.2f}]")
        ax_n.plot(t["N"], t["nn"], marker, color=colour, alpha=0.4, ms=3, mew=0)
        ax_n.plot(med.index, med["nn"], "-", marker=marker, color=colour, lw=1, ms=4, label=label)
    guide = scan["Rg"].median() * np.sqrt(N_all / np.median(N_all))
    ax_r.plot(N_all, guide, "k:", label=r"$\propto\sqrt{N}$ (fixed density)")
    for ax in (ax_r, ax_n):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xticks(N_all, [f"{n:g}" for n in N_all])
        ax.minorticks_off()
        ax.set_xlabel("N")
        ax.grid(alpha=0.3)
    ax_r.set_ylabel(r"radius of gyration $R_g$ (bound part)")
    ax_n.set_ylabel("mean nearest-neighbour distance")
    # under the panels, in two columns: inside, it covered the largest swarms' sizes
    body.legend(*ax_r.get_legend_handles_labels(), loc="outside lower center", ncols=1, frameon=False)
    return fig


@styled
def mill_scaling(scan, theory, *, title=None, claims=None) -> Figure:
    """Levine's mill against N (`SwarmReport.mill_scan`): M and P (median, and the range over seeds as
    bars), and the annulus' inner, mean and outer radius with the radii of a rigid ring mill of the
    same N (`varp.swarm.model.ring_mill_radii`; none where no ring can turn at the cruising speed).

    >>> import pandas as pd
    >>> scan = pd.DataFrame({"N": [50, 50, 100, 100], "M": [0.9, 0.8, 0.95, 0.85], "P": [0.01, 0.02, 0.01, 0.0],
    ...                      "regime": "mill", "R_inner": [1.0, 1.1, 1.5, 1.6], "R_mean": [1.5, 1.6, 2.0, 2.1],
    ...                      "R_outer": [2.0, 2.1, 2.5, 2.6]})
    >>> fig = mill_scaling(scan, pd.DataFrame({"N": [50, 100], "ring_radii": [[1.2], [1.8, 3.0]]}))
    >>> fig.axes[1].get_legend_handles_labels()[1]
    ['inner radius of the swarm (median)', 'mean radius of the swarm (median)', 'outer radius of the swarm (median)', 'rigid ring mill (theory)']
    """
    fig = Figure(figsize=(PAGE_WIDTH, 3.8), layout="constrained")
    body = titled(fig, title, claims, SOURCE, body_height=3.8)
    ax_o, ax_r = body.subplots(1, 2, sharex=True)
    g = scan.groupby("N")
    N = np.array(sorted(g.groups), dtype=float)
    for column, marker, label in (("M", "o", "angular momentum M"), ("P", "s", "polarisation P")):
        med, lo, hi = g[column].median(), g[column].min(), g[column].max()
        ax_o.errorbar(N, med, yerr=[med - lo, hi - med], fmt=marker + "-", capsize=3, label=label)
    ax_o.set_ylim(-0.03, 1.03)
    ax_o.set_ylabel("order parameter (median, range over seeds)")
    bound = scan[scan["regime"] != "dispersed"]
    for column, style in (("R_inner", "v:"), ("R_mean", "o-"), ("R_outer", "^:")):
        if len(bound):
            med = bound.groupby("N")[column].median()
            ax_r.plot(med.index, med, style, color="C0", label=f"{column[2:]} radius of the swarm (median)")
    for _, row in theory.iterrows():
        for k, R in enumerate(row["ring_radii"]):
            ax_r.plot([row["N"]], [R], "kx", ms=8, label="rigid ring mill (theory)" if k == 0 and row["N"] == max(
                r["N"] for _, r in theory.iterrows() if r["ring_radii"]) else None)
    ax_r.set_yscale("log")
    ax_r.set_ylabel("radius")
    for ax in (ax_o, ax_r):
        ax.set_xscale("log")
        ax.set_xticks(N, [f"{n:g}" for n in N])
        ax.set_xticks([], minor=True)
        ax.set_xlabel("N")
        ax.grid(alpha=0.3)
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), frameon=False)
    # the radii span less than a decade: plain numbers at 1, 2, 5 x 10^k, not one lone power of ten
    ax_r.yaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
    ax_r.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    ax_r.yaxis.set_minor_formatter(NullFormatter())
    return fig
