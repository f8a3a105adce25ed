"""The Kelly robot of Caltech's MVWT under VARP control (paper, section 3; notebooks 02-03).

    model.py     the plant (eq 5), the fan-thrust law (eqs 20-23), forward Euler (eqs 29-32), RK4; the
                 fans as built: thrusts clipped to fan_limits, or allocated turn first
    sensing.py   the law seen through the lab's cameras: frames, latency, noise, thrusts held
    compiled.py  the same equations in numba loops: batches of trajectories, long runs
    setups.py    rows of data/kelly_experiments.csv -> `KellySetup`, ready to run
    metrics.py   the numbers the claims of Figures 2-14 use
    figures.py   the figure of Figures 2-14: plan view, potential surface, control panels
    report.py    what notebook 03 calls: run, draw, judge

>>> from varp.kelly import simulate, Source
>>> run = simulate([Source((12.0, 12.0), Ca=4.0, la=5.0)], (0.0, 0.0), 0.8, alpha=0.2, t_final=1.0)
>>> len(run)
101
"""

from ..potentials import Source
from .model import (
                    COLUMNS,
                    IDEAL_FANS,
                    KELLY,
                    METHODS,
                    Robot,
                    check_start,
                    derivatives,
                    allocated_thrusts,
                    applied_thrust,
                    fan_thrusts,
                    n_steps,
                    plant_rates,
                    simulate,
                    thrusts_from_gradient,
                    wrap_angle,
)
from .sensing import Camera
from .setups import KellySetup, kelly_rows, kelly_setup

__all__ = ["Source", "Robot", "KELLY", "COLUMNS", "METHODS", "fan_thrusts", "thrusts_from_gradient",
           "plant_rates", "derivatives", "simulate", "wrap_angle", "check_start", "n_steps",
           "KellySetup", "kelly_rows", "kelly_setup", "IDEAL_FANS", "applied_thrust", "allocated_thrusts", "Camera"]
