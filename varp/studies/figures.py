"""Figures of the studies beyond the paper (notebooks 05-06): one function per figure, each taking
the study's results and returning a matplotlib `Figure`.

    convergence(...)     global error against h for forward Euler, RK4 and the geodesic Heun step
    loop_radius(...)     the loop radius round the target against h, on S^2 and in the plane
    basin(m, title)      a Kelly map of start points: outcome and arrival time
    regimes(m, ...)      an S^2 map over (alpha, C_a): regime and how far from the target it ends
"""

from __future__ import annotations

import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure
from matplotlib.patches import Circle
from matplotlib.ticker import NullFormatter

from ..figures import styled, symbols
from ..kelly import compiled as kelly_compiled

#: The colour of each outcome of a map.
COLOURS = {"reached": "#66bb6a", "trapped": "#ffa726", "collided": "#263238",
           "reaches": "#66bb6a", "orbits": "#42a5f5", "wanders": "#ffa726"}
_STYLES = {"euler": ("o-", "forward Euler"), "rk4": ("s--", "RK4"), "heun": ("s--", "geodesic Heun")}


def percent(x: float) -> str:
    """A share for a legend: whole percent, one decimal below 1 %."""
    return f"{100 * x:.1f} %" if 0 < x < 0.01 else f"{100 * x:.0f} %"


@styled
def convergence(kelly_conv, sphere_conv, order, sphere_info: dict, error_floor: float) -> Figure:
    """Global error against h (log-log): the Kelly robot (left) and S^2 (right).

    `kelly_conv`, `sphere_conv` are tables of `varp.studies.integrators.kelly_convergence` and
    `sphere_convergence` (concatenated over experiments), `order` their `orders`, `sphere_info`
    {panel: info} the S^2 runs' second return values (with the compiled Euler check at tiny h).
    Errors at or below `error_floor` are the references' own and are not drawn.
    """
    fig = Figure(figsize=(11, 6.0), layout="constrained")
    axes = fig.subplots(1, 2)
    for ax, conv, model, unit in ((axes[0], kelly_conv, "kelly", "m"), (axes[1], sphere_conv, "sphere", "rad")):
        for k, ((exp, method), g) in enumerate(conv.groupby(["experiment", "method"], sort=False)):
            p = order[(order.experiment == exp) & (order.method == method)]["order"].iloc[0]
            marker, name = _STYLES[method]
            g = g[g["error"] > error_floor]
            ax.loglog(g["h"], g["error"], marker, color=f"C{list(conv.experiment.unique()).index(exp)}",
                      label=f"{exp}, {name}: order {p:g}")
        if model == "sphere":
            for panel, info in sphere_info.items():
                hs = sorted(info["euler_check"])
                ax.loglog(hs, [info["euler_check"][h] for h in hs], "o:", mfc="none",
                          color=f"C{list(sphere_info).index(panel)}", label=f"{panel}, Euler at tiny h (compiled)")
        ax.axvline(0.01, color="0.6", lw=0.8, ls=":")
        ticks = sorted(set(conv["h"]) | (set(h for i in sphere_info.values() for h in i["euler_check"])
                                         if model == "sphere" else set()))
        ax.set_xticks(ticks, [f"{h:g}" for h in ticks], rotation=45, fontsize=8)
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set_xlabel("step h")
        ax.set_ylabel(f"global error at $t_f$ ({unit})")
        ax.grid(True, which="major", alpha=0.3)
        # below the axes: inside, the legend covered the small-h errors
        ax.legend(fontsize=7.5, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2, frameon=False)
    axes[0].set_title("Kelly robot: eqs 29-32 and RK4 against solve_ivp (DOP853)", fontsize=10)
    axes[1].set_title("S²: eq 52 and geodesic Heun against Heun at h = 1e-5", fontsize=10)
    fig.suptitle("Forward Euler's global error (the paper's h = 0.01 dotted)")
    return fig


@styled
def loop_radius(loops, panels, kelly_experiments, loop_h) -> Figure:
    """Loop radius round the target against h: S^2 panels (left, eq 52 and Heun) and Kelly
    experiments (right, forward Euler and RK4). `loops` has columns model, experiment, method, h,
    'orbit radius'."""
    fig = Figure(figsize=(11, 4.2), layout="constrained")
    axes = fig.subplots(1, 2)
    for ax, model, exps, unit, names in ((axes[0], "sphere", panels, "rad", {"euler": "eq 52", "heun": "Heun"}),
                                         (axes[1], "kelly", kelly_experiments, "m",
                                          {"euler": "forward Euler", "rk4": "RK4"})):
        for k, e in enumerate(exps):
            for method, style in zip(names, ("o-", "s--")):
                g = loops[(loops.model == model) & (loops.experiment == e) & (loops.method == method)]
                ax.semilogx(g["h"], g["orbit radius"], style, color=f"C{k}", label=f"{e}, {names[method]}")
        ax.axvline(0.01, color="0.6", lw=0.8, ls=":")
        ax.set_xticks(loop_h, [f"{h:g}" for h in loop_h])
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set_xlabel("step h")
        ax.set_ylabel(f"loop radius round the target ({unit})")
        ax.set_ylim(bottom=0)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7.5, ncol=2)
    axes[0].set_title("S²: median distance to the target after capture", fontsize=10)
    axes[1].set_title("Kelly robot: mean distance over the last 50 s", fontsize=10)
    fig.suptitle("Loop radius against the step size (the paper's h = 0.01 dotted)")
    return fig


def _outcome_image(ax, m, extent, **kwargs) -> None:
    """A map's outcomes as coloured cells, with a legend entry per outcome and its share."""
    cmap = ListedColormap([COLOURS[c] for c in m.categories])
    ax.imshow(m.codes(), origin="lower", extent=extent, cmap=cmap, vmin=-0.5,
              vmax=len(m.categories) - 0.5, interpolation="nearest", **kwargs)
    counts = m.counts().set_index("outcome")["share"]
    for c in m.categories:
        if counts[c] > 0:      # a class no cell has would be a legend entry nobody can find
            ax.plot([], [], "s", color=COLOURS[c], ms=9, label=f"{c} ({percent(counts[c])})")


def _interpolated(m) -> str:
    """A panel title's note on an adaptive map: how many cells were run (the others interpolated)."""
    if m.computed.all():
        return ""
    return f" ({100 * m.computed.mean():.0f} % of cells run, the others interpolated)"


@styled
def basin(m, title: str) -> Figure:
    """Outcome and arrival-time maps of a Kelly basin (`varp.studies.maps.OutcomeMap`), with the
    obstacles, the target and the figure's own run."""
    setup, row = m.setup, m.row
    extent = (row["x_min"], row["x_max"], row["y_min"], row["y_max"])
    run = kelly_compiled.trajectory(setup)
    fig = Figure(figsize=(12, 5.4), layout="constrained")
    axes = fig.subplots(1, 2)
    _outcome_image(axes[0], m, extent)
    arrival = m.table["arrival_time"].to_numpy().reshape(m.shape)
    im = axes[1].imshow(np.ma.masked_invalid(arrival), origin="lower", extent=extent, cmap="viridis",
                        interpolation="nearest")
    axes[1].set_facecolor("0.85")
    fig.colorbar(im, ax=axes[1], label="arrival time (s); grey: never arrives")
    for ax in axes:
        for o in setup.obstacles:
            ax.add_patch(Circle(o.position, o.lr, fill=False, ec="white", lw=1.0, ls="--"))
            # the collision disc's outline only: the collided cells inside it stay visible
            ax.add_patch(Circle(o.position, row["collision_radius"], fill=False, ec="white", lw=0.8))
        ax.plot(run["x"], run["y"], "-", color="#d32f2f", lw=0.6, alpha=0.8)
        ax.plot(*setup.target.position, "*", color="#1565c0", ms=16, mec="white", label="target")
        ax.plot(*setup.start, "^", color="#d32f2f", ms=10, mec="white", label="the figure's start")
        ax.set_xlim(extent[:2])
        ax.set_ylim(extent[2:])
        ax.set_aspect("equal")
        ax.set_xlabel("start x (m)")
        ax.set_ylabel("start y (m)")
    axes[0].legend(loc="upper left", fontsize=8, framealpha=0.9)
    axes[0].set_title("outcome from each start (dashed: the obstacles' $\\ell_r^O$; "
                      "solid: collision radius)", fontsize=10)
    axes[1].set_title("arrival time" + _interpolated(m), fontsize=10)
    fig.suptitle(f"{symbols(title)}: {m.shape[0]} × {m.shape[1]} starts, $t_f$ = {setup.t_final:g} s")
    return fig


@styled
def regimes(m, other, other_name, panels, rows: dict) -> Figure:
    """Regimes of an S^2 map over (alpha, C_a), with the figures' panels and, when `other` (the same
    map under another scheme) is given, its boundaries; and the median distance to the target."""
    row = m.row
    extent = (row["x_min"], row["x_max"], row["y_min"], row["y_max"])
    fig = Figure(figsize=(12, 5), layout="constrained")
    axes = fig.subplots(1, 2)
    _outcome_image(axes[0], m, extent, aspect="auto")
    if other is not None:
        for c in ("reaches", "wanders"):
            axes[0].contour(other.x, other.y, (other.labels == c).astype(float), levels=[0.5],
                            colors="black", linewidths=1.0, linestyles="--")
        axes[0].plot([], [], "k--", lw=1.0, label=f"boundaries under {other_name}")
    med = m.table["median_distance_second_half"].to_numpy().reshape(m.shape)
    im = axes[1].imshow(med, origin="lower", extent=extent, cmap="magma", aspect="auto",
                        interpolation="nearest")
    fig.colorbar(im, ax=axes[1], label="median distance to the target, second half (rad)")
    for ax in axes:
        for p in panels:
            a, c = rows[p]["alpha"], rows[p]["Ca_T"]
            ax.plot(a, c, "o", color="white", mec="black", ms=7)
            ax.annotate(p[3:], (a, c), xytext=(5, 4), textcoords="offset points", fontsize=9,
                        color="black" if ax is axes[0] else "white")
        ax.set_xlabel("self-propulsion $\\alpha$")
        ax.set_ylabel("target's attraction $C_a^T$")
    axes[0].legend(loc="upper left", fontsize=8, framealpha=0.9)
    axes[0].set_title("regime after 5000 steps of eq 52 (h = 0.01)", fontsize=10)
    axes[1].set_title("how far from the target it ends up" + _interpolated(m), fontsize=10)
    fig.suptitle(f"S²-VARP, Figures 15-16: {m.shape[0]} × {m.shape[1]} values of ($\\alpha$, $C_a^T$)")
    return fig


_VERDICT_COLOURS = {"holds": "#2e7d32", "fails": "#c62828", "inconclusive": "#757575"}


@styled
def support(table, title: str) -> Figure:
    """Every claim's support: the share of draws in which it holds, with its Wilson 95 % interval, one
    row per claim, coloured by the verdict at our geometry (`varp.studies.support.support` tables,
    concatenated over models). A table with both priors shows the narrow one (filled) above the broad
    one (open) on each row. The dashed line at 1/2 separates typical verdicts from lucky ones."""
    models = list(dict.fromkeys(table["model"]))
    priors = list(dict.fromkeys(table["prior"])) if "prior" in table else [None]
    first = table if priors == [None] else table[table["prior"] == priors[0]]
    heights = [max(3.0, 0.17 * (first["model"] == m).sum() + 1.2) for m in models]
    fig = Figure(figsize=(11, sum(heights)), layout="constrained")
    axes = fig.subplots(len(models), 1, gridspec_kw={"height_ratios": heights}, squeeze=False)[:, 0]
    shift = {p: (0.18 - 0.36 * i if len(priors) > 1 else 0.0) for i, p in enumerate(priors)}
    for ax, model in zip(axes, models):
        for prior in priors:
            t = table[(table["model"] == model) & ((table["prior"] == prior) if prior else True)].reset_index(drop=True)
            y = np.arange(len(t))[::-1] + shift[prior]
            for verdict, colour in _VERDICT_COLOURS.items():
                sel = (t["verdict"] == verdict).to_numpy()
                if not sel.any():
                    continue
                f = t["holds_fraction"].to_numpy()[sel]
                err = np.vstack([f - t["ci_low"].to_numpy()[sel], t["ci_high"].to_numpy()[sel] - f])
                filled = prior in (None, priors[0])
                ax.errorbar(f, y[sel], xerr=err, fmt="o", ms=4, color=colour, capsize=2, lw=1,
                            mfc=colour if filled else "white",
                            label=f"{verdict} at our geometry" + (f", {prior} prior" if prior else ""))
        t = first[first["model"] == model].reset_index(drop=True)
        y = np.arange(len(t))[::-1]
        ax.axvline(0.5, color="k", ls="--", lw=0.8)
        labels = [f"{e}: {c[:55]}" + (" [by construction]" if k == "construction" else "")
                  for e, c, k in zip(t["experiment"], t["claim"], t["cls"])]
        ax.set_yticks(y, labels, fontsize=7)
        ax.set_ylim(-0.7, len(t) - 0.3)
        ax.set_xlim(-0.02, 1.02)
        ax.set_xlabel(f"share of {int(t['draws'].iloc[0])} draws in which the claim holds (95 % Wilson interval)")
        ax.set_title(f"{'Kelly robot, Figs 2-14' if model == 'kelly' else 'S², Figs 15-20'}", fontsize=10)
        ax.grid(axis="x", alpha=0.3)
    legend = {}
    for ax in axes:
        legend.update(zip(*reversed(ax.get_legend_handles_labels())))
    fig.legend(list(legend.values()), list(legend), loc="outside lower center", ncols=3, fontsize=9)
    fig.suptitle(title)
    return fig


@styled
def drivers(table, title: str, n: int = 10) -> Figure:
    """The n strongest drivers (`varp.studies.support.drivers` rows): for each claim, the holds
    fraction in the lowest and the highest third of the draws of its main driver, joined by a line,
    labelled with the driver and where the claim flips."""
    t = table[table["driver"] != "-"].sort_values(["effect", "model", "experiment"], ascending=[False, True, True],
                                                  kind="stable").head(n).reset_index(drop=True)
    fig = Figure(figsize=(11, 0.42 * max(len(t), 1) + 1.6), layout="constrained")
    ax = fig.subplots()
    y = np.arange(len(t))[::-1]
    for yi, r in zip(y, t.itertuples()):
        ax.plot([r.low_third, r.high_third], [yi, yi], color="0.6", lw=1.5, zorder=1)
    ax.scatter(t["low_third"], y, marker="<", s=40, color="#1565c0", zorder=2, label="lowest third of the driver's draws")
    ax.scatter(t["high_third"], y, marker=">", s=40, color="#e65100", zorder=2, label="highest third")
    labels = [f"{r.experiment}: {r.claim[:48]}\n{r.driver}: holds in {r.below:.2f} below {r.cut:g}, {r.above:.2f} above"
              for r in t.itertuples()]
    ax.set_yticks(y, labels, fontsize=7)
    ax.set_xlim(-0.02, 1.02)
    ax.set_ylim(-0.7, len(t) - 0.3)
    ax.axvline(0.5, color="k", ls="--", lw=0.8)
    ax.set_xlabel("share of draws in which the claim holds")
    ax.grid(axis="x", alpha=0.3)
    fig.legend(loc="outside lower center", ncols=2, fontsize=9)
    fig.suptitle(title)
    return fig
