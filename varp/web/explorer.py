"""The web edition's explorers (issue 27): Fig 3's Kelly robot and Fig 17's S^2 scene, re-run in the
browser when a slider moves (`static/explorer.js`, a JavaScript twin of varp's compiled loops, pinned
to them by tests/browser/test_explorer.py on every row of both experiment tables).

This module writes what the pages need: every row of the table as varp's set-up builds it (sources,
start, robot; `kelly_rows` / `sphere_rows`), the sliders of `varp.explorers` (names, ranges, and the
words and check of each, so that a refused value gets varp's message), and the page's text.

>>> spec = explorer_spec("kelly")
>>> spec["experiment"], spec["rows"]["fig03"]["sliders"], len(spec["rows"]) == len(kelly_rows())
('fig03', ['alpha', 'Ca_T', 'la_T', 'Cr_O', 'lr_O', 'start_x', 'start_y'], True)
"""

from __future__ import annotations

import html
import json

from ..checks import finite_real, nonnegative, positive
from ..explorers import kelly as kelly_explorer
from ..explorers import sphere as sphere_explorer
from ..explorers.panel import Slider
from ..kelly.setups import kelly_rows, kelly_setup
from ..mvarp.setups import sphere_rows, sphere_setup

CHECK_NAMES = {finite_real: "finite_real", positive: "positive", nonnegative: "nonnegative"}
#: The sliders the S^2 page adds to the explorer's: the friction mu (section 4's, which the paper never
#: gives) and v0's direction (aim0, degrees off the geodesic to the target), as the issue asks.
SPHERE_EXTRA = (Slider("mu", "μ (1/s)", 0.5, 10.0, 0.5, "μ, the friction, 1/s", positive),
                Slider("aim0", "v0's aim (°)", -90.0, 90.0, 1.0, "v0's angle off the target's direction, degrees",
                       finite_real))
#: What each page starts from: the caption's experiment, and its three things to try (notebooks 03, 04).
PAGES = {
    "kelly": dict(experiment="fig03", title="Explorer: the Kelly robot of Fig 3",
                  tries=["Double α, from 0.2 to 0.4 (notebook 03, Try this 1): the robot cruises about twice as fast on "
                         "its straight leg and reaches the target at t = 137 s instead of 220 s.",
                         "Switch the target off, C_a = 0 (Try this 2): only α and the obstacle are left; nothing turns "
                         "the robot towards the target, and it drives past it.",
                         "Set the obstacle's ℓ_r from 0.5 m to 2 m, then C_r = 0 (Try this 3): the robot passes 4.34 m "
                         "from the obstacle instead of 1.85 m, and with C_r = 0 it keeps its straight line, 1.42 m from it."]),
    "sphere": dict(experiment="fig17", title="Explorer: M-VARP on the sphere, Fig 17",
                   tries=["Switch the target off, C_a = 0 (notebook 04, Try this 1): past the obstacle the state runs on "
                          "along a great circle at the speed α/μ = 0.5, and never reaches the target.",
                          "Raise α from 2 to 4 (Try this 2): more self-propulsion than the pit can hold carries the state "
                          "away; it comes no nearer the target than 0.45 rad.",
                          "Start at the antipode, longitude −135° (Try this 3): varp refuses it, since the direction of "
                          "the target, from which v0 is aimed, does not exist there; one degree away it runs."]),
}


def _kelly_row(e: str, rows: dict) -> dict:
    s = kelly_setup(e, rows=rows)
    source = lambda o: dict(x=o.position[0], y=o.position[1], Ca=o.Ca, la=o.la, Cr=o.Cr, lr=o.lr)   # noqa: E731
    r = s.robot
    return dict(figure=s.row["figure"], alpha=s.alpha, t_final=s.t_final, h=s.h, start=list(s.start),
                theta0=s.theta0, u0=s.u0, v0=s.v0, omega0=s.omega0,
                robot=dict(m=r.m, mu=r.mu, J=r.J, psi=r.psi, r_f=r.r_f),
                target=source(s.target), obstacles=[source(o) for o in s.obstacles])


def _sphere_row(p: str, rows: dict) -> dict:
    s = sphere_setup(p, rows=rows)
    source = lambda o: dict(q=[float(c) for c in o.position], Ca=o.Ca, la=o.la, Cr=o.Cr, lr=o.lr)   # noqa: E731
    return dict(figure=p, alpha=s.alpha, mu=s.mu, steps=s.steps, h=s.h, x0=[float(c) for c in s.x0],
                v0=[float(c) for c in s.v0], x0_lat=s.row["x0_lat"], x0_lon=s.row["x0_lon"], speed0=s.row["speed0"],
                aim0=s.row["aim0"], target_lat=s.row["target_lat"], target_lon=s.row["target_lon"], target=source(s.target), obstacles=[source(o) for o in s.obstacles])


def _slider(s: Slider) -> dict:
    return dict(name=s.name, label=s.label, low=s.low, high=s.high, step=s.step, what=s.what, check=CHECK_NAMES[s.check])


def explorer_spec(model: str) -> dict:
    """What the page of `model` ("kelly" or "sphere") embeds: every row of its table as varp builds it,
    with the sliders varp's explorer gives that row (`varp.explorers`: C_r, l_r are the obstacles' where
    it has obstacles, else the target's) and their values; the slider definitions; and the caption's
    experiment the page starts from.

    >>> spec = explorer_spec("sphere")
    >>> spec["rows"]["fig17"]["sliders"][-2:], spec["sliders"]["alpha"]["check"], spec["arrival_radius"]
    (['mu', 'aim0'], 'positive', 0.1)
    >>> explorer_spec("kelly")["rows"]["fig02"]["sliders"][3:5]         # no obstacles: the target's C_r, l_r
    ['Cr_T', 'lr_T']
    """
    if model not in PAGES:
        raise ValueError(f"model must be one of {sorted(PAGES)}, got {model!r}")
    sliders, rows = {}, {}
    if model == "kelly":
        table = kelly_rows()
        out = dict(model="kelly", table="kelly_experiments.csv", arrival_radius=kelly_explorer.ARRIVAL_RADIUS)
        for e in table:
            ex = kelly_explorer.KellyExplorer(e)
            rows[e] = dict(_kelly_row(e, table), experiment=e, sliders=[s.name for s in ex.sliders], values=ex.defaults)
            sliders.update({s.name: _slider(s) for s in ex.sliders})
    else:
        table = sphere_rows()
        out = dict(model="sphere", table="sphere_experiments.csv", arrival_radius=sphere_explorer.ARRIVAL_RADIUS)
        for p in table:
            ex = sphere_explorer.SphereExplorer(p)
            rows[p] = dict(_sphere_row(p, table), experiment=p, sliders=[s.name for s in ex.sliders + SPHERE_EXTRA],
                           values={**ex.defaults, "mu": table[p]["mu"], "aim0": table[p]["aim0"]})
            sliders.update({s.name: _slider(s) for s in ex.sliders + SPHERE_EXTRA})
    return dict(out, experiment=PAGES[model]["experiment"], rows=rows, sliders=sliders)


def explorer_page(model: str) -> str:
    """The MyST page of one explorer: its text, its three things to try, the canvas and sliders, and
    the spec as JSON for `static/explorer.js`."""
    page = PAGES[model]
    spec = explorer_spec(model)
    data = json.dumps(spec, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")
    tries = "\n".join(f"{n}. {t}" for n, t in enumerate(page["tries"], start=1))
    words = ("the plan view, the fan thrusts F_R and F_L, and the distance to the target"
             if model == "kelly" else "the sphere, seen from above the start and the target, and the distance to the target")
    return "\n".join([
        f"# {page['title']}", "",
        f"Move a slider and the experiment runs again in your browser, here and now: {words}. The page starts "
        f"from the caption's values (`{page['experiment']}` of `data/{spec['table']}`). The model is a JavaScript "
        "twin of varp's own compiled loop, pinned to it on every row of the table by the web edition's tests; "
        "nothing is fetched from anywhere. The address carries the sliders' values, so a link gives this setting "
        "to someone else.", "",
        "Three things to try:", "", tries, "",
        "```{raw} html",
        f'<div class="varp-explorer" data-spec="explorer-{model}-spec">'
        '<div class="explorer-sliders"></div>'
        '<p><button type="button" class="explorer-reset">reset to the caption</button></p>'
        f'<p class="explorer-message" aria-live="polite"></p>'
        f'<canvas width="900" height="420" aria-label="{html.escape(page["title"])}"></canvas></div>',
        f'<script type="application/json" id="explorer-{model}-spec">{data}</script>',
        '<script src="_static/explorer.js"></script>',
        "```", ""])
