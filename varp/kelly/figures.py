"""Figures of the Kelly-robot experiments (Figures 2-14): one function per kind of figure.

Each function takes simulation results and returns a matplotlib `Figure`; nothing here simulates or
saves (saving is `varp.io.save_figure`).
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.cm import ScalarMappable
from matplotlib.figure import Figure
from matplotlib.patches import Circle
from matplotlib.ticker import FuncFormatter, MultipleLocator

from ..figures import potential_scale, styled, with_chosen_note
from ..potentials import potential
from .metrics import unwrapped, wrap_drops, wrap_rises

TARGET_COLOUR = "tab:blue"
OBSTACLE_COLOUR = "#a63603"
PATH_COLOUR = "tab:red"
WINDOW = 10.0      # s: the after-arrival window of row (c), ~15 periods of the chatter at h = 0.01


def _arrived(arrival_time) -> bool:
    """Whether the robot arrived (metrics give None or inf when it never does)."""
    return arrival_time is not None and math.isfinite(arrival_time)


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
    ax.plot(*setup.target.position, "*", color=TARGET_COLOUR, ms=14, mec="white", mew=0.6,
            label="target", zorder=5)
    for k, o in enumerate(setup.obstacles, start=1):
        ax.plot(*o.position, "x", color=OBSTACLE_COLOUR, ms=8, mew=2,
                label="obstacle (dashed: $\\ell_r^O$)" if k == 1 else None)
        ax.add_patch(_circle(o.position, o.lr))
        if len(setup.obstacles) <= 6:
            ax.annotate(f"O{k}", o.position, xytext=(4, 4), textcoords="offset points",
                        color=OBSTACLE_COLOUR, fontsize=8)
    ax.set_xlim(extent[0], extent[1])
    ax.set_ylim(extent[2], extent[3])
    ax.set_aspect("equal")
    ax.grid(False)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="lower right", fontsize=8)


def _circle(centre, radius):
    return Circle(centre, radius, fill=False, ls="--", lw=0.8, color=OBSTACLE_COLOUR)


def orbit_zoom(ax, run, setup, arrival_time=None) -> tuple:
    """The target's surroundings magnified: the orbit after arrival (the last tenth of the run if the
    robot never arrives), which the target's marker hides at the plan view's scale. Returns the
    zoomed square (x0, x1, y0, y1)."""
    t, x, y = run["t"].to_numpy(), run["x"].to_numpy(), run["y"].to_numpy()
    arrived = _arrived(arrival_time)
    after = t >= (arrival_time if arrived else t[-1] - 0.1 * (t[-1] - t[0]))
    q = np.asarray(setup.target.position, dtype=float)
    cx, cy = (q if arrived else (x[after].mean(), y[after].mean()))
    half = max(1.25 * float(np.max(np.hypot(x[after] - cx, y[after] - cy))), 0.1)
    ax.plot(x, y, color=PATH_COLOUR, lw=0.4, alpha=0.35)
    ax.plot(x[after], y[after], color=PATH_COLOUR, lw=0.7)
    ax.plot(*q, "*", color=TARGET_COLOUR, ms=9, mec="white", mew=0.5, zorder=5)
    for o in setup.obstacles:
        ax.plot(*o.position, "x", color=OBSTACLE_COLOUR, ms=6, mew=1.5)
        ax.add_patch(_circle(o.position, o.lr))
    box = (cx - half, cx + half, cy - half, cy + half)
    ax.set_xlim(box[0], box[1])
    ax.set_ylim(box[2], box[3])
    ax.set_aspect("equal")
    ax.grid(False)
    ax.set_title("the boxed square after arrival, magnified" if arrived
                 else "the boxed square over the run's last tenth, magnified", fontsize=9)
    ax.set_xlabel("x (m)")
    ax.tick_params(labelsize=7)
    return box


def surface_view(ax, run, setup, V):
    """The potential V as a 3D surface, the trajectory in red on it over the target's blue pit and
    under the obstacles' brown spikes."""
    X, Y, Z = V
    cmap, norm = potential_scale(Z, centre=0.0)    # eq 4's far field, V -> 0, is white
    ax.plot_surface(X, Y, Z, cmap=cmap, norm=norm, rstride=1, cstride=1, linewidth=0,
                    antialiased=False, alpha=0.85, zorder=1, rasterized=True)
    zpath = potential(setup.sources, np.stack([run["x"].to_numpy(), run["y"].to_numpy()], axis=-1))
    ax.plot(run["x"], run["y"], zpath + 0.01 * (Z.max() - Z.min()), color=PATH_COLOUR, lw=1.8,
            zorder=10)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("")
    ax.view_init(elev=38, azim=-65)  # from the side, so a diagonal path is not seen end-on
    return cmap, norm


def _pi_axis(ax, top: float) -> None:
    """Ticks at multiples of π (every 2π, or π for a short range)."""
    step = math.pi if top <= 4 * math.pi else 2 * math.pi * max(1, round(top / (2 * math.pi) / 6))
    ax.yaxis.set_major_locator(MultipleLocator(step))
    ax.yaxis.set_major_formatter(FuncFormatter(
        lambda v, _: "0" if abs(v) < 1e-9 else f"{v / math.pi:.0f}π"))


def control_panels(axes, run, arrival_time=None, window=None):
    """F_R(t), F_L(t), theta(t) and the distance to the target, over the run or a `window` (t0, t1).

    theta is drawn in [0, 2 pi) as the paper does, unless it wraps more than three times over the run
    (the robot circles the target, or a trap): then the wrapped curve would fill the panel, and theta
    is drawn unwrapped, with dotted lines at the multiples of 2 pi where the paper's curve jumps (up
    to a dozen turns; past that the lines would hatch the panel and are left out).
    """
    t = run["t"].to_numpy()
    keep = slice(None) if window is None else (t >= window[0]) & (t <= window[1])
    arrived = _arrived(arrival_time)
    theta = run["theta"].to_numpy()
    unwrap = window is None and wrap_drops(theta) + wrap_rises(theta) > 3
    shown = {"FR": run["FR"].to_numpy(), "FL": run["FL"].to_numpy(),
             "theta": unwrapped(theta) if unwrap else theta, "distance": run["distance"].to_numpy()}
    labels = {"FR": "$F_R$ (N)", "FL": "$F_L$ (N)",
              "theta": "θ unwrapped (rad)" if unwrap else "θ (rad), in [0, 2π)",
              "distance": "distance to target (m)"}
    colours = {"FR": "tab:orange", "FL": "tab:green", "theta": "tab:purple", "distance": "k"}
    for ax, col in zip(axes, shown):
        ax.plot(t[keep], shown[col][keep], color=colours[col], lw=0.9 if window is None else 1.1)
        ax.set_ylabel(labels[col])
        ax.set_xlabel("t (s)")
        if arrived and (window is None or window[0] <= arrival_time <= window[1]):
            ax.axvline(arrival_time, color="0.45", ls=":", lw=1)
    if arrived and window is None:
        # right of the line: after arrival the distance is near 0, so the label covers nothing
        axes[3].annotate(f"arrival, t = {arrival_time:.0f} s", (arrival_time, 1.0),
                         xycoords=("data", "axes fraction"), xytext=(3, -3), textcoords="offset points",
                         ha="left", va="top", fontsize=7, color="0.3")
    th = shown["theta"][keep]
    if unwrap:
        turns = range(math.floor(th.min() / (2 * math.pi)), math.ceil(th.max() / (2 * math.pi)) + 1)
        for k in turns if len(turns) <= 13 else ():   # more would hatch the panel
            axes[2].axhline(2 * math.pi * k, color="tab:purple", ls=":", lw=0.5, alpha=0.6)
        _pi_axis(axes[2], float(th.max() - min(th.min(), 0.0)))
    else:
        axes[2].set_ylim(0, 2 * math.pi)
        axes[2].set_yticks([0, math.pi, 2 * math.pi], ["0", "π", "2π"])
    axes[0].axhline(0, color="0.6", lw=0.6)
    axes[1].axhline(0, color="0.6", lw=0.6)


def _window(run, arrival_time) -> tuple:
    t = run["t"].to_numpy()
    if _arrived(arrival_time) and arrival_time + WINDOW <= t[-1]:
        return (arrival_time, arrival_time + WINDOW)
    return (t[-1] - WINDOW, t[-1])


@styled
def kelly_figure(run, setup, title: str, extent, arrival_time=None, subtitle: str = "") -> Figure:
    """A Figure-2-to-14 style figure: (a) target approaching, plan view, the orbit magnified and the
    3D potential surface; (b) control figures, F_R(t), F_L(t), theta(t) and the distance to the
    target over the run; (c) the same over the 10 s after arrival, where the thrusts chatter."""
    fig = Figure(figsize=(15, 11.2), layout="constrained")
    fig.suptitle(with_chosen_note(title + (f"\n{subtitle}" if subtitle else "")), fontsize=11)
    top, middle, bottom = fig.subfigures(3, 1, height_ratios=[1.45, 1, 0.8])
    top.suptitle("(a) Target approaching", fontsize=10, x=0.02, ha="left")
    middle.suptitle("(b) Control figures", fontsize=10, x=0.02, ha="left")
    t0, t1 = _window(run, arrival_time)
    arrived = _arrived(arrival_time) and t0 == arrival_time
    bottom.suptitle(f"(c) The {WINDOW:g} s after arrival (t = {t0:.0f}-{t1:.0f} s), magnified"
                    if arrived else f"(c) The run's last {WINDOW:g} s, magnified",
                    fontsize=10, x=0.02, ha="left")
    V = _surface_grid(setup, extent)
    grid = top.add_gridspec(1, 3, width_ratios=[1, 0.55, 1.05])
    ax_plan, ax_zoom = top.add_subplot(grid[0]), top.add_subplot(grid[1])
    plan_view(ax_plan, run, setup, extent, V)
    box = orbit_zoom(ax_zoom, run, setup, arrival_time)
    # the box alone: connector lines to the magnified axes would cross its title
    ax_plan.indicate_inset([box[0], box[2], box[1] - box[0], box[3] - box[2]], edgecolor="0.3", lw=0.8)
    # computed_zorder=False draws the path over the surface instead of hiding it behind.
    ax_3d = top.add_subplot(grid[2], projection="3d", computed_zorder=False)
    cmap, norm = surface_view(ax_3d, run, setup, V)
    top.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=ax_3d, shrink=0.7, pad=0.06,
                 label="potential V (eq 4)")
    q = setup.target.position
    shown = run.assign(distance=np.hypot(run["x"] - q[0], run["y"] - q[1]))
    control_panels(middle.subplots(1, 4), shown, arrival_time)
    control_panels(bottom.subplots(1, 4), shown, arrival_time, window=(t0, t1))
    return fig


