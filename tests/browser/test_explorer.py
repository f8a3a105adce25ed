"""The web edition's explorers (varp/web/explorer.py, varp/web/static/explorer.js) in headless Chromium:
the JavaScript twin gives varp's trajectories on every row of both experiment tables (to 1e-9, whole runs), a
slider redraws, a refused value shows varp's own message, the address carries the values, the reset
button restores the caption's, and the page works offline from file://.

Run with `make test-html`, beside tests/browser/test_site.py.
"""

import base64
from pathlib import Path
from urllib.parse import parse_qs, urlsplit

import numpy as np
import pytest

from varp.explorers.kelly import KellyExplorer
from varp.explorers.sphere import SphereExplorer
from varp import elementary
from varp.kelly.compiled import trajectory as kelly_trajectory
from varp.kelly.setups import kelly_rows, kelly_setup
from varp.mvarp.compiled import trajectory as sphere_trajectory
from varp.mvarp.setups import sphere_rows, sphere_setup
from varp.web.browser import SITE, open_page

ROOT = Path(__file__).resolve().parents[2]
TOLERANCE = 1e-9
RUN = "(p) => window.varpExplorer.run(p, {packed: true})"
MOVE_ALPHA = """() => { const s = document.querySelector('input[name="alpha"]'); s.value = 0.5;
                        s.dispatchEvent(new Event('input')); }"""
# how many pixels of the canvas are drawn (not transparent)
PIXELS = """() => { const c = document.querySelector('.varp-explorer canvas');
  const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data; let n = 0;
  for (let k = 3; k < d.length; k += 4) { if (d[k] > 0) { n++; } } return n; }"""
EXPLORERS = {"kelly": KellyExplorer("fig03"), "sphere": SphereExplorer("fig17")}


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


def same_bits(a, b) -> bool:
    """Equal to the bit, any NaN equal to any NaN (C's inf - inf has the sign bit set, JavaScript's
    NaN comes back without it)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return a.shape == b.shape and bool(np.all((a.view(np.int64) == b.view(np.int64)) | (np.isnan(a) & np.isnan(b))))


def largest_difference(js: dict, ref) -> float:
    assert sorted(js) == sorted(ref.columns), (sorted(js), list(ref.columns))
    assert all(len(js[c]) == len(ref) for c in ref.columns)
    return max(float(np.max(np.abs(js[c] - ref[c].to_numpy(dtype=float)))) for c in ref.columns)


@pytest.fixture(scope="module")
def kelly_runs(pages):
    """{experiment: (the JavaScript run, varp's run)} of every row of data/kelly_experiments.csv."""
    page, _ = pages["kelly"]
    return {e: (unpacked(page.evaluate(RUN, {"experiment": e})), kelly_trajectory(kelly_setup(e))) for e in kelly_rows()}


@pytest.mark.parametrize("experiment", list(kelly_rows()))
def test_the_kelly_twin_gives_varps_run_on_every_row(kelly_runs, pages, experiment):
    """The whole run, the orbit after arrival included (Figs 2, 11 and the doorway's orbit amplifies a
    last-bit difference of exp, sin or cos into another orbit: varp.elementary is why they agree)."""
    js, ref = kelly_runs[experiment]
    assert largest_difference(js, ref) <= TOLERANCE
    assert all(same_bits(js[c], ref[c]) for c in ref.columns)       # in fact to the bit, theta's wrap too
    assert not pages["kelly"][1]


# arguments of exp, sin and cos at every scale, and the edges of their domains
ARGUMENTS = np.concatenate([
    np.random.default_rng(27).uniform(-1.0, 1.0, 4000) * 10.0 ** np.random.default_rng(28).uniform(-8, 7, 4000),
    np.random.default_rng(29).uniform(-746.0, 710.0, 2000),
    [0.0, -0.0, 1e-300, -5e-324, 709.782712893384, 709.7827128933841, -745.1332191019412, -745.1332191019411,
     -708.5, -740.0, 2.0 ** 22, -(2.0 ** 22), 1e15, -1e300, np.pi / 4, np.pi / 2, np.pi, 1e22,
     np.inf, -np.inf, np.nan]])
ELEMENTARY = """(xs) => { const E = window.varpExplorer.elementary, out = {};
  for (const f of ["exp", "sin", "cos"]) { out[f] = xs.map(E[f]); }
  out.cos_sin = xs.map(E.cos_sin); return out; }"""
CONSTANTS = """() => Object.fromEntries(Object.entries(window.varpExplorer.elementary.constants)
  .map(([k, v]) => [k, ArrayBuffer.isView(v) ? Array.from(v) : v]))"""


def test_the_twins_of_exp_sin_cos_and_their_constants_are_varp_elementarys_bit_for_bit(pages):
    page, _ = pages["kelly"]
    js = page.evaluate(ELEMENTARY, [float(x) for x in ARGUMENTS])
    for name in ("exp", "sin", "cos"):
        ours = np.array([getattr(elementary, name)(float(x)) for x in ARGUMENTS])
        assert same_bits(js[name], ours), name
    assert same_bits(js["cos_sin"], [elementary.cos_sin(float(x)) for x in ARGUMENTS])
    constants = page.evaluate(CONSTANTS)
    for name, value in constants.items():
        assert value == (list(getattr(elementary, name)) if isinstance(value, list) else getattr(elementary, name)), name
    assert set(constants) == {n for n in vars(elementary) if n.isupper()}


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
        assert largest_difference(js, ref) <= TOLERANCE, move


def test_mu_and_the_aim_of_v0_on_s2_are_varps(pages):
    page, _ = pages["sphere"]
    for move in ({"mu": 1.0}, {"aim0": 90.0}, {"aim0": -45.0, "x0_lat": 10.0}):
        js = unpacked(page.evaluate(RUN, move))
        setup = sphere_setup("fig17", {k: v for k, v in move.items()})
        assert largest_difference(js, sphere_trajectory(setup)) <= TOLERANCE, move


BAD = {"kelly": [{"alpha": 0.0}, {"alpha": -1.0}, {"la_T": 0.0}, {"Ca_T": -2.0}, {"lr_O": 0.0}, {"alpha": "abc"},
                 {"alpha": "0x10"}, {"alpha": float("inf")}, {"start_x": 10.0, "start_y": 8.0}, {"start_x": 1e200},
                 {"Ca_T": 1e99, "la_T": 1e-5}, {"beta": 9.0}],
       "sphere": [{"alpha": 0.0}, {"la_T": 0.0}, {"lr_O": -1.0}, {"Cr_O": -0.5},
                  {"x0_lon": -135.0}, {"x0_lon": 45.0}, {"x0_lon": 22.5}, {"Cr_O": 10.0, "lr_O": 0.01},
                  {"Ca_T": 1e99, "la_T": 0.05}]}


def python_message(model: str, values: dict) -> str:
    """varp's message for `values`, from its explorer (the path of data/ as the page writes it)."""
    with pytest.raises(ValueError) as err:
        EXPLORERS[model].run(**values)
    return str(err.value).replace(str(ROOT) + "/", "")


REFUSED = "(p) => { try { window.varpExplorer.run(p); return 'ran'; } catch (e) { return e.message; } }"


@pytest.mark.parametrize("model", ["kelly", "sphere"])
def test_a_refused_value_gets_varps_own_message(pages, model):
    page, _ = pages[model]
    for values in BAD[model]:
        shown = {k: (None if v == float("inf") else v) for k, v in values.items()}   # JSON has no inf
        if None in shown.values():
            message = page.evaluate("(p) => { try { window.varpExplorer.run(Object.fromEntries(Object.entries(p)"
                                    ".map(([k, v]) => [k, v === null ? Infinity : v]))); return 'ran'; } "
                                    "catch (e) { return e.message; } }", shown)
        else:
            message = page.evaluate(REFUSED, shown)
        assert message == python_message(model, values), values


def test_mu_on_s2_is_refused_as_varp_refuses_it(pages):
    page, _ = pages["sphere"]
    with pytest.raises(ValueError) as err:
        sphere_setup("fig17", {"mu": 300.0})
    assert page.evaluate(REFUSED, {"mu": 300.0}) == str(err.value)


def test_a_slider_moved_redraws_and_the_address_carries_it(site):
    context, base = site
    with open_page(context, base + "explorer_kelly.html", base) as (page, problems):
        root = page.locator(".varp-explorer")
        before = int(root.get_attribute("data-redraws"))
        first = page.locator(".explorer-message").text_content()
        pixels = page.evaluate(PIXELS)
        page.evaluate(MOVE_ALPHA)
        assert int(root.get_attribute("data-redraws")) == before + 1
        assert page.evaluate(PIXELS) != pixels and page.evaluate(PIXELS) > 0     # the canvas was drawn again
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
    for query, values in (("la_T=0", {"la_T": 0.0}), ("alpah=0.5", {"alpah": 0.5}), ("alpha=0x10", {"alpha": "0x10"}),
                          ("alpha=1e400", {"alpha": float("inf")})):
        with open_page(context, base + "explorer_kelly.html?" + query, base) as (page, problems):
            shown = page.locator(".explorer-message")
            assert shown.text_content() == ("varp refuses this value: " + python_message("kelly", values)
                                            + " (the plot shows the caption's values)"), query
            assert "explorer-refused" in shown.get_attribute("class")
            assert page.evaluate(PIXELS) > 0                        # not a blank plot
            assert urlsplit(page.url).query == query                # the link is kept as it was given
            assert not problems


def test_the_explorers_work_offline_from_file(site):
    context, _ = site
    for model in ("kelly", "sphere"):
        with open_page(context, (SITE / f"explorer_{model}.html").resolve().as_uri(), "file://") as (page, problems):
            assert page.locator(".explorer-message").text_content().startswith("reaches the target")
            page.evaluate(MOVE_ALPHA)
            assert page.locator(".explorer-message").text_content() == \
                type(EXPLORERS[model]).summary(*EXPLORERS[model].run(alpha=0.5))
            assert not problems
