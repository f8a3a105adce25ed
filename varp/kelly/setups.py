"""The Kelly experiments of Figures 2-14 as rows of `data/kelly_experiments.csv`, turned into
ready-to-run set-ups.

`kelly_setup("fig03")` reads row fig03, applies any overrides (papermill parameters that are not
None) and returns a `KellySetup` holding the sources, the initial state and the robot, with
`.simulate()` to run it (`varp.kelly.model.simulate`, eqs 29-32).

>>> setup = kelly_setup("fig03")
>>> setup.alpha, len(setup.obstacles)
(0.2, 1)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from .._checks import nonnegative
from ..paths import DATA
from ..potentials import Source
from ..tables import pick, read_table, spread, with_overrides
from . import model

KELLY_TABLE = DATA / "kelly_experiments.csv"

KELLY_SCHEMA = {
    "figure": "str",        # which figure of the paper the row reproduces
    "label": "str",         # caption values, or what a variant changes
    "alpha": "float",       # self-propelling magnitude alpha (N)
    "beta": "float",        # VARP friction beta = plant friction mu (kg/s)
    "psi": "float",         # plant's angular friction (kg m^2/s); the law assumes 0
    "t_final": "float",     # simulated time t_f (s)
    "h": "float",           # forward-Euler step (s)
    "start_x": "float", "start_y": "float",  # z(0) (m)
    "theta0_deg": "float",  # theta(0) (degrees)
    "u0": "float", "v0": "float", "omega0": "float",  # initial velocities (m/s, m/s, rad/s)
    "target_x": "float", "target_y": "float",  # target position (m)
    "Ca_T": "float", "la_T": "float", "Cr_T": "float", "lr_T": "float",  # target's potential
    "obstacles_x": "floats", "obstacles_y": "floats",  # obstacle positions (m)
    "Cr_O": "floats", "lr_O": "floats",  # obstacles' repulsion, one value for all or one each
}


KELLY_DESCRIPTIVE = ("figure", "label")


@dataclass(frozen=True)
class KellySetup:
    """A Kelly-robot experiment ready to run: sources, initial state, robot, and its table row."""

    experiment: str
    row: dict
    target: Source
    obstacles: tuple
    start: tuple
    theta0: float
    alpha: float
    t_final: float
    h: float
    u0: float
    v0: float
    omega0: float
    robot: model.Robot
    overrides: dict = field(default_factory=dict)
    method: str = "euler"

    @property
    def sources(self) -> tuple:
        return (self.target, *self.obstacles)

    def simulate(self):
        """Run `varp.kelly.model.simulate` on this set-up (forward Euler, eqs 29-32, unless `method`)."""
        return model.simulate(self.sources, self.start, self.theta0, self.alpha, self.t_final, self.h,
                              u0=self.u0, v0=self.v0, omega0=self.omega0, robot=self.robot,
                              method=self.method)


def kelly_rows(path=KELLY_TABLE) -> dict:
    """All rows of the Kelly table, checked."""
    return read_table(path, KELLY_SCHEMA, descriptive=KELLY_DESCRIPTIVE)


def kelly_setup(experiment: str, overrides: dict | None = None, path=KELLY_TABLE,
                method: str = "euler") -> KellySetup:
    """Build the set-up of one row of `data/kelly_experiments.csv`, with optional overrides.

    Every value is checked before anything runs: a bad override or cell raises a ValueError that
    names it.
    """
    row = pick(kelly_rows(path), experiment, path)
    row, applied = with_overrides(row, KELLY_SCHEMA, overrides or {}, experiment)
    where = f"{path} (experiment {experiment})"
    target = Source((row["target_x"], row["target_y"]), Ca=row["Ca_T"], la=row["la_T"],
                    Cr=row["Cr_T"], lr=row["lr_T"])
    n = len(row["obstacles_x"])
    if len(row["obstacles_y"]) != n:
        raise ValueError(f"{where}: obstacles_x has {n} values but obstacles_y has "
                         f"{len(row['obstacles_y'])}")
    Cr = spread(row["Cr_O"], n, "Cr_O", where) if n else ()
    lr = spread(row["lr_O"], n, "lr_O", where) if n else ()
    obstacles = tuple(Source((x, y), Cr=c, lr=length)
                      for x, y, c, length in zip(row["obstacles_x"], row["obstacles_y"], Cr, lr))
    robot = model.KELLY.with_(mu=nonnegative("beta", row["beta"]), psi=nonnegative("psi", row["psi"]))
    setup = KellySetup(experiment=experiment, row=row, target=target, obstacles=obstacles,
                       start=(row["start_x"], row["start_y"]),
                       theta0=math.radians(row["theta0_deg"]), alpha=row["alpha"],
                       t_final=row["t_final"], h=row["h"], u0=row["u0"], v0=row["v0"],
                       omega0=row["omega0"], robot=robot, overrides=applied, method=method)
    if method not in model.METHODS:
        raise ValueError(f"method must be one of {model.METHODS}, got {method!r}")
    # Checks the initial state as simulate would, so a bad value fails here, before any work.
    model.check_start(setup.sources, setup.start)
    for name in ("alpha", "t_final", "h"):
        if getattr(setup, name) <= 0:
            raise ValueError(f"{name} must be > 0, got {getattr(setup, name)!r} ({where})")
    model.check_run(setup.t_final, setup.h, setup.robot, method)
    return setup
