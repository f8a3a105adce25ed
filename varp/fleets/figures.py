"""Figures of notebook 08: one function per figure kind, returning a matplotlib `Figure`.

    fleet_figure(run, setup, title, safety)   plan view with every robot's path coloured by time, and
                                              the closest pair's distance against time
    sphere_fleet_figure(run, setup, title, keep_apart)
                                              an S^2 fleet: paths in latitude and longitude, distances
"""

from __future__ import annotations

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.ticker import FuncFormatter, ScalarFormatter

from ..figures import styled
from ..kelly import fleet
from ..manifolds import Sphere
from ..mvarp import fleet as mvarp_fleet


def _plain_log_labels(ax) -> None:
    """Log-scale ticks written as plain numbers (0.3, 1, 3), not as powers of ten (3 × 10^-1)."""
    ax.yaxis.set_major_formatter(ScalarFormatter())
    ax.yaxis.set_minor_formatter(FuncFormatter(lambda v, _: f"{v:g}" if f"{v:.0e}"[0] in "25" else ""))


@styled
def fleet_figure(run, setup, title: str, safety: float) -> Figure:
    """(a) the robots' paths from above, coloured by time, starts as dots, targets as stars, obstacles
    and walls as crosses; (b) the smallest distance between two robots against time, with the safety
    distance of `keeps_apart`."""
    n = setup.n
    Z = run[["x", "y"]].to_numpy().reshape(-1, n, 2)
    t = run["t"].to_numpy()[::n]
    fig = Figure(figsize=(12, 5.2), layout="constrained")
    ax, bx = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.15, 1]})
    norm = (t[:-1] - t[0]) / max(t[-1] - t[0], 1e-12)
    every = max(1, len(t) // 2000)
    for i in range(n):
        pts = Z[::every, i]
        segs = np.stack([pts[:-1], pts[1:]], axis=1)
        lc = LineCollection(segs, cmap="viridis", linewidths=1.3)
        lc.set_array(norm[::every][:len(segs)])
        ax.add_collection(lc)
    ax.plot(Z[0, :, 0], Z[0, :, 1], "o", color="k", ms=4, label="starts")
    T = np.array([q.position for q in setup.targets])
    ax.plot(T[:, 0], T[:, 1], "*", color="#1565c0", ms=13, label="target" + ("s" if len(set(map(tuple, T))) > 1 else ""))
    obstacles = [o for o in setup.obstacles if o not in setup.walls]
    if obstacles:
        O = np.array([o.position for o in obstacles])
        ax.plot(O[:, 0], O[:, 1], "x", color="#c62828", ms=9, mew=2, label="obstacles")
    if setup.walls:
        W = np.array([w.position for w in setup.walls])
        ax.plot(W[:, 0], W[:, 1], "s", color="#8d6e63", ms=3, label="wall sources")
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.margins(0.08)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncols=4, fontsize=8, frameon=False)
    cbar = fig.colorbar(lc, ax=ax, shrink=0.8)
    cbar.set_label(f"time (share of $t_f$ = {t[-1]:g} s)")
    ax.set_title("(a) paths, coloured by time", loc="left", fontsize=10)
    d = fleet.pair_distance(run)
    bx.plot(t, d, color="k", lw=1)
    bx.axhline(safety, color="#c62828", ls="--", lw=1)
    bx.annotate(f"safety distance {safety:g} m", (t[-1], safety), xytext=(-4, 4), textcoords="offset points",
                ha="right", va="bottom", color="#c62828", fontsize=8)
    bx.set_yscale("log")
    _plain_log_labels(bx)
    bx.set_xlabel("t (s)")
    bx.set_ylabel("closest pair distance (m)")
    bx.set_title("(b) the two closest robots", loc="left", fontsize=10)
    bx.grid(alpha=0.3, which="both")
    fig.suptitle(title)
    return fig


@styled
def sphere_fleet_figure(run, setup, title: str, keep_apart: float) -> Figure:
    """(a) every agent's path in latitude and longitude; (b) each agent's distance to the target; (c)
    the closest pair's distance, with the `keeps_apart` line (half the pair's l_r)."""
    n = setup.n
    X = run[["x1", "x2", "x3"]].to_numpy().reshape(-1, n, 3)
    step = run["step"].to_numpy()[::n]
    lat = np.degrees(np.arcsin(np.clip(X[..., 2], -1.0, 1.0)))
    lon = np.degrees(np.arctan2(X[..., 1], X[..., 0]))
    q = np.asarray(setup.target.position)
    fig = Figure(figsize=(13, 4.4), layout="constrained")
    ax, bx, cx = fig.subplots(1, 3)
    colours = [f"C{i}" for i in range(n)]
    for i in range(n):
        ax.plot(lon[:, i], lat[:, i], color=colours[i], lw=1)
        ax.plot(lon[0, i], lat[0, i], "o", color=colours[i], ms=4)
        bx.plot(step, Sphere(2).dist(X[:, i], q), color=colours[i], lw=1, label=f"agent {i}")
    ax.plot(setup.row["target_lon"], setup.row["target_lat"], "*", color="#1565c0", ms=14)
    ax.set_xlabel("longitude (deg)")
    ax.set_ylabel("latitude (deg)")
    ax.set_aspect("equal")
    ax.set_title("(a) paths (dots: starts, star: target)", loc="left", fontsize=10)
    bx.set_yscale("log")
    _plain_log_labels(bx)
    bx.set_xlabel("step")
    bx.set_ylabel("distance to the target (rad)")
    bx.legend(fontsize=7, ncols=2)
    bx.set_title("(b) every agent", loc="left", fontsize=10)
    cx.plot(step, mvarp_fleet.pair_distance(Sphere(2), run), color="k", lw=1)
    cx.axhline(keep_apart, color="#c62828", ls="--", lw=1, label=f"half the pair's l_r: {keep_apart:g} rad")
    cx.legend(loc="upper right", fontsize=8)
    cx.set_yscale("log")
    _plain_log_labels(cx)
    cx.set_xlabel("step")
    cx.set_ylabel("closest pair distance (rad)")
    cx.set_title("(c) the two closest agents", loc="left", fontsize=10)
    for a in (bx, cx):
        a.grid(alpha=0.3, which="both")
    fig.suptitle(title)
    return fig
