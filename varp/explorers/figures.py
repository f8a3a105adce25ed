"""The explorers' figures (notebooks 03 and 04): one figure each, made once, whose artists a redraw
updates in place (`line.set_data`, `image.set_data`) instead of drawing a new figure, so that a
slider's redraw stays well under 0.3 s. They take simulation results and draw; nothing here runs.

    KellyCanvas   the plan view over the potential V (eq 4) and the fan thrusts F_R, F_L (eqs 22-23)
                  with the distance to the target
    SphereCanvas  S^2 in orthographic projection coloured by V (eq 40), and the geodesic distances to
                  the target and the nearest obstacle against the step
"""

from __future__ import annotations

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Circle
from matplotlib.ticker import MaxNLocator

from ..figures import potential_scale, styled
from ..trajectory import distance_to as plane_distance
from ..kelly.metrics import plot_extent
from ..mvarp.figures import graticule_lines, project, view_frame, visible_half
from ..mvarp.metrics import distance_to, positions
from ..mvarp.model import potential as sphere_potential
from ..potentials import potential

PATH, TARGET, OBSTACLE = "tab:red", "navy", "darkorange"


def _few_ticks(*axes) -> None:
    """At most 5 ticks an axis: tick labels are most of a redraw's time (a quarter less with these)."""
    for ax in axes:
        ax.xaxis.set_major_locator(MaxNLocator(5, steps=[1, 2, 5, 10]))
        ax.yaxis.set_major_locator(MaxNLocator(5, steps=[1, 2, 5, 10]))


def _colour(image, V) -> None:
    """The report's colour scale of a potential (`varp.figures.potential_scale`): blue pit, brown
    spikes, the far field (V -> 0) white."""
    cmap, norm = potential_scale(V[np.isfinite(V)], centre=0.0)
    image.set_cmap(cmap)
    image.set_norm(norm)


class KellyCanvas:
    """The Kelly explorer's figure: (left) the plan view, V (eq 4) as shading, the path, the start,
    the target and the obstacles with their repulsive range ℓ_r dashed; (right) F_R(t), F_L(t) and
    the distance to the target.

    >>> canvas = KellyCanvas(grid=20)            # the plan, the thrusts and the distance's own y axis
    >>> [ax.get_xlabel() for ax in canvas.figure.axes], canvas.V.get_array().shape
    (['x (m)', 't (s)', ''], (2, 2))
    """

    @styled
    def __init__(self, grid: int = 90):
        self.grid = grid
        self.figure = fig = Figure(figsize=(11, 4.4))
        FigureCanvasAgg(fig)   # headless: canvas.draw() renders (a bare Figure's canvas draws nothing)
        fig.subplots_adjust(left=0.06, right=0.93, bottom=0.12, top=0.88, wspace=0.25)
        self.title = fig.suptitle("", fontsize=11)
        self.plan, self.fans = fig.subplots(1, 2, width_ratios=[1, 1.3])
        self.V = self.plan.imshow(np.zeros((2, 2)), origin="lower", interpolation="bilinear")
        (self.path,) = self.plan.plot([], [], color=PATH, lw=1.2, label="trajectory")
        (self.start,) = self.plan.plot([], [], "ko", ms=5, label="start")
        (self.target,) = self.plan.plot([], [], "*", color=TARGET, ms=14, label="target")
        (self.obstacles,) = self.plan.plot([], [], "x", color=OBSTACLE, ms=8, mew=2, label="obstacle")
        self.ranges = []
        self.plan.set_aspect("equal")
        self.plan.set_xlabel("x (m)")
        self.plan.set_ylabel("y (m)")
        # Titles and labels name what legends would (a legend costs a fifth of a redraw).
        self.plan.set_title("● start   ★ target   ✕ obstacle, its ℓ_r dashed", fontsize=9)
        (self.FR,) = self.fans.plot([], [], color="tab:orange", lw=0.9, label="F_R")
        (self.FL,) = self.fans.plot([], [], color="tab:green", lw=0.9, label="F_L")
        self.fans.axhline(0, color="0.6", lw=0.6)
        self.fans.set_xlabel("t (s)")
        self.fans.set_ylabel("fan thrust (N): F_R orange, F_L green")
        self.fans.grid(True, lw=0.3)
        self.dist_axes = self.fans.twinx()
        self.dist_axes.spines["right"].set_visible(True)   # the report's style hides right spines
        (self.distance,) = self.dist_axes.plot([], [], color="k", lw=0.8, ls="--", label="distance to target")
        self.dist_axes.set_ylabel("distance to target (m), dashed")
        _few_ticks(self.plan, self.fans, self.dist_axes)

    def update(self, setup, run, title: str) -> None:
        """Redraw for the set-up `setup` (a `KellySetup`) and its run (columns t x y FR FL).

        >>> import pandas as pd
        >>> from varp.kelly.setups import kelly_setup
        >>> run = pd.DataFrame({"t": [0.0, 1.0, 2.0], "x": [0.0, 1.0, 2.0], "y": [0.0, 0.5, 1.5],
        ...                     "FR": [0.1, 0.2, 0.1], "FL": [0.1, 0.0, 0.1]})      # a made-up path, t x y FR FL
        >>> canvas = KellyCanvas(grid=20)
        >>> canvas.update(kelly_setup("fig03"), run, "fig03, a made-up path")
        >>> canvas.title.get_text(), canvas.V.get_array().shape, len(canvas.ranges)     # one obstacle
        ('fig03, a made-up path', (20, 20), 1)
        >>> canvas.distance.get_ydata().round(4).tolist()          # to the target at (12, 12)
        [16.9706, 15.9138, 14.5]
        """
        x0, x1, y0, y1 = extent = plot_extent(setup, run)
        X, Y = np.meshgrid(np.linspace(x0, x1, self.grid), np.linspace(y0, y1, self.grid))
        V = potential(setup.sources, np.stack([X, Y], axis=-1))
        self.V.set_data(V)
        self.V.set_extent(extent)
        _colour(self.V, V)
        x, y, t = run["x"].to_numpy(), run["y"].to_numpy(), run["t"].to_numpy()
        self.path.set_data(x, y)
        self.start.set_data([setup.start[0]], [setup.start[1]])
        self.target.set_data([setup.target.position[0]], [setup.target.position[1]])
        self.obstacles.set_data([o.position[0] for o in setup.obstacles], [o.position[1] for o in setup.obstacles])
        for c in self.ranges:
            c.remove()
        self.ranges = [self.plan.add_patch(Circle(o.position, o.lr, fill=False, ls="--", lw=0.8, color=OBSTACLE))
                       for o in setup.obstacles]
        self.plan.set_xlim(x0, x1)
        self.plan.set_ylim(y0, y1)
        self.FR.set_data(t, run["FR"].to_numpy())
        self.FL.set_data(t, run["FL"].to_numpy())
        self.distance.set_data(t, plane_distance(x, y, setup.target.position))
        for ax in (self.fans, self.dist_axes):
            ax.relim()
            ax.autoscale_view()
        self.dist_axes.set_ylim(bottom=0)
        self.title.set_text(title)


class SphereCanvas:
    """The sphere explorer's figure: (left) S^2 seen from above the midpoint of the start and the
    target (an orthographic projection), coloured by V (eq 40), with a 30° graticule, the path
    (solid on the near side, faint behind), the start, the target and the obstacles; (right) the
    geodesic distances to the target and the nearest obstacle against the step.

    >>> canvas = SphereCanvas(arrival_radius=0.1, grid=20)
    >>> [ax.get_xlabel() for ax in canvas.figure.axes], canvas.dist.get_legend_handles_labels()[1]
    (['', 'step'], ['to target', 'to nearest obstacle'])
    """

    @styled
    def __init__(self, arrival_radius: float | None = None, grid: int = 160):
        self.grid = grid
        self.figure = fig = Figure(figsize=(9.5, 4.4))
        FigureCanvasAgg(fig)
        fig.subplots_adjust(left=0.02, right=0.97, bottom=0.12, top=0.88, wspace=0.15)
        self.title = fig.suptitle("", fontsize=11)
        self.globe, self.dist = fig.subplots(1, 2, width_ratios=[1, 1.3])
        self.V = self.globe.imshow(np.zeros((2, 2)), extent=(-1, 1, -1, 1), interpolation="bilinear")
        self.globe.add_patch(Circle((0, 0), 1.0, fill=False, color="0.3", lw=0.8))
        (self.graticule,) = self.globe.plot([], [], color="0.55", lw=0.35)
        (self.path_behind,) = self.globe.plot([], [], color=PATH, lw=0.8, alpha=0.3)
        (self.path,) = self.globe.plot([], [], color=PATH, lw=1.4)
        (self.start,) = self.globe.plot([], [], "o", color="k", ms=5)
        (self.target,) = self.globe.plot([], [], "*", color=TARGET, mec="white", ms=14)
        (self.obstacles,) = self.globe.plot([], [], "X", color=OBSTACLE, mec="k", ms=8)
        self.globe.set_xlim(-1.05, 1.05)
        self.globe.set_ylim(-1.05, 1.05)
        self.globe.set_aspect("equal")
        self.globe.set_axis_off()
        (self.to_target,) = self.dist.plot([], [], color=TARGET, lw=0.9, label="to target")
        (self.to_obstacle,) = self.dist.plot([], [], color=OBSTACLE, lw=0.8, label="to nearest obstacle")
        if arrival_radius is not None:   # 'reaches' (data/metric_settings.csv)
            self.dist.axhline(arrival_radius, color="0.5", ls=":", lw=0.8)
        self.dist.set_xlabel("step")
        self.dist.set_ylabel("distance (rad)")
        self.dist.grid(True, lw=0.3)
        self.dist.legend(fontsize=8, loc="upper right")
        _few_ticks(self.dist)
        self.view = None

    @staticmethod
    def frame(setup) -> np.ndarray:
        """The view's orthonormal frame (right, up, towards the viewer): from above the midpoint of
        the start and the target, north up (so the view moves only when the start does).

        >>> from varp.mvarp.setups import sphere_setup
        >>> setup = sphere_setup("fig15a")           # from (0, 0) to the target at 45 E on the equator
        >>> frame = SphereCanvas.frame(setup)       # rows: right, up, towards the viewer
        >>> frame[2].round(4).tolist(), round(float(frame[1, 2]), 6)
        ([0.9239, 0.3827, 0.0], 1.0)
        """
        q, x0 = np.asarray(setup.target.position), np.asarray(setup.x0)
        w = q + x0
        return view_frame(w if np.linalg.norm(w) > 1e-6 else q)

    def _background(self, setup, frame) -> None:
        P, _ = visible_half(frame, self.grid)
        inside = ~np.isnan(P[..., 0])
        V = np.full(inside.shape, np.nan)
        V[inside] = sphere_potential(setup.manifold, setup.sources, P[inside])
        self.V.set_data(V)
        _colour(self.V, V)

    def _graticule(self, frame) -> None:
        """The report's graticule (`varp.mvarp.figures.graticule_lines`) as one line, NaN between
        its parts, on the near side."""
        pts = np.concatenate([np.vstack([line, [np.nan] * 3]) for line in graticule_lines()])
        xy = self._project(pts, frame, front=True)
        self.graticule.set_data(xy[:, 0], xy[:, 1])

    @staticmethod
    def _project(points, frame, front: bool) -> np.ndarray:
        """Screen coordinates of `points` on the near (front) or the far side, NaN elsewhere."""
        x, y, near = project(np.asarray(points, dtype=float).reshape(-1, 3), frame)
        keep = near if front else ~near
        return np.column_stack([np.where(keep, x, np.nan), np.where(keep, y, np.nan)])

    def update(self, setup, run, title: str) -> None:
        """Redraw for the set-up `setup` (an `MvarpSetup` on S^2) and its run (eq 52).

        >>> import pandas as pd
        >>> from varp.manifolds import latlon_to_point
        >>> from varp.mvarp.setups import sphere_setup
        >>> X = latlon_to_point([0.0, 0.0, 0.0], [0.0, 15.0, 30.0])       # along the equator, towards 45 E
        >>> run = pd.DataFrame(np.hstack([X, 0 * X]), columns=["x1", "x2", "x3", "v1", "v2", "v3"]).assign(step=[0, 1, 2])
        >>> canvas = SphereCanvas(arrival_radius=0.1, grid=20)
        >>> canvas.update(sphere_setup("fig15a"), run, "fig15a, a made-up path")
        >>> canvas.title.get_text(), canvas.to_target.get_ydata().round(4).tolist(), canvas.V.get_array().shape
        ('fig15a, a made-up path', [0.7854, 0.5236, 0.2618], (20, 20))
        """
        frame = self.frame(setup)
        self._background(setup, frame)
        if self.view is None or not np.allclose(frame, self.view):
            self._graticule(frame)
            self.view = frame
        x = positions(run)
        for line, front in ((self.path, True), (self.path_behind, False)):
            xy = self._project(x, frame, front)
            line.set_data(xy[:, 0], xy[:, 1])
        for marker, pts in ((self.start, [setup.x0]), (self.target, [setup.target.position]),
                            (self.obstacles, [o.position for o in setup.obstacles])):
            xy = self._project(pts, frame, True) if pts else np.empty((0, 2))
            marker.set_data(xy[:, 0], xy[:, 1])
        step = run["step"].to_numpy()
        self.to_target.set_data(step, distance_to(run, setup.target.position, setup.manifold))
        if setup.obstacles:
            d = np.min([distance_to(run, o.position, setup.manifold) for o in setup.obstacles], axis=0)
            self.to_obstacle.set_data(step, d)
        else:
            self.to_obstacle.set_data([], [])
        self.dist.relim()
        self.dist.autoscale_view()
        self.dist.set_ylim(bottom=0)
        self.title.set_text(title)

