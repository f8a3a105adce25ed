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
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from ..figures import OKABE_ITO, PAGE_HEIGHT, PAGE_WIDTH, header, potential_colorbar, potential_scale, styled
from ..manifolds import latlon_to_point
from . import metrics as SM
from .model import potential
from .setups import sphere_setup

PIXELS = 361          # the sphere image's side: the potential at ~130,000 points of the visible half
INSET = 0.45          # an orbit inset's side, as a share of its panel's
LIMIT = 1.03          # a panel shows the image from -LIMIT to LIMIT
NEAR = 0.15           # an inset is drawn when the path's last third stays this close to the target (in the image)
PATH_COLOUR = "tab:red"
TARGET_COLOUR = "#08306b"
OBSTACLE_COLOUR = "#a63603"


def view_direction(run, setup) -> np.ndarray:
    """A unit vector to look from: the mean of the trajectory's points and the target.

    >>> setup, run = _toy_run()                   # fig15a's set-up, three points along the equator
    >>> view_direction(run, setup).round(4).tolist()
    [0.8645, 0.5027, 0.0]
    """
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
    """The points of S^2 behind each pixel of an n x n image of the visible half (NaN outside).

    >>> P, depth = visible_half(view_frame([0.0, 0.0, 1.0]), 3)      # seen from above the north pole
    >>> P[1].round(6).tolist(), np.isnan(P[0, 0]).tolist(), depth.round(6).tolist()
    ([[-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]], [True, True, True], [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0]])
    """
    u = np.linspace(-1.0, 1.0, n)
    U, W = np.meshgrid(u, u[::-1])
    r2 = U ** 2 + W ** 2
    depth = np.sqrt(np.clip(1.0 - r2, 0.0, None))
    P = U[..., None] * frame[0] + W[..., None] * frame[1] + depth[..., None] * frame[2]
    P[r2 > 1.0] = np.nan
    return P, depth


def project(points, frame):
    """Screen coordinates of points of S^2 (the frame of `view_frame`) and whether each faces the
    viewer.

    >>> x, y, front = project([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]], view_frame([1.0, 0.0, 0.0]))
    >>> x.tolist(), y.tolist(), front.tolist()
    ([0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [True, True, False])
    """
    p = np.asarray(points, dtype=float) @ frame.T
    return p[..., 0], p[..., 1], p[..., 2] >= 0.0


def graticule_lines(step_deg: int = 30) -> list:
    """Parallels and meridians every `step_deg` degrees, each an array of points of S^2 (1° apart).

    >>> lines = graticule_lines()                # 5 parallels and 12 meridians
    >>> len(lines), lines[0].shape, lines[-1].shape, len(graticule_lines(45))
    (17, (361, 3), (181, 3), 11)
    """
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


def potential_image(run, setup):
    """The frame a panel is seen in and the potential on the visible half: (frame, V, depth), V NaN
    off the sphere.

    >>> setup, run = _toy_run()                   # fig15a's set-up, three points along the equator
    >>> frame, V, depth = potential_image(run, setup)
    >>> V.shape, int(np.isnan(V).sum()), round(float(np.nanmin(V)), 4)
    ((361, 361), 28560, -2.4963)
    """
    frame = view_frame(view_direction(run, setup))
    P, depth = visible_half(frame)
    inside = ~np.isnan(P[..., 0])
    V = np.full(depth.shape, np.nan)
    V[inside] = potential(setup.manifold, setup.sources, P[inside])
    return frame, V, depth


def potential_extremes(setups, n: int = 4000) -> tuple:
    """The lowest and highest potential of a group of set-ups (Figs 17-19 share one colour scale):
    over n near-uniform points of S^2 and every source's centre, where the pit's bottom and the
    spikes' tops are.

    >>> from varp.mvarp.setups import sphere_setup
    >>> lo, hi = potential_extremes([sphere_setup("fig17"), sphere_setup("fig18")])
    >>> lo < 0 < hi
    True
    """
    k = np.arange(n) + 0.5
    z = 1.0 - 2.0 * k / n
    phi = np.pi * (1.0 + 5.0 ** 0.5) * k
    r = np.sqrt(1.0 - z ** 2)
    sample = np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=-1)
    values = [potential(s.manifold, s.sources, np.vstack([sample, [src.position for src in s.sources]]))
              for s in setups]
    return float(min(v.min() for v in values)), float(max(v.max() for v in values))


def sphere_panel(ax, run, setup, title: str = "", image=None, norm=None, cmap=None, zoom=None,
                 arrival_radius=None, capture_radius=None):
    """Draw one panel: the potential as colour on the visible half of S^2 (in the figure's one colour
    scale, `norm` and `cmap`), the path (its far half faint), the start, the target and the
    obstacles; `zoom` the half-width of the orbit inset (shared by every panel of a figure), None for
    no inset.

    >>> setup, run = _toy_run()                   # fig15a's set-up, three points along the equator
    >>> ax = Figure().subplots()
    >>> sphere_panel(ax, run, setup, "(a)")
    >>> ax.get_title(loc="left"), len(ax.images), len(ax.lines), [float(v) for v in ax.get_xlim()]
    ('(a)', 1, 21, [-1.03, 1.03])
    """
    frame, V, depth = image if image is not None else potential_image(run, setup)
    inside = ~np.isnan(V)
    if norm is None:
        cmap, norm = potential_scale(V[inside], centre=0.0)     # eq 40's far field, V -> 0, is white
    rgba = cmap(norm(V))
    rgba[..., :3] *= (0.88 + 0.12 * depth)[..., None]    # a little limb darkening, for the roundness
    rgba[~inside] = 0.0
    ax.imshow(rgba, extent=(-1, 1, -1, 1), interpolation="bilinear", zorder=1)
    ax.add_patch(Circle((0, 0), 1.0, fill=False, lw=0.8, color="0.3", zorder=2))
    _graticule(ax, frame)
    x, y, front = project(SM.positions(run), frame)
    ax.plot(np.where(front, np.nan, x), np.where(front, np.nan, y), color=PATH_COLOUR, lw=0.7,
            alpha=0.3, zorder=4, label="path, far half")
    ax.plot(np.where(front, x, np.nan), np.where(front, y, np.nan), color=PATH_COLOUR, lw=1.1,
            zorder=5, label="path, near half")
    _marker(ax, setup.x0, frame, marker="o", ms=4, color="black", ls="none")
    _marker(ax, setup.target.position, frame, marker="*", ms=11, color=TARGET_COLOUR, mec="white",
            mew=0.6, ls="none")
    for o in setup.obstacles:       # small marks and their l_r circles: a barrier's obstacles stay apart
        _marker(ax, o.position, frame, marker="x", ms=4, mew=1.1, color=OBSTACLE_COLOUR, ls="none")
        cx, cy, c_front = project(geodesic_circle(o.position, o.lr), frame)
        ax.plot(np.where(c_front, cx, np.nan), np.where(c_front, cy, np.nan), color=OBSTACLE_COLOUR, lw=0.5,
                ls="--", zorder=6)
    ax.set_xlim(-LIMIT, LIMIT)
    ax.set_ylim(-LIMIT, LIMIT)
    ax.set_aspect("equal")
    ax.set_axis_off()
    ax.set_title(title, fontsize=7, loc="left")
    if zoom is not None:
        orbit_inset(ax, x, y, setup, frame, zoom, arrival_radius, capture_radius)


def _tail_distance(x, y, front, setup, frame):
    """How far (in the image) the path's last third strays from the target, NaN when it is not all on
    the near half or the target is not."""
    tail = slice(2 * len(x) // 3, None)
    qx, qy, q_front = project(setup.target.position, frame)
    if not (q_front and np.all(front[tail])):
        return float("nan")
    return float(np.hypot(x[tail] - qx, y[tail] - qy).max())


def magnification(zoom: float) -> float:
    """How much an orbit inset of half-width `zoom` (in the image) magnifies its panel.

    >>> round(magnification(0.1), 2)
    4.63
    """
    return INSET * LIMIT / zoom


def orbit_inset(ax, x, y, setup, frame, half: float, arrival_radius=None, capture_radius=None) -> None:
    """The orbit round the target magnified in the panel's bottom right corner, at the figure's one
    zoom (a square of half-width `half` in the image), with the arrival circle (`arrival_radius` rad
    round the target) for scale: the target's marker hides the orbit at the sphere's scale.

    >>> from varp.mvarp.setups import sphere_setup
    >>> setup, ax = sphere_setup("fig15a"), Figure().subplots()
    >>> orbit_inset(ax, np.array([0.0, 0.1]), np.array([0.0, 0.1]), setup, view_frame(setup.target.position), 0.05, 0.1)
    >>> inset = ax.child_axes[0]       # the path, its last third, the target and the 0.1 rad circle
    >>> np.round(inset.get_xlim(), 6).tolist(), len(inset.lines)
    ([-0.05, 0.05], 4)
    """
    tail = slice(2 * len(x) // 3, None)
    qx, qy, _ = project(setup.target.position, frame)
    inset = ax.inset_axes([1.02 - INSET, -0.02, INSET, INSET])
    inset.set_in_layout(False)    # inside the panel: the layout need not make room for it
    inset.plot(x, y, color=PATH_COLOUR, lw=0.5, alpha=0.35)
    inset.plot(x[tail], y[tail], color=PATH_COLOUR, lw=0.8)
    inset.plot(qx, qy, marker="*", ms=6, color=TARGET_COLOUR, mec="white", mew=0.4)
    for radius, colour, style in ((arrival_radius, "0.3", ":"), (capture_radius, OKABE_ITO["green"], "--")):
        if radius is not None:
            cx, cy, _ = project(geodesic_circle(setup.target.position, radius), frame)
            inset.plot(cx, cy, color=colour, lw=0.6, ls=style)
    for o in setup.obstacles:          # a barrier next to the target shows at the inset's zoom
        ox, oy, o_front = project(o.position, frame)
        if o_front:
            inset.plot(ox, oy, marker="x", ms=5, mew=1.2, color=OBSTACLE_COLOUR, ls="none")
    inset.set_xlim(qx - half, qx + half)
    inset.set_ylim(qy - half, qy + half)
    inset.set_aspect("equal")
    inset.set_xticks([])
    inset.set_yticks([])
    inset.set_facecolor("white")
    for side in inset.spines.values():
        side.set_visible(True)
    ax.indicate_inset([qx - half, qy - half, 2 * half, 2 * half], edgecolor="0.25", lw=0.7)


def geodesic_circle(centre, radius: float, n: int = 181) -> np.ndarray:
    """Points of S^2 at geodesic distance `radius` from `centre`.

    >>> c = geodesic_circle([0.0, 0.0, 1.0], 0.1)
    >>> bool(np.allclose(np.arccos(c[:, 2]), 0.1))
    True
    """
    c = np.asarray(centre, dtype=float)
    a = np.cross(c, [1.0, 0.0, 0.0] if abs(c[0]) < 0.9 else [0.0, 1.0, 0.0])
    a /= np.linalg.norm(a)
    b = np.cross(c, a)
    t = np.linspace(0.0, 2.0 * np.pi, n)[:, None]
    return np.cos(radius) * c + np.sin(radius) * (np.cos(t) * a + np.sin(t) * b)


def distance_panel(ax, run, setup, arrival_radius=None, colour=None, capture_radius=None) -> None:
    """Geodesic distance to the target (and to the nearest obstacle) against the step, on a log
    scale: the approach and the orbit round the target show at once, and so does the gap between
    the target and an obstacle next to it (Fig 20's barrier), which a linear scale hides.

    >>> setup, run = _toy_run()                   # fig15a's set-up, three points along the equator
    >>> ax = Figure().subplots()
    >>> distance_panel(ax, run, setup, arrival_radius=0.1)
    >>> ax.get_yscale(), ax.get_legend_handles_labels()[1], ax.lines[0].get_ydata().round(4).tolist()
    ('log', ['to the target', 'arrival radius, 0.1 rad'], [0.7854, 0.5236, 0.2618])
    """
    step = run["step"].to_numpy()
    floor = 1e-3
    ax.plot(step, np.maximum(SM.distance_to(run, setup.target.position), floor), color=colour or TARGET_COLOUR,
            lw=0.8, label="to the target")
    if setup.obstacles:
        d_o = np.min([SM.distance_to(run, o.position) for o in setup.obstacles], axis=0)
        ax.plot(step, np.maximum(d_o, floor), color=colour or OBSTACLE_COLOUR, lw=0.7, alpha=0.85,
                ls="--", label="to the nearest obstacle")
    ax.set_yscale("log")
    if arrival_radius is not None:
        ax.axhline(arrival_radius, color="0.4", ls=":", lw=0.9, label=f"arrival radius, {arrival_radius:g} rad")
    if capture_radius is not None:
        ax.axhline(capture_radius, color=OKABE_ITO["green"], ls="--", lw=0.9,
                   label=f"capture radius, {capture_radius:g} rad ('stays')")
    ax.set_ylim(bottom=max(floor, ax.get_ylim()[0]), top=4.0)
    ax.set_xlabel("step")
    ax.set_ylabel("geodesic distance (rad)")


@styled
def sphere_figure(panels, title: str, arrival_radius=None, claims=None, caption: str = "",
                  extremes=None, compared=(), capture_radius=None) -> Figure:
    """A figure laid out for a 7.2 in page: a header (the title with how many claims hold, the shared
    parameters in `caption`, one line per claim of `claims` with its verdict and measured value), then
    one cell per panel [(run, setup, panel title), ...], two cells a row: the sphere above, the
    distances below. One colour scale for every panel (and `extremes`, a (low, high) the scale must
    hold: Figs 17-19 share theirs), one zoom for every orbit inset. `compared` panels (same form) are
    another figure's, drawn after the figure's own for comparison, their titles saying so.

    >>> setup, run = _toy_run()                   # fig15a's set-up, three points along the equator
    >>> fig = sphere_figure([(run, setup, "(a)")], "Figure 15")     # the sphere, the distances, the colour bar
    >>> [ax.get_xlabel() for ax in fig.axes]
    ['', 'step', 'potential V (eq 40), on the visible halves']
    """
    everything = list(panels) + list(compared)
    n = len(everything)
    cols = 1 if n == 1 else 2
    rows = -(-n // cols)
    images = [potential_image(run, setup) for run, setup, _ in everything]
    values = np.concatenate([V[~np.isnan(V)] for _, V, _ in images] + ([np.asarray(extremes)] if extremes else []))
    cmap, norm = potential_scale(values, centre=0.0)    # eq 40's far field, V -> 0, is white
    # one zoom for every inset: the widest orbit among the panels whose last third stays near the target
    tails = [_tail_distance(*project(SM.positions(run), im[0]), setup, im[0])
             for (run, setup, _), im in zip(everything, images)]
    near = [d for d in tails if np.isfinite(d) and d < NEAR]
    zoom = max(1.3 * max(near), 0.02) if near else None
    if zoom is not None:
        caption += (f"; insets: the path's last third round the target, one zoom for every panel "
                    f"(×{magnification(zoom):.1f})" + (f", dotted: the {arrival_radius:g} rad arrival circle"
                                             if arrival_radius is not None else "")
                    + (f", dashed: the {capture_radius:g} rad capture circle" if capture_radius is not None else ""))
    cell = (3.25 if n > 2 else 3.6) if cols == 2 else 4.0
    fig = Figure(figsize=(PAGE_WIDTH, PAGE_HEIGHT), layout="constrained")
    body = header(fig, title, caption, claims, "data/sphere_claims.csv", [p[2] for p in everything],
                  body_height=rows * cell + 0.4)
    if cols == 1:
        grid = body.add_gridspec(1, 2, width_ratios=[1.15, 1])
        spheres, lower = [body.add_subplot(grid[0, 0])], [body.add_subplot(grid[0, 1])]
    else:
        grid = body.add_gridspec(2 * rows, 2, height_ratios=[2.6, 1] * rows)
        spheres = [body.add_subplot(grid[2 * (k // 2), k % 2]) for k in range(n)]
        lower = [body.add_subplot(grid[2 * (k // 2) + 1, k % 2]) for k in range(n)]
    for k, ((run, setup, panel_title), image) in enumerate(zip(everything, images)):
        mine = k < len(panels)
        sphere_panel(spheres[k], run, setup, panel_title if mine else f"for comparison: {panel_title}",
                     image, norm, cmap, zoom if zoom is not None and tails[k] <= zoom else None, arrival_radius, capture_radius)
        distance_panel(lower[k], run, setup, arrival_radius, None if mine else "0.5", capture_radius)
    potential_colorbar(body, norm, cmap, spheres + lower, "potential V (eq 40), on the visible halves",
                       location="bottom", shrink=0.5, aspect=40, pad=0.01)
    # one legend for every distance panel (the panel with the most curves has every entry)
    entries = max((a.get_legend_handles_labels() for a in lower), key=lambda e: len(e[1]))
    body.legend(*entries, loc="outside lower center", ncols=2, fontsize=7, frameon=False)
    return fig


def _toy_run():
    """The examples' set-up and run: fig15a's set-up (target at 45 E), and a run of three points at
    0, 15 and 30 E on the equator, at rest."""
    X = latlon_to_point([0.0, 0.0, 0.0], [0.0, 15.0, 30.0])
    run = pd.DataFrame(np.hstack([X, 0 * X]), columns=["x1", "x2", "x3", "v1", "v2", "v3"]).assign(step=[0, 1, 2])
    return sphere_setup("fig15a"), run
