"""How much a verdict says about the paper: every Kelly and S^2 claim re-judged across what the paper
leaves unstated (the support study), and across small changes of what it states (the ±5 % study).

The same engine re-judges the fleets of notebook 08 over their formations (models fleet and
sphere_fleet). A verdict at our chosen geometry may say as much about our choice as about the paper. The support
study draws every unstated value (start, heading, target and obstacle placement, initial velocity,
and on S^2 the friction mu) from the ranges of `data/unstated_priors.csv`, once per draw for the whole
table, so that comparative claims compare runs of one scene; it runs every experiment of the table
with them (the compiled loops of `varp.kelly.compiled` / `varp.mvarp.compiled`), computes the same
metrics (those the claims read, `claims.metrics_read`: a metric no claim reads is not computed) and
judges every claim by its kind (`varp.claims`). The ±5 % study scales the stated
magnitudes instead. Each claim gets the share of draws in which it holds and a Wilson 95 % interval.

    read_priors(model)                the ranges that apply to each experiment
    draw_values(priors, seed)         one draw {name: value}
    judge_draw(model, mode, seed, spread)
                                      every claim of a table judged in one draw (a worker's task)
    support(model, draws, mode=...)   one row per claim: draws, holds_fraction, ci_low, ci_high
    typical(verdict, fraction)        whether our geometry's verdict is the usual one
    write_support(tables, path)       data/claim_support.csv, written atomically

>>> priors = read_priors("sphere")
>>> sorted(draw_values(priors, 0))[:3]
['Cr_T_scale', 'aim0_deg', 'alpha_scale']
"""

from __future__ import annotations

import csv
from functools import lru_cache
from pathlib import Path

import numpy as np
import pandas as pd

from .. import claims as C
from .._checks import choice, folder, positive_int, whole_number
from ..batch import map_tasks
from ..fleets import metrics as fleet_metrics
from ..fleets import setups as fleet_setups
from ..io import atomic_path
from ..kelly import compiled as kelly_compiled
from ..kelly import setups as kelly_setups
from ..kelly.metrics import metrics as kelly_metrics
from ..mvarp import compiled as sphere_compiled
from ..mvarp import setups as sphere_setups
from ..mvarp.metrics import metrics as sphere_metrics
from ..paths import DATA, SETTINGS
from ..tables import read_settings

PRIORS = DATA / "unstated_priors.csv"
SUPPORT = DATA / "claim_support.csv"
ROBUSTNESS = DATA / "claim_robustness.csv"
MODELS = ("kelly", "sphere")
MODES = ("unstated", "perturbed")
PRIOR_MODELS = (*MODELS, "fleet", "sphere_fleet")
PRIOR_COLUMNS = ("model", "name", "low", "high", "unit", "applies", "stated", "chosen", "why")
#: The stated values the ±5 % study scales, each by its own factor in [1 - spread, 1 + spread].
STATED = {"kelly": ("alpha", "Ca_T", "la_T", "Cr_O", "lr_O"),
          "sphere": ("alpha", "Ca_T", "la_T", "Cr_T", "lr_T", "Cr_O", "lr_O")}


def read_priors(model: str, path=PRIORS) -> list[dict]:
    """The rows of `data/unstated_priors.csv` for `model`, checked: low <= chosen <= high."""
    model = choice("model", model, PRIOR_MODELS)
    path = Path(path)
    out = []
    with path.open(newline="") as fh:
        reader = csv.DictReader(r for r in fh if not r.lstrip().startswith("#"))
        missing = [c for c in PRIOR_COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            raise ValueError(f"{path}: missing columns {missing}")
        for n, raw in enumerate(reader, start=2):
            if raw["model"].strip() != model:
                continue
            try:
                low, high, chosen = (float(raw[c]) for c in ("low", "high", "chosen"))
            except ValueError:
                raise ValueError(f"{path}, row {n}: low, high and chosen must be numbers") from None
            if not low <= chosen <= high:
                raise ValueError(f"{path}, row {n} ({raw['name']}): chosen {chosen!r} is outside "
                                 f"[{low!r}, {high!r}]")
            applies = raw["applies"].split()
            out.append(dict(name=raw["name"].strip(), low=low, high=high, chosen=chosen,
                            applies=None if applies == ["all"] else set(applies)))
    return out


def draw_values(priors: list[dict], seed: int) -> dict:
    """One draw: every prior's value, uniform in its range, from a generator seeded by `seed`."""
    rng = np.random.default_rng([10, int(seed)])
    return {p["name"]: float(rng.uniform(p["low"], p["high"])) for p in priors}


def _applying(priors, values: dict, experiment: str) -> dict:
    return {p["name"]: values[p["name"]] for p in priors
            if p["applies"] is None or experiment in p["applies"]}


def _scaled(row: dict, factors: dict) -> dict:
    out = {}
    for name, f in factors.items():
        value = row[name]
        if isinstance(value, tuple):
            if value:
                out[name] = " ".join(repr(v * f) for v in value)
        else:
            out[name] = value * f
    return out


@lru_cache(maxsize=None)
def _table(model: str):
    """What every draw of a model's table shares: its rows and claims, the experiments a draw runs
    with the metrics its claims read of each, how to build a set-up with overrides, how to redraw a
    row's unstated values, how to run a set-up and how to measure a run (only those metrics: a metric
    no claim reads is not computed)."""
    if model == "kelly":
        rows, build, scene = kelly_setups.kelly_rows(), kelly_setups.kelly_setup, kelly_setups.scene_overrides
        settings = read_settings(SETTINGS, "kelly")
        run, measure = kelly_compiled.trajectory, lambda r, s, names: kelly_metrics(r, s, settings, names)
    elif model == "sphere":
        rows, build, scene = sphere_setups.sphere_rows(), sphere_setups.sphere_setup, sphere_setups.scene_overrides
        settings = read_settings(SETTINGS, "sphere")
        run, measure = sphere_compiled.trajectory, lambda r, s, names: sphere_metrics(r, s, settings, names)
    elif model == "fleet":
        rows, build = fleet_setups.fleet_rows(), fleet_setups.fleet_setup
        scene = lambda row, values, e: fleet_setups.formation_overrides(row, values)   # noqa: E731
        settings = read_settings(SETTINGS, "kelly")
        run, measure = (lambda s: s.simulate()), (lambda r, s, names: fleet_metrics.metrics(r, s, settings, names))
    else:
        rows, build = fleet_setups.sphere_fleet_rows(), fleet_setups.sphere_fleet_setup
        scene = lambda row, values, e: fleet_setups.spacing_overrides(row, values)   # noqa: E731
        run, measure = (lambda s: s.simulate()), (lambda r, s, names: fleet_metrics.sphere_metrics(r, s, names))
    claims = C.read_claims(DATA / f"{model}_claims.csv", model)
    needed = list(dict.fromkeys([c["experiment"] for c in claims] + sorted(C.references(claims))))
    return rows, claims, C.metrics_read(claims, needed), build, scene, run, measure


def judge_draw(model: str, mode: str, seed: int, spread: float = 0.05) -> list[str]:
    """Every claim of `model`'s table judged in draw `seed`: one verdict each, in the table's order."""
    rows, claims, needed, build, scene, run, measure = _table(model)
    if mode == "unstated":
        priors = read_priors(model)
        values = draw_values(priors, seed)
        overrides = {e: scene(rows[e], _applying(priors, values, e), e) for e in needed}
    else:
        rng = np.random.default_rng([11, int(seed)])
        factors = dict(zip(STATED[model], rng.uniform(1 - spread, 1 + spread, len(STATED[model])).tolist()))
        overrides = {e: _scaled(rows[e], factors) for e in needed}
    found = {}
    for e, names in needed.items():
        setup = build(e, overrides[e], rows=rows)
        found[e] = measure(run(setup), setup, names)
    return C.evaluate(claims, found)["verdict"].tolist()


def support(model: str, draws: int, *, mode: str = "unstated", seed: int = 0, spread: float = 0.05,
            workers: int = 2, client=None, progress=None) -> pd.DataFrame:
    """Each claim of `model`'s table judged in `draws` draws: the share in which it holds, with a
    Wilson 95 % interval, and the verdict at our geometry (`verdict`, the table's recorded one).

    mode "unstated" draws the values of `data/unstated_priors.csv`; "perturbed" scales the stated
    magnitudes (`STATED`, the paper's two tables only) by independent factors in [1 - spread, 1 + spread].
    """
    model = choice("model", model, PRIOR_MODELS)
    mode = choice("mode", mode, MODES)
    if mode == "perturbed" and model not in STATED:
        raise ValueError(f"mode 'perturbed' scales the paper's stated values: model must be one of "
                         f"{tuple(STATED)}, got {model!r}")
    draws = whole_number("draws", draws, 1)
    seed = whole_number("seed", seed, 0)
    if not 0.0 < float(spread) < 1.0:
        raise ValueError(f"spread must be in (0, 1), got {spread!r}")
    claims = _table(model)[1]
    tasks = [(model, mode, seed + i, float(spread)) for i in range(draws)]
    verdicts = map_tasks(judge_draw, tasks, client=client, workers=workers, progress=progress,
                         label=f"{model} {mode}", unit="draw")
    held = {(c["experiment"], c["claim"]): [v[i] == "holds" for v in verdicts]
            for i, c in enumerate(claims)}
    out = C.support_table(held)
    out.insert(0, "model", model)
    out.insert(3, "verdict", [c["expected"] for c in claims])
    out.insert(4, "kind", [c["kind"] for c in claims])
    out.insert(5, "cls", [c["cls"] for c in claims])
    out["typical"] = [typical(v, f) for v, f in zip(out["verdict"], out["holds_fraction"])]
    return out


def typical(verdict: str, fraction: float) -> str:
    """Whether the verdict at our geometry is the one most draws give (fixed before any draw):
    "typical" when it holds and holds in at least half the draws, or fails and holds in fewer than
    half; "lucky" otherwise; an inconclusive verdict is "-"."""
    if verdict == "inconclusive":
        return "-"
    return "typical" if (verdict == "holds") == (fraction >= 0.5) else "lucky"


def write_support(tables: list[pd.DataFrame], path=SUPPORT) -> Path:
    """Write the support tables of both models to one CSV, atomically."""
    table = pd.concat(tables, ignore_index=True)
    with atomic_path(path, ".csv") as tmp:
        table.to_csv(tmp, index=False, lineterminator="\n")
    return Path(path)


def read_support(path=SUPPORT) -> pd.DataFrame:
    """The committed support table (computed by `make figures`)."""
    return pd.read_csv(path)


def check_parameters(draws, robustness_draws, seed, workers, write_dir) -> tuple:
    """Notebook 07's parameters, checked before anything runs: numbers of draws >= 0 (0: read the
    committed tables), a seed >= 0, workers >= 1, and write_dir None or a folder name."""
    return (whole_number("draws", draws, 0), whole_number("robustness_draws", robustness_draws, 0),
            whole_number("seed", seed, 0), positive_int("workers", workers), folder("write_dir", write_dir))


def study(kind: str, draws: int, *, seed: int = 0, workers: int = 2, write_dir=None, progress=None):
    """The support study (kind "unstated") or the ±5 % study ("perturbed") of both models: computed
    with `draws` draws (and written to `write_dir` when given), or, with draws = 0, the committed
    table of `data/` (claim_support.csv, claim_robustness.csv) that `make figures` computed."""
    kind = choice("kind", kind, MODES)
    path = SUPPORT if kind == "unstated" else ROBUSTNESS
    if draws == 0:
        return read_support(path)
    tables = [support(m, draws, mode=kind, seed=seed, workers=workers, progress=progress) for m in MODELS]
    if write_dir is not None:
        write_support(tables, Path(write_dir) / path.name)
    return pd.concat(tables, ignore_index=True)


def lowest(table: pd.DataFrame, n: int = 10) -> pd.DataFrame:
    """The n claims with the lowest support (ties: the narrower interval's first)."""
    return table.sort_values(["holds_fraction", "ci_high", "model", "experiment"]).head(n)
