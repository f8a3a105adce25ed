"""Figures of the studies beyond the paper (notebooks 05-06): one function per figure, each taking
the study's results and returning a matplotlib `Figure`.

    convergence(...)     global error against h for forward Euler, RK4 and the geodesic Heun step
    loop_radius(...)     the loop radius round the target against h, on S^2 and in the plane
    basin(m, run, title) a Kelly map of start points: outcome and arrival time, with the given run
    regimes(m, ...)      an S^2 map over (alpha, C_a): regime and how far from the target it ends
"""

from __future__ import annotations

import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Rectangle
from matplotlib.ticker import NullFormatter

from ..figures import OKABE_ITO, PAGE_HEIGHT, PAGE_WIDTH, VERDICT_COLOUR, VERDICT_MARK, styled, symbols, titled, wrap
from ..kelly.figures import plan_view

#: The colour of each outcome of a map.
#: The colour of each outcome of a map: Okabe and Ito's colour-blind-safe palette, with a lightness that
#: differs between neighbours too (reached light green, trapped orange, collided near black).
COLOURS = {"reached": "#8fd1b4", "trapped": OKABE_ITO["orange"], "collided": "#263238",
           "reaches": "#8fd1b4", "orbits": OKABE_ITO["blue"], "wanders": OKABE_ITO["orange"]}
_STYLES = {"euler": ("o-", "forward Euler"), "rk4": ("s--", "RK4"), "heun": ("s--", "geodesic Heun")}


def percent(x: float) -> str:
    """A share for a legend: whole percent, one decimal below 1 %."""
    return f"{100 * x:.1f} %" if 0 < x < 0.01 else f"{100 * x:.0f} %"


@styled
def convergence(kelly_conv, sphere_conv, order, sphere_info: dict, error_floor: float, claims=None) -> Figure:
    """Global error against h (log-log): the Kelly robot (left) and S^2 (right).

    `kelly_conv`, `sphere_conv` are tables of `varp.studies.integrators.kelly_convergence` and
    `sphere_convergence` (concatenated over experiments), `order` their `orders`, `sphere_info`
    {panel: info} the S^2 runs' second return values (with the compiled Euler check at tiny h).
    Errors at or below `error_floor` are the references' own and are not drawn. `claims` (notebook 05's
    claims table on the scheme) puts each claim's verdict under the title.
    """
    fig = Figure(figsize=(PAGE_WIDTH, 5.6), layout="constrained")
    body = titled(fig, "Forward Euler's global error (the paper's h = 0.01 dotted)", claims,
                  "data/numerics_claims.csv", body_height=5.6)
    axes = body.subplots(1, 2)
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
        ax.set_xticks(ticks, [f"{h:g}" for h in ticks], rotation=60)
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set_xlabel("step h")
        ax.set_ylabel(f"global error at $t_f$ ({unit})")
        ax.grid(True, which="major", alpha=0.3)
        # below the axes: inside, the legend covered the small-h errors
    axes[0].set_title("Kelly robot: eqs 29-32 and RK4\nagainst solve_ivp (DOP853)")
    axes[1].set_title("S²: eq 52 and geodesic Heun\nagainst Heun at h = 1e-5")
    # one legend under both panels: the Kelly runs' entries in the left column, the S^2 runs' in the right
    entries = [ax.get_legend_handles_labels() for ax in axes]
    rows = max(len(e[1]) for e in entries)
    handles, labels = [], []
    for h, lab in entries:
        handles += list(h) + [Line2D([], [], alpha=0.0)] * (rows - len(h))
        labels += list(lab) + [""] * (rows - len(lab))
    body.legend(handles, labels, loc="outside lower center", ncols=2, frameon=False)
    return fig


@styled
def loop_radius(loops, panels, kelly_experiments, loop_h) -> Figure:
    """Loop radius round the target against h: S^2 panels (left, eq 52 and Heun) and Kelly
    experiments (right, forward Euler and RK4). `loops` has columns model, experiment, method, h,
    'orbit radius'."""
    fig = Figure(figsize=(PAGE_WIDTH, 4.0), layout="constrained")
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
        ax.legend(ncol=2, fontsize=7)
    axes[0].set_title("S²: median distance to the target\nafter capture")
    axes[1].set_title("Kelly robot: mean distance\nover the last 50 s")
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
            ax.plot([], [], "s", color=COLOURS[c], ms=7, label=f"{c} ({percent(counts[c])})")


def _interpolated(m) -> str:
    """A panel title's second line on an adaptive map: how many cells were run (the others
    interpolated); empty when every cell was run."""
    if m.computed.all():
        return ""
    return f"\n({100 * m.computed.mean():.0f} % of cells run, the others interpolated)"


@styled
def basin(m, run, title: str, claims=None) -> Figure:
    """Outcome and arrival-time maps of a Kelly basin (`varp.studies.maps.OutcomeMap`), with the
    obstacles, the target and `run`, the figure's own run (`m.figure_run()`); `claims` (its rows of
    data/corridor_claims.csv, judged) puts each claim's verdict under the title."""
    setup, row = m.setup, m.row
    extent = (row["x_min"], row["x_max"], row["y_min"], row["y_max"])
    fig = Figure(figsize=(PAGE_WIDTH, 4.2), layout="constrained")
    body = titled(fig, f"{symbols(title)}: {m.shape[0]} × {m.shape[1]} starts, $t_f$ = {setup.t_final:g} s",
                  claims, "data/corridor_claims.csv", body_height=4.0)
    axes = body.subplots(1, 2)
    _outcome_image(axes[0], m, extent)
    arrival = m.table["arrival_time"].to_numpy().reshape(m.shape)
    im = axes[1].imshow(np.ma.masked_invalid(arrival), origin="lower", extent=extent, cmap="viridis",
                        interpolation="nearest")
    axes[1].set_facecolor("0.85")
    body.colorbar(im, ax=axes[1], label="arrival time (s); grey: never arrives", shrink=0.8)
    for ax in axes:
        for o in setup.obstacles:
            ax.add_patch(Circle(o.position, o.lr, fill=False, ec="white", lw=1.0, ls="--"))
            # the collision disc's outline only: the collided cells inside it stay visible
            ax.add_patch(Circle(o.position, row["collision_radius"], fill=False, ec="white", lw=0.8))
        ax.plot(run["x"], run["y"], "-", color="#d32f2f", lw=0.6, alpha=0.8)
        ax.plot(*setup.target.position, "*", color=OKABE_ITO["blue"], ms=12, mec="white", label="target")
        ax.plot(*setup.start, "^", color="#d32f2f", ms=8, mec="white", label="the figure's start")
        ax.set_xlim(extent[:2])
        ax.set_ylim(extent[2:])
        ax.set_aspect("equal")
        ax.set_xlabel("start x (m)")
        ax.set_ylabel("start y (m)")
    body.legend(*axes[0].get_legend_handles_labels(), loc="outside lower center", ncols=5, frameon=False)
    axes[0].set_title("outcome from each start\n(dashed: the obstacles' $\\ell_r^O$; solid: collision radius)")
    axes[1].set_title("arrival time" + _interpolated(m))
    return fig


@styled
def regimes(m, other, other_name, panels, rows: dict) -> Figure:
    """Regimes of an S^2 map over (alpha, C_a), with the figures' panels and, when `other` (the same
    map under another scheme) is given, its boundaries; and the median distance to the target."""
    row = m.row
    extent = (row["x_min"], row["x_max"], row["y_min"], row["y_max"])
    fig = Figure(figsize=(PAGE_WIDTH, 3.9), layout="constrained")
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
    fig.colorbar(im, ax=axes[1], label="median distance to the target,\nsecond half (rad)")
    for ax in axes:
        for p in panels:
            a, c = rows[p]["alpha"], rows[p]["Ca_T"]
            ax.plot(a, c, "o", color="white", mec="black", ms=5)
            ax.annotate(p[3:], (a, c), xytext=(4, 3), textcoords="offset points", fontsize=7,
                        color="black" if ax is axes[0] else "white")
        ax.set_xlabel("self-propulsion $\\alpha$")
        ax.set_ylabel("target's attraction $C_a^T$")
    fig.legend(*axes[0].get_legend_handles_labels(), loc="outside lower center", ncols=4, frameon=False)
    axes[0].set_title("regime after 5000 steps of eq 52 (h = 0.01)")
    axes[1].set_title("how far from the target it ends up" + _interpolated(m))
    fig.suptitle(f"S²-VARP, Figures 15-16: {m.shape[0]} × {m.shape[1]} values of ($\\alpha$, $C_a^T$)")
    return fig


#: A verdict's marker, beside its colour (`varp.figures.VERDICT_COLOUR`): the shape tells it without colour.
VERDICT_MARKERS = {"holds": "o", "fails": "X", "inconclusive": "D"}
ROW_PITCH = 0.118          # in: one line of a 7 pt label
MODEL_NAMES = {"kelly": "Kelly robot, Figs 2-14", "sphere": "S², Figs 15-20"}


def _claim_label(experiment, claim, cls, width=4.4) -> list:
    """A claim's label in the paper's symbols, wrapped (never cut) to `width` inches at 7 pt; a label
    of two lines is split at the space nearest its middle, so neither half is an orphan word."""
    text = symbols(f"{experiment}: {claim}" + (" [by construction]" if cls == "construction" else ""))
    lines = wrap(text, 7.0, width=width, indent="  ")
    if len(lines) == 2:
        spaces = [k for k, ch in enumerate(text) if ch == " " and text[:k].count("$") % 2 == 0]
        k = min(spaces, key=lambda k: abs(k - len(text) / 2))
        lines = [text[:k], "  " + text[k + 1:]]
    return lines


@styled
def support(table, title: str) -> Figure:
    """Every claim's support for one model: the share of draws in which it holds, with its Wilson 95 %
    interval, one row per claim (its label wrapped, never cut), coloured and shaped by the verdict at our
    geometry (`varp.studies.support.support` rows of one model). A table with both priors shows the
    narrow one (filled) above the broad one (open) on each row. The dashed line at 1/2 separates
    typical verdicts from lucky ones."""
    models = list(dict.fromkeys(table["model"]))
    if len(models) != 1:
        raise ValueError(f"support draws one model a figure, got {models}: split the table by 'model'")
    priors = list(dict.fromkeys(table["prior"])) if "prior" in table else [None]
    first = (table if priors == [None] else table[table["prior"] == priors[0]]).reset_index(drop=True)
    labels = [_claim_label(e, c, k) for e, c, k in zip(first["experiment"], first["claim"], first["cls"])]
    lines = np.array([len(lab) for lab in labels])
    # each row's centre, top down, a row as tall as its label
    y = -(np.cumsum(lines) - lines / 2.0)
    pitch = ROW_PITCH
    fig = Figure(figsize=(PAGE_WIDTH, min(PAGE_HEIGHT, pitch * lines.sum() + 1.25)), layout="constrained")
    ax = fig.subplots()
    shift = {p: (0.25 - 0.5 * i if len(priors) > 1 else 0.0) for i, p in enumerate(priors)}
    for prior in priors:
        t = table[(table["prior"] == prior) if prior else np.ones(len(table), bool)].reset_index(drop=True)
        yy = y + shift[prior]
        for verdict, colour in VERDICT_COLOUR.items():
            sel = (t["verdict"] == verdict).to_numpy()
            if not sel.any():
                continue
            f = t["holds_fraction"].to_numpy()[sel]
            err = np.vstack([f - t["ci_low"].to_numpy()[sel], t["ci_high"].to_numpy()[sel] - f])
            filled = prior in (None, priors[0])
            ax.errorbar(f, yy[sel], xerr=err, fmt=VERDICT_MARKERS[verdict], ms=3.5, color=colour, capsize=1.5,
                        lw=0.8, mfc=colour if filled else "white",
                        label=f"{verdict} at our geometry" + (f", {prior} prior" if prior else ""))
    ax.axvline(0.5, color="k", ls="--", lw=0.8)
    ax.set_yticks(y, ["\n".join(lab) for lab in labels], fontsize=7)
    ax.set_ylim(-lines.sum() - 0.3, 0.3)
    ax.set_xlim(-0.02, 1.02)
    ax.set_xlabel(f"share of {int(first['draws'].iloc[0])} draws in which the claim holds\n(95 % Wilson interval)")
    ax.grid(axis="x", alpha=0.3)
    ax.set_title(MODEL_NAMES.get(models[0], models[0]), loc="left")
    handles, names = ax.get_legend_handles_labels()
    legend = dict(zip(names, handles))
    fig.legend(list(legend.values()), list(legend), loc="outside lower center", ncols=2)
    fig.suptitle(title)
    return fig


@styled
def drivers(table, title: str, n: int = 10) -> Figure:
    """The n strongest drivers (`varp.studies.support.drivers` rows): for each claim, the holds
    fraction in the lowest and the highest third of the draws of its main driver, joined by a line,
    labelled with the driver and where the claim flips (the cut that best splits holds from fails,
    with the share that holds on either side: another statistic than the thirds the markers show)."""
    t = table[table["driver"] != "-"].sort_values(["effect", "model", "experiment"], ascending=[False, True, True],
                                                  kind="stable").head(n).reset_index(drop=True)
    labels = ["\n".join(wrap(f"{r.experiment}: {r.claim}", 7.0, width=3.6, indent="  ")
                        + [f"{r.driver}: flips at {r.cut:g} (holds in {r.below:.2f} of draws below, {r.above:.2f} above)"])
              for r in t.itertuples()]
    fig = Figure(figsize=(PAGE_WIDTH, min(PAGE_HEIGHT, 0.36 * max(len(t), 1) + 1.4)), layout="constrained")
    ax = fig.subplots()
    y = np.arange(len(t))[::-1]
    for yi, r in zip(y, t.itertuples()):
        ax.plot([r.low_third, r.high_third], [yi, yi], color="0.6", lw=1.5, zorder=1)
    ax.scatter(t["low_third"], y, marker="<", s=30, color=OKABE_ITO["blue"], zorder=2,
               label="lowest third of the driver's draws")
    ax.scatter(t["high_third"], y, marker=">", s=30, color=OKABE_ITO["orange"], zorder=2, label="highest third")
    ax.set_yticks(y, labels, fontsize=7)
    ax.set_xlim(-0.02, 1.02)
    ax.set_ylim(-0.7, len(t) - 0.3)
    ax.axvline(0.5, color="k", ls="--", lw=0.8)
    ax.set_xlabel("share of draws in which the claim holds")
    ax.grid(axis="x", alpha=0.3)
    fig.legend(loc="outside lower center", ncols=2)
    fig.suptitle(title)
    return fig


@styled
def robot_survival(table, machines: dict, title: str) -> Figure:
    """The paper's claims (stated or implied) against the machines of notebook 10: one row per claim,
    one column per machine, each cell coloured and marked by the verdict at our values, with the share
    of the support study's draws in which it holds. `table` is `varp.studies.robot.support`'s; `machines`
    {name: label} in column order. A blank cell: the machine does not judge that claim (a floor runs
    Figs 3, 6, 8 and 10, and not the claims that read the clock)."""
    paper = table[table["source"] != "ours"]
    # the runs that hit the floor's edge at our values (their claims are judged on the run up to the hit)
    hits = {(r.machine, r.experiment) for r in table.itertuples() if r.kind == "on_floor" and r.verdict == "fails"}
    keys = list(dict.fromkeys(zip(paper["experiment"], paper["claim"])))
    cells = {(r.machine, r.experiment, r.claim): r for r in paper.itertuples()}
    # each label wrapped, never cut, its row as tall as its lines; y: each row's centre, top down
    labels = [_claim_label(e, c, "", width=3.55) for e, c in keys]
    lines = np.array([len(lab) for lab in labels])
    tops = np.concatenate([[0], np.cumsum(lines)[:-1]])
    centres = -(tops + lines / 2.0) + 0.5
    height = min(PAGE_HEIGHT, 0.104 * lines.sum() + 1.75)
    fig = Figure(figsize=(PAGE_WIDTH, height), layout="constrained")
    ax = fig.subplots()
    names = list(machines)
    for i, ((e, c), y, n) in enumerate(zip(keys, centres, lines)):
        for j, name in enumerate(names):
            r = cells.get((name, e, c))
            if r is None:
                continue
            built = r.cls == "construction"
            ax.add_patch(Rectangle((j - 0.47, y - n / 2.0 + 0.05), 0.94, n - 0.1, lw=0,
                                   color="0.88" if built else VERDICT_COLOUR[r.verdict],
                                   alpha=1.0 if built else 0.28 if r.verdict == "holds" else 0.5))
            hit = "‡" if (name, e) in hits else ""
            ax.text(j, y, f"{VERDICT_MARK[r.verdict]} {100 * r.holds_fraction:.0f}{hit}", ha="center", va="center",
                    fontsize=7, color="black")
    counts = []
    for name in names:
        mine = paper[(paper["machine"] == name) & (paper["cls"] != "construction")]
        counts.append(f"{(mine['verdict'] == 'holds').sum()}/{len(mine)}")
    ax.set_xticks(range(len(names)), [f"{wrap_label(machines[n], 0.55)}\n{k} hold" for n, k in zip(names, counts)],
                  fontsize=7)
    ax.grid(False)
    ax.xaxis.tick_top()
    ax.set_yticks(centres, ["\n".join(lab) for lab in labels], fontsize=7)
    ax.set_xlim(-0.5, len(names) - 0.5)
    ax.set_ylim(-lines.sum() + 0.5, 0.5)
    ax.tick_params(length=0)
    for side in ax.spines.values():
        side.set_visible(False)
    draws = int(paper["draws"].iloc[0])
    fig.supxlabel("\n".join(wrap(f"cell: the verdict at our values (✓ holds, ✗ fails, ? inconclusive) and the % of "
                                  f"{draws} draws of the unstated values in which it holds; blank: not judged on "
                                  "that machine; grey: by construction (fixed by the parameters, not counted)"
                                  + ("; ‡ the run hits the floor's edge at our values and stops there" if hits else ""), 7.0, width=PAGE_WIDTH - 0.5, indent="")), fontsize=7)
    fig.suptitle(title)
    return fig


def wrap_label(text: str, width: float = 1.0) -> str:
    """A column label wrapped to `width` inches at 7 pt.

    >>> wrap_label("(c) clipped, torque first")
    '(c) clipped, torque\\nfirst'
    """
    return "\n".join(wrap(text, 7.0, width=width, indent=""))


@styled
def fan_alpha_map(table, reference: tuple, title: str) -> Figure:
    """Fig 3 on fans [0, F_max] against alpha (`varp.studies.robot.fan_alpha_map`), one panel per
    allocation: each cell coloured by the first of reaches, revolves, avoids that does not hold (green:
    all three hold), the paper's point `reference` (alpha, F_max) starred."""
    outcomes = {"all three hold": "#8fd1b4", "does not reach": "#4d4d4d",
                "reaches, does not revolve": OKABE_ITO["orange"], "revolves, does not avoid": OKABE_ITO["vermillion"]}
    names = list(outcomes)

    def outcome(r):
        if r["reaches"] != "holds":
            return "does not reach"
        if r["revolves"] != "holds":
            return "reaches, does not revolve"
        return "revolves, does not avoid" if r["avoids"] != "holds" else "all three hold"
    allocations = list(dict.fromkeys(table["allocation"]))
    fig = Figure(figsize=(PAGE_WIDTH, 3.9), layout="constrained")
    axes = np.atleast_1d(fig.subplots(1, len(allocations), sharey=True))
    shares = dict.fromkeys(names, 0.0)
    for ax, allocation in zip(axes, allocations):
        t = table[table["allocation"] == allocation]
        F = np.array(sorted(set(t["F_max"])))
        A = np.array(sorted(set(t["alpha"])))
        code = np.full((len(F), len(A)), np.nan)
        for r in t.to_dict("records"):
            code[np.searchsorted(F, r["F_max"]), np.searchsorted(A, r["alpha"])] = names.index(outcome(r))
        # cells centred on the grid's points: alpha spaced evenly, F_max geometrically (a log axis)
        a_edges = np.concatenate([[A[0] - (A[1] - A[0]) / 2], (A[1:] + A[:-1]) / 2, [A[-1] + (A[-1] - A[-2]) / 2]])
        f_edges = np.concatenate([[F[0] ** 1.5 / F[1] ** 0.5], np.sqrt(F[1:] * F[:-1]), [F[-1] ** 1.5 / F[-2] ** 0.5]])
        ax.pcolormesh(a_edges, f_edges, code, cmap=ListedColormap(list(outcomes.values())), vmin=-0.5,
                      vmax=len(names) - 0.5)
        for k, n in enumerate(names):
            shares[n] = max(shares[n], float(np.mean(code == k)))
        ax.plot(*reference, "*", color="white", mec="black", ms=12)
        ax.set_yscale("log")
        ax.set_yticks([0.05, 0.1, 0.2, 0.5, 1, 2, 4.5], ["0.05", "0.1", "0.2", "0.5", "1", "2", "4.5"])
        ax.yaxis.set_minor_formatter(NullFormatter())
        ax.set_xlabel(symbols("alpha"))
        counts = {n: float(np.mean(code == k)) for k, n in enumerate(names)}
        at = t[(t["alpha"] == reference[0]) & (t["F_max"] == reference[1])]
        verdict = outcome(at.iloc[0]) if len(at) else "not on the grid"
        ax.set_title(("each fan clipped alone" if allocation == "clip" else "torque first")
                     + f": all three hold in {percent(counts['all three hold'])} of cells;\nat Fig 3's point: {verdict}",
                     fontsize=8)
    axes[0].set_ylabel("F_max: the most one fan pushes (N, log scale;\nsection 3.1's fans: 4.5)")
    for n, colour in outcomes.items():
        if shares[n] > 0:
            axes[0].plot([], [], "s", color=colour, ms=7, label=n)
    axes[0].plot([], [], "*", color="white", mec="black", ms=12, label=symbols("Fig 3 (alpha = 0.2, 4.5 N)"))
    fig.legend(*axes[0].get_legend_handles_labels(), loc="outside lower center", fontsize=7, ncols=3)
    fig.suptitle(title)
    return fig


@styled
def robot_floor(runs, machine_label: str, base_label: str, claims, title: str) -> Figure:
    """Figs 3, 6, 8 and 10 scaled to section 3.1's floor: one plan view each, the floor's edges drawn,
    the run of the robot as built (`runs`: [(experiment, run, setup, base_run, floor, scale, hit)], its
    run cut at a collision `hit`) over the ideal machine's on the same floor (grey dash-dot); the header
    holds the claims' verdicts on the floor (`claims`, a `varp.studies.robot.judge_machine` table)."""
    fig = Figure(figsize=(PAGE_WIDTH, 6.0), layout="constrained")
    body = titled(fig, title, claims, "data/kelly_claims.csv and data/robot_claims.csv", body_height=5.6)
    axes = body.subplots(2, 2)
    for ax, (exp, run, setup, base, floor, scale, hit) in zip(axes.flat, runs):
        plan_view(ax, run, setup, (-0.3, floor[0] + 0.3, -0.3, floor[1] + 0.3),
                  base=(base, None, base_label))
        ax.add_patch(Rectangle((0, 0), floor[0], floor[1], fill=False, lw=1.4, color="black"))
        if hit:
            ax.plot(run["x"].iloc[-1], run["y"].iloc[-1], "X", color=OKABE_ITO["vermillion"], ms=9,
                    mec="black", label="hits the floor's edge")
        ax.set_title(f"{exp} on the floor (lengths x {scale:.3g})" + (": hits an edge" if hit else ""), fontsize=8)
    handles = {}
    for ax in axes.flat:
        for h, n in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(n.replace("trajectory", f"trajectory, {machine_label}"), h)
    body.legend(list(handles.values()), list(handles), loc="outside lower center", ncols=3, fontsize=7)
    return fig
