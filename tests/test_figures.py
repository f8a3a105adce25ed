"""The figures read as their captions do: titles in the paper's symbols with our choices marked, the
orbit magnified, theta unwrapped where wrapping would fill the panel, every line of a sphere inside
its outline, the potential's colours centred on its far field."""

import io as _io
import math

import numpy as np
import pytest

from varp.figures import PIT_CMAP, POTENTIAL_CMAP, potential_scale, symbols
from varp.io import DPI, save_paper_figure, settle_layout
from varp.kelly.compiled import trajectory
from varp.kelly.figures import kelly_figure
from varp.kelly.metrics import plot_extent
from varp.kelly.report import caption_parameters
from varp.kelly.setups import kelly_rows, kelly_setup
from varp.mvarp.figures import sphere_figure
from varp.mvarp.report import SphereReport


@pytest.fixture(scope="module")
def fig02():
    setup = kelly_setup("fig02")
    run = trajectory(setup)
    q = setup.target.position
    d = np.hypot(run["x"] - q[0], run["y"] - q[1]).to_numpy()
    arrival = float(run["t"].to_numpy()[np.argmax(d < 0.5)])
    return setup, run, arrival, kelly_figure(run, setup, "Fig 2", plot_extent(setup, run), arrival,
                                             caption_parameters(kelly_rows()["fig02"]))


def test_kelly_title_carries_the_caption_in_symbols_and_marks_our_choices(fig02):
    title = fig02[3]._suptitle.get_text()
    for symbol in (r"$\alpha$ = 0.2", r"$C_a^T$ = 4", r"$\ell_a^T$ = 5", r"$t_f$ = 300 s"):
        assert symbol in title
    assert "target (12, 12)†" in title and "the paper does not state it" in title
    assert "theta0" not in title and "deg" not in title


def test_kelly_orbit_is_magnified(fig02):
    setup, run, arrival, fig = fig02
    zoom = next(ax for ax in fig.axes if "magnified" in ax.get_title())
    x0, x1 = zoom.get_xlim()
    after = run["t"].to_numpy() >= arrival
    assert x1 - x0 < 1.5                                 # the plan view spans 16 m
    assert np.all((run["x"].to_numpy()[after] >= x0) & (run["x"].to_numpy()[after] <= x1))


def test_kelly_theta_is_unwrapped_when_it_wraps_often(fig02):
    setup, run, arrival, fig = fig02
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert "θ unwrapped (rad)" in labels                 # the full run: it circles the target
    assert "θ (rad), in [0, 2π)" in labels               # the 10 s window after arrival


def test_symbols_and_potential_colours():
    assert symbols("barrier, lower repulsive range l_r = 1") == r"barrier, lower repulsive range $\ell_r$ = 1"
    cmap, norm = potential_scale([-3.0, -1.0, 0.0, 2.0], centre=0.0)
    assert cmap is POTENTIAL_CMAP and math.isclose(norm(0.0), 0.5)
    cmap, norm = potential_scale([-3.0, -1.0, -0.01], centre=0.0)
    assert cmap is PIT_CMAP and norm(-3.0) == 0.0 and norm(0.0) == 1.0   # all pit: no brown at all


def test_sphere_lines_stay_inside_the_outline_and_titles_tell_figures_apart():
    report = SphereReport(experiment="fig18 fig19", figures_dir=None)
    titles = {}
    for figure in ("fig18", "fig19"):
        panel = report.panels_of(figure)[0]
        fig = sphere_figure([(report.run(panel), report.setup(panel), report._panel_title(panel))],
                            figure, 0.1)
        sphere = fig.axes[0]
        for line in sphere.get_lines():
            x, y = (np.asarray(v, dtype=float) for v in line.get_data())
            r = np.hypot(x, y)
            assert np.all(r[np.isfinite(r)] <= 1.0 + 1e-9), line.get_label()
        titles[figure] = sphere.get_title()
        assert any(ax.get_label() == "<colorbar>" for ax in fig.axes)
    assert "$C_r^T$ = 0.1" in titles["fig18"] and titles["fig18"] != titles["fig19"]
    assert "two obstacles" in titles["fig19"] and "one obstacle" in titles["fig18"]


def test_a_settled_layout_is_frozen_and_draws_as_its_second_pass(tmp_path):
    """settle_layout runs the constrained layout twice and freezes it: a later save draws what an
    unfrozen figure draws after two passes, and does not move anything again."""
    setup = kelly_setup("fig08")
    run = trajectory(setup)

    def figure():
        return kelly_figure(run, setup, "Fig 8", plot_extent(setup, run), None, "")

    unfrozen = figure()
    engine = unfrozen.get_layout_engine()
    engine.execute(unfrozen)                       # the first pass; the save runs the second
    reference = _io.BytesIO()
    unfrozen.savefig(reference, format="png", dpi=DPI, metadata={"Software": None})
    frozen = figure()
    settle_layout(frozen)
    assert type(frozen.get_layout_engine()).__name__ == "PlaceHolderLayoutEngine"
    again = _io.BytesIO()
    frozen.savefig(again, format="png", dpi=DPI, metadata={"Software": None})
    assert again.getvalue() == reference.getvalue()
    positions = [ax.get_position().bounds for ax in frozen.axes]
    frozen.savefig(_io.BytesIO(), format="png", dpi=DPI)
    assert [ax.get_position().bounds for ax in frozen.axes] == positions   # a draw moves nothing
    settle_layout(frozen)                          # frozen already: nothing to do
    assert save_paper_figure(frozen, tmp_path, "f").exists() and (tmp_path / "f.pdf").exists()
