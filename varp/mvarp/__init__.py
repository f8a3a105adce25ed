"""M-VARP: VARP control of a second-order system on a Riemannian manifold (paper, sections 4.2-4.4;
notebook 04).

    model.py     the control field (eq 42), the potential on a manifold (eq 40), forward Euler on the
                 manifold (eq 52) and a geodesic Heun step, written against the manifold protocol
    compiled.py  the same scheme on S^2 in numba loops: batches of trajectories, long runs
    setups.py    rows of data/sphere_experiments.csv -> `MvarpSetup`, ready to run
    metrics.py   trajectory measures on a manifold, and the numbers the claims of Figures 15-20 use
    figures.py   the figure of Figures 15-20: the sphere coloured by V, the path, the distances
    report.py    what notebook 04 calls: run, draw, judge

>>> from varp.mvarp import simulate, Source
>>> from varp.manifolds import Euclidean
>>> run = simulate(Euclidean(2), [Source((1.0, 0.0), Ca=1.0)], (0.0, 0.0), (0.1, 0.0), 0.5, 2.0, 10)
>>> len(run)
11
"""

from ..potentials import Source
from .model import METHODS, ControlField, columns, control_field, heun_step, potential, simulate
from .setups import MvarpSetup, figure_of, sphere_rows, sphere_setup

__all__ = ["Source", "ControlField", "control_field", "potential", "simulate", "heun_step", "columns",
           "METHODS", "MvarpSetup", "figure_of", "sphere_rows", "sphere_setup"]
