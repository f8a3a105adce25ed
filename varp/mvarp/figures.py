"""Figures of the S^2 M-VARP experiments (Figures 15-20): the sphere coloured by the potential, with
the trajectory, the target and the obstacles, seen from where the trajectory is.

Each function takes simulation results and returns a matplotlib `Figure` (or draws on given axes).
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib import colormaps, colors
from matplotlib.figure import Figure

from . import metrics as SM
from .model import potential


def view_direction(run, setup) -> np.ndarray:
    """A unit vector to look from: the mean of the trajectory's points and the target."""
    pts = SM.positions(run)
    w = pts.mean(axis=0) + np.asarray(setup.target.position)
    n = np.linalg.norm(w)
    return w / n if n > 1e-6 else np.asarray(setup.target.position)


def _sphere_grid(n_lat=91, n_lon=181):
    lat = np.linspace(-math.pi / 2, math.pi / 2, n_lat)
    lon = np.linspace(-math.pi, math.pi, n_lon)
    LON, LAT = np.meshgrid(lon, lat)
    return np.stack([np.cos(LAT) * np.cos(LON), np.cos(LAT) * np.sin(LON), np.sin(LAT)], axis=-1)


def _graticule(ax, view, step_deg: int = 30) -> None:
    """Meridians and parallels every `step_deg` degrees on the side facing the viewer."""
    t = np.radians(np.linspace(-180, 180, 361))
    lines = []
    for lat in range(-90 + step_deg, 90, step_deg):
        a = math.radians(lat)
        lines.append(np.stack([np.cos(a) * np.cos(t), np.cos(a) * np.sin(t), np.full_like(t, np.sin(a))], -1))
    u = np.radians(np.linspace(-90, 90, 181))
    for lon in range(-180, 180, step_deg):
        b = math.radians(lon)
        lines.append(np.stack([np.cos(u) * np.cos(b), np.cos(u) * np.sin(b), np.sin(u)], -1))
    for line in lines:
        p = np.where((line @ view >= 0.0)[:, None], line * 1.005, np.nan)
        ax.plot(p[:, 0], p[:, 1], p[:, 2], color="0.55", lw=0.35, zorder=2)


def sphere_panel(ax, run, setup, title: str = "") -> None:
    """Draw one panel on a 3D axes: the potential as colour on S^2, the path, target and obstacles.

    The side of the path facing the viewer is drawn solid, the far side faint.
    """
    P = _sphere_grid()
    V = potential(setup.manifold, setup.sources, P)
    # Centres of the cells colour the faces; the scale is clipped so the pit and spikes do not
    # wash out the rest.
    Vc = 0.25 * (V[:-1, :-1] + V[1:, :-1] + V[:-1, 1:] + V[1:, 1:])
    lo, hi = np.percentile(Vc, [1, 99])
    # A power law stretches the shallow flanks of the pit so its extent shows, not only its centre.
    face = colormaps["Blues_r"](colors.PowerNorm(0.4, lo, hi, clip=True)(Vc) ** 1.0)
    ax.plot_surface(P[..., 0], P[..., 1], P[..., 2], facecolors=face, rstride=1, cstride=1,
                    linewidth=0, antialiased=False, shade=False, zorder=1)
    view = view_direction(run, setup)
    _graticule(ax, view)
    x = SM.positions(run) * 1.01
    front = x @ view >= 0.0
    for mask, style in ((~front, dict(alpha=0.25, lw=0.8)), (front, dict(alpha=1.0, lw=1.4))):
        seg = np.where(mask[:, None], x, np.nan)
        ax.plot(seg[:, 0], seg[:, 1], seg[:, 2], color="tab:red", zorder=5, **style)
    q = np.asarray(setup.target.position) * 1.02
    ax.scatter(*q, marker="*", s=160, color="navy", edgecolor="white", zorder=6)
    x0 = np.asarray(setup.x0) * 1.02
    ax.scatter(*x0, marker="o", s=30, color="black", zorder=6)
    for o in setup.obstacles:
        p = np.asarray(o.position) * 1.02
        ax.scatter(*p, marker="X", s=70, color="darkorange", edgecolor="black", zorder=6)
    elev = math.degrees(math.asin(float(np.clip(view[2], -1.0, 1.0))))
    azim = math.degrees(math.atan2(view[1], view[0]))
    ax.view_init(elev=elev, azim=azim)
    ax.set_box_aspect((1, 1, 1), zoom=1.35)
    ax.set_xlim(-1, 1)
    ax.set_ylim(-1, 1)
    ax.set_zlim(-1, 1)
    ax.set_axis_off()
    ax.set_title(title, fontsize=9)


def distance_panel(ax, run, setup, arrival_radius=None) -> None:
    """Geodesic distance to the target (and to the nearest obstacle) against the step."""
    step = run["step"].to_numpy()
    ax.plot(step, SM.distance_to(run, setup.target.position), color="navy", lw=0.9, label="to target")
    if setup.obstacles:
        d_o = np.min([SM.distance_to(run, o.position) for o in setup.obstacles], axis=0)
        ax.plot(step, d_o, color="darkorange", lw=0.8, label="to nearest obstacle")
    if arrival_radius is not None:
        ax.axhline(arrival_radius, color="0.5", ls=":", lw=0.8)
    ax.set_xlabel("step")
    ax.set_ylabel("distance (rad)")
    ax.set_ylim(bottom=0)
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=7, loc="upper right")


def sphere_figure(panels, title: str, arrival_radius=None) -> Figure:
    """A figure of one or more panels [(run, setup, panel title), ...]: spheres above, distances below."""
    n = len(panels)
    fig = Figure(figsize=(4.2 * n + 0.6, 6.4), layout="constrained")
    fig.suptitle(title, fontsize=11)
    grid = fig.add_gridspec(2, n, height_ratios=[2.6, 1])
    for k, (run, setup, panel_title) in enumerate(panels):
        ax = fig.add_subplot(grid[0, k], projection="3d", computed_zorder=False)
        sphere_panel(ax, run, setup, panel_title)
        distance_panel(fig.add_subplot(grid[1, k]), run, setup, arrival_radius)
    return fig
