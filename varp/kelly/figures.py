"""Figures of the Kelly-robot experiments (Figures 2-14): one function per kind of figure.

Each function takes simulation results and returns a matplotlib `Figure`; nothing here simulates or
saves (saving is `varp.io.save_figure`).
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from ..potentials import potential

TARGET_COLOUR = "tab:blue"
OBSTACLE_COLOUR = "tab:red"
PATH_COLOUR = "tab:red"


def _surface_grid(setup, extent, n=121):
    xs = np.linspace(extent[0], extent[1], n)
    ys = np.linspace(extent[2], extent[3], n)
    X, Y = np.meshgrid(xs, ys)
    return X, Y, potential(setup.sources, np.stack([X, Y], axis=-1))


def plan_view(ax, run, setup, extent, V=None):
    """The trajectory seen from above, with equipotentials, the target and the obstacles."""
    if V is not None:
        X, Y, Z = V
        ax.contour(X, Y, Z, levels=15, colors="0.8", linewidths=0.6)
    ax.plot(run["x"], run["y"], color=PATH_COLOUR, lw=1.2, label="trajectory")
    ax.plot(*setup.start, "ko", ms=5, label="start")
    ax.plot(*setup.target.position, "*", color=TARGET_COLOUR, ms=14, label="target")
    for k, o in enumerate(setup.obstacles, start=1):
        ax.plot(*o.position, "x", color=OBSTACLE_COLOUR, ms=8, mew=2)
        ax.add_patch(_circle(o.position, o.lr))
        if len(setup.obstacles) <= 6:
            ax.annotate(f"O{k}", o.position, xytext=(4, 4), textcoords="offset points",
                        color=OBSTACLE_COLOUR, fontsize=8)
    ax.set_xlim(extent[0], extent[1])
    ax.set_ylim(extent[2], extent[3])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="lower right", fontsize=8)


def _circle(centre, radius):
    return Circle(centre, radius, fill=False, ls="--", lw=0.8, color=OBSTACLE_COLOUR)


def surface_view(ax, run, setup, V):
    """The potential V as a 3D surface, the trajectory in red on it over the target's blue pit."""
    X, Y, Z = V
    ax.plot_surface(X, Y, Z, cmap="Blues_r", rstride=2, cstride=2, linewidth=0, antialiased=False,
                    alpha=0.8, zorder=1)
    zpath = potential(setup.sources, np.stack([run["x"].to_numpy(), run["y"].to_numpy()], axis=-1))
    ax.plot(run["x"], run["y"], zpath + 0.01 * (Z.max() - Z.min()), color=PATH_COLOUR, lw=1.8,
            zorder=10)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("V")
    ax.view_init(elev=38, azim=-65)  # from the side, so a diagonal path is not seen end-on


def control_panels(axes, run, arrival_time=None):
    """F_R(t), F_L(t), theta(t) in [0, 2 pi) and the distance to the target."""
    t = run["t"]
    series = [("FR", "F_R (N)", "tab:orange"), ("FL", "F_L (N)", "tab:green"),
              ("theta", "θ (rad)", "tab:purple"), ("distance", "distance to target (m)", "k")]
    for ax, (col, label, colour) in zip(axes, series):
        ax.plot(t, run[col], color=colour, lw=0.9)
        ax.set_ylabel(label)
        ax.set_xlabel("t (s)")
        ax.grid(True, lw=0.3)
        if arrival_time is not None and math.isfinite(arrival_time):
            ax.axvline(arrival_time, color="0.5", ls=":", lw=1)
    axes[2].set_ylim(0, 2 * math.pi)
    axes[2].set_yticks([0, math.pi, 2 * math.pi], ["0", "π", "2π"])
    axes[0].axhline(0, color="0.6", lw=0.6)
    axes[1].axhline(0, color="0.6", lw=0.6)


def kelly_figure(run, setup, title: str, extent, arrival_time=None) -> Figure:
    """A Figure-2-to-14 style figure: (a) target approaching, plan view and 3D potential surface;
    (b) control figures, F_R(t), F_L(t), theta(t) and the distance to the target."""
    fig = Figure(figsize=(15, 8.6), layout="constrained")
    fig.suptitle(title, fontsize=12)
    top, bottom = fig.subfigures(2, 1, height_ratios=[1.45, 1])
    top.suptitle("(a) Target approaching", fontsize=10, x=0.02, ha="left")
    bottom.suptitle("(b) Control figures", fontsize=10, x=0.02, ha="left")
    V = _surface_grid(setup, extent)
    ax_plan = top.add_subplot(1, 2, 1)
    plan_view(ax_plan, run, setup, extent, V)
    # computed_zorder=False draws the path over the surface instead of hiding it behind.
    ax_3d = top.add_subplot(1, 2, 2, projection="3d", computed_zorder=False)
    surface_view(ax_3d, run, setup, V)
    q = setup.target.position
    shown = run.assign(distance=np.hypot(run["x"] - q[0], run["y"] - q[1]))
    control_panels(bottom.subplots(1, 4), shown, arrival_time)
    return fig
