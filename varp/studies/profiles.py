"""Section 2.1's claim that the qualitative results do not depend on the form of the potential.

"The authors of [9] verified experimentally that qualitative results are independent of the explicit
expression of the interaction potential." Each figure of `data/profile_claims.csv` is re-run, with the
figures its claims compare with, under another profile of the same magnitudes and ranges (by default
the Gaussian, `varp.potentials` with p = 2: -C_a exp(-(d/l_a)^2) + C_r exp(-(d/l_r)^2)), by the
models' own `simulate` (the compiled loops run the exponential only); every claim of the figure is
judged by its kind, as under eq 4, and set against the verdict recorded under eq 4.

    FIGURES                     the figures re-run, each with its claims table and the runs it needs
    verdicts(figure, p)         every claim of a figure judged under the profile of exponent p
    same_verdict_share(table)   the share of those verdicts equal to the recorded ones
    profile_table(p)            `data/profile_claims.csv` judged: one row per figure

>>> sorted(FIGURES)
['fig03', 'fig08', 'fig17', 'swarm_regimes']
"""

from __future__ import annotations

from dataclasses import replace

import pandas as pd

from .. import claims as C
from ..checks import positive
from ..kelly.metrics import metrics as kelly_metrics
from ..kelly.setups import kelly_setup
from ..mvarp.metrics import metrics as sphere_metrics
from ..mvarp.setups import sphere_setup
from ..paths import DATA, SETTINGS
from ..swarm.metrics import summarise
from ..swarm.model import simulate as swarm_simulate
from ..swarm.setups import experiment_job, load_experiments, regime_limits
from ..tables import read_settings

PROFILE_CLAIMS = DATA / "profile_claims.csv"
#: The figure a row re-runs: the model, its claims table, the experiments whose claims count, and
#: every experiment run (those, and the ones their claims compare with).
FIGURES = {
    "fig03": ("kelly", ["fig03"], ["fig03"]),
    "fig08": ("kelly", ["fig08"], ["fig08", "fig06", "fig07"]),
    "fig17": ("sphere", ["fig17"], ["fig17"]),
    "swarm_regimes": ("swarm", ["regime_mill", "regime_flock", "regime_collapse"],
                      ["regime_mill", "regime_flock", "regime_collapse"]),
}


def _with_profile(setup, p: float):
    """A Kelly or S^2 set-up whose every source takes the profile of exponent p."""
    return replace(setup, target=replace(setup.target, p=p), obstacles=tuple(replace(o, p=p) for o in setup.obstacles))


def _metrics(model: str, experiment: str, p: float) -> dict:
    if model == "kelly":
        setup = _with_profile(kelly_setup(experiment), p)
        return kelly_metrics(setup.simulate(), setup, read_settings(SETTINGS, "kelly"))
    if model == "sphere":
        setup = _with_profile(sphere_setup(experiment), p)
        return sphere_metrics(setup.simulate(), setup, read_settings(SETTINGS, "sphere"))
    job = experiment_job(load_experiments()[experiment])
    return summarise(swarm_simulate(**job, p=p), regime_limits())


def verdicts(figure: str, p: float = 2.0) -> pd.DataFrame:
    """Every claim of `figure` (a key of FIGURES) judged, by its kind, on runs under the profile of
    exponent p: the claims table of `varp.claims.evaluate`, with the verdict recorded under eq 4
    (`expected`) beside the new one (`verdict`).

    >>> verdicts("fig99")
    Traceback (most recent call last):
    ...
    ValueError: figure must be one of ['fig03', 'fig08', 'fig17', 'swarm_regimes'], got 'fig99'
    """
    if figure not in FIGURES:
        raise ValueError(f"figure must be one of {sorted(FIGURES)}, got {figure!r}")
    p = positive("p", p)
    model, judged, runs = FIGURES[figure]
    claims = [c for c in C.read_claims(DATA / f"{model}_claims.csv", model) if c["experiment"] in judged]
    found = {e: _metrics(model, e, p) for e in runs}
    return C.evaluate(claims, found)


def same_verdict_share(table: pd.DataFrame) -> float:
    """The share of a `verdicts` table's claims (by-construction ones aside) whose verdict is the one
    recorded under eq 4.

    >>> table = pd.DataFrame({"cls": ["construction", "absolute", "absolute", "comparative"],
    ...                       "verdict": ["holds", "holds", "fails", "holds"], "expected": ["fails", *["holds"] * 3]})
    >>> round(same_verdict_share(table), 6)        # the by-construction claim aside: 2 of 3
    0.666667
    """
    t = table[table["cls"] != "construction"]
    return float((t["verdict"] == t["expected"]).mean()) if len(t) else float("nan")


def profile_table(p: float = 2.0) -> tuple[pd.DataFrame, dict]:
    """`data/profile_claims.csv` judged under the profile of exponent p: the claims table (one row per
    figure, metric `same_verdict_share`), and {figure: its `verdicts` table}.

    >>> profile_table(p=0.0)        # p is checked before any figure runs
    Traceback (most recent call last):
    ...
    ValueError: p must be > 0, got 0.0
    """
    claims = C.read_claims(PROFILE_CLAIMS, "profile")
    tables = {c["experiment"]: verdicts(c["experiment"], p) for c in claims}
    found = {f: {"same_verdict_share": same_verdict_share(t)} for f, t in tables.items()}
    return C.evaluate(claims, found), tables
