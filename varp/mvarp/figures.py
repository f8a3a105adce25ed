"""Figures of the S^2 M-VARP experiments (Figures 15-20): the sphere coloured by the potential, with
the trajectory, the target and the obstacles, seen from where the trajectory is.

The sphere is drawn as an orthographic image, computed pixel by pixel on a fine grid (so the
potential is smooth, not blocky), with a colour scale over the visible half that does not clip and
a colour bar. Everything on the far half (the path, the graticule, a marker) is projected through
the sphere and drawn faint, so every line stays inside the sphere's outline.

Each function takes simulation results and returns a matplotlib `Figure` (or draws on given axes).
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from ..figures import potential_scale, styled, with_chosen_note
from . import metrics as SM
from .model import potential

PIXELS = 361          # the sphere image's side: the potential at ~130,000 points of the visible half
PATH_COLOUR = "tab:red"
TARGET_COLOUR = "#08306b"
OBSTACLE_COLOUR = "#a63603"


def view_direction(run, setup) -> np.ndarray:
    """A unit vector to look from: the mean of the trajectory's points and the target."""
    pts = SM.positions(run)
    w = pts.mean(axis=0) + np.asarray(setup.target.position)
    n = np.linalg.norm(w)
    return w / n if n > 1e-6 else np.asarray(setup.target.position)


def view_frame(view) -> np.ndarray:
    """Rows e1, e2, w: the screen's right and up directions and the direction to the viewer; the
    north pole is up whenever the view is not along the axis.

    >>> view_frame([1.0, 0.0, 0.0]).round(6).tolist()
    [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]
    """
    w = np.asarray(view, dtype=float)
    w = w / np.linalg.norm(w)
    up = np.array([0.0, 0.0, 1.0]) if abs(w[2]) < 0.99 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(up, w)
    e1 /= np.linalg.norm(e1)
    return np.stack([e1, np.cross(w, e1), w])


def visible_half(frame, n: int = PIXELS):
    """The points of S^2 behind each pixel of an n x n image of the visible half (NaN outside)."""
    u = np.linspace(-1.0, 1.0, n)
    U, W = np.meshgrid(u, u[::-1])
    r2 = U ** 2 + W ** 2
    depth = np.sqrt(np.clip(1.0 - r2, 0.0, None))
    P = U[..., None] * frame[0] + W[..., None] * frame[1] + depth[..., None] * frame[2]
    P[r2 > 1.0] = np.nan
    return P, depth


def project(points, frame):
    """Screen coordinates of points of S^2 (the frame of `view_frame`) and whether each faces the
    viewer."""
    p = np.asarray(points, dtype=float) @ frame.T
    return p[..., 0], p[..., 1], p[..., 2] >= 0.0


def graticule_lines(step_deg: int = 30) -> list:
    """Parallels and meridians every `step_deg` degrees, each an array of points of S^2 (1° apart)."""
    t = np.radians(np.linspace(-180, 180, 361))
    u = np.radians(np.linspace(-90, 90, 181))
    lines = [np.stack([np.cos(a) * np.cos(t), np.cos(a) * np.sin(t), np.full_like(t, np.sin(a))], -1)
             for a in np.radians(np.arange(-90 + step_deg, 90, step_deg))]
    return lines + [np.stack([np.cos(u) * np.cos(b), np.cos(u) * np.sin(b), np.sin(u)], -1)
                    for b in np.radians(np.arange(-180, 180, step_deg))]


def _graticule(ax, frame, step_deg: int = 30) -> None:
    """The graticule on the visible half only."""
    for line in graticule_lines(step_deg):
        x, y, front = project(line, frame)
        ax.plot(np.where(front, x, np.nan), np.where(front, y, np.nan), color="0.45", lw=0.3, alpha=0.6)


def _marker(ax, point, frame, **style) -> None:
    x, y, front = project(point, frame)
    ax.plot(x, y, alpha=1.0 if front else 0.35, zorder=6, **style)


def sphere_panel(ax, run, setup, title: str = ""):
    """Draw one panel: the potential as colour on the visible half of S^2, the path (its far half
    faint), the start, the target and the obstacles. Returns the image (for a colour bar)."""
    frame = view_frame(view_direction(run, setup))
    P, depth = visible_half(frame)
    inside = ~np.isnan(P[..., 0])
    V = np.full(depth.shape, np.nan)
    V[inside] = potential(setup.manifold, setup.sources, P[inside])
    cmap, norm = potential_scale(V[inside], centre=0.0)     # eq 40's far field, V -> 0, is white
    rgba = cmap(norm(V))
    rgba[..., :3] *= (0.88 + 0.12 * depth)[..., None]    # a little limb darkening, for the roundness
    rgba[~inside] = 0.0
    image = ax.imshow(rgba, extent=(-1, 1, -1, 1), interpolation="bilinear", zorder=1)
    image.set_cmap(cmap)
    image.set_norm(norm)
    ax.add_patch(Circle((0, 0), 1.0, fill=False, lw=0.8, color="0.3", zorder=2))
    _graticule(ax, frame)
    x, y, front = project(SM.positions(run), frame)
    ax.plot(np.where(front, np.nan, x), np.where(front, np.nan, y), color=PATH_COLOUR, lw=0.8,
            alpha=0.3, zorder=4, label="path, far half")
    ax.plot(np.where(front, x, np.nan), np.where(front, y, np.nan), color=PATH_COLOUR, lw=1.3,
            zorder=5, label="path, near half")
    _marker(ax, setup.x0, frame, marker="o", ms=5, color="black", ls="none")
    _marker(ax, setup.target.position, frame, marker="*", ms=13, color=TARGET_COLOUR, mec="white",
            mew=0.6, ls="none")
    for o in setup.obstacles:
        _marker(ax, o.position, frame, marker="x", ms=7, mew=2, color=OBSTACLE_COLOUR, ls="none")
    ax.set_xlim(-1.03, 1.03)
    ax.set_ylim(-1.03, 1.03)
    ax.set_aspect("equal")
    ax.set_axis_off()
    ax.set_title(title, fontsize=9)
    orbit_inset(ax, x, y, front, setup, frame)
    return image


def orbit_inset(ax, x, y, front, setup, frame, near: float = 0.3) -> None:
    """The orbit round the target magnified in the panel's bottom right corner, when the path's last
    third stays within `near` rad of the target (the target's marker hides it at the sphere's scale)."""
    tail = slice(2 * len(x) // 3, None)
    qx, qy, q_front = project(setup.target.position, frame)
    dist = np.hypot(x[tail] - qx, y[tail] - qy)
    if not (q_front and np.all(front[tail]) and dist.max() < near):
        return
    half = max(1.3 * float(dist.max()), 0.02)
    inset = ax.inset_axes([0.72, 0.0, 0.28, 0.28])
    inset.set_in_layout(False)    # inside the panel: the layout need not make room for it
    inset.plot(x, y, color=PATH_COLOUR, lw=0.5, alpha=0.35)
    inset.plot(x[tail], y[tail], color=PATH_COLOUR, lw=0.8)
    inset.plot(qx, qy, marker="*", ms=7, color=TARGET_COLOUR, mec="white", mew=0.4)
    inset.set_xlim(qx - half, qx + half)
    inset.set_ylim(qy - half, qy + half)
    inset.set_aspect("equal")
    inset.set_xticks([])
    inset.set_yticks([])
    inset.set_facecolor("white")
    for side in inset.spines.values():
        side.set_visible(True)
    inset.text(0.04, 0.96, f"last third, ×{1 / half:.0f}", transform=inset.transAxes, ha="left",
               va="top", fontsize=6.5, color="0.25")
    ax.indicate_inset([qx - half, qy - half, 2 * half, 2 * half], edgecolor="0.25", lw=0.7)


def distance_panel(ax, run, setup, arrival_radius=None) -> None:
    """Geodesic distance to the target (and to the nearest obstacle) against the step, on a log
    scale: the approach and the orbit round the target show at once, and so does the gap between
    the target and an obstacle next to it (Fig 20's barrier), which a linear scale hides."""
    step = run["step"].to_numpy()
    floor = 1e-3
    ax.plot(step, np.maximum(SM.distance_to(run, setup.target.position), floor), color=TARGET_COLOUR,
            lw=0.9, label="to the target")
    if setup.obstacles:
        d_o = np.min([SM.distance_to(run, o.position) for o in setup.obstacles], axis=0)
        ax.plot(step, np.maximum(d_o, floor), color=OBSTACLE_COLOUR, lw=0.8, alpha=0.85,
                label="to the nearest obstacle")
    ax.set_yscale("log")
    if arrival_radius is not None:
        ax.axhline(arrival_radius, color="0.4", ls=":", lw=0.9, label=f"arrival radius, {arrival_radius:g} rad")
    ax.set_ylim(bottom=max(floor, ax.get_ylim()[0]), top=4.0)
    ax.set_xlabel("step")
    ax.set_ylabel("geodesic distance (rad)")


@styled
def sphere_figure(panels, title: str, arrival_radius=None) -> Figure:
    """A figure of one or more panels [(run, setup, panel title), ...]: spheres above, each with its
    potential's colour bar, distances below."""
    n = len(panels)
    fig = Figure(figsize=(4.3 * n + 0.8, 7.0), layout="constrained")
    fig.suptitle(with_chosen_note(title, *(p[2] for p in panels)), fontsize=11)
    grid = fig.add_gridspec(2, n, height_ratios=[2.7, 1])
    lower = []
    for k, (run, setup, panel_title) in enumerate(panels):
        ax = fig.add_subplot(grid[0, k])
        image = sphere_panel(ax, run, setup, panel_title)
        fig.colorbar(image, ax=ax, location="bottom", shrink=0.7, pad=0.01, aspect=30,
                     label="potential V (eq 40), visible half")
        lower.append(fig.add_subplot(grid[1, k]))
        distance_panel(lower[-1], run, setup, arrival_radius)
    # one legend for every distance panel (the panel with the most curves has every entry)
    entries = max((a.get_legend_handles_labels() for a in lower), key=lambda e: len(e[1]))
    fig.legend(*entries, loc="outside lower center", ncols=3, fontsize=8, frameon=False)
    return fig
