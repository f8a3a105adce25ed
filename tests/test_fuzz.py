"""Every papermill parameter of every notebook, fed numbers of every sign and size, nan, inf, text,
empty values and lists: each input either is accepted, and then runs, or is refused by the notebook's
checking layer with a ValueError that names the parameter. Never a MemoryError, a TypeError, or a
traceback from inside numpy or numba. The checking layers are tested directly; `test_papermill_*`
drives papermill itself on a sample."""

import json
import os
import re
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from varp.checks import whole_number
from varp.attitude.report import AttitudeReport
from varp.fleets.report import check_parameters as check_fleet_parameters
from varp.kelly.report import KellyReport
from varp.mvarp.report import SphereReport
from varp.studies import integrators, maps
from varp.studies.support import check_parameters as check_support_parameters
from varp.swarm.report import SwarmReport

ROOT = Path(__file__).resolve().parents[1]

ANY = st.one_of(
    st.none(), st.booleans(),
    st.integers(-10 ** 18, 10 ** 18),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e-300, 1e300, -1e300, 1e-12, 1e12, 0.5, 2.0, 45.0, 600.0]),
    st.text(max_size=6), st.just(""), st.just("1 2"), st.just("nan"),
    st.lists(st.floats(-1e3, 1e3, allow_nan=False), max_size=3),
)
# `make test` tries 15 values per parameter; `make check` (CI) 60 (VARP_FUZZ_EXAMPLES, from the Makefile's
# FUZZ_EXAMPLES); VARP_FUZZ_EXAMPLES=1000 for a longer search than CI's.
FUZZ = settings(max_examples=int(os.environ.get("VARP_FUZZ_EXAMPLES", 15)), deadline=None,
                suppress_health_check=[HealthCheck.too_slow])

KELLY_PARAMETERS = ["alpha", "beta", "psi", "t_final", "h", "start_x", "start_y", "theta0_deg", "u0", "v0",
                    "omega0", "target_x", "target_y", "Ca_T", "la_T", "Cr_T", "lr_T", "obstacles_x",
                    "obstacles_y", "Cr_O", "lr_O"]
SPHERE_PARAMETERS = ["alpha", "mu", "steps", "h", "x0_lat", "x0_lon", "speed0", "aim0", "target_lat",
                     "target_lon", "Ca_T", "la_T", "Cr_T", "lr_T", "obstacle_lat", "obstacle_lon", "Ca_O",
                     "Cr_O", "lr_O"]


def names(message: str, parameter: str) -> bool:
    """Does the error message name the parameter (or the physical value it sets)?"""
    stems = {parameter, parameter.split("_")[0], parameter.replace("_deg", "").replace("0", "")}
    stems |= {"start" if parameter.startswith("start") else parameter, "target" if "target" in parameter else parameter}
    stems |= {"obstacle" if "obstacle" in parameter else parameter, "theta" if "theta" in parameter else parameter}
    return any(re.search(rf"\b{re.escape(s)}", message) for s in stems if s)


def accepted_or_named(build, parameter, value):
    try:
        return build()
    except ValueError as err:
        assert names(str(err), parameter), f"{parameter} = {value!r}: {err}"
        return None


@FUZZ
@given(parameter=st.sampled_from(KELLY_PARAMETERS), value=ANY)
def test_notebook_03_overrides(parameter, value):
    report = accepted_or_named(lambda: KellyReport("fig03", {parameter: value}, None), parameter, value)
    if report is not None:   # accepted: the run goes, here for its first 20 s
        setup = report.setup("fig03")
        short = replace(setup, t_final=min(setup.t_final, max(20.0, 2 * setup.h)))
        short.simulate()


@FUZZ
@given(parameter=st.sampled_from(SPHERE_PARAMETERS), value=ANY)
def test_notebook_04_overrides(parameter, value):
    report = accepted_or_named(lambda: SphereReport("fig20a", {parameter: value}, None), parameter, value)
    if report is not None:
        setup = report.setup("fig20a")
        replace(setup, steps=min(setup.steps, 200)).simulate()


@FUZZ
@given(parameter=st.sampled_from(["draws", "robustness_draws", "seed", "workers", "write_dir"]), value=ANY)
def test_notebook_07_parameters(parameter, value):
    kwargs = {"draws": 0, "robustness_draws": 0, "seed": 0, "workers": 1, "write_dir": None, parameter: value}
    try:
        check_support_parameters(**kwargs)
    except ValueError as err:
        assert parameter in str(err)


@FUZZ
@given(parameter=st.sampled_from(["N", "steps", "seed", "C", "l", "workers", "figures_dir", "full_size"]), value=ANY)
def test_notebook_01_parameters(parameter, value):
    kwargs = {"workers": 2, parameter: value}
    figures_dir = kwargs.pop("figures_dir", None)
    accepted_or_named(lambda: SwarmReport(figures_dir, **kwargs), parameter, value)


@FUZZ
@given(parameter=st.sampled_from(["n_sources", "n_states", "seed"]), value=ANY)
def test_notebook_02_parameters(parameter, value):
    accepted_or_named(lambda: whole_number(parameter, value, 0 if parameter == "seed" else 1), parameter, value)


NB05 = dict(figures_dir="../build/figures", workers=2, kelly_smooth=["fig03", "fig08"], kelly_rough=["fig02", "fig09"],
            euler_h=[0.02, 0.01], rk4_h=[0.08, 0.04], ivp_rtol=1e-12, error_floor=1e-10,
            sphere_runs={"fig17": 2.5}, sphere_h=[0.04, 0.02], sphere_h_ref=1e-5, fine_h=[0.005], loop_h=[0.01],
            compiled_sphere=True)


@FUZZ
@given(parameter=st.sampled_from(sorted(NB05)),
       value=st.one_of(ANY, st.dictionaries(st.text(max_size=6), ANY, max_size=2)))
def test_notebook_05_parameters(parameter, value):
    accepted_or_named(lambda: integrators.check_parameters(**{**NB05, parameter: value}), parameter, value)


NB06 = dict(figures_dir="../build/figures", full_size=False, grid_n=None, workers=2, scheduler=None,
            sphere_compare="heun", near_radius=1.0, near_fraction=0.1, adaptive=True, compare_brute_force=True)


@FUZZ
@given(parameter=st.sampled_from(sorted(NB06)), value=ANY)
def test_notebook_06_parameters(parameter, value):
    accepted_or_named(lambda: maps.check_parameters(**{**NB06, parameter: value}), parameter, value)


@FUZZ
@given(parameter=st.sampled_from(["experiment", "figures_dir", "support_draws"]), value=ANY)
def test_notebook_08_parameters(parameter, value):
    kwargs = {"experiment": "fleet_orbit", "figures_dir": None, "support_draws": 0, parameter: value}
    accepted_or_named(lambda: check_fleet_parameters(**kwargs), parameter, value)


@FUZZ
@given(value=ANY)
def test_notebook_09_parameters(value):
    accepted_or_named(lambda: AttitudeReport(figures_dir=value), "figures_dir", value)


# --- papermill itself, on a sample ----------------------------------------------------------------------

# One notebook in `make test`; the other three, each a kernel's start and imports, in `make check`.
@pytest.mark.parametrize("notebook, parameters, message", [
    ("03_kelly_experiments.ipynb", ["-p", "experiment", "fig03", "-p", "h", "1e-9"],
     r"t_final / h = 300000000000 would need"),
    pytest.param("04_sphere_mvarp.ipynb", ["-p", "experiment", "fig15", "-p", "mu", "nan"],
                 r"parameter mu \(experiment fig15a\), column 'mu': 'nan' is not finite|mu .* not finite",
                 marks=pytest.mark.slow),
    pytest.param("06_maps.ipynb", ["-p", "grid_n", "0"], r"grid_n must be a whole number > 0, got 0",
                 marks=pytest.mark.slow),
    pytest.param("01_levine_swarm.ipynb", ["-p", "N", "-5"], r"N must be a whole number > 0, got -5",
                 marks=pytest.mark.slow),
])
def test_papermill_stops_in_the_first_cells_naming_the_parameter(tmp_path, notebook, parameters, message):
    out = tmp_path / notebook
    res = subprocess.run([sys.executable, "-m", "papermill", "--cwd", str(ROOT / "notebooks"), "--no-progress-bar",
                          str(ROOT / "notebooks" / notebook), str(out), "-p", "figures_dir", str(tmp_path),
                          *parameters], capture_output=True, text=True, timeout=300)
    assert res.returncode != 0
    assert "ValueError" in res.stderr and re.search(message, res.stderr), res.stderr[-2000:]
    cells = [c for c in json.loads(out.read_text())["cells"] if c["cell_type"] == "code"]
    failed = [k for k, c in enumerate(cells) if any(o.get("output_type") == "error" for o in c.get("outputs", []))]
    assert failed and failed[0] <= 3, failed      # parameters, injected parameters, set-up: the first cells
