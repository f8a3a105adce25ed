"""varp: the models of Bigelli, Polenta & Fiori, *Virtual Attractive-Repulsive Potentials Control
Theory: A Review and an Extension to Riemannian Manifolds*, Symmetry 14(2), 257 (2022).

The package has one folder per part of the paper, each with the same rooms:

    model.py     the reference implementation, written like the equations
    compiled.py  its numba twin, for batches and long runs (calling the model's own functions where
                 numba can compile them, pinned to the model by tests where it cannot)
    setups.py    the part's data/ table -> ready-to-run set-ups
    metrics.py   the numbers its claims use
    figures.py   one function per figure kind, returning a matplotlib Figure
    report.py    what its notebook calls

    swarm/       section 2.1, eqs 1-2: the Levine-Rappel-Cohen swarm (notebook 01)
    kelly/       section 3, eqs 3-32: the Kelly robot and its fan-thrust law (notebooks 02-03)
    manifolds/   section 4.1: the manifold protocol (checked faces and batch kernels), `Sphere(n)`
                 (eq 53), `Euclidean(n)`, `SO3()` (the rotations)
    mvarp/       sections 4.2-4.4, eqs 36-53: M-VARP and the S^2 experiments (notebook 04)
    attitude/    beyond the paper: M-VARP on SO(3), a spacecraft's attitude slews with a boresight
                 cone to keep out of (notebook 09)
    studies/     beyond the paper: integrators (notebook 05), maps (notebook 06), the support of
                 every claim over what the paper leaves unstated (notebook 07), other potential
                 profiles (notebook 07), the energy balance of eq 43 (notebook 09), the paper's
                 Kelly experiments on the robot as built, fans, camera and floor (notebook 10)
    fleets/      beyond the paper: fleets under section 2.2's multi-vehicle rule (notebook 08); the
                 models are kelly/fleet.py and mvarp/fleet.py
    explorers/   for teachers: sliders that re-run an experiment of notebooks 03-04 with other values
                 (no model of its own: the set-ups and compiled runs of kelly/ and mvarp/)
    web/         the web edition (`make html`): pages of the notebooks, the gallery of Figures 2-20,
                 the claims and the tables, and its browser check (`make test-html`)

and, shared by all of them:

    potentials.py  the exponential attraction-repulsion profile of eqs 2, 4, 40, `Source`, and the
                   profile's slope dV/dd, written once (`slope`, `slopes`) for every model and loop
    elementary.py  exp, sin and cos in IEEE 754's basic operations, for the loops of eqs 5, 7, 42: the
                   Kelly robot's runs the same bits on every CPU and in the web edition's twin
    trajectory.py  measures of a run that every part uses: arrival, turns, distance to a line, ...
    claims.py      the paper's claims as computed verdicts, and the report base class
    reports.py     what the notebooks share of their reports: claims tables, support, summaries
    results.py     the README's results section, judged on fresh runs (`python -m varp.results`)
    manifest.py    data/figures.csv, the one place a figure is declared (read by make, web, tests)
    tables.py      data/ tables with their provenance columns, and overrides
    batch.py       where runs go: chunks, the process pool, threads, Dask, progress bars
    io.py          atomic output of figures and tables
    figures.py     the figures' style, page (7.2 in, no text under 7 pt) and header of verdicts
    saving.py      figures saved checked for the page, atomically, the same bytes for the same figure
    paths.py       where data/ and figures/ are
    checks.py      input checks that name the parameter and the bad value
    warm.py        the numba loops several notebooks share, compiled once before make figures runs them
    numba_cache.py where numba caches them: a folder keyed on the code they compile from other files
    parameters.py  a notebook's papermill parameters checked by name (a misspelt one is refused)
    uv_install.py  make setup's installer: uv, given the package index settings pip has
    __main__.py    `python -m varp split|ids`: the experiment tables split row by row for make

Equation index: where each equation of the paper that the code implements lives.

    eq 1        varp.swarm.model.simulate
    eq 2        varp.potentials.profile
    eq 4        varp.potentials.potential
    eq 5        varp.kelly.model.plant_rates
    eq 7        varp.potentials.gradient
    eq 7        varp.potentials.slopes
    eq 20-21    varp.kelly.model.thrusts_from_gradient
    eq 22-23    varp.kelly.model.fan_thrusts
    eq 22-23    varp.kelly.model.allocated_thrusts
    eq 29-32    varp.kelly.model.simulate
    eq 33       varp.manifolds.base.Manifold.log
    eq 40       varp.mvarp.model.potential
    eq 42       varp.mvarp.model.control_field
    eq 42       varp.mvarp.model.ControlField
    eq 43       varp.studies.energy.power
    eq 52       varp.mvarp.model.euler_step
    eq 52       varp.mvarp.model.simulate
    eq 53       varp.manifolds.sphere.Sphere    (twins: varp.manifolds.compiled)

    section 2.2's multi-vehicle rule (eq 3)   varp.kelly.fleet.simulate, varp.mvarp.fleet.simulate

Beyond the paper's equations: what the code adds, and where it lives.

    SO(3) exp, log, transport       varp.manifolds.so3.SO3
    SO(3) hat, vee, Rodrigues       varp.manifolds.so3.expm_so3
    boresight cone potential        varp.attitude.model.BoresightCone
    energy balance of eq 43         varp.studies.energy.symbolic_balance
    energy split of eq 52's step    varp.studies.energy.euler_energy_split
    geodesic Heun step              varp.mvarp.model.heun_step
    fans as built (0 to 4.5 N)      varp.kelly.model.applied_thrust
    the lab's cameras               varp.kelly.sensing.Camera
    other potential profiles        varp.potentials.shape_slope
"""

__version__ = "0.2.0"

from .numba_cache import configure as _configure_numba_cache

_configure_numba_cache()
