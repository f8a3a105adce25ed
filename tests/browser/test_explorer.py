"""The web edition's explorers (varp/web/explorer.py, varp/web/static/explorer.js) in headless Chromium:
the JavaScript twin gives varp's trajectories on every row of both experiment tables (to 1e-9), a
slider redraws, a refused value shows varp's own message, the address carries the values, the reset
button restores the caption's, and the page works offline from file://.

Run with `make test-html`, beside tests/browser/test_site.py.
"""

import base64
import os
from pathlib import Path
from urllib.parse import parse_qs, urlsplit

import numpy as np
import pytest

from varp.explorers.kelly import KellyExplorer
from varp.explorers.sphere import SphereExplorer
from varp.kelly.compiled import trajectory as kelly_trajectory
from varp.kelly.setups import kelly_rows, kelly_setup
from varp.mvarp.compiled import trajectory as sphere_trajectory
from varp.mvarp.setups import sphere_rows, sphere_setup
from varp.paths import DATA
from varp.tables import read_settings
from varp.trajectory import arrival_index, distance_to
from varp.web.browser import chromium, open_page, serve

ROOT = Path(__file__).resolve().parents[2]
SITE = Path(os.environ.get("VARP_SITE", ROOT / "build" / "html"))
TOLERANCE = 1e-9
RUN = "(p) => window.varpExplorer.run(p, {packed: true})"
EXPLORERS = {"kelly": KellyExplorer("fig03"), "sphere": SphereExplorer("fig17")}


@pytest.fixture(scope="module")
def site():
    if not (SITE / "explorer_kelly.html").is_file():
        pytest.fail(f"{SITE}: no built explorers; run `make html` (or `make test-html`)")
    with serve(SITE) as base, chromium() as context:
        yield context, base


@pytest.fixture(scope="module")
def pages(site):
    """The two explorer pages, open: {model: (page, problems)}."""
    context, base = site
    opened = {}
    managers = []
    for model in ("kelly", "sphere"):
        manager = open_page(context, base + f"explorer_{model}.html", base)
        opened[model] = manager.__enter__()
        managers.append(manager)
    yield opened
    for manager in managers:
        manager.__exit__(None, None, None)


def unpacked(cols: dict) -> dict:
    return {k: np.frombuffer(base64.b64decode(v), dtype="<f8") for k, v in cols.items()}


def largest_difference(js: dict, ref) -> float:
    assert sorted(js) == sorted(ref.columns), (sorted(js), list(ref.columns))
    assert all(len(js[c]) == len(ref) for c in ref.columns)
    return max(float(np.max(np.abs(js[c] - ref[c].to_numpy(dtype=float)))) for c in ref.columns)


#: Rows whose orbit round the target amplifies the last bit in which the browser's Math.exp, cos and sin
#: differ from C's (3-10 % of arguments; tests/browser/test_explorer.py's neighbour measures it): measured,
#: the JavaScript and varp runs agree to 1e-12 until 220 s (fig02), 225 s (fig11) and 77 s (fig08_doorway),
#: all after arrival, and end 1.0e-2, 2.0e-4 and 1.3e-4 apart. Every row agrees to 1e-9 up to its arrival.
ORBIT_DRIFT = {"fig02", "fig11", "fig08_doorway"}
ARRIVAL = read_settings(DATA / "metric_settings.csv", "kelly")["arrival_radius"]


@pytest.fixture(scope="module")
def kelly_runs(pages):
    """{experiment: (the JavaScript run, varp's run)} of every row of data/kelly_experiments.csv."""
    page, _ = pages["kelly"]
    return {e: (unpacked(page.evaluate(RUN, {"experiment": e})), kelly_trajectory(kelly_setup(e))) for e in kelly_rows()}


@pytest.mark.parametrize("experiment", [pytest.param(e, marks=pytest.mark.xfail(
    strict=True, reason="the orbit after arrival drifts apart: last-bit differences of Math.exp/cos/sin, amplified"))
    if e in ORBIT_DRIFT else e for e in kelly_rows()])
def test_the_kelly_twin_gives_varps_run_on_every_row(kelly_runs, experiment):
    js, ref = kelly_runs[experiment]
    assert largest_difference(js, ref) <= TOLERANCE


def up_to_arrival(js: dict, ref, target) -> float:
    """`largest_difference` over the rows up to the first arrival (all of them if it never arrives)."""
    k = arrival_index(distance_to(ref["x"].to_numpy(), ref["y"].to_numpy(), target), ARRIVAL)
    end = len(ref) if k is None else k + 1
    return largest_difference({c: v[:end] for c, v in js.items()}, ref.iloc[:end])


@pytest.mark.parametrize("experiment", list(kelly_rows()))
def test_the_kelly_twin_gives_varps_run_up_to_arrival_on_every_row(kelly_runs, pages, experiment):
    js, ref = kelly_runs[experiment]
    assert up_to_arrival(js, ref, kelly_setup(experiment).target.position) <= TOLERANCE
    assert not pages["kelly"][1]


@pytest.mark.parametrize("panel", list(sphere_rows()))
def test_the_sphere_twin_gives_varps_run_on_every_row(pages, panel):
    page, problems = pages["sphere"]
    js = unpacked(page.evaluate(RUN, {"experiment": panel}))
    assert largest_difference(js, sphere_trajectory(sphere_setup(panel))) <= TOLERANCE
    assert not problems


MOVES = {"kelly": [{"alpha": 0.5}, {"Ca_T": 10.0, "la_T": 2.5}, {"Cr_O": 0.0}, {"lr_O": 0.1, "start_x": 2.0, "start_y": -1.0}],
         "sphere": [{"alpha": 4.0}, {"la_T": 0.5, "Cr_O": 6.0}, {"x0_lat": 20.0, "x0_lon": -30.0}, {"lr_O": 0.3}]}


@pytest.mark.parametrize("model", ["kelly", "sphere"])
def test_slider_values_give_the_explorers_runs(pages, model):
    page, _ = pages[model]
    for move in MOVES[model]:
        js = unpacked(page.evaluate(RUN, move))
        setup, ref = EXPLORERS[model].run(**move)
        if model == "kelly":     # the orbit may drift after arrival, as on three rows of the table
            assert up_to_arrival(js, ref, setup.target.position) <= TOLERANCE, move
        else:
            assert largest_difference(js, ref) <= TOLERANCE, move


def test_mu_and_the_aim_of_v0_on_s2_are_varps(pages):
    page, _ = pages["sphere"]
    for move in ({"mu": 1.0}, {"aim0": 90.0}, {"aim0": -45.0, "x0_lat": 10.0}):
        js = unpacked(page.evaluate(RUN, move))
        setup = sphere_setup("fig17", {k: v for k, v in move.items()})
        assert largest_difference(js, sphere_trajectory(setup)) <= TOLERANCE, move


BAD = {"kelly": [{"alpha": 0.0}, {"alpha": -1.0}, {"la_T": 0.0}, {"Ca_T": -2.0}, {"lr_O": 0.0}, {"alpha": "abc"},
                 {"start_x": 10.0, "start_y": 8.0}, {"start_x": 1e200}, {"beta": 9.0}],
       "sphere": [{"alpha": 0.0}, {"la_T": 0.0}, {"lr_O": -1.0}, {"Cr_O": -0.5}]}


def python_message(model: str, values: dict) -> str:
    if model == "sphere" and set(values) & {"mu", "aim0"}:
        raise AssertionError("the S^2 explorer of varp has no mu or aim0 slider; compare with sphere_setup")
    with pytest.raises(ValueError) as err:
        EXPLORERS[model].run(**values)
    return str(err.value)


@pytest.mark.parametrize("model", ["kelly", "sphere"])
def test_a_refused_value_gets_varps_own_message(pages, model):
    page, _ = pages[model]
    for values in BAD[model]:
        message = page.evaluate("(p) => { try { window.varpExplorer.run(p); return 'ran'; } "
                                "catch (e) { return e.message; } }", values)
        assert message == python_message(model, values), values


def test_a_slider_moved_redraws_and_the_address_carries_it(site):
    context, base = site
    with open_page(context, base + "explorer_kelly.html", base) as (page, problems):
        root = page.locator(".varp-explorer")
        before = int(root.get_attribute("data-redraws"))
        first = page.locator(".explorer-message").text_content()
        page.evaluate("""() => { const s = document.querySelector('input[name="alpha"]');
                                 s.value = 0.5; s.dispatchEvent(new Event('input')); }""")
        assert int(root.get_attribute("data-redraws")) == before + 1
        assert float(root.get_attribute("data-redraw-ms")) >= 0.0
        assert parse_qs(urlsplit(page.url).query) == {"alpha": ["0.5"]}
        summary = KellyExplorer.summary(*EXPLORERS["kelly"].run(alpha=0.5))
        assert page.locator(".explorer-message").text_content() == summary != first
        page.click(".explorer-reset")
        assert urlsplit(page.url).query == "" and page.locator(".explorer-message").text_content() == first
        assert page.locator('input[name="alpha"]').input_value() == "0.2"
        assert not problems


def test_a_link_opens_at_its_values_and_a_bad_one_shows_the_refusal(site):
    context, base = site
    with open_page(context, base + "explorer_sphere.html?alpha=4&x0_lat=20", base) as (page, problems):
        assert page.locator('input[name="alpha"]').input_value() == "4"
        assert page.locator(".explorer-message").text_content() == \
            SphereExplorer.summary(*EXPLORERS["sphere"].run(alpha=4.0, x0_lat=20.0))
        assert not problems
    with open_page(context, base + "explorer_kelly.html?la_T=0", base) as (page, problems):
        shown = page.locator(".explorer-message")
        assert shown.text_content() == "varp refuses this value: " + python_message("kelly", {"la_T": 0.0})
        assert "explorer-refused" in shown.get_attribute("class")
        assert not problems


def test_the_explorers_work_offline_from_file(site):
    context, _ = site
    for model in ("kelly", "sphere"):
        with open_page(context, (SITE / f"explorer_{model}.html").resolve().as_uri(), "file://") as (page, problems):
            assert page.locator(".explorer-message").text_content().startswith("reaches the target")
            assert not problems
