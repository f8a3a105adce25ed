"""M-VARP's explorer on the sphere (notebook 04): sliders for α, C_a, ℓ_a, C_r, ℓ_r and the start
x(0) (latitude, longitude), redrawing the S² view (an orthographic projection) and the geodesic
distances to the target and the nearest obstacle of one run of eq 52 (control field of eq 42) by
varp's compiled loop (`varp.mvarp.compiled.trajectory`), in a fraction of a second.

It starts from a panel of `data/sphere_experiments.csv`, so its first figure has the caption's
values; any other column can be fixed at the start (`SphereExplorer("fig15d", mu=8)`). The sliders
are named as the table's columns, the names papermill takes: alpha, Ca_T, la_T, then Cr_O, lr_O (the
obstacles' repulsion, one value for all) or Cr_T, lr_T (the target's) in a panel without obstacles,
and x0_lat, x0_lon.
v(0) keeps the panel's speed and its angle from the direction of the target when the start moves.

>>> ex = SphereExplorer("fig20a")
>>> ex.defaults["Cr_O"], ex.defaults["x0_lon"]
(4.0, 0.0)
>>> ex.run(lr_O=-0.1)
Traceback (most recent call last):
...
ValueError: lr_O (ℓ_r, the repulsive range, rad) must be > 0, got -0.1
"""

from __future__ import annotations

import numpy as np

from ..checks import finite_real, nonnegative, positive
from ..mvarp.compiled import trajectory
from ..mvarp.metrics import distance_to, first_arrival
from ..mvarp.setups import sphere_rows, sphere_setup
from ..paths import DATA
from ..tables import read_settings
from . import panel as P
from .figures import SphereCanvas

SLIDERS = (
    P.Slider("alpha", "α", 0.1, 8.0, 0.1, "α, the self-propelling magnitude", positive),
    P.Slider("Ca_T", "C_a", 0.0, 20.0, 0.25, "C_a, the target's attractive magnitude", nonnegative),
    P.Slider("la_T", "ℓ_a (rad)", 0.05, 1.5, 0.05, "ℓ_a, the target's attractive range, rad", positive),
    P.Slider("Cr_O", "C_r", 0.0, 10.0, 0.1, "C_r, the repulsive magnitude", nonnegative),
    P.Slider("lr_O", "ℓ_r (rad)", 0.01, 1.0, 0.01, "ℓ_r, the repulsive range, rad", positive),
    P.Slider("x0_lat", "start lat (°)", -90.0, 90.0, 1.0, "the start's latitude, degrees", finite_real),
    P.Slider("x0_lon", "start lon (°)", -180.0, 180.0, 1.0, "the start's longitude, degrees", finite_real),
)
# 'reaches' on S^2, drawn as the dotted line of the distance panel (data/metric_settings.csv).
ARRIVAL_RADIUS = read_settings(DATA / "metric_settings.csv", "sphere")["arrival_radius"]


class SphereExplorer(P.Explorer):
    """One panel of `data/sphere_experiments.csv` and the values the sliders replace in it.

    Parameters
    ----------
    panel : str
        The row the explorer starts from ("fig17"): its values are the first figure's.
    **fixed
        Other columns fixed for every redraw (`mu=8`, `steps=3000`), checked as papermill overrides.

    >>> ex = SphereExplorer("fig20b", steps=50)         # the barrier of three obstacles, 50 steps
    >>> ex.defaults["lr_O"], ex.fixed, len(ex.run()[0].obstacles)
    (0.07, {'steps': 50}, 3)
    >>> ex.run(x0_lat=float("inf"))
    Traceback (most recent call last):
    ...
    ValueError: x0_lat (the start's latitude, degrees) must be finite, got inf
    """

    def __init__(self, panel: str = "fig17", **fixed):
        super().__init__()
        self.panel, self.fixed = panel, dict(fixed)
        self.rows = sphere_rows()               # read once: a redraw only builds a set-up
        base = self.setup(self.fixed)           # checks the row and the fixed values now
        self.defaults = {**P.source_sliders(base), "x0_lat": base.row["x0_lat"], "x0_lon": base.row["x0_lon"]}
        self.sliders = P.named_sliders(SLIDERS, list(self.defaults))

    def setup(self, overrides: dict):
        """The `MvarpSetup` of the panel with the table overrides `overrides` (`varp.mvarp.setups`).

        >>> setup = SphereExplorer("fig15a").setup({"alpha": 2.0, "steps": 50})
        >>> setup.alpha, setup.steps, setup.h, [round(float(c), 4) for c in setup.target.position]
        (2.0, 50, 0.01, [0.7071, 0.7071, 0.0])
        """
        return sphere_setup(self.panel, overrides, rows=self.rows)

    @staticmethod
    def simulate(setup):
        """Eq 52 under the control field of eq 42, by the compiled loop.

        >>> run = SphereExplorer.simulate(SphereExplorer("fig15a").setup({"steps": 50}))
        >>> list(run.columns), len(run)
        (['step', 't', 'x1', 'x2', 'x3', 'v1', 'v2', 'v3'], 51)
        """
        return trajectory(setup)

    def make_canvas(self):
        """A new `SphereCanvas` with the arrival radius dotted on the distance panel.

        >>> canvas = SphereExplorer("fig15a").make_canvas()
        >>> type(canvas).__name__, canvas.grid, [float(y) for y in canvas.dist.lines[-1].get_ydata()]  # dotted
        ('SphereCanvas', 160, [0.1, 0.1])
        """
        return SphereCanvas(arrival_radius=ARRIVAL_RADIUS)

    def title(self, setup) -> str:
        """The figure's title: the panel, its steps and its step size.

        >>> ex = SphereExplorer("fig17", steps=300)
        >>> ex.title(ex.setup(ex.fixed))
        'fig17, 300 steps of h = 0.01'
        """
        return f"{self.panel}, {setup.steps} steps of h = {setup.h:g}"

    @staticmethod
    def summary(setup, run) -> str:
        """The first step within ARRIVAL_RADIUS of the target, the distance left at the end and how
        near it passes the obstacles (rounded, so that a batch run prints the same everywhere).

        >>> SphereExplorer.summary(*SphereExplorer("fig15c", steps=300).run())
        'reaches the target (within 0.1 rad) at step 82; distance at the end: 0.11 rad'
        >>> SphereExplorer.summary(*SphereExplorer("fig20a", steps=300).run())
        'does not reach the target (within 0.1 rad) in 300 steps; distance at the end: 1.25 rad; nearest an obstacle: 0.26 rad'
        """
        k = first_arrival(run, setup.target.position, ARRIVAL_RADIUS, setup.manifold)
        d = distance_to(run, setup.target.position, setup.manifold)
        text = (f"reaches the target (within {ARRIVAL_RADIUS:g} rad) at step {k}" if k is not None
                else f"does not reach the target (within {ARRIVAL_RADIUS:g} rad) in {setup.steps} steps")
        text += f"; distance at the end: {d[-1]:.2f} rad"
        if setup.obstacles:
            nearest = np.min([distance_to(run, o.position, setup.manifold) for o in setup.obstacles])
            text += f"; nearest an obstacle: {nearest:.2f} rad"
        return text


def explore(panel: str = "fig17", with_sliders: bool | None = None, **fixed):
    """Notebook 04's explorer: the figure of `panel`'s row and, at a live frontend, sliders for α,
    C_a, ℓ_a, C_r, ℓ_r and the start that redraw it (`varp.explorers.panel.explore`).

    `with_sliders` True or False forces the choice (None: `varp.explorers.panel.interactive()`: sliders
    at a frontend that runs the kernel with stdin on, as JupyterLab does); `fixed` as in the class.

    >>> explore("fig15a", with_sliders=False, steps=50)        # no sliders: the figure and its summary
    does not reach the target (within 0.1 rad) in 50 steps; distance at the end: 0.58 rad
    (not in a notebook, so nothing is drawn: SphereExplorer(...).figure(...) returns the Figure, e.g. to .savefig('explorer.png'))
    """
    return P.explore(SphereExplorer(panel, **fixed), with_sliders)
