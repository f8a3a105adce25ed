"""Compile the numba loops that several notebooks share, once, before they run: `python -m
varp.warm [PART ...]`.

The compiled loops (`varp.kelly.compiled`, `varp.mvarp.compiled`, `varp.manifolds.compiled`) keep
their machine code in numba's on-disk cache, keyed by the source file's time stamp. After a source is
touched, or on a fresh clone, every kernel that uses a loop would compile it again for itself, side
by side with the others: about 3-5 s of one core per loop and notebook. `make figures` runs this
first instead (`build/.compiled`), one process per part, so the notebooks load the loops from the
cache. Only the loops of more than one notebook are warmed: forward Euler's Kelly run (notebooks 03,
05, 06, 07, 09) and S^2 run and batch (05, 06, 07). A loop that one notebook alone uses (the Kelly batch
of the maps, RK4 and the Heun step of notebook 05, the swarm's and the fleets' loops) is compiled by
that notebook, as fast as here, and warming it would only keep the other notebooks waiting.

Each part calls the public entry points on a tiny case of the types the notebooks pass (float64
arrays): what is compiled is what they run, and nothing is simulated at length.

>>> sorted(PARTS)
['kelly', 'sphere']
"""

from __future__ import annotations

import sys
from dataclasses import replace

import numpy as np

from .kelly import compiled as kelly_compiled
from .kelly.setups import kelly_setup
from .mvarp import compiled as sphere_compiled
from .mvarp.setups import sphere_setup


def warm_kelly() -> None:
    """The Kelly robot's forward-Euler run (eqs 29-32): `varp.kelly.compiled.trajectory`."""
    kelly_compiled.trajectory(replace(kelly_setup("fig08"), t_final=0.1))


def warm_sphere() -> None:
    """The S^2 run by eq 52: a trajectory and a batch of two alphas (`varp.mvarp.compiled`)."""
    setup = replace(sphere_setup("fig20a"), steps=5)
    sphere_compiled.trajectory(setup)
    sphere_compiled.batch(setup, {"alpha": np.array([1.0, 2.0])}, arrival_radius=0.1, capture_radius=0.2,
                          collision_radius=0.05, steps=5, workers=1, progress=False)


PARTS = {"kelly": warm_kelly, "sphere": warm_sphere}


def warm(parts=None) -> None:
    """Compile (or load from numba's cache) the shared loops of each part named (all by default).

    >>> warm(["moon"])
    Traceback (most recent call last):
    ...
    ValueError: parts must be among ['kelly', 'sphere'], got ['moon']
    """
    names = list(PARTS) if not parts else list(parts)
    unknown = [p for p in names if p not in PARTS]
    if unknown:
        raise ValueError(f"parts must be among {sorted(PARTS)}, got {unknown}")
    for name in names:
        PARTS[name]()


if __name__ == "__main__":
    warm(sys.argv[1:])
