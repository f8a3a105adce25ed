"""The swarm experiments of notebook 01 as rows of `data/swarm_experiments.csv`.

`load_experiments()` reads the table (N, C and l may hold several values: a size scan, a diagram's
range); `experiment_job(row)` turns a row into the keyword arguments of `varp.swarm.model.simulate`,
with seeded initial conditions (`start` box: uniform in a square of side `box`; lattice: a square
lattice at `box` times the pair minimum d*); `regime_limits()` reads the limits `classify` needs from
the regime kinds of data/claim_kinds.csv, so a regime and a claim about it are read alike.
"""

from __future__ import annotations

from .. import claims
from ..checks import check_memory, nonnegative, positive_int
from ..paths import DATA
from ..tables import read_table
from .model import (
    lattice_initial_conditions,
    pair_minimum,
    potential_from_ratios,
    random_initial_conditions,
    seed_value,
)

#: Columns of data/swarm_experiments.csv and their kinds (see `varp.tables`). N, C and l may hold
#: several space-separated values (a size scan; a diagram's lowest and highest C and l); the others
#: are single numbers. `seeds` runs seed, seed + 1, ...; `start` is box or lattice (see
#: `experiment_job`); `cutoff` is r_c / l_a (0: every pair); `cells` the cells per axis of a (C, l)
#: diagram (0: not a diagram); ci_N, ci_seeds and ci_cells replace N, seeds and cells in the CI-sized
#: run that nbval checks (the notebook's default; `make figures` runs the full size).
SWARM_SCHEMA = dict(
    N="floats", steps="int", h="float", record_every="int", seed="int", seeds="int", start="str",
    box="float", speed="float", drift_x="float", drift_y="float", alpha="float", beta="float",
    mass="float", Ca="float", la="float", C="floats", l="floats", cutoff="float", cells="int",
    ci_N="floats", ci_seeds="int", ci_cells="int")
STARTS = ("box", "lattice")
#: The regime classes of `varp.swarm.metrics.classify` and the kinds of data/claim_kinds.csv whose
#: thresholds they use.
REGIME_KINDS = dict(dispersed_group="bound", collapse_nn_over_lr="collapse", flock_P="flock", mill_M="mill")
LIST_COLUMNS = ("N", "C", "l", "ci_N")


def load_experiments(path=None) -> dict:
    """Read data/swarm_experiments.csv into {experiment name: row dict} with `varp.tables.read_table`.

    N, C and l become lists when a cell holds several space-separated values, numbers otherwise.
    Raises ValueError naming the file, row and column of a missing or malformed value, and checks that
    every parameter column is named in exactly one of `stated` and `chosen`.

    >>> rows = load_experiments()
    >>> rows["mill_scaling"]["N"], rows["mill"]["N"], rows["phase_diagram"]["C"], rows["mill"]["start"]
    ([50, 100, 200], 200, [0.1, 1000.0], 'box')
    """
    path = DATA / "swarm_experiments.csv" if path is None else path
    rows = read_table(path, SWARM_SCHEMA)
    for name, row in rows.items():
        for col in LIST_COLUMNS:
            values = list(row[col])
            if not values:
                raise ValueError(f"{path} (experiment {name}), column {col!r}: missing value")
            if col in ("N", "ci_N"):
                if not all(float(n).is_integer() for n in values):
                    raise ValueError(f"{path} (experiment {name}), column {col!r}: {values!r} are not "
                                     "whole numbers")
                values = [int(n) for n in values]
            row[col] = values if len(values) > 1 else values[0]
        if row["start"] not in STARTS:
            raise ValueError(f"{path} (experiment {name}), column 'start': {row['start']!r} is not one of "
                             f"{list(STARTS)}")
        row["experiment"] = name
    return rows


def experiment_job(exp: dict, *, N=None, C=None, l=None, seed=None) -> dict:
    """The `simulate` keyword arguments of one experiment row (see `load_experiments`), for one
    N, C, l and seed (default: the row's, which must then be single numbers).

    Start `box`: positions uniform in a square of side `box`, velocities (drift_x, drift_y) plus a
    random part of magnitude below `speed` (`random_initial_conditions`). Start `lattice`: a square
    lattice at `box` x d*, d* the distance where the pair force vanishes (`pair_minimum`), velocities
    the drift plus a normal part of spread `speed` (`lattice_initial_conditions`), so the density of
    the start does not grow with N. `cutoff` > 0 leaves out the pairs beyond cutoff x l_a.

    >>> rows = load_experiments()
    >>> job = experiment_job(rows["hstab_C32"], N=50, seed=2)
    >>> job["x0"].shape, job["v0"].shape, job["cutoff"], job["steps"]
    ((50, 2), (50, 2), 16.0, 400)
    >>> experiment_job(rows["mill_scaling"])
    Traceback (most recent call last):
    ...
    ValueError: experiment 'mill_scaling': N = [50, 100, 200] holds several values; pass one
    """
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
    seed = seed_value(exp["seed"] if seed is None else seed)
    potential = potential_from_ratios(C, l, Ca=exp["Ca"], la=exp["la"])
    drift = (exp["drift_x"], exp["drift_y"])
    if exp.get("start", "box") == "lattice":
        spacing = exp["box"] * pair_minimum(**potential)
        x0, v0 = lattice_initial_conditions(N, seed, spacing=spacing, speed=exp["speed"], drift=drift)
    else:
        x0, v0 = random_initial_conditions(N, seed, box=exp["box"], speed=exp["speed"], drift=drift)
    cutoff = nonnegative("cutoff", exp.get("cutoff", 0.0))
    return dict(x0=x0, v0=v0, steps=exp["steps"], h=exp["h"], alpha=exp["alpha"], beta=exp["beta"],
                mass=exp["mass"], record_every=exp["record_every"],
                cutoff=cutoff * potential["la"] if cutoff > 0.0 else None, **potential)


def seeds_of(exp: dict) -> list:
    """The seeds a row runs: seed, seed + 1, ..., `seeds` of them.

    >>> seeds_of({"seed": 1, "seeds": 3}), seeds_of({"seed": 7, "seeds": 1})
    ([1, 2, 3], [7])
    """
    return [seed_value(exp["seed"]) + k for k in range(positive_int("seeds", exp["seeds"]))]


def regime_limits() -> dict:
    """The limits of the regime classes (dispersed_group, collapse_nn_over_lr, flock_P, mill_M): the
    thresholds of the kinds bound, collapse, flock and mill of data/claim_kinds.csv, fixed before
    the runs that use them.

    >>> regime_limits()
    {'dispersed_group': 0.5, 'collapse_nn_over_lr': 0.1, 'flock_P': 0.9, 'mill_M': 0.5}
    """
    kinds = claims.read_kinds()
    return {limit: float(claims.kind_of(kinds, kind, "swarm")["threshold"]) for limit, kind in REGIME_KINDS.items()}
