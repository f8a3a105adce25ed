"""The Kelly robot of Caltech's MVWT under VARP control (paper, section 3; notebooks 02-03).

    model.py     the plant (eq 5), the fan-thrust law (eqs 20-23), forward Euler (eqs 29-32), RK4
    compiled.py  the same equations in numba loops: batches of trajectories, long runs
    setups.py    rows of data/kelly_experiments.csv -> `KellySetup`, ready to run
    metrics.py   the numbers the claims of Figures 2-14 use
    figures.py   the figure of Figures 2-14: plan view, potential surface, control panels
    report.py    what notebook 03 calls: run, draw, judge; the barrier study

>>> from varp.kelly import simulate, Source
>>> run = simulate([Source((12.0, 12.0), Ca=4.0, la=5.0)], (0.0, 0.0), 0.8, alpha=0.2, t_final=1.0)
>>> len(run)
101
"""

from ..potentials import Source
from .model import (
                    COLUMNS,
                    KELLY,
                    METHODS,
                    Robot,
                    check_start,
                    derivatives,
                    fan_thrusts,
                    n_steps,
                    plant_rates,
                    simulate,
                    thrusts_from_gradient,
                    wrap_angle,
)
from .setups import KellySetup, kelly_rows, kelly_setup

__all__ = ["Source", "Robot", "KELLY", "COLUMNS", "METHODS", "fan_thrusts", "thrusts_from_gradient",
           "plant_rates", "derivatives", "simulate", "wrap_angle", "check_start", "n_steps",
           "KellySetup", "kelly_rows", "kelly_setup"]
