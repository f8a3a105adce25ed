"""The explorers of notebooks 03 and 04 (`varp.explorers`): a slider's redraw draws varp's own run of
the new values, and a value varp refuses is shown as varp's message, not raised at the reader.

Short runs (fixed at the start, as a teacher could) keep the reference model's runs fast.
"""

import html
import re

import numpy as np
import pytest

from varp.explorers import KellyExplorer, Panel, SphereExplorer, explore, interactive
from varp.kelly.setups import kelly_setup
from varp.mvarp.metrics import distance_to
from varp.mvarp.setups import sphere_setup


@pytest.fixture(scope="module")
def kelly():
    return KellyExplorer("fig03", t_final=60.0)


@pytest.fixture(scope="module")
def sphere():
    return SphereExplorer("fig17", steps=300)


def test_a_kelly_slider_redraws_the_run_of_varps_simulate(kelly):
    kelly.draw()
    before = kelly.canvas.path.get_xydata().copy()
    kelly.draw(alpha=0.7, la_T=8.0)
    c = kelly.canvas
    after = c.path.get_xydata()
    assert after.shape == before.shape and not np.allclose(after, before)
    run = kelly_setup("fig03", {"t_final": 60.0, "alpha": 0.7, "la_T": 8.0}).simulate()   # the model
    np.testing.assert_allclose(after, run[["x", "y"]].to_numpy(), rtol=0, atol=1e-12)
    np.testing.assert_allclose(c.FR.get_ydata(), run["FR"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(c.FL.get_ydata(), run["FL"], rtol=0, atol=1e-12)
    assert "alpha = 0.7, la_T = 8" in c.title.get_text()


def test_the_kelly_repulsion_and_start_sliders_reach_the_obstacles_and_the_start(kelly):
    setup, _ = kelly.run(Cr_O=1.5, lr_O=2.0, start_x=3.0, start_y=-1.0)
    assert [(o.Cr, o.lr) for o in setup.obstacles] == [(1.5, 2.0)]
    assert setup.start == (3.0, -1.0)
    kelly.draw(lr_O=2.0, start_x=3.0, start_y=-1.0)
    assert kelly.canvas.start.get_xydata().tolist() == [[3.0, -1.0]]
    assert [c.get_radius() for c in kelly.canvas.ranges] == [2.0]


def test_a_sphere_slider_redraws_the_run_of_varps_simulate(sphere):
    sphere.draw()
    before = sphere.canvas.to_target.get_ydata().copy()
    sphere.draw(alpha=1.0, Cr_O=0.5)
    setup, _ = sphere.last
    after = sphere.canvas.to_target.get_ydata()
    assert not np.allclose(after, before)
    run = sphere_setup("fig17", {"steps": 300, "alpha": 1.0, "Cr_O": "0.5"}).simulate()   # the model
    assert setup.alpha == 1.0 and [o.Cr for o in setup.obstacles] == [0.5]
    np.testing.assert_allclose(after, distance_to(run, setup.target.position), rtol=0, atol=1e-9)
    # The path on the near side is the model's positions, projected.
    x = run[["x1", "x2", "x3"]].to_numpy()
    frame = sphere.canvas.frame(setup)
    shown = sphere.canvas.path.get_xydata()
    near = (x @ frame[2]) >= 0
    np.testing.assert_allclose(shown[near], (x @ frame[:2].T)[near], rtol=0, atol=1e-9)


def test_the_start_sliders_move_the_sphere_start(sphere):
    setup, _ = sphere.run(x0_lat=10.0, x0_lon=-20.0)
    lat = np.degrees(np.arcsin(setup.x0[2]))
    lon = np.degrees(np.arctan2(setup.x0[1], setup.x0[0]))
    assert (round(lat, 9), round(lon, 9)) == (10.0, -20.0)


@pytest.mark.parametrize("make, bad, message", [
    (lambda: KellyExplorer("fig03", t_final=20.0), {"la_T": 0.0},
     "la_T (ℓ_a, the target's attractive range, m) must be > 0, got 0.0"),
    (lambda: KellyExplorer("fig03", t_final=20.0), {"start_x": 10.0, "start_y": 8.0}, "obstacle"),
    (lambda: SphereExplorer("fig17", steps=100), {"lr_O": -0.1}, "lr_O (ℓ_r, the repulsive range, rad) must be > 0"),
    (lambda: SphereExplorer("fig17", steps=100), {"x0_lat": 0.0, "x0_lon": 45.0}, "target"),
])
def test_a_value_varp_refuses_is_its_message_in_the_panel_and_the_figure_stays(make, bad, message):
    explorer = make()
    with pytest.raises(ValueError, match=re.escape(message)):
        explorer.run(**bad)                      # varp's ValueError, from the API
    panel = Panel(explorer)                      # headless: ipywidgets without a frontend
    image = bytes(panel.image.value)
    assert image[:4] == b"\x89PNG" and "reach the target" in panel.message.value
    assert panel.update(**bad) is False          # no exception reaches the reader
    assert "not run" in panel.message.value and html.escape(message) in panel.message.value
    assert bytes(panel.image.value) == image and panel.values == {}
    name = next(iter(panel.controls))
    panel.controls[name].value = panel.controls[name].value * 1.5   # a slider moved by hand redraws
    assert bytes(panel.image.value) != image and panel.values == {name: panel.controls[name].value}


def test_an_unknown_slider_is_named():
    with pytest.raises(ValueError, match="'beta' is not a slider of the explorer; sliders: alpha, Ca"):
        KellyExplorer("fig03", t_final=1.0).run(beta=1.0)


def test_the_rows_defaults_are_inside_the_sliders_ranges():
    for explorer in (KellyExplorer("fig03"), SphereExplorer("fig17")):
        for s in explorer.sliders:
            assert s.low <= explorer.defaults[s.name] <= s.high, s.name


def test_without_a_frontend_the_explorer_shows_its_first_figure_and_no_widget(monkeypatch, capsys):
    monkeypatch.delenv("VARP_BATCH", raising=False)
    assert interactive() is False                 # no kernel here
    assert explore(KellyExplorer("fig03", t_final=20.0)) is None
    out = capsys.readouterr().out
    assert "does not reach the target" in out and ".figure(...) returns the Figure" in out   # not Figure(1100x440)
    monkeypatch.setenv("VARP_BATCH", "1")
    assert interactive() is False


def test_explorers_in_a_script_return_the_figure_and_show_says_how(capsys):
    """Outside a notebook `show` cannot draw inline: it prints the summary and points to `figure`,
    which returns the Figure at the given values (its title says them)."""
    import matplotlib.figure

    from varp.explorers.kelly import KellyExplorer
    from varp.explorers.panel import in_notebook
    assert not in_notebook()
    explorer = KellyExplorer("fig03")
    explorer.show(alpha=0.4)
    out = capsys.readouterr().out
    assert "reaches the target" in out and ".figure(...) returns the Figure" in out
    fig = explorer.figure(alpha=0.4)
    assert isinstance(fig, matplotlib.figure.Figure)
    assert any("alpha = 0.4" in t.get_text() for t in fig.texts + [a.title for a in fig.axes]) or \
        "alpha = 0.4" in (fig._suptitle.get_text() if fig._suptitle else "")


def test_the_sliders_are_named_as_the_papermill_parameters():
    """A slider and the notebook's parameter (a column of the table) have one name."""
    from varp.kelly.setups import KELLY_SCHEMA
    from varp.mvarp.setups import SPHERE_SCHEMA

    kelly = KellyExplorer("fig03", t_final=20.0)
    assert [s.name for s in kelly.sliders] == ["alpha", "Ca_T", "la_T", "Cr_O", "lr_O", "start_x", "start_y"]
    assert [s.name for s in KellyExplorer("fig02", t_final=20.0).sliders][3:5] == ["Cr_T", "lr_T"]   # no obstacle
    sphere = SphereExplorer("fig17", steps=100)
    assert [s.name for s in sphere.sliders] == ["alpha", "Ca_T", "la_T", "Cr_O", "lr_O", "x0_lat", "x0_lon"]
    assert {s.name for s in kelly.sliders} <= set(KELLY_SCHEMA)
    assert {s.name for s in sphere.sliders} <= set(SPHERE_SCHEMA)
