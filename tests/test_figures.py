"""The figures read as their captions do: a header in the paper's symbols with our choices marked and
every claim's verdict, the orbit magnified, theta in [0, 2 pi) up to arrival, the fans on one axis, a
variant over its base, every line of a sphere inside its outline, one colour scale per figure (and for
Figs 17-19), the potential's colours centred on its far field."""

import io as _io
import math

import numpy as np
import pytest

from varp.figures import PIT_CMAP, POTENTIAL_CMAP, potential_scale, symbols
from varp.saving import DPI, save_paper_figure, settle_layout
from varp.kelly.compiled import trajectory
from varp.kelly.figures import kelly_figure
from varp.kelly.metrics import plot_extent
from varp.kelly.report import KellyReport, caption_parameters
from varp.kelly.setups import kelly_rows, kelly_setup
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


def _header_text(fig) -> str:
    return "\n".join(t.get_text() for t in fig.subfigs[0].texts)


def test_kelly_header_carries_the_caption_in_symbols_and_marks_our_choices(fig02):
    text = _header_text(fig02[3])
    for symbol in (r"$\alpha$ = 0.2", r"$C_a^T$ = 4", r"$\ell_a^T$ = 5", r"$t_f$ = 300 s"):
        assert symbol in text
    assert "target (12, 12)†" in text and "the paper does not state it" in text
    assert "theta0" not in text and "deg" not in text


def test_kelly_header_gives_each_claims_verdict_and_measured_value():
    report = KellyReport("fig07", figures_dir=None)
    fig = report.show("fig07")
    text = _header_text(fig)
    table = report.claims_table("fig07")
    assert "claims: 1 of 3 hold, 2 fail; 2 by construction" in text
    for r in table.itertuples():
        assert f"{r.verdict}:" in text
    assert "✗ fails: (implied, as in Fig 6) reaches the target by t_f. Measured: min target distance = 10.1" in text
    assert len(fig.verdicts) == len(table) and fig.verdicts[1].startswith("fig07: fails: (implied")


def test_kelly_orbit_is_magnified(fig02):
    setup, run, arrival, fig = fig02
    zoom = next(ax for ax in fig.axes if "magnified" in ax.get_title())
    x0, x1 = zoom.get_xlim()
    after = run["t"].to_numpy() >= arrival
    assert x1 - x0 < 1.5                                 # the plan view spans 16 m
    assert np.all((run["x"].to_numpy()[after] >= x0) & (run["x"].to_numpy()[after] <= x1))


def test_kelly_theta_is_wrapped_up_to_arrival_and_the_turns_after_it_counted(fig02):
    setup, run, arrival, fig = fig02
    theta_axes = [ax for ax in fig.axes if ax.get_ylabel() == "θ (rad)"]
    assert len(theta_axes) == 2                          # the run and the 10 s window
    t, th = (np.asarray(v, dtype=float) for v in theta_axes[0].get_lines()[0].get_data())
    shown = np.isfinite(th)
    assert np.all((th[shown] >= 0) & (th[shown] < 2 * math.pi))
    assert not np.any(shown & (t > arrival))            # after arrival: counted, not drawn
    assert theta_axes[0].get_ylim() == (0, 2 * math.pi)
    assert [tick.get_text() for tick in theta_axes[0].get_yticklabels()] == ["0", "π/2", "π", "3π/2", "2π"]
    assert any("turns" in text.get_text() for text in theta_axes[0].texts)


def test_a_variant_overlays_its_base_and_draws_switched_off_obstacles_hollow():
    report = KellyReport("fig10_nowall", figures_dir=None)
    fig = report.show("fig10_nowall")
    plan = fig.axes[0]
    labels = [line.get_label() for line in plan.get_lines()]
    assert "Fig 10, for comparison" in labels
    hollow = [line for line in plan.get_lines() if line.get_label() == "obstacle switched off ($C_r^O$ = 0)"]
    assert hollow and hollow[0].get_markerfacecolor() == "none"
    names = [t.get_text() for t in plan.texts]
    assert names == []                                   # eleven wall sources: no names
    doorway = KellyReport("fig08_doorway", figures_dir=None).show("fig08_doorway")
    assert [t.get_text() for t in doorway.axes[0].texts] == ["O1", "O4"]


def test_fan_thrusts_share_one_axis(fig02):
    thrust_axes = [ax for ax in fig02[3].axes if ax.get_ylabel() == "fan thrust (N)"]
    assert len(thrust_axes) == 2
    labels = [line.get_label() for line in thrust_axes[0].get_lines()]
    assert "$F_R$" in labels and "$F_L$" in labels


def test_symbols_and_potential_colours():
    assert symbols("barrier, lower repulsive range l_r = 1") == r"barrier, lower repulsive range $\ell_r$ = 1"
    cmap, norm = potential_scale([-3.0, -1.0, 0.0, 2.0], centre=0.0)
    assert cmap is POTENTIAL_CMAP and math.isclose(norm(0.0), 0.5)
    cmap, norm = potential_scale([-3.0, -1.0, -0.01], centre=0.0)
    assert cmap is PIT_CMAP and norm(-3.0) == 0.0 and norm(0.0) == 1.0   # all pit: no brown at all


def test_sphere_lines_stay_inside_the_outline_and_titles_tell_figures_apart():
    report = SphereReport(experiment="fig17 fig18 fig19", figures_dir=None)
    titles = {}
    for figure in ("fig18", "fig19"):
        fig = report.show(figure)
        spheres = [ax for ax in fig.axes if not ax.axison and ax.get_label() != "<colorbar>"]
        for sphere in spheres:
            for line in sphere.get_lines():
                x, y = (np.asarray(v, dtype=float) for v in line.get_data())
                r = np.hypot(x, y)
                assert np.all(r[np.isfinite(r)] <= 1.0 + 1e-9), line.get_label()
        titles[figure] = [s.get_title(loc="left") for s in spheres]
        assert sum(ax.get_label() == "<colorbar>" for ax in fig.axes) == 1     # one scale per figure
    assert len(titles["fig18"]) == 2 and titles["fig18"][1].startswith("for comparison: Fig 17")
    assert "one obstacle" in titles["fig18"][0] and "two obstacles" in titles["fig19"][0]


def test_figures_17_to_19_share_one_colour_scale():
    report = SphereReport(experiment="fig17 fig18 fig19", figures_dir=None)
    ranges = set()
    for figure in ("fig17", "fig18", "fig19"):
        bar = next(ax for ax in report.show(figure).axes if ax.get_label() == "<colorbar>")
        ranges.add(tuple(round(v, 9) for v in bar.get_xlim()))
    assert len(ranges) == 1


def test_a_settled_layout_is_frozen_and_draws_as_its_second_pass(tmp_path):
    """settle_layout runs the constrained layout twice and freezes it: a later save draws what an
    unfrozen figure draws after two passes (to the 1e-7 of the page it rounds to), and does not move
    anything again."""
    setup = kelly_setup("fig08")
    run = trajectory(setup)

    def figure():
        return kelly_figure(run, setup, "Fig 8", plot_extent(setup, run), None, "")

    unfrozen = figure()
    unfrozen.set_dpi(DPI)                          # the layout's text extents at the PNG's dpi
    engine = unfrozen.get_layout_engine()
    engine.execute(unfrozen)                       # the first pass; the save runs the second
    unfrozen.savefig(_io.BytesIO(), format="png", dpi=DPI, metadata={"Software": None})
    reference = [ax.get_position().bounds for ax in unfrozen.axes]
    frozen = figure()
    settle_layout(frozen)
    assert type(frozen.get_layout_engine()).__name__ == "PlaceHolderLayoutEngine"
    frozen.savefig(_io.BytesIO(), format="png", dpi=DPI, metadata={"Software": None})
    assert np.allclose([ax.get_position().bounds for ax in frozen.axes], reference, rtol=0, atol=1e-6)
    positions = [ax.get_position().bounds for ax in frozen.axes]
    frozen.savefig(_io.BytesIO(), format="png", dpi=DPI)
    assert [ax.get_position().bounds for ax in frozen.axes] == positions   # a draw moves nothing
    settle_layout(frozen)                          # frozen already: nothing to do
    assert save_paper_figure(frozen, tmp_path, "f").exists() and (tmp_path / "f.pdf").exists()


def test_figure_15s_insets_share_one_zoom_and_its_header_says_which():
    fig = SphereReport(experiment="fig15", figures_dir=None).show("fig15")
    insets = [inset for ax in fig.axes for inset in ax.child_axes]     # the orbit insets of the spheres
    spans = {round(ax.get_xlim()[1] - ax.get_xlim()[0], 9) for ax in insets}
    assert len(insets) == 3 and len(spans) == 1          # (a)-(c) orbit the target; (d) wanders
    assert "one zoom for every panel" in _header_text(fig)


def test_fleet_robots_have_a_colour_each_and_the_swarm_a_colour_per_regime():
    from varp.fleets.figures import robot_style
    from varp.swarm.figures import REGIME_COLOUR
    styles = {tuple(robot_style(i).items()) for i in range(20)}
    assert len(styles) == 20                              # twenty robots, twenty colour-and-line pairs
    assert "#F0E442" not in {robot_style(i)["color"] for i in range(20)}     # no pale yellow on white
    assert len(set(REGIME_COLOUR.values())) == len(REGIME_COLOUR)


def test_a_settled_layout_is_rounded_so_the_pdf_is_the_same_every_run():
    """Constrained layout can place a panel 1e-13 of the page apart from one run to the next (its sums
    follow memory addresses); settle_layout rounds every box to 1e-7 so that the PDF's coordinates,
    which keep ten decimals, are the same bytes every run."""
    setup = kelly_setup("fig09")
    run = trajectory(setup)
    fig = kelly_figure(run, setup, "Fig 9", plot_extent(setup, run), None, "")
    settle_layout(fig)
    boxes = [ax.get_position(original=True).bounds for ax in fig.axes]
    boxes += [tuple(sf.bbox_relative.bounds) for sf in fig.subfigs]
    assert all(abs(v * 1e7 - round(v * 1e7)) < 1e-6 for box in boxes for v in box)
