"""The Kelly robot's explorer (notebook 03): sliders for α, C_a, ℓ_a, C_r, ℓ_r and the start z(0),
redrawing the plan view and the fan thrusts F_R, F_L (eqs 22-23) of one forward-Euler run
(eqs 29-32) by varp's compiled loop (`varp.kelly.compiled.trajectory`), in a fraction of a second.

It starts from a row of `data/kelly_experiments.csv`, so its first figure has the caption's values;
any other column of the row can be fixed at the start (`KellyExplorer("fig03", t_final=600)`).
The sliders are named as the table's columns, the names papermill takes: alpha, Ca_T, la_T, then
Cr_O, lr_O (the obstacles' repulsion, one value for all of them), or Cr_T, lr_T (the target's) in a
row without obstacles, and start_x, start_y.

>>> ex = KellyExplorer("fig03")
>>> ex.defaults
{'alpha': 0.2, 'Ca_T': 4.0, 'la_T': 5.0, 'Cr_O': 3.0, 'lr_O': 0.5, 'start_x': 0.0, 'start_y': 0.0}
>>> setup, run = ex.run(alpha=0.5)
>>> setup.alpha, round(float(run["t"].iloc[-1]), 6)
(0.5, 300.0)
>>> ex.run(la_T=0.0)
Traceback (most recent call last):
...
ValueError: la_T (ℓ_a, the target's attractive range, m) must be > 0, got 0.0
"""

from __future__ import annotations

from ..checks import finite_real, nonnegative, positive
from ..kelly.compiled import trajectory
from ..trajectory import arrival_index, distance_to
from ..kelly.setups import kelly_rows, kelly_setup
from ..paths import DATA
from ..tables import read_settings
from . import panel as P
from .figures import KellyCanvas

SLIDERS = (
    P.Slider("alpha", "α (N)", 0.05, 2.0, 0.05, "α, the self-propelling magnitude, N", positive),
    P.Slider("Ca_T", "C_a", 0.0, 40.0, 0.5, "C_a, the target's attractive magnitude", nonnegative),
    P.Slider("la_T", "ℓ_a (m)", 0.5, 40.0, 0.5, "ℓ_a, the target's attractive range, m", positive),
    P.Slider("Cr_O", "C_r", 0.0, 10.0, 0.1, "C_r, the repulsive magnitude", nonnegative),
    P.Slider("lr_O", "ℓ_r (m)", 0.1, 5.0, 0.1, "ℓ_r, the repulsive range, m", positive),
    P.Slider("start_x", "start x (m)", -5.0, 20.0, 0.5, "start x, m", finite_real),
    P.Slider("start_y", "start y (m)", -5.0, 20.0, 0.5, "start y, m", finite_real),
)
#: 'at the target' (data/metric_settings.csv), for the summary line.
ARRIVAL_RADIUS = read_settings(DATA / "metric_settings.csv", "kelly")["arrival_radius"]


class KellyExplorer(P.Explorer):
    """One row of `data/kelly_experiments.csv` and the values the sliders replace in it.

    Parameters
    ----------
    experiment : str
        The row the explorer starts from ("fig03"): its values are the first figure's.
    **fixed
        Other columns of the table fixed for every redraw (`t_final=600`, `obstacles_x="10 11"`),
        checked as papermill overrides are.

    >>> ex = KellyExplorer("fig06", t_final=5)             # the barrier of four obstacles
    >>> ex.defaults["Cr_O"], ex.fixed, len(ex.run()[0].obstacles)
    (3.0, {'t_final': 5}, 4)
    >>> ex.run(start_x=float("inf"))
    Traceback (most recent call last):
    ...
    ValueError: start_x (start x, m) must be finite, got inf
    """

    def __init__(self, experiment: str = "fig03", **fixed):
        super().__init__()
        self.experiment, self.fixed = experiment, dict(fixed)
        self.rows = kelly_rows()                 # read once: a redraw only builds a set-up
        base = self.setup(self.fixed)            # checks the row and the fixed values now
        self.defaults = {**P.source_sliders(base), "start_x": base.start[0], "start_y": base.start[1]}
        self.sliders = P.named_sliders(SLIDERS, list(self.defaults))

    def setup(self, overrides: dict):
        """The `KellySetup` of the row with the table overrides `overrides` (`varp.kelly.setups`).

        >>> setup = KellyExplorer("fig03").setup({"alpha": 0.5, "t_final": 5})
        >>> setup.alpha, setup.start, setup.target.position, len(setup.obstacles)
        (0.5, (0.0, 0.0), (12.0, 12.0), 1)
        """
        return kelly_setup(self.experiment, overrides, rows=self.rows)

    @staticmethod
    def simulate(setup):
        """Forward Euler (eqs 29-32) with the thrusts of eqs 22-23 in the columns FR, FL.

        >>> run = KellyExplorer.simulate(KellyExplorer("fig03").setup({"t_final": 5}))
        >>> list(run.columns), len(run)
        (['t', 'x', 'y', 'u', 'v', 'theta', 'omega', 'FR', 'FL'], 501)
        """
        return trajectory(setup)

    def make_canvas(self):
        """A new `KellyCanvas`: the plan view, the fan thrusts and the distance to the target.

        >>> canvas = KellyExplorer("fig03").make_canvas()
        >>> type(canvas).__name__, canvas.grid, len(canvas.figure.axes)
        ('KellyCanvas', 90, 3)
        """
        return KellyCanvas()

    def title(self, setup) -> str:
        """The figure's title: the paper's figure and the row.

        >>> ex = KellyExplorer("fig03_alpha05")
        >>> ex.title(ex.setup({}))
        'Fig 3 (variant) (fig03_alpha05)'
        """
        return f"{setup.row['figure']} ({self.experiment})"

    @staticmethod
    def summary(setup, run) -> str:
        """When the run first comes within ARRIVAL_RADIUS of the target, and how near it passes the
        obstacles (rounded: what a batch run prints is the same on every machine).

        >>> KellyExplorer.summary(*KellyExplorer("fig02").run())
        'reaches the target (within 0.5 m) at t = 215.3 s'
        >>> KellyExplorer.summary(*KellyExplorer("fig03", t_final=5).run())
        'does not reach the target (within 0.5 m) in 5 s; nearest an obstacle: 12.61 m'
        """
        x, y, t = run["x"].to_numpy(), run["y"].to_numpy(), run["t"].to_numpy()
        k = arrival_index(distance_to(x, y, setup.target.position), ARRIVAL_RADIUS)
        text = (f"reaches the target (within {ARRIVAL_RADIUS:g} m) at t = {t[k]:.1f} s" if k is not None
                else f"does not reach the target (within {ARRIVAL_RADIUS:g} m) in {t[-1]:g} s")
        if setup.obstacles:
            nearest = min(distance_to(x, y, o.position).min() for o in setup.obstacles)
            text += f"; nearest an obstacle: {nearest:.2f} m"
        return text


def explore(experiment: str = "fig03", with_sliders: bool | None = None, **fixed):
    """Notebook 03's explorer: the figure of `experiment`'s row and, at a live frontend, sliders for
    α, C_a, ℓ_a, C_r, ℓ_r and the start that redraw it (`varp.explorers.panel.explore`).

    `with_sliders` True or False forces the choice (None: `varp.explorers.panel.interactive()`: sliders
    at a frontend that runs the kernel with stdin on, as JupyterLab does); `fixed` as in the class.

    >>> explore("fig03", with_sliders=False, t_final=5)        # no sliders: the figure and its summary
    does not reach the target (within 0.5 m) in 5 s; nearest an obstacle: 12.61 m
    (not in a notebook, so nothing is drawn: KellyExplorer(...).figure(...) returns the Figure, e.g. to .savefig('explorer.png'))
    """
    return P.explore(KellyExplorer(experiment, **fixed), with_sliders)
