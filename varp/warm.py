"""Compile every numba loop once, before the notebooks run: `python -m varp warm [PART ...]`.

The compiled loops (`varp.kelly.compiled`, `varp.mvarp.compiled`, `varp.manifolds.compiled`,
`varp.swarm.compiled`) keep their machine code in numba's on-disk cache, keyed by the source file's
time stamp. After a source is touched, or on a fresh clone, every kernel that uses a loop would
compile it again for itself: about 10 s of one core per part, paid by each of the notebook runs of
`make figures` side by side. `make figures` runs this first instead (`build/.compiled`), one process
per part, so the notebooks load the loops from the cache.

Each part calls its public entry points on a tiny case of the types the notebooks pass (float64
arrays, the methods they use): what is compiled is what they run, and nothing is simulated at length.

>>> sorted(PARTS)
['kelly', 'sphere', 'swarm']
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from .kelly import compiled as kelly_compiled
from .kelly.setups import kelly_setup
from .mvarp import compiled as sphere_compiled
from .mvarp.setups import sphere_setup
from .swarm.model import simulate as swarm_simulate


def warm_kelly() -> None:
    """The Kelly robot's loops: a trajectory by forward Euler and RK4, a batch of two starts."""
    for method in kelly_compiled.METHODS:
        setup = replace(kelly_setup("fig08", method=method), t_final=0.1)
        kelly_compiled.trajectory(setup)
        kelly_compiled.batch(setup, {"start_x": np.array([0.0, 0.5]), "start_y": np.array([0.0, 0.5])},
                       arrival_radius=0.5, collision_radius=0.25, workers=1, progress=False)


def warm_sphere() -> None:
    """The S^2 loops (eq 52 and the geodesic Heun step): a trajectory and a batch of two alphas."""
    for method in sphere_compiled.METHODS:
        setup = replace(sphere_setup("fig20a", method=method), steps=5)
        sphere_compiled.trajectory(setup)
        sphere_compiled.batch(setup, {"alpha": np.array([1.0, 2.0])}, arrival_radius=0.1, capture_radius=0.2,
                       collision_radius=0.05, steps=5, workers=1, progress=False)


def warm_swarm() -> None:
    """The swarm's pair loops (eqs 1-2): every pair, and a cut-off with a cell list."""
    rng = np.random.default_rng(0)
    x0, v0 = rng.uniform(-1.0, 1.0, (6, 2)), np.zeros((6, 2))
    for cutoff in (None, 3.0):
        swarm_simulate(x0, v0, 2, 0.01, alpha=1.0, beta=0.5, Ca=1.0, la=1.0, Cr=0.5, lr=0.5, cutoff=cutoff)


PARTS = {"kelly": warm_kelly, "sphere": warm_sphere, "swarm": warm_swarm}


def warm(parts=None) -> None:
    """Compile (or load from numba's cache) the loops of each part named (all by default)."""
    names = list(PARTS) if not parts else list(parts)
    unknown = [p for p in names if p not in PARTS]
    if unknown:
        raise ValueError(f"parts must be among {sorted(PARTS)}, got {unknown}")
    for name in names:
        PARTS[name]()
