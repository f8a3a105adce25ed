"""Figures of the Kelly-robot experiments (Figures 2-14): one function per kind of figure.

Each function takes simulation results and returns a matplotlib `Figure`; nothing here simulates or
saves (saving is `varp.saving.save_figure`).
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from ..figures import (OKABE_ITO, PAGE_HEIGHT, PAGE_WIDTH, header, joined_legend, potential_colorbar, potential_scale,
                       styled)
from ..potentials import potential
from ..trajectory import unwrapped

TARGET_COLOUR = OKABE_ITO["blue"]
OBSTACLE_COLOUR = "#8c3b0a"      # the potential's brown spikes
PATH_COLOUR = "#d62728"          # the paper's red trajectory
BASE_COLOUR = "0.45"             # a variant's base figure, drawn under it for comparison (dash-dot)
FAN_COLOURS = {"FR": OKABE_ITO["orange"], "FL": OKABE_ITO["blue"]}
WINDOW = 10.0      # s: the after-arrival window of row (c), ~15 periods of the chatter at h = 0.01
#: Metrics that read F_R - F_L: a figure with a claim on one of them draws the difference too.
DIFFERENCE_METRICS = ("fan_mismatch_over_alpha", "bend_direction", "time_of_peak_right_lead")


def _arrived(arrival_time) -> bool:
    """Whether the robot arrived (metrics give None or inf when it never does)."""
    return arrival_time is not None and math.isfinite(arrival_time)


def _surface_grid(setup, extent, n=121):
    xs = np.linspace(extent[0], extent[1], n)
    ys = np.linspace(extent[2], extent[3], n)
    X, Y = np.meshgrid(xs, ys)
    return X, Y, potential(setup.sources, np.stack([X, Y], axis=-1))


def surface_extent(setup, extent) -> tuple:
    """The plan's box grown to reach l_a^T beyond the target on every side, so that the 3D surface
    shows the target's whole pit, not a wedge of it.

    >>> from varp.kelly.setups import kelly_setup
    >>> surface_extent(kelly_setup("fig02"), (-2.0, 14.0, -2.0, 14.0))
    (-2.0, 17.0, -2.0, 17.0)
    """
    (qx, qy), la = setup.target.position, setup.target.la
    return (min(extent[0], qx - la), max(extent[1], qx + la), min(extent[2], qy - la), max(extent[3], qy + la))


def obstacle_names(setup, base=None) -> list:
    """O1, O2, ... in the table's order; a variant's obstacles keep the names of the base figure's
    obstacles at the same places (Fig 8's doorway keeps O1 and O4).

    >>> from varp.kelly.setups import kelly_setup
    >>> obstacle_names(kelly_setup("fig08_doorway"), kelly_setup("fig08"))
    ['O1', 'O4']
    """
    names = []
    for k, o in enumerate(setup.obstacles, start=1):
        same = [j for j, b in enumerate(base.obstacles if base is not None else (), start=1)
                if np.allclose(b.position, o.position)]
        names.append(f"O{same[0] if same else k}")
    return names


def plan_view(ax, run, setup, extent, V=None, names=None, base=None):
    """The trajectory seen from above, with equipotentials, the target and the obstacles (a switched-off
    one, C_r^O = 0, hollow); a variant's base run under it in grey.

    >>> from varp.kelly.setups import kelly_setup
    >>> setup = kelly_setup("fig03", {"t_final": 1.0})
    >>> ax = Figure().add_subplot()
    >>> plan_view(ax, setup.simulate(), setup, (-2.0, 14.0, -2.0, 14.0))
    >>> [label.split(" (")[0] for label in ax.get_legend_handles_labels()[1]]
    ['trajectory', 'start', 'target', 'obstacle']
    >>> [t.get_text() for t in ax.texts], [float(v) for v in ax.get_xlim()], len(ax.patches)   # O1's l_r circle
    (['O1'], [-2.0, 14.0], 1)
    """
    if V is not None:
        X, Y, Z = V
        ax.contour(X, Y, Z, levels=15, colors="0.82", linewidths=0.5)
    if base is not None:
        ax.plot(base[0]["x"], base[0]["y"], color=BASE_COLOUR, lw=1.0, ls="-.", label=base[2])
    ax.plot(run["x"], run["y"], color=PATH_COLOUR, lw=1.1, label="trajectory")
    ax.plot(*setup.start, "ko", ms=4, label="start")
    ax.plot(*setup.target.position, "*", color=TARGET_COLOUR, ms=12, mec="white", mew=0.6,
            label="target", zorder=5)
    names = names or obstacle_names(setup)
    live = [o.Cr > 0 for o in setup.obstacles]
    for k, (o, name) in enumerate(zip(setup.obstacles, names)):
        if live[k]:
            ax.plot(*o.position, "x", color=OBSTACLE_COLOUR, ms=6, mew=1.6,
                    label="obstacle (dashed: $\\ell_r^O$)" if k == live.index(True) else None)
        else:
            ax.plot(*o.position, "o", mfc="none", mec=OBSTACLE_COLOUR, ms=4.5, mew=0.8,
                    label="obstacle switched off ($C_r^O$ = 0)" if k == live.index(False) else None)
        ax.add_patch(_circle(o.position, o.lr, live[k]))
        if len(setup.obstacles) <= 6:
            ax.annotate(name, o.position, xytext=(3, 3), textcoords="offset points",
                        color=OBSTACLE_COLOUR, fontsize=7)
    ax.set_xlim(extent[0], extent[1])
    ax.set_ylim(extent[2], extent[3])
    ax.set_aspect("equal")
    ax.grid(False)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def _circle(centre, radius, live=True):
    return Circle(centre, radius, fill=False, ls="--", lw=0.7, color=OBSTACLE_COLOUR if live else "0.6")


def orbit_zoom(ax, run, setup, arrival_time=None) -> tuple:
    """The target's surroundings magnified: the orbit after arrival (the last tenth of the run if the
    robot never arrives), which the target's marker hides at the plan view's scale. Returns the
    zoomed square (x0, x1, y0, y1).

    >>> import pandas as pd
    >>> from varp.kelly.setups import kelly_setup
    >>> t = np.linspace(0.0, 10.0, 101)                  # an orbit of radius 0.2 m round the target
    >>> run = pd.DataFrame({"t": t, "x": 12.0 + 0.2 * np.cos(t), "y": 12.0 + 0.2 * np.sin(t)})
    >>> ax = Figure().add_subplot()
    >>> box = orbit_zoom(ax, run, kelly_setup("fig03"), arrival_time=5.0)
    >>> [round(float(b), 6) for b in box], ax.get_title().split()
    ([11.75, 12.25, 11.75, 12.25], ['after', 'arrival,', 'magnified'])
    """
    t, x, y = run["t"].to_numpy(), run["x"].to_numpy(), run["y"].to_numpy()
    arrived = _arrived(arrival_time)
    after = t >= (arrival_time if arrived else t[-1] - 0.1 * (t[-1] - t[0]))
    q = np.asarray(setup.target.position, dtype=float)
    cx, cy = (q if arrived else (x[after].mean(), y[after].mean()))
    half = max(1.25 * float(np.max(np.hypot(x[after] - cx, y[after] - cy))), 0.1)
    ax.plot(x, y, color=PATH_COLOUR, lw=0.4, alpha=0.35)
    ax.plot(x[after], y[after], color=PATH_COLOUR, lw=0.7)
    ax.plot(*q, "*", color=TARGET_COLOUR, ms=8, mec="white", mew=0.5, zorder=5)
    for o in setup.obstacles:
        ax.plot(*o.position, "x" if o.Cr > 0 else "o", color=OBSTACLE_COLOUR, ms=5, mew=1.2,
                mfc="none")
        ax.add_patch(_circle(o.position, o.lr, o.Cr > 0))
    box = (cx - half, cx + half, cy - half, cy + half)
    ax.set_xlim(box[0], box[1])
    ax.set_ylim(box[2], box[3])
    ax.set_aspect("equal")
    ax.grid(False)
    ax.set_title("after arrival,\nmagnified" if arrived else "the run's last tenth,\nmagnified")
    ax.set_xlabel("x (m)")
    return box


def surface_view(ax, run, setup, V):
    """The potential V as a 3D surface, the trajectory in red on it over the target's blue pit and
    under the obstacles' brown spikes.

    >>> from varp.kelly.setups import kelly_setup
    >>> setup = kelly_setup("fig02", {"t_final": 1.0})
    >>> ax = Figure().add_subplot(projection="3d")
    >>> cmap, norm = surface_view(ax, setup.simulate(), setup, _surface_grid(setup, (-2.0, 14.0, -2.0, 14.0), n=11))
    >>> cmap.name, round(float(norm.vmin), 3), round(float(norm.vmax), 3), len(ax.lines)
    ('varp_potential_pit', -3.572, 0.0, 1)
    """
    X, Y, Z = V
    cmap, norm = potential_scale(Z, centre=0.0)    # eq 4's far field, V -> 0, is white
    ax.plot_surface(X, Y, Z, cmap=cmap, norm=norm, rstride=1, cstride=1, linewidth=0,
                    antialiased=False, alpha=0.85, zorder=1, rasterized=True)
    zpath = potential(setup.sources, np.stack([run["x"].to_numpy(), run["y"].to_numpy()], axis=-1))
    ax.plot(run["x"], run["y"], zpath + 0.01 * (Z.max() - Z.min()), color=PATH_COLOUR, lw=1.5,
            zorder=10)
    ax.set_xlabel("x (m)", labelpad=-6)
    ax.set_ylabel("y (m)", labelpad=-6)
    ax.set_zlabel("")
    ax.tick_params(pad=-2)
    ax.view_init(elev=38, azim=-65)  # from the side, so a diagonal path is not seen end-on
    return cmap, norm


def _pi_axis(ax) -> None:
    """θ in [0, 2π), ticked at 0, π/2, π, 3π/2, 2π."""
    ax.set_ylim(0, 2 * math.pi)
    ax.set_yticks([k * math.pi / 2 for k in range(5)], ["0", "π/2", "π", "3π/2", "2π"])


def turns_after(theta, t, arrival_time) -> float:
    """Signed turns of the heading after arrival (counter-clockwise positive), from the unwrapped
    heading.

    >>> import numpy as np
    >>> t = np.linspace(0.0, 10.0, 1001)
    >>> round(turns_after(np.mod(2 * np.pi * t / 5.0, 2 * np.pi), t, 5.0), 2)
    1.0
    """
    u = unwrapped(theta)
    after = t >= arrival_time
    return float((u[after][-1] - u[after][0]) / (2 * math.pi)) if after.any() else 0.0


def control_panels(axes, run, arrival_time=None, window=None, base=None, difference=False, mean=None,
                   settings=None):
    """F_R(t) and F_L(t) on one axis (with F_R - F_L when `difference`, and `mean`, the run's and the
    base's mean thrust (metric `mean_thrust`), as dotted lines), θ(t) and the distance to the target, over the run or a
    `window` (t0, t1); a variant's base run in grey under them. With `settings` (data/metric_settings.csv's
    Kelly rows) the distance panel draws the arrival radius and shades the settling time after arrival,
    which the claims on the orbit skip.

    θ is drawn in [0, 2π) as the paper draws it, up to arrival: after it the robot spins round the
    target and the wrapped curve would fill the panel, so the panel says how many turns follow
    instead (row (c) shows ten seconds of them).

    >>> from varp.kelly.setups import kelly_setup
    >>> run = kelly_setup("fig03", {"t_final": 1.0}).simulate()
    >>> axes = Figure().subplots(1, 3)
    >>> control_panels(axes, run.assign(distance=np.hypot(run["x"] - 12.0, run["y"] - 12.0)), difference=True)
    >>> [ax.get_ylabel() for ax in axes], axes[0].get_legend_handles_labels()[1]
    (['fan thrust (N)', 'θ (rad)', 'distance to target (m)'], ['$F_R$', '$F_L$', '$F_R - F_L$'])
    """
    ax_f, ax_th, ax_d = axes
    t = run["t"].to_numpy()
    keep = np.ones(len(t), bool) if window is None else (t >= window[0]) & (t <= window[1])
    arrived = _arrived(arrival_time)
    theta = run["theta"].to_numpy()
    if base is not None:
        bt = base[0]["t"].to_numpy()
        bkeep = np.ones(len(bt), bool) if window is None else (bt >= window[0]) & (bt <= window[1])
        for col in ("FR", "FL"):
            ax_f.plot(bt[bkeep], base[0][col].to_numpy()[bkeep], color=BASE_COLOUR, lw=0.6,
                      label=f"{base[2]}: $F_R$, $F_L$" if col == "FR" else None)
        ax_d.plot(bt[bkeep], base[0]["distance"].to_numpy()[bkeep], color=BASE_COLOUR, lw=0.8, ls="-.")
    lw = 0.8 if window is None else 1.0
    ax_f.plot(t[keep], run["FR"].to_numpy()[keep], color=FAN_COLOURS["FR"], lw=lw, label="$F_R$")
    ax_f.plot(t[keep], run["FL"].to_numpy()[keep], color=FAN_COLOURS["FL"], lw=lw, ls="--", label="$F_L$")
    if difference:
        ax_f.plot(t[keep], (run["FR"] - run["FL"]).to_numpy()[keep], color="k", lw=0.6,
                  label="$F_R - F_L$")
    if mean is not None and window is None:
        for m, colour, who in zip(mean, ("k", BASE_COLOUR), ("", f"{base[2].split(',')[0]}: " if base else "")):
            if m is not None:
                ax_f.axhline(m, color=colour, ls=":", lw=1.0, label=f"{who}mean thrust {m:.3g} N")
    ax_f.axhline(0, color="0.6", lw=0.5)
    ax_f.set_ylabel("fan thrust (N)")
    shown = keep & ((t <= arrival_time) if arrived and window is None else True)
    th = np.where(shown, theta, np.nan)
    th[1:][np.abs(np.diff(theta)) > math.pi] = np.nan      # no line across a wrap: the paper's spikes
    ax_th.plot(t, th, color=OKABE_ITO["purple"], lw=lw)
    ax_th.set_xlim(t[keep][0], t[keep][-1])
    _pi_axis(ax_th)
    ax_th.set_ylabel("θ (rad)")
    if arrived and window is None:
        n = turns_after(theta, t, arrival_time)
        right = arrival_time < t[0] + 0.6 * (t[-1] - t[0])     # the note on the side away from the arrival line
        ax_th.text(0.98 if right else 0.02, 0.5, f"after arrival\n{abs(n):.0f} turn{'' if round(abs(n)) == 1 else 's'}\n"
                   f"{'anti' if n > 0 else ''}clockwise\n(not drawn)", transform=ax_th.transAxes,
                   ha="right" if right else "left", va="center", fontsize=7, color="0.3")
    ax_d.plot(t[keep], run["distance"].to_numpy()[keep], color="k", lw=lw)
    ax_d.set_ylabel("distance to target (m)")
    if settings is not None:
        ax_d.axhline(settings["arrival_radius"], color=OKABE_ITO["blue"], ls=":", lw=0.9,
                     label=f"arrival radius {settings['arrival_radius']:g} m")
        if arrived and arrival_time < t[keep][-1]:
            ax_d.axvspan(arrival_time, min(arrival_time + settings["settle_time"], t[keep][-1]), color="0.85",
                         lw=0, zorder=0, label=f"settling, {settings['settle_time']:g} s (the orbit's claims skip it)")
    for ax in axes:
        ax.set_xlabel("t (s)")
        if arrived and (window is None or window[0] <= arrival_time <= window[1]):
            ax.axvline(arrival_time, color="0.45", ls=":", lw=0.9)
    if arrived and window is None:
        # right of the line: after arrival the distance is near 0, so the label covers nothing
        ax_d.annotate(f"arrival,\nt = {arrival_time:.0f} s", (arrival_time, 1.0),
                      xycoords=("data", "axes fraction"), xytext=(3, -3), textcoords="offset points",
                      ha="left", va="top", fontsize=7, color="0.3")


def _window(run, arrival_time) -> tuple:
    t = run["t"].to_numpy()
    if _arrived(arrival_time) and arrival_time + WINDOW <= t[-1]:
        return (arrival_time, arrival_time + WINDOW)
    return (t[-1] - WINDOW, t[-1])


def _with_distance(run, setup):
    q = setup.target.position
    return run.assign(distance=np.hypot(run["x"] - q[0], run["y"] - q[1]))


@styled
def kelly_figure(run, setup, title: str, extent, arrival_time=None, subtitle: str = "", claims=None,
                 base=None, names=None, read=(), source: str = "data/kelly_claims.csv", settings=None,
                 mean_thrust=None) -> Figure:
    """A Figure-2-to-14 style figure, laid out for a 7.2 in page: a header (the title with how many
    claims hold, the caption's parameters, one line per claim with its verdict and measured value,
    `claims` being the experiment's claims table); (a) target approaching: the plan view, the orbit
    magnified and the 3D potential surface; (b) control figures: the fan thrusts on one axis, θ(t)
    and the distance to the target over the run; (c) the same over the 10 s after arrival, where the
    thrusts chatter. `base` (run, setup, label) is a variant's base figure, drawn in grey under it in (a)
    and (b);
    `names` the obstacles' labels (`obstacle_names`); `read` the metrics any claim reads of this run
    (`varp.claims.metrics_read`): the thrust panels draw F_R - F_L where one does, and `mean_thrust`
    (the run's and the base's metric, where a claim reads it);
    `settings` the metrics' settings, whose arrival radius and settling time the distance panels draw.

    >>> from varp.kelly.setups import kelly_setup
    >>> setup = kelly_setup("fig03", {"t_final": 1.0})
    >>> fig = kelly_figure(setup.simulate(), setup, "Fig 3", (-2.0, 14.0, -2.0, 14.0))
    >>> len(fig.axes), [sub._suptitle.get_text() for sub in fig.subfigs[1].subfigs]
    (10, ['(a) Target approaching', '(b) Control figures', "(c) The run's last 10 s, magnified"])
    """
    fig = Figure(figsize=(PAGE_WIDTH, PAGE_HEIGHT), layout="constrained")
    body = header(fig, title, subtitle, claims, source)
    top, middle, bottom = body.subfigures(3, 1, height_ratios=[1.3, 1, 1], hspace=0.0)
    top.suptitle("(a) Target approaching", fontsize=8, x=0.01, ha="left", fontweight="bold")
    middle.suptitle("(b) Control figures", fontsize=8, x=0.01, ha="left", fontweight="bold")
    t0, t1 = _window(run, arrival_time)
    arrived = _arrived(arrival_time) and t0 == arrival_time
    bottom.suptitle(f"(c) The {WINDOW:g} s after arrival (t = {t0:.0f}-{t1:.0f} s), magnified"
                    if arrived else f"(c) The run's last {WINDOW:g} s, magnified",
                    fontsize=8, x=0.01, ha="left", fontweight="bold")
    base_run = None if base is None else (_with_distance(base[0], base[1]), base[1], base[2])
    grid = top.add_gridspec(1, 3, width_ratios=[1, 0.62, 1.15])
    ax_plan, ax_zoom = top.add_subplot(grid[0]), top.add_subplot(grid[1])
    plan_view(ax_plan, run, setup, extent, _surface_grid(setup, extent), names, base_run)
    box = orbit_zoom(ax_zoom, run, setup, arrival_time)
    # the box alone: connector lines to the magnified axes would cross its title
    ax_plan.indicate_inset([box[0], box[2], box[1] - box[0], box[3] - box[2]], edgecolor="0.3", lw=0.8)
    # computed_zorder=False draws the path over the surface instead of hiding it behind.
    ax_3d = top.add_subplot(grid[2], projection="3d", computed_zorder=False)
    cmap, norm = surface_view(ax_3d, run, setup, _surface_grid(setup, surface_extent(setup, extent)))
    potential_colorbar(top, norm, cmap, ax_3d, "potential V (eq 4)", shrink=0.62, pad=0.1)
    top.legend(*ax_plan.get_legend_handles_labels(), loc="outside lower center", ncols=6, fontsize=7,
               frameon=False, handlelength=1.5, columnspacing=1.0)
    shown = _with_distance(run, setup)
    difference = bool(set(read) & set(DIFFERENCE_METRICS))
    axes = middle.subplots(1, 3)
    control_panels(axes, shown, arrival_time, base=base_run, difference=difference, mean=mean_thrust,
                   settings=settings)
    middle.legend(*joined_legend(axes[0], axes[2]), loc="outside lower center", ncols=3, fontsize=7,
                  frameon=False, handlelength=2.0)
    # (c) is the run's own chatter after its own arrival: the base's, at other times of its run, is not drawn
    control_panels(bottom.subplots(1, 3), shown, arrival_time, window=(t0, t1), difference=difference,
                   settings=settings)
    return fig
