"""Figures of notebook 08: one function per figure kind, returning a matplotlib `Figure`.

    fleet_figure(run, setup, title, safety)   plan view with every robot's path coloured by time, and
                                              the closest pair's distance against time
    sphere_fleet_figure(run, setup, title, keep_apart)
                                              an S^2 fleet: paths in latitude and longitude, distances
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import FuncFormatter, ScalarFormatter

from ..figures import OKABE_ITO, PAGE_WIDTH, header, joined_legend, styled
from ..kelly import fleet
from ..manifolds import Sphere
from ..mvarp import fleet as mvarp_fleet


def _plain_log_labels(ax) -> None:
    """Log-scale ticks written as plain numbers (0.3, 1, 3), not as powers of ten (3 × 10^-1)."""
    ax.yaxis.set_major_formatter(ScalarFormatter())
    ax.yaxis.set_minor_formatter(FuncFormatter(lambda v, _: f"{v:g}" if f"{v:.0e}"[0] in "25" else ""))


#: One colour per robot (Okabe and Ito's palette without its yellow, pale on white, and grey; black is
#: the starts'); past seven robots the colours repeat with another line style.
ROBOT_COLOURS = [OKABE_ITO[c] for c in ("blue", "orange", "green", "vermillion", "purple", "sky")] + ["0.45"]
ROBOT_STYLES = ("-", "--", ":")
DOTS = 10          # time marks along every path: a dot every t_f / DOTS


def robot_style(i: int) -> dict:
    """Robot i's colour and line style.

    >>> robot_style(0)["color"] == robot_style(7)["color"], robot_style(7)["ls"]
    (True, '--')
    """
    return {"color": ROBOT_COLOURS[i % len(ROBOT_COLOURS)], "ls": ROBOT_STYLES[(i // len(ROBOT_COLOURS)) % 3]}


@styled
def fleet_figure(run, setup, title: str, safety: float, claims=None, caption: str = "") -> Figure:
    """A header (the title with how many claims hold, one line per claim of `claims`), then (a) the
    robots' paths from above, one colour per robot, a dot every t_f / 10 on each, starts as black
    dots, targets as stars, obstacles and walls as crosses; (b) the targets' surroundings over the last
    tenth of the run, magnified; (c) the smallest distance between two robots against time, with the
    safety distance of `keeps_apart`.

    >>> from varp.fleets.setups import fleet_setup
    >>> setup = fleet_setup("fleet_swap", {"t_final": 10.0})
    >>> fig = fleet_figure(setup.simulate(compiled_loop=False), setup, "a short swap", safety=0.5)
    >>> [a.get_title(loc="left") for a in fig.axes][1:]
    ['(b) the last 1 s', '(c) the two closest robots']
    """
    n = setup.n
    Z = run[["x", "y"]].to_numpy().reshape(-1, n, 2)
    t = run["t"].to_numpy()[::n]
    fig = Figure(figsize=(PAGE_WIDTH, 4.0), layout="constrained")
    body = header(fig, title, caption, claims, "data/fleet_claims.csv", body_height=3.9)
    ax, zx, bx = body.subplots(1, 3, gridspec_kw={"width_ratios": [1.25, 0.95, 1]})
    marks = np.searchsorted(t, t[0] + (t[-1] - t[0]) * np.arange(1, DOTS + 1) / DOTS).clip(0, len(t) - 1)
    T = np.array([q.position for q in setup.targets])
    plural = "s" if len(set(map(tuple, T))) > 1 else ""
    last = max(2, len(t) // 10)         # the last tenth of the run, where the robots end
    for i in range(n):
        ax.plot(Z[:, i, 0], Z[:, i, 1], lw=0.9, **robot_style(i))
        ax.plot(Z[marks, i, 0], Z[marks, i, 1], "o", ms=2.2, color=robot_style(i)["color"])
        zx.plot(Z[:, i, 0], Z[:, i, 1], lw=0.5, alpha=0.3, **robot_style(i))
        zx.plot(Z[-last:, i, 0], Z[-last:, i, 1], lw=1.0, **robot_style(i))
    # the targets hollow, so the robots parked on them stay visible; the starts on top
    for a in (ax, zx):
        a.plot(T[:, 0], T[:, 1], "*", mfc="none", mec="k", mew=0.8, ms=10, zorder=5)
    ax.plot(Z[0, :, 0], Z[0, :, 1], "o", color="k", ms=3.0, zorder=6, label="starts")
    ax.plot([], [], "o", color="0.4", ms=2.2, label=f"a dot every {(t[-1] - t[0]) / DOTS:g} s")
    ax.plot([], [], "*", mfc="none", mec="k", mew=0.8, ms=9, label="target" + plural)
    obstacles = [o for o in setup.obstacles if o not in setup.walls]
    if obstacles:
        O = np.array([o.position for o in obstacles])
        for a in (ax, zx):
            a.plot(O[:, 0], O[:, 1], "x", color="#8c3b0a", ms=7, mew=1.6, label="obstacles" if a is ax else None)
    if setup.walls:
        W = np.array([w.position for w in setup.walls])
        ax.plot(W[:, 0], W[:, 1], "s", color="#8c3b0a", ms=2.5, label="wall sources")
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.margins(0.08)
    # (b): the targets' surroundings over the last tenth of the run, magnified
    tail = Z[-last:].reshape(-1, 2)
    centre = T.mean(axis=0)
    half = max(1.15 * float(np.abs(tail - centre).max()), 0.3)
    zx.set_xlim(centre[0] - half, centre[0] + half)
    zx.set_ylim(centre[1] - half, centre[1] + half)
    zx.set_aspect("equal")
    zx.set_xlabel("x (m)")
    zx.set_title(f"(b) the last {(t[-1] - t[-last]):.0f} s round\nthe target{plural}", loc="left")
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    if 2 * half < 0.6 * min(x1 - x0, y1 - y0):      # a box only where (b) magnifies
        box = ax.indicate_inset([centre[0] - half, centre[1] - half, 2 * half, 2 * half], edgecolor="0.3", lw=0.7)
        box.set_clip_on(True)
    else:
        zx.set_title(f"(b) the last {(t[-1] - t[-last]):.0f} s", loc="left")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    body.legend(*ax.get_legend_handles_labels(), loc="outside lower center", ncols=5, frameon=False)
    ax.set_title(f"(a) paths of the {n} robots,\none colour{' and line style' if n > len(ROBOT_COLOURS) else ''} each",
                 loc="left")
    d = fleet.pair_distance(run)
    bx.plot(t, d, color="k", lw=0.9)
    bx.axhline(safety, color=OKABE_ITO["vermillion"], ls="--", lw=1)
    bx.annotate(f"safety distance {safety:g} m", (t[-1], safety), xytext=(-4, -4), textcoords="offset points",
                ha="right", va="top", color=OKABE_ITO["vermillion"], fontsize=7)
    bx.set_yscale("log")
    _plain_log_labels(bx)
    bx.set_xlabel("t (s)")
    bx.set_ylabel("closest pair distance (m)")
    bx.set_title("(c) the two closest robots", loc="left")
    bx.grid(alpha=0.3, which="both")
    return fig


@styled
def sphere_fleet_figure(run, setup, title: str, keep_apart: float, claims=None) -> Figure:
    """A header (the title with how many claims hold, one line per claim of `claims`), then (a) every
    agent's path in latitude and longitude; (b) each agent's distance to the target; (c) the closest
    pair's distance, with the `keeps_apart` line (half the pair's l_r).

    >>> from varp.fleets.setups import sphere_fleet_setup
    >>> setup = sphere_fleet_setup("sphere_fleet", {"steps": 10})
    >>> fig = sphere_fleet_figure(setup.simulate(), setup, "ten steps", keep_apart=0.025)
    >>> [a.get_title(loc="left") for a in fig.axes][1:]
    ['(b) every agent', '(c) the two closest agents']
    """
    n = setup.n
    X = run[["x1", "x2", "x3"]].to_numpy().reshape(-1, n, 3)
    step = run["step"].to_numpy()[::n]
    lat = np.degrees(np.arcsin(np.clip(X[..., 2], -1.0, 1.0)))
    lon = np.degrees(np.arctan2(X[..., 1], X[..., 0]))
    q = np.asarray(setup.target.position)
    fig = Figure(figsize=(PAGE_WIDTH, 3.0), layout="constrained")
    body = header(fig, title, "", claims, "data/sphere_fleet_claims.csv", body_height=2.9)
    ax, bx, cx = body.subplots(1, 3)
    for i in range(n):
        ax.plot(lon[:, i], lat[:, i], lw=0.9, **robot_style(i))
        ax.plot(lon[0, i], lat[0, i], "o", color=robot_style(i)["color"], ms=3)
        bx.plot(step, Sphere(2).dist(X[:, i], q), lw=0.9, label=f"agent {i}", **robot_style(i))
    ax.plot(setup.row["target_lon"], setup.row["target_lat"], "*", color="k", mec="white", ms=10)
    ax.set_xlabel("longitude (deg)")
    ax.set_ylabel("latitude (deg)")
    ax.set_aspect("equal")
    ax.set_title("(a) paths (dots: starts,\nstar: target)", loc="left")
    bx.set_yscale("log")
    _plain_log_labels(bx)
    bx.set_xlabel("step")
    bx.set_ylabel("distance to the target (rad)")

    bx.set_title("(b) every agent", loc="left")
    cx.plot(step, mvarp_fleet.pair_distance(Sphere(2), run), color="k", lw=0.9)
    cx.axhline(keep_apart, color=OKABE_ITO["vermillion"], ls="--", lw=1,
               label=f"half the pair's $\\ell_r$: {keep_apart:g} rad")
    body.legend(*joined_legend(bx, cx), loc="outside lower center", ncols=4, frameon=False)
    cx.set_yscale("log")
    _plain_log_labels(cx)
    cx.set_xlabel("step")
    cx.set_ylabel("closest pair distance (rad)")
    cx.set_title("(c) the two closest agents", loc="left")
    for a in (bx, cx):
        a.grid(alpha=0.3, which="both")
    return fig
