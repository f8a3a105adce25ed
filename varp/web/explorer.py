"""The web edition's explorers (issue 27): Fig 3's Kelly robot and Fig 17's S^2 scene, re-run in the
browser when a slider moves (`static/explorer.js`, a JavaScript twin of varp's compiled loops, pinned
to them by tests/browser/test_explorer.py on every row of both experiment tables).

This module writes what the pages need: every row of the table as varp's set-up builds it (sources,
start, robot; `kelly_rows` / `sphere_rows`), the sliders of `varp.explorers` (names, ranges, and the
words and check of each, so that a refused value gets varp's message), and the page's text.

>>> spec = explorer_spec("kelly")
>>> spec["experiment"], [s["name"] for s in spec["sliders"]], len(spec["rows"]) == len(kelly_rows())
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
                  tries=["Move α from 0.2 to 0.5, the top of section 3.4's range: the robot arrives sooner and "
                         "its orbit round the target widens (notebook 03, Fig 3's variants).",
                         "Lower ℓ_r of the obstacle from 0.5 to 0.1 m: the bend round it comes later and sharper; "
                         "set C_r to 0 and the robot flies straight through where it stood.",
                         "Start the robot at x = 10, y = 8, on the obstacle itself: varp refuses the start, since "
                         "the obstacle's repulsion has no direction there."]),
    "sphere": dict(experiment="fig17", title="Explorer: M-VARP on the sphere, Fig 17",
                   tries=["Lower μ from 4 to 1: with less friction the agent overshoots and loops round the target "
                          "(notebook 04 on the friction the paper does not give).",
                          "Aim v0 90° off the target: the agent starts across the geodesic and curves back.",
                          "Raise ℓ_r of the obstacle from 0.1 to 0.5 rad: the detour round it widens, and at "
                          "large C_r the agent is held off the target."]),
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
                aim0=s.row["aim0"], target=source(s.target), obstacles=[source(o) for o in s.obstacles])


def explorer_spec(model: str) -> dict:
    """What the page of `model` ("kelly" or "sphere") embeds: every row of its table as varp builds it,
    the caption's experiment the page starts from, and the sliders (at that row's values).

    >>> spec = explorer_spec("sphere")
    >>> [s["name"] for s in spec["sliders"]][-2:], spec["sliders"][0]["check"], spec["arrival_radius"]
    (['mu', 'aim0'], 'positive', 0.1)
    """
    if model not in PAGES:
        raise ValueError(f"model must be one of {sorted(PAGES)}, got {model!r}")
    first = PAGES[model]["experiment"]
    if model == "kelly":
        rows = kelly_rows()
        ex = kelly_explorer.KellyExplorer(first)
        out = dict(model="kelly", table="kelly_experiments.csv", arrival_radius=kelly_explorer.ARRIVAL_RADIUS,
                   rows={e: _kelly_row(e, rows) for e in rows})
        sliders, defaults = ex.sliders, ex.defaults
    else:
        rows = sphere_rows()
        ex = sphere_explorer.SphereExplorer(first)
        out = dict(model="sphere", table="sphere_experiments.csv", arrival_radius=sphere_explorer.ARRIVAL_RADIUS,
                   rows={p: _sphere_row(p, rows) for p in rows})
        sliders = ex.sliders + SPHERE_EXTRA
        defaults = {**ex.defaults, "mu": rows[first]["mu"], "aim0": rows[first]["aim0"]}
    out["experiment"] = first
    out["sliders"] = [dict(name=s.name, label=s.label, low=s.low, high=s.high, step=s.step, what=s.what,
                           check=CHECK_NAMES[s.check], value=defaults[s.name]) for s in sliders]
    return out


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
