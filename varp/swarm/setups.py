"""The swarm experiments of notebook 01 as rows of `data/swarm_experiments.csv`.

`load_experiments()` reads the table (N, C and l may hold several values: a size scan, a grid);
`experiment_job(row)` turns a row into the keyword arguments of `varp.swarm.model.simulate`, with
seeded random initial conditions; `regime_limits()` reads the limits `classify` needs.
"""

from __future__ import annotations

from .._checks import check_memory, positive_int
from ..paths import DATA, SETTINGS
from ..tables import read_settings, read_table
from .model import potential_from_ratios, random_initial_conditions

#: Columns of data/swarm_experiments.csv and their kinds (see `varp.tables`). N, C and l may hold
#: several space-separated values (a size scan, a grid); the others are single numbers.
SWARM_SCHEMA = dict(
    N="floats", steps="int", h="float", record_every="int", seed="int", box="float", speed="float",
    drift_x="float", drift_y="float", alpha="float", beta="float", mass="float", Ca="float", la="float",
    C="floats", l="floats")
LIST_COLUMNS = ("N", "C", "l")


def load_experiments(path=None) -> dict:
    """Read data/swarm_experiments.csv into {experiment name: row dict} with `varp.tables.read_table`.

    N, C and l become lists when a cell holds several space-separated values, numbers otherwise.
    Raises ValueError naming the file, row and column of a missing or malformed value, and checks that
    every parameter column is named in exactly one of `stated` and `chosen`.
    """
    path = DATA / "swarm_experiments.csv" if path is None else path
    rows = read_table(path, SWARM_SCHEMA)
    for name, row in rows.items():
        for col in LIST_COLUMNS:
            values = list(row[col])
            if not values:
                raise ValueError(f"{path} (experiment {name}), column {col!r}: missing value")
            if col == "N":
                if not all(float(n).is_integer() for n in values):
                    raise ValueError(f"{path} (experiment {name}), column 'N': {values!r} are not "
                                     "whole numbers")
                values = [int(n) for n in values]
            row[col] = values if len(values) > 1 else values[0]
        row["experiment"] = name
    return rows


def experiment_job(exp: dict, *, N=None, C=None, l=None) -> dict:
    """The `simulate` keyword arguments of one experiment row (see `load_experiments`), for one
    N, C, l (default: the row's, which must then be single numbers)."""
    N = exp["N"] if N is None else N
    C = exp["C"] if C is None else C
    l = exp["l"] if l is None else l
    for name, value in (("N", N), ("C", C), ("l", l)):
        if isinstance(value, (list, tuple)):
            if len(value) != 1:
                raise ValueError(f"experiment {exp.get('experiment')!r}: {name} = {value!r} holds several "
                                 "values; pass one")
    N, C, l = (value[0] if isinstance(value, (list, tuple)) else value for value in (N, C, l))
    # every run is summarised, and its metrics compare all pairs of particles
    N = positive_int("N", N)
    check_memory("N", N, 4 * N ** 2 * 8, "the N x N pair distances of its metrics")
    steps = positive_int("steps", exp["steps"])
    frames = steps // positive_int("record_every", exp["record_every"]) + 1
    check_memory("steps", steps, 2 * frames * N * 2 * 8, f"the recorded frames of {N} positions and velocities")
    x0, v0 = random_initial_conditions(N, exp["seed"], box=exp["box"], speed=exp["speed"],
                                       drift=(exp["drift_x"], exp["drift_y"]))
    return dict(x0=x0, v0=v0, steps=exp["steps"], h=exp["h"], alpha=exp["alpha"], beta=exp["beta"],
                mass=exp["mass"], record_every=exp["record_every"],
                **potential_from_ratios(C, l, Ca=exp["Ca"], la=exp["la"]))


def regime_limits() -> dict:
    """The regime thresholds of data/metric_settings.csv (dispersed_group, collapse_nn_over_lr,
    flock_P, mill_M)."""
    return read_settings(SETTINGS, "swarm")
