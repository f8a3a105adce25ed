"""Figures of the attitude experiments (notebook 09): the boresight's path on the sphere with the Sun's
keep-out cone, and the angles against time. Each function returns a matplotlib `Figure`."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure

from ..figures import OKABE_ITO, PAGE_WIDTH, header, styled
from ..mvarp.figures import geodesic_circle
from . import metrics as AM
from .model import boresight

COLOURS = {"slew": OKABE_ITO["blue"], "subgroup": OKABE_ITO["green"], "forbidden": OKABE_ITO["purple"],
           "cone": OKABE_ITO["vermillion"]}
STYLES = {"slew": "-", "subgroup": "--", "forbidden": "-.", "cone": ":"}


def _basis(view: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors spanning the plane seen face-on from `view`, the second as near to z as can be."""
    up = np.array([0.0, 0.0, 1.0]) if abs(view[2]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(up, view)
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(view, e1)


def _project(ax, pts, view, e1, e2, **kw):
    """Orthographic projection of points of S^2: the near side solid, the far side dotted."""
    pts = np.asarray(pts)
    near = pts @ view >= 0.0
    for mask, style in ((near, "-"), (~near, ":")):
        p = np.where(mask[:, None], pts, np.nan)
        ax.plot(p @ e1, p @ e2, ls=style, **kw)
        kw.pop("label", None)          # one legend entry per path


@styled
def boresight_figure(items, title: str = "", claims=None) -> Figure:
    """items: [(experiment, run, setup)]. A header (the title with how many claims hold, one line per
    claim of `claims`); left: the boresight b = R e_z on S^2 (seen from the Sun's side) with the
    keep-out cone; right: the distance to the target attitude and the Sun angle against time.

    >>> from varp.attitude.setups import attitude_setup
    >>> setup = attitude_setup("cone", {"steps": 10})
    >>> fig = boresight_figure([("cone", setup.simulate(), setup)], "a short slew")
    >>> [a.get_title() for a in fig.axes][1:]
    ['distance to the target attitude', "the boresight's angle to the Sun"]
    """
    fig = Figure(figsize=(PAGE_WIDTH, 4.4), layout="constrained")
    body = header(fig, title, "", claims, "data/attitude_claims.csv", body_height=4.3)
    ax, ad, asun = body.add_subplot(1, 2, 1), body.add_subplot(2, 2, 2), body.add_subplot(2, 2, 4)
    setup0 = items[0][2]
    sun = np.asarray(setup0.scene["cone"].sun)
    b0 = boresight(np.asarray(setup0.x0))
    bT = boresight(np.asarray(setup0.target.position))
    view = sun + 0.5 * (b0 + bT)
    view /= np.linalg.norm(view)
    e1, e2 = _basis(view)
    t = np.linspace(0.0, 2.0 * math.pi, 361)
    ax.plot(np.cos(t), np.sin(t), color="0.3", lw=0.8)
    for lat in range(-60, 90, 30):
        a = math.radians(lat)
        _project(ax, np.stack([np.cos(a) * np.cos(t), np.cos(a) * np.sin(t), np.full_like(t, np.sin(a))], -1),
                 view, e1, e2, color="0.8", lw=0.5)
    for lon in range(0, 180, 30):
        b = math.radians(lon)
        _project(ax, np.stack([np.cos(t) * np.cos(b), np.cos(t) * np.sin(b), np.sin(t)], -1), view, e1, e2,
                 color="0.8", lw=0.5)
    theta = math.radians(setup0.scene["cone"].cone_deg)
    ring = geodesic_circle(sun, theta, n=241)
    ax.fill(ring @ e1, ring @ e2, color="#ffd54f", alpha=0.5, lw=0, label=f"keep-out cone ({setup0.scene['cone'].cone_deg:g}°)")
    ax.plot(ring @ e1, ring @ e2, color="#e6a700", lw=1.2)
    ax.plot(sun @ e1, sun @ e2, marker="*", ms=16, color="#e6a700", ls="", label="Sun direction")
    for name, run, setup in items:
        b = boresight(AM.attitudes(run))
        _project(ax, b, view, e1, e2, color=COLOURS.get(name, "k"), lw=1.5, label=name)
        tt = run["t"].to_numpy()
        ad.plot(tt, np.degrees(AM.target_distance(run, setup)), color=COLOURS.get(name, "k"), lw=1.1,
                ls=STYLES.get(name, "-"), label=name)
        asun.plot(tt, AM.sun_angle_deg(run, setup), color=COLOURS.get(name, "k"), lw=1.1,
                  ls=STYLES.get(name, "-"), label=name)
    ax.plot(b0 @ e1, b0 @ e2, "ko", ms=7, label="boresight at the start")
    ax.plot(bT @ e1, bT @ e2, marker="X", color="k", ms=10, ls="", label="boresight at the target attitude")
    ax.set_aspect("equal")
    ax.set_axis_off()
    ax.set_title("the boresight $b = R\\,e_z$ on the sphere\n(dotted: far side)")
    body.legend(*ax.get_legend_handles_labels(), loc="outside lower center", ncols=4, frameon=False)
    ad.set_ylabel("$d(R, R_T)$ (deg)")
    ad.set_title("distance to the target attitude")
    ad.axhline(math.degrees(0.1), color="0.4", lw=0.8, ls="--")
    ad.annotate("arrival radius 0.1 rad", (1.0, math.degrees(0.1)), xycoords=("axes fraction", "data"),
                xytext=(-2, 3), textcoords="offset points", ha="right", va="bottom", fontsize=7, color="0.3")
    ad.legend(loc="upper right")
    asun.axhspan(0.0, setup0.scene["cone"].cone_deg, color="#ffd54f", alpha=0.5, lw=0)
    asun.text(0.99, 0.04, "inside the cone", transform=asun.transAxes, ha="right", fontsize=7, color="#8a6500")
    asun.set_ylim(0.0, None)
    asun.set_ylabel("angle (deg)")
    asun.set_title("the boresight's angle to the Sun")
    asun.set_xlabel("t (s)")
    for a in (ad, asun):
        a.grid(alpha=0.3)
    return fig
