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
from ..checks import choice, flag, folder, positive_int, whole_number
from ..batch import check_scheduler, map_tasks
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
DRIVERS = DATA / "claim_drivers.csv"
MODES = ("unstated", "perturbed")
#: The two priors of every unstated value, both fixed before any run drew from them: "narrow", the
#: tightest range the text allows (narrow_low, narrow_high), and "broad", the range until issue 23.
PRIORS_NAMES = ("narrow", "broad")
PRIOR_MODELS = (*MODELS, "fleet", "sphere_fleet", "robot")
PRIOR_COLUMNS = ("model", "name", "low", "high", "unit", "applies", "stated", "chosen", "why")
#: The stated values the ±5 % study scales, each by its own factor in [1 - spread, 1 + spread].
STATED = {"kelly": ("alpha", "Ca_T", "la_T", "Cr_O", "lr_O"),
          "sphere": ("alpha", "Ca_T", "la_T", "Cr_T", "lr_T", "Cr_O", "lr_O")}


def read_priors(model: str, path=PRIORS, prior: str = "broad") -> list[dict]:
    """The rows of `data/unstated_priors.csv` for `model`, checked: low <= chosen <= high, and the
    narrow range inside the broad one. `prior` "narrow" gives each value its narrow range.

    >>> [(p["name"], p["low"], p["high"]) for p in read_priors("sphere_fleet", prior="narrow")]
    [('start_spacing', 0.9, 1.1), ('aim_offset_deg', -5.0, 5.0), ('mu', 4.0, 5.0)]
    """
    model = choice("model", model, PRIOR_MODELS)
    prior = choice("prior", prior, PRIORS_NAMES)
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
            try:
                narrow = float(raw["narrow_low"]), float(raw["narrow_high"])
            except (KeyError, TypeError, ValueError):
                raise ValueError(f"{path}, row {n} ({raw['name']}): narrow_low and narrow_high must be "
                                 "numbers") from None
            if not low <= narrow[0] <= narrow[1] <= high:
                raise ValueError(f"{path}, row {n} ({raw['name']}): the narrow range {list(narrow)} is not "
                                 f"inside the broad [{low!r}, {high!r}]")
            if prior == "narrow":
                low, high = narrow
            applies = raw["applies"].split()
            out.append(dict(name=raw["name"].strip(), low=low, high=high, chosen=chosen,
                            applies=None if applies == ["all"] else set(applies)))
    return out


def draw_values(priors: list[dict], seed: int, stream: int = 10) -> dict:
    """One draw: every prior's value, uniform in its range, from a generator seeded by (`stream`, `seed`);
    priors drawn apart (notebook 10's camera beside the scene) take another stream, so that their values
    are independent of the first list's.

    >>> {k: round(v, 6) for k, v in draw_values([{"name": "a", "low": 0.0, "high": 1.0}], seed=0).items()}
    {'a': 0.956002}
    """
    rng = np.random.default_rng([int(stream), int(seed)])
    return {p["name"]: float(rng.uniform(p["low"], p["high"])) for p in priors}


def applying(priors, values: dict, experiment: str) -> dict:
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


def judge_draw(model: str, mode: str, seed: int, spread: float = 0.05, prior: str = "broad") -> list[tuple]:
    """Every claim of `model`'s table judged in draw `seed`, in the table's order: for each, its
    verdicts under its primary reading and then each of its other readings (data/claim_readings.csv)."""
    if mode == "unstated":
        priors = read_priors(model, prior=prior)
        return judge_values(model, draw_values(priors, seed), priors)
    rows, _, needed = _table(model)[:3]
    rng = np.random.default_rng([11, int(seed)])
    factors = dict(zip(STATED[model], rng.uniform(1 - spread, 1 + spread, len(STATED[model])).tolist()))
    return _judged(model, {e: _scaled(rows[e], factors) for e in needed})


def judge_values(model: str, values: dict, priors: list) -> list[tuple]:
    """Every claim of `model`'s table judged with the unstated values `values` ({name: value} for
    each of `priors`): its verdicts under each reading, primary first, in the table's order."""
    rows, _, needed, _, scene = _table(model)[:5]
    return _judged(model, {e: scene(rows[e], applying(priors, values, e), e) for e in needed})


def _measured(model: str, experiment: str, overrides: dict, names) -> dict:
    """The metrics `names` of one run of `model`'s `experiment` with `overrides`."""
    rows, _, _, build, _, run, measure = _table(model)
    setup = build(experiment, overrides, rows=rows)
    return measure(run(setup), setup, names)


def _judged(model: str, overrides: dict) -> list[tuple]:
    """Every claim of `model`'s table judged on runs with `overrides` ({experiment: overrides}): its
    verdicts, primary reading first (`varp.claims.verdicts`), in the table's order."""
    _, claims, needed = _table(model)[:3]
    found = {e: _measured(model, e, overrides[e], names) for e, names in needed.items()}
    return [tuple(C.verdicts(c, found).values()) for c in claims]


def prior_pairs(prior: str = "narrow") -> pd.DataFrame:
    """The prior ranges set against the claims of their own figure whose verdict they bound by
    themselves, one row per pair: whether the range keeps every reading of the claim reachable.

    A pair is a value whose range alone can decide a claim, whatever the rest of the scene does:

    - Fig 2's heading offset and `straight`: the heading must turn through |offset| on the approach,
      so |offset| must stay under every reading's threshold less its margin;
    - Fig 3's obstacle side and `bends_left`: an obstacle on the route's left bends the robot right;
    - the route's scale and `around_time`: Fig 3's bend comes at our peak time times the scale (the
      robot flies the same route, longer or shorter), which must stay in every reading's window;
    - the obstacle's place along the route and `around_time`: likewise, in proportion to it;
    - the route's scale and `reaches`: Fig 2's arrival time times the scale must stay within t_f.

    >>> prior_pairs("wide")
    Traceback (most recent call last):
    ...
    ValueError: prior must be one of ('narrow', 'broad'), got 'wide'
    """
    prior = choice("prior", prior, PRIORS_NAMES)
    listed = read_priors("kelly", prior=prior)
    priors = {p["name"]: p for p in listed}
    kinds = C.read_kinds()
    rows, scene = _table("kelly")[0], _table("kelly")[4]
    chosen = {p["name"]: p["chosen"] for p in listed}
    found = {e: _measured("kelly", e, scene(rows[e], applying(listed, chosen, e), e), names)
             for e, names in (("fig02", ["arrival_time"]), ("fig03", ["time_of_peak_right_lead"]))}

    def windows(kind):
        k = kinds[(kind, "kelly")]
        return [k, *k["readings"]]

    out = []
    h = priors["heading_offset_deg"]
    limit = min(r["threshold"] * (1 - r["margin"]) for r in windows("straight"))
    out.append(dict(name="heading_offset_deg", kind="straight", range=f"[{h['low']:g}, {h['high']:g}]",
                    needs=f"|offset| <= {limit:g} deg", ok=max(abs(h["low"]), abs(h["high"])) <= limit))
    o = priors["obstacle_lateral"]
    out.append(dict(name="obstacle_lateral", kind="bends_left", range=f"[{o['low']:g}, {o['high']:g}]",
                    needs="< 0 m (the route's right)", ok=o["high"] < 0))
    peak = found["fig03"]["time_of_peak_right_lead"]
    lo, hi = max(w["threshold"][0] for w in windows("around_time")), min(w["threshold"][1] for w in windows("around_time"))
    r = priors["route_scale"]
    out.append(dict(name="route_scale", kind="around_time", range=f"[{r['low']:g}, {r['high']:g}]",
                    needs=f"{C.sig(peak, 3):g} s x scale in [{lo:g}, {hi:g}] s",
                    ok=lo <= peak * r["low"] and peak * r["high"] <= hi))
    a = priors["obstacle_along"]
    ours = a["chosen"]
    out.append(dict(name="obstacle_along", kind="around_time", range=f"[{a['low']:g}, {a['high']:g}]",
                    needs=f"{C.sig(peak, 3):g} s x share / {ours:g} in [{lo:g}, {hi:g}] s",
                    ok=lo <= peak * a["low"] / ours and peak * a["high"] / ours <= hi))
    arrival, t_final = found["fig02"]["arrival_time"], rows["fig02"]["t_final"]
    out.append(dict(name="route_scale", kind="reaches", range=f"[{r['low']:g}, {r['high']:g}]",
                    needs=f"{C.sig(arrival, 3):g} s x scale <= t_f = {t_final:g} s", ok=arrival * r["high"] <= t_final))
    table = pd.DataFrame(out)
    table.insert(0, "prior", prior)
    return table


def solo_failures(model: str, prior: str = "narrow", points: int = 3) -> pd.DataFrame:
    """Claims that one unstated value makes fail by itself: every value at our chosen one but one,
    which takes `points` values across its `prior` range (its ends included); a claim that holds at
    our values and fails at one of those is listed, with the value and where. Empty when no range of
    the prior can make a claim of its own figure fail alone."""
    model = choice("model", model, PRIOR_MODELS)
    priors = read_priors(model, prior=prior)
    claims = _table(model)[1]
    chosen = {p["name"]: p["chosen"] for p in priors}
    base = judge_values(model, chosen, priors)
    rows = []
    for p in priors:
        for x in np.linspace(p["low"], p["high"], points):
            if x == p["chosen"]:
                continue
            got = judge_values(model, {**chosen, p["name"]: float(x)}, priors)
            for c, b, g in zip(claims, base, got):
                if b[0] == "holds" and g[0] == "fails":
                    rows.append(dict(model=model, prior=prior, name=p["name"], value=C.sig(float(x), 3),
                                     experiment=c["experiment"], claim=c["claim"], source=c["source"]))
    return pd.DataFrame(rows, columns=["model", "prior", "name", "value", "experiment", "claim", "source"])


def support(model: str, draws: int, *, mode: str = "unstated", seed: int = 0, spread: float = 0.05,
            prior: str = "broad", workers: int = 2, client=None, progress=None, with_drivers: bool = False):
    """Each claim of `model`'s table judged in `draws` draws: the share in which it holds, with a
    Wilson 95 % interval, and the verdict at our geometry (`verdict`, the table's recorded one).

    mode "unstated" draws the values of `data/unstated_priors.csv` from their `prior` range ("narrow"
    or "broad"); "perturbed" scales the stated magnitudes (`STATED`, the paper's two tables only) by
    independent factors in [1 - spread, 1 + spread]. `readings` gives the share under each of the
    claim's other readings, `robust_share` the share of draws in which every reading agrees. With
    `with_drivers` (mode "unstated"), also each claim's main driver (`drivers`): (table, drivers).

    >>> support("kelly", draws=0)
    Traceback (most recent call last):
    ...
    ValueError: draws must be a whole number >= 1 (and at most 1e+100), got 0
    """
    model = choice("model", model, PRIOR_MODELS)
    mode = choice("mode", mode, MODES)
    prior = choice("prior", prior, PRIORS_NAMES)
    if mode == "perturbed" and model not in STATED:
        raise ValueError(f"mode 'perturbed' scales the paper's stated values: model must be one of "
                         f"{tuple(STATED)}, got {model!r}")
    draws = whole_number("draws", draws, 1)
    seed = whole_number("seed", seed, 0)
    if not 0.0 < float(spread) < 1.0:
        raise ValueError(f"spread must be in (0, 1), got {spread!r}")
    claims = _table(model)[1]
    tasks = [(model, mode, seed + i, float(spread), prior) for i in range(draws)]
    verdicts = map_tasks(judge_draw, tasks, client=client, workers=workers, progress=progress,
                         label=f"{model} {mode}" + (f" {prior}" if mode == "unstated" else ""), unit="draw")
    held = {(c["experiment"], c["claim"]): [v[i][0] == "holds" for v in verdicts]
            for i, c in enumerate(claims)}
    out = C.support_table(held)
    out.insert(0, "model", model)
    out.insert(1, "prior", prior if mode == "unstated" else "stated ±5 %")
    out.insert(4, "source", [c["source"] for c in claims])
    out.insert(5, "verdict", [c["expected"] for c in claims])
    out.insert(6, "kind", [c["kind"] for c in claims])
    out.insert(7, "cls", [c["cls"] for c in claims])
    out["typical"] = [typical(v, f) for v, f in zip(out["verdict"], out["holds_fraction"])]
    out["readings"] = [_readings_support(c, [v[i] for v in verdicts]) for i, c in enumerate(claims)]
    out["robust_share"] = [round(float(np.mean([len(set(v[i])) == 1 for v in verdicts])), 3)
                           for i in range(len(claims))]
    if not with_drivers:
        return out
    if mode != "unstated":
        raise ValueError("drivers are found for the unstated values (mode 'unstated')")
    priors = read_priors(model, prior=prior)
    values = [draw_values(priors, seed + i) for i in range(draws)]
    return out, drivers(model, prior, claims, [[v[i][0] == "holds" for v in verdicts] for i in range(len(claims))],
                        values, priors)


def _readings_support(c: dict, verdicts: list) -> str:
    """'name share [low, high]' for each of a claim's other readings, from its per-draw verdicts."""
    parts = []
    for j, d in enumerate(c["readings"], start=1):
        k = sum(v[j] == "holds" for v in verdicts)
        low, high = C.wilson(k, len(verdicts))
        parts.append(f"{d['reading']} {k / len(verdicts):.3f} [{low:.3f}, {high:.3f}]")
    return "; ".join(parts) or "-"


def main_driver(flags: list, values: list, names: list, min_share: float = 0.1) -> dict:
    """The drawn value that most changes whether a claim holds, found from its draws.

    For each name, the draws are sorted by its value; the holds fraction of the lowest third is set
    against that of the highest third, and the name whose two differ most is the driver (ties: the
    first name). Its flip is the single cut of its values (keeping at least `min_share` of the draws
    on each side) whose two sides' holds fractions differ most: the claim holds in `below` of the
    draws under the cut and in `above` of those over it.

    >>> d = main_driver([True] * 5 + [False] * 5, [dict(a=float(i), b=float(i % 2)) for i in range(10)], ["a", "b"])
    >>> d["driver"], d["cut"], d["below"], d["above"]
    ('a', 4.5, 1.0, 0.0)
    """
    flags = np.asarray(flags, dtype=float)
    n = len(flags)
    best = dict(driver="-", low_third=float("nan"), high_third=float("nan"), cut=float("nan"),
                below=float("nan"), above=float("nan"), effect=0.0)
    third = max(1, n // 3)
    for name in names:
        x = np.array([v[name] for v in values])
        if x.min() == x.max():
            continue   # a value the prior holds fixed (a range of one point) drives nothing
        order = np.argsort(x, kind="stable")
        low, high = flags[order[:third]].mean(), flags[order[-third:]].mean()
        if abs(high - low) > best["effect"] + 1e-12:
            xs, fs = x[order], flags[order]
            cum = np.cumsum(fs)
            k_min = max(1, int(np.ceil(min_share * n)))
            gap, at = -1.0, None
            for k in range(k_min, n - k_min + 1):
                if xs[k - 1] == xs[min(k, n - 1)]:
                    continue
                b, a = cum[k - 1] / k, (cum[-1] - cum[k - 1]) / (n - k)
                if abs(b - a) > gap:
                    gap, at = abs(b - a), k
            cut = 0.5 * (xs[at - 1] + xs[at]) if at is not None else float("nan")
            best = dict(driver=name, low_third=round(float(low), 3), high_third=round(float(high), 3),
                        cut=C.sig(cut, 3), below=round(float(cum[at - 1] / at), 3) if at else float("nan"),
                        above=round(float((cum[-1] - cum[at - 1]) / (n - at)), 3) if at else float("nan"),
                        effect=round(float(abs(high - low)), 3))
    return best


def drivers(model: str, prior: str, claims: list, flags: list, values: list, priors: list) -> pd.DataFrame:
    """Each claim's main driver among the values drawn for its experiment or its reference."""
    rows = []
    for c, f in zip(claims, flags):
        exps = {c["experiment"], c["reference"]} - {""}
        names = [p["name"] for p in priors if p["applies"] is None or exps & p["applies"]]
        rows.append(dict(model=model, prior=prior, experiment=c["experiment"], claim=c["claim"],
                         source=c["source"], holds_fraction=round(float(np.mean(f)), 3), **main_driver(f, values, names)))
    return pd.DataFrame(rows)


def typical(verdict: str, fraction: float) -> str:
    """Whether the verdict at our geometry is the one most draws give (fixed before any draw):
    "typical" when it holds and holds in at least half the draws, or fails and holds in fewer than
    half; "lucky" otherwise; an inconclusive verdict is "-".

    >>> typical("holds", 0.3), typical("fails", 0.3), typical("inconclusive", 0.9)
    ('lucky', 'typical', '-')
    """
    if verdict == "inconclusive":
        return "-"
    return "typical" if (verdict == "holds") == (fraction >= 0.5) else "lucky"


def write_support(tables: list[pd.DataFrame], path=SUPPORT) -> Path:
    """Write the support tables of both models to one CSV, atomically.

    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     read_support(write_support([pd.DataFrame({"a": [1]}), pd.DataFrame({"a": [2]})], Path(d) / "s.csv"))["a"].tolist()
    [1, 2]
    """
    table = pd.concat(tables, ignore_index=True)
    with atomic_path(path, ".csv") as tmp:
        table.to_csv(tmp, index=False, lineterminator="\n")
    return Path(path)


def read_support(path=SUPPORT) -> pd.DataFrame:
    """The committed support table (computed by `make figures`).

    >>> read_support().columns[:6].tolist()
    ['model', 'prior', 'experiment', 'claim', 'source', 'verdict']
    """
    return pd.read_csv(path)


def check_parameters(draws, robustness_draws, seed, workers, write_dir, scheduler=None, profile_study=True) -> tuple:
    """Notebook 07's parameters, checked before anything runs: numbers of draws >= 0 (0: read the
    committed tables), a seed >= 0, workers >= 1, write_dir None or a folder name, scheduler None
    or a Dask scheduler's address ("tcp://host:8786"), and profile_study True or False.

    >>> check_parameters(0, 0, seed=0, workers=1, write_dir=None)
    (0, 0, 0, 1, None, None, True)
    """
    check_scheduler(scheduler)
    return (whole_number("draws", draws, 0), whole_number("robustness_draws", robustness_draws, 0),
            whole_number("seed", seed, 0), positive_int("workers", workers), folder("write_dir", write_dir),
            scheduler, flag("profile_study", profile_study))


def study(kind: str, draws: int, *, seed: int = 0, workers: int = 2, write_dir=None, progress=None,
          client=None):
    """The support study (kind "unstated", under both priors) or the ±5 % study ("perturbed") of both
    models: computed with `draws` draws (and written to `write_dir` when given), or, with draws = 0,
    the committed tables of `data/` (claim_support.csv and claim_drivers.csv, claim_robustness.csv)
    that `make figures` computed. Kind "unstated" returns (support, drivers); "perturbed" the table.
    `client` runs the draws on a Dask cluster."""
    kind = choice("kind", kind, MODES)
    path = SUPPORT if kind == "unstated" else ROBUSTNESS
    if draws == 0:
        return (read_support(path), read_support(DRIVERS)) if kind == "unstated" else read_support(path)
    if kind == "perturbed":
        tables = [support(m, draws, mode=kind, seed=seed, workers=workers, progress=progress, client=client)
                  for m in MODELS]
        if write_dir is not None:
            write_support(tables, Path(write_dir) / path.name)
        return pd.concat(tables, ignore_index=True)
    found = [support(m, draws, seed=seed, prior=prior, workers=workers, progress=progress, client=client,
                     with_drivers=True) for prior in PRIORS_NAMES for m in MODELS]
    tables, driver_tables = [t for t, _ in found], [d for _, d in found]
    if write_dir is not None:
        write_support(tables, Path(write_dir) / path.name)
        write_support(driver_tables, Path(write_dir) / DRIVERS.name)
    return pd.concat(tables, ignore_index=True), pd.concat(driver_tables, ignore_index=True)


def both_priors(table: pd.DataFrame) -> pd.DataFrame:
    """One row per claim with its support under each prior side by side (narrow, broad)."""
    keys = ["model", "experiment", "claim", "source", "verdict", "kind"]
    n = table[table["prior"] == "narrow"].set_index(keys)
    b = table[table["prior"] == "broad"].set_index(keys)
    out = pd.DataFrame(index=n.index)
    for name, t in (("narrow", n), ("broad", b)):
        out[name] = [f"{f:.3f} [{lo:.3f}, {hi:.3f}]" for f, lo, hi in zip(t["holds_fraction"], t["ci_low"], t["ci_high"])]
    out["narrow_fraction"] = n["holds_fraction"]
    out["typical (narrow)"] = n["typical"]
    out["typical (broad)"] = b["typical"].reindex(n.index)
    return out.reset_index()


def lowest(table: pd.DataFrame, n: int = 10) -> pd.DataFrame:
    """The n claims with the lowest support (ties: the narrower interval's first).

    >>> table = pd.DataFrame({"holds_fraction": [0.9, 0.2, 0.2], "ci_high": [1.0, 0.5, 0.4], "model": "k", "experiment": list("abc")})
    >>> lowest(table, 2)["experiment"].tolist()
    ['c', 'b']
    """
    return table.sort_values(["holds_fraction", "ci_high", "model", "experiment"], kind="stable").head(n)
