"""How much of what the paper shows is forward Euler's: global errors, orders, and claims against h.

The paper integrates both of its models by forward Euler at h = 0.01 (eqs 29-32 for the Kelly
robot, eq 52 on S^2) and says so on purpose (sections 3.3 and 4.3). This module measures what that
choice costs, against references that are not Euler:

    Kelly robot   classical RK4 (`varp.kelly.model.simulate(method="rk4")`), checked against
                  `scipy.integrate.solve_ivp` (DOP853) at rtol = atol = 1e-12;
    S^2           the geodesic Heun step (`varp.mvarp.model.simulate(method="heun")`, second order),
                  its reference run at a tiny h by the compiled loop of `varp.mvarp.compiled`.

    global_error         the error at the end of a run, against a reference final state
    kelly_convergence    global errors of Euler and RK4 over several step sizes, against solve_ivp
    sphere_convergence   the same for eq 52 and Heun on S^2, against Heun at a tiny step
    observed_order       the slope of log(error) against log(h): ~1 for Euler, ~2 Heun, ~4 RK4
    orders               that slope for every (experiment, method) of a convergence table
    metrics_across       every experiment's metrics under several (method, h) variants
    claims_across        every claim of a claims table evaluated for those variants, side by side
    flip_summary, compact   the same per experiment, and for reading

Same physical time: a Kelly run keeps its t_final; an S^2 panel keeps steps x h (the paper counts
S^2 runs in steps of h = 0.01, so a panel of 500 steps at h = 0.01 becomes 5000 steps at 0.001).

>>> round(observed_order([0.02, 0.01, 0.005], [4e-3, 2e-3, 1e-3]), 6)
1.0
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from scipy.integrate import solve_ivp

from .. import batch
from .. import claims as C
from ..checks import flag, folder, names_in, positive, positive_int, positive_list, step_count
from ..kelly import compiled as kelly_compiled
from ..kelly import model as kelly_model
from ..kelly.metrics import metrics as kelly_metrics
from ..kelly.setups import kelly_rows, kelly_setup
from ..manifolds import Sphere
from ..mvarp import compiled as sphere_compiled
from ..mvarp.metrics import metrics as sphere_metrics
from ..mvarp.setups import sphere_rows, sphere_setup
from ..paths import DATA, SETTINGS
from ..tables import read_settings

DEFAULT_RTOL = 1e-12


# --------------------------------------------------------------------------------------------------
# set-ups at another step size, same physical time
# --------------------------------------------------------------------------------------------------

def kelly_at(experiment: str, h: float, method: str = "euler", overrides: dict | None = None):
    """`kelly_setup(experiment, overrides)` with step h and `method` (t_final, the physical time,
    is the row's unless `overrides` change it)."""
    return kelly_setup(experiment, {**(overrides or {}), "h": positive("h", h)}, method=method)


def sphere_steps(row: dict, h: float) -> int:
    """Steps at h covering the same time as the panel's own steps at its own h (steps x h)."""
    h = positive("h", h)
    n = step_count(row["steps"] * row["h"], h, "the panel's time steps x h over h")
    if n < 1:
        raise ValueError(f"h = {h!r} is longer than the whole run ({row['steps']} x {row['h']})")
    return n


def sphere_at(panel: str, h: float, method: str = "euler", duration: float | None = None):
    """`sphere_setup(panel)` with step h, `method`, and the same time steps x h (or `duration`)."""
    row = dict(sphere_rows()[panel]) if panel in sphere_rows() else None
    if row is None:
        return sphere_setup(panel)  # raises the table's "not in" error
    if duration is not None:
        row = dict(row, steps=positive("duration", duration) / row["h"])
    return sphere_setup(panel, {"h": h, "steps": sphere_steps(row, h)}, method=method)


# --------------------------------------------------------------------------------------------------
# references and errors
# --------------------------------------------------------------------------------------------------

def kelly_ivp(setup, rtol: float = DEFAULT_RTOL, atol: float = DEFAULT_RTOL) -> np.ndarray:
    """The state (x, y, u, v, theta, Omega) at t_final by `solve_ivp` (DOP853, adaptive steps).

    The right-hand side is `kelly_rates`: the rates of `varp.kelly.model.derivatives`, the ones that
    forward Euler and RK4 step with, bit for bit.
    """
    rtol = positive("rtol", rtol)
    atol = positive("atol", atol)
    rhs = kelly_rates(setup)
    y0 = (*setup.start, setup.u0, setup.v0, setup.theta0, setup.omega0)
    sol = solve_ivp(rhs, (0.0, kelly_model.n_steps(setup.t_final, setup.h) * setup.h), y0, method="DOP853",
                    rtol=rtol, atol=atol)
    if not sol.success:
        raise ValueError(f"solve_ivp failed on {setup.experiment}: {sol.message}")
    return sol.y[:, -1]


def kelly_rates(setup):
    """rhs(t, y): d/dt (x, y, u, v, theta, Omega) of eq 5 under the law of eqs 20-23 for `setup`.

    It is the RK4 stage of `varp.kelly.compiled` (the model's thrust law and plant compiled, with
    grad V of eq 7), which gives `varp.kelly.model.derivatives`' rates bit for bit
    (tests/test_numerics.py) at a third of the cost of a Python call: a DOP853 reference at
    rtol 1e-13 takes some 10^5 evaluations.
    """
    src = np.array([kelly_compiled.source_row(s) for s in setup.sources], dtype=float)
    m, mu, J, psi, r_f, lo, hi, tf = kelly_compiled.robot_array(setup.robot, setup.fan_limits, setup.allocation)
    alpha = float(setup.alpha)
    stage = kelly_compiled.kelly_stage

    def rhs(t, y):
        return stage(src, alpha, m, mu, J, psi, r_f, lo, hi, tf != 0.0, y[0], y[1], y[2], y[3], y[4], y[5])[:6]

    return rhs


def kelly_final(setup) -> np.ndarray:
    """The final state (x, y, u, v, theta wrapped, Omega) of a Kelly run of `setup`.

    Run by `varp.kelly.compiled.trajectory`, which gives `varp.kelly.simulate`'s numbers bit for bit
    (tests/test_compiled.py) 20-100 times faster.
    """
    run = kelly_compiled.trajectory(setup)
    return run.iloc[-1][["x", "y", "u", "v", "theta", "omega"]].to_numpy(dtype=float)


def sphere_final(setup, compiled: bool = False) -> np.ndarray:
    """The final point x^N of an S^2 run: `setup.simulate()` (varp.mvarp), or the compiled loop of
    `varp.mvarp.compiled.batch` (same scheme, for runs of 10^5-10^6 steps)."""
    if compiled:
        out = sphere_compiled.batch(setup, arrival_radius=0.0, capture_radius=0.0, stop_on=(), workers=1,
                           progress=False)
        return out.iloc[0][["x1", "x2", "x3"]].to_numpy(dtype=float)
    return setup.simulate().iloc[-1][["x1", "x2", "x3"]].to_numpy(dtype=float)


def global_error(model: str, final, reference) -> float:
    """Distance between a run's final position and the reference's: metres in the plane ("kelly"),
    geodesic radians on S^2 ("sphere")."""
    final = np.asarray(final, dtype=float)
    reference = np.asarray(reference, dtype=float)
    if model == "kelly":
        return float(math.hypot(final[0] - reference[0], final[1] - reference[1]))
    if model == "sphere":
        return float(Sphere(2).dist(final[:3], reference[:3]))
    raise ValueError(f"model must be 'kelly' or 'sphere', got {model!r}")


def observed_order(h, error) -> float:
    """Least-squares slope of log(error) against log(h): the measured order of convergence.

    >>> round(observed_order([0.04, 0.02, 0.01], [1.6e-3, 1e-4, 6.25e-6]), 3)
    4.0
    """
    h = np.asarray(h, dtype=float)
    e = np.asarray(error, dtype=float)
    if h.shape != e.shape or h.size < 2:
        raise ValueError(f"observed_order needs two or more (h, error) pairs, got {h.size} and {e.size}")
    if np.any(h <= 0) or np.any(e <= 0) or not (np.all(np.isfinite(h)) and np.all(np.isfinite(e))):
        raise ValueError(f"h and error must be finite and > 0, got h = {h.tolist()}, error = {e.tolist()}")
    return float(np.polyfit(np.log(h), np.log(e), 1)[0])


def kelly_convergence(experiment: str, steps: dict, rtol: float = DEFAULT_RTOL,
                      overrides: dict | None = None) -> tuple[pd.DataFrame, dict]:
    """Global error at t_final of `varp.kelly.simulate` for each method and step size.

    `steps` maps a method ("euler", "rk4") to its step sizes; `overrides` change the experiment's
    row (e.g. a shorter t_final). The reference is `kelly_ivp` at rtol = atol = `rtol`; its own
    accuracy is estimated against a run ten times tighter.

    Returns (table of model, experiment, method, h, steps, error (m)), and {"reference":
    final state, "reference_check": |z(rtol) - z(rtol / 10)| (m), "t_final": s}.
    """
    base = kelly_at(experiment, 0.01, overrides=overrides)
    ref = kelly_ivp(base, rtol, rtol)
    check = global_error("kelly", kelly_ivp(base, rtol / 10, rtol / 10), ref)
    rows = []
    for method, hs in steps.items():
        for h in hs:
            setup = kelly_at(experiment, h, method, overrides)
            rows.append(dict(model="kelly", experiment=experiment, method=method, h=float(h),
                             steps=int(round(setup.t_final / h)),
                             error=global_error("kelly", kelly_final(setup), ref)))
    return pd.DataFrame(rows), {"reference": ref, "reference_check": check, "t_final": base.t_final}


def sphere_convergence(panel: str, steps: dict, duration: float, h_ref: float = 1e-5,
                       check_h: tuple = (1e-4, 1e-5)) -> tuple[pd.DataFrame, dict]:
    """Global error at time `duration` of `varp.mvarp.simulate` for each method and step size.

    The reference is the geodesic Heun step at `h_ref` (compiled loop of `varp.mvarp.compiled`). Forward
    Euler at the tiny steps `check_h` (compiled too) checks it: Euler must approach the reference
    at its own rate, so the two schemes agree on the limit.

    Returns (table of model, experiment, method, h, steps, error (rad)), and {"reference": x(T),
    "euler_check": {h: error}, "duration": T}.
    """
    ref = sphere_final(sphere_at(panel, h_ref, "heun", duration), compiled=True)
    rows = []
    for method, hs in steps.items():
        for h in hs:
            setup = sphere_at(panel, h, method, duration)
            rows.append(dict(model="sphere", experiment=panel, method=method, h=float(h),
                             steps=setup.steps, error=global_error("sphere", sphere_final(setup), ref)))
    euler_check = {float(h): global_error("sphere", sphere_final(sphere_at(panel, h, "euler", duration),
                                                                 compiled=True), ref)
                   for h in check_h}
    return pd.DataFrame(rows), {"reference": ref, "euler_check": euler_check, "duration": duration}


def orders(table: pd.DataFrame, digits: int = 3, floor: float = 0.0) -> pd.DataFrame:
    """The observed order of each (model, experiment, method) of a convergence table, to `digits`
    significant figures, fitted on the errors above `floor` (below it the reference's own error and
    rounding decide; NaN when fewer than two are left)."""
    rows = []
    for (model, exp, method), g in table.groupby(["model", "experiment", "method"], sort=False):
        g = g[g["error"] > floor]
        order = C.sig(observed_order(g["h"], g["error"]), digits) if len(g) >= 2 else float("nan")
        rows.append(dict(model=model, experiment=exp, method=method,
                         h=f"{g['h'].min():g}-{g['h'].max():g}" if len(g) else "-", order=order))
    return pd.DataFrame(rows)


# --------------------------------------------------------------------------------------------------
# the claims, variant by variant
# --------------------------------------------------------------------------------------------------

def variant_label(method: str, h: float) -> str:
    """'euler h=0.01', 'rk4 h=0.01', ..."""
    return f"{method} h={h:g}"


def _kelly_metrics(experiment: str, method: str, h: float) -> dict:
    """Metrics of one Kelly experiment at (method, h), by the compiled loop of `varp.kelly.compiled`, which
    gives `varp.kelly.simulate`'s numbers bit for bit (tests/test_compiled.py) 20-100 times faster."""
    setup = kelly_at(experiment, h, method)
    return kelly_metrics(kelly_compiled.trajectory(setup), setup, read_settings(SETTINGS, "kelly"))


def _sphere_metrics(panel: str, method: str, h: float, compiled: bool = False) -> dict:
    """Metrics of one S^2 panel at (method, h) (same time steps x h), by `varp.mvarp.simulate`, or
    with `compiled` by `varp.mvarp.compiled.trajectory` (the same scheme, equal to rounding)."""
    setup = sphere_at(panel, h, method)
    run = sphere_compiled.trajectory(setup) if compiled else setup.simulate()
    return sphere_metrics(run, setup, read_settings(SETTINGS, "sphere"))


def _check_variants(model: str, variants) -> list:
    methods = ("euler", "rk4") if model == "kelly" else ("euler", "heun")
    if model not in ("kelly", "sphere"):
        raise ValueError(f"model must be 'kelly' or 'sphere', got {model!r}")
    if not variants:
        raise ValueError("variants must list at least one (method, h)")
    checked = []
    for v in variants:
        try:
            method, h = v
        except (TypeError, ValueError):
            raise ValueError(f"each variant must be a (method, h) pair, got {v!r}") from None
        if method not in methods:
            raise ValueError(f"variant {v!r}: method must be one of {methods} for {model}")
        checked.append((method, positive("h", h)))
    return checked


def metrics_across(model: str, variants: list, experiments: list | None = None, *, compiled: bool = True,
                   client=None, workers: int = 2, progress: bool | None = None) -> dict:
    """{variant label: {experiment: metrics}} for each (method, h) variant and experiment.

    Kelly runs use `varp.kelly.compiled` (bit for bit `varp.kelly.simulate`). S^2 runs use
    `varp.mvarp.compiled` when `compiled` (same scheme as `varp.mvarp.simulate`, equal to rounding, a hundred
    times faster at h = 0.001), else `varp.mvarp.simulate` itself, as notebook 04 does. One task per
    (experiment, variant), longest first, runs on `workers` threads of this process
    (`varp.batch.map_tasks(..., threads=True)`: the compiled loops release the GIL), or on a Dask
    `client`. Not a local process pool: each of its workers spends some 3 s of CPU importing numpy,
    pandas, scipy and numba, more than notebook 05's runs of a cell take in all (about 5 s for the
    Kelly variants).
    """
    checked = _check_variants(model, variants)
    rows = kelly_rows() if model == "kelly" else sphere_rows()
    experiments = list(rows) if experiments is None else list(experiments)
    for e in experiments:
        if e not in rows:
            raise ValueError(f"experiment {e!r} is not a {model} experiment; known: {', '.join(rows)}")
    fn = _kelly_metrics if model == "kelly" else _sphere_metrics
    tasks = [(e, method, h) for method, h in checked for e in experiments]
    cost = [(rows[e]["t_final"] if model == "kelly" else rows[e]["steps"] * rows[e]["h"]) / h
            * (4.0 if method == "rk4" else 2.0 if method == "heun" else 1.0) for e, method, h in tasks]
    order = sorted(range(len(tasks)), key=lambda k: -cost[k])   # longest first: the pool balances
    extra = () if model == "kelly" else (bool(compiled),)
    ordered = [tasks[k] + extra for k in order]
    done = batch.map_tasks(fn, ordered, client=client, workers=workers, progress=progress,
                           label=f"{model} runs", unit="run", threads=True)
    results = [None] * len(tasks)
    for k, r in zip(order, done):
        results[k] = r
    out = {}
    for k, (e, method, h) in enumerate(tasks):
        out.setdefault(variant_label(method, h), {})[e] = results[k]
    return out


def claims_across(model: str, variants: list, metrics: dict | None = None, *, compiled: bool = True,
                  client=None, workers: int = 2, progress: bool | None = None) -> pd.DataFrame:
    """Every claim of `data/<model>_claims.csv` evaluated under each (method, h) variant.

    Parameters
    ----------
    model : {"kelly", "sphere"}
    variants : list of (method, h)
        e.g. [("euler", 0.01), ("euler", 0.005), ("euler", 0.001), ("rk4", 0.01)]; the first is
        the one the others are compared with (the paper's).
    metrics : dict, optional
        The result of `metrics_across` for these variants (computed here if not given).
    compiled : bool
        S^2 runs by the compiled loop (see `metrics_across`).
    client, workers, progress
        Where the runs go, as in `varp.batch.map_tasks`.

    Returns
    -------
    pandas.DataFrame
        One row per claim: experiment, claim, kind, rule, then for each variant its value
        (3 significant figures), its verdict (holds / fails / inconclusive) and whether the kind's
        other readings agree with it (`varp.claims.agreement`), and ``flips`` (True when some
        variant's verdict differs from another's).
    """
    checked = _check_variants(model, variants)
    if metrics is None:
        metrics = metrics_across(model, checked, compiled=compiled, client=client, workers=workers,
                                 progress=progress)
    claims = C.read_claims(DATA / f"{model}_claims.csv", model)
    tables = {}
    for method, h in checked:
        label = variant_label(method, h)
        if label not in metrics:
            raise ValueError(f"metrics has no variant {label!r}; it has {', '.join(metrics)}")
        tables[label] = C.evaluate(claims, metrics[label])
    first = tables[variant_label(*checked[0])]
    out = first[["experiment", "claim", "kind", "rule"]].copy()
    for label, t in tables.items():
        out[label] = t["value"].to_numpy()
        out[f"{label} verdict"] = t["verdict"].to_numpy()
        out[f"{label} agreement"] = t["agreement"].to_numpy()
    verdicts = np.array([t["verdict"].to_numpy() for t in tables.values()])
    out["flips"] = (verdicts != verdicts[0]).any(axis=0)
    return out


def flip_summary(table: pd.DataFrame) -> pd.DataFrame:
    """Per experiment: how many claims, how many hold under every variant, and which flip."""
    cols = [c for c in table.columns if c.endswith(" verdict")]
    agree = [c for c in table.columns if c.endswith(" agreement")]
    rows = []
    for exp, g in table.groupby("experiment", sort=False):
        always = (g[cols] == "holds").all(axis=1)
        never = (g[cols] == "fails").all(axis=1)
        robust = (g[agree] == "robust").all(axis=1)
        rows.append({"experiment": exp, "claims": len(g), "hold in every variant": int(always.sum()),
                     "fail in every variant": int(never.sum()),
                     "robust to reading in every variant": int(robust.sum()),
                     "flip": "; ".join(g.loc[g["flips"], "claim"]) or "-"})
    return pd.DataFrame(rows)


def compact(table: pd.DataFrame) -> pd.DataFrame:
    """A `claims_across` table for reading: per variant one column 'value ✓' or 'value ✗', with an 'r'
    where the claim's other readings do not all give that verdict (reading-dependent)."""
    labels = [c[:-len(" verdict")] for c in table.columns if c.endswith(" verdict")]
    marks = {"holds": "✓", "fails": "✗", "inconclusive": "?"}
    out = table[["experiment", "claim"]].copy()
    for label in labels:
        out[label] = [f"{v:g} {marks[h]}" + ("" if a == "robust" else " r")
                      for v, h, a in zip(table[label], table[f"{label} verdict"], table[f"{label} agreement"])]
    out["flips"] = ["FLIPS" if f else "" for f in table["flips"]]
    return out


NUMERICS_CLAIMS = DATA / "numerics_claims.csv"
#: The convergence runs the numerics claims are recorded from: notebook 05's default parameters
#: (tests/test_results.py holds the notebook's parameters cell to them).
NUMERICS_GRIDS = dict(kelly_smooth=["fig03", "fig08"], euler_h=[0.02, 0.01, 0.005, 0.0025],
                      rk4_h=[0.08, 0.04, 0.02, 0.01], ivp_rtol=1e-12, error_floor=1e-10,
                      sphere_runs={"fig17": 2.5, "fig20a": 10.0}, sphere_h=[0.04, 0.02, 0.01, 0.005, 0.0025],
                      sphere_h_ref=1e-5)


def numerics_convergence(grids: dict | None = None) -> pd.DataFrame:
    """The convergence tables of notebook 05's smooth runs (its default grids, `NUMERICS_GRIDS`), one
    table: what `numerics_metrics` reads."""
    g = {**NUMERICS_GRIDS, **(grids or {})}
    tables = [kelly_convergence(e, {"euler": g["euler_h"], "rk4": g["rk4_h"]}, rtol=g["ivp_rtol"])[0]
              for e in g["kelly_smooth"]]
    tables += [sphere_convergence(p, {"euler": g["sphere_h"], "heun": g["sphere_h"]}, d, h_ref=g["sphere_h_ref"],
                                  check_h=(1e-3, 1e-4))[0] for p, d in g["sphere_runs"].items()]
    return pd.concat(tables, ignore_index=True)
#: Stages (field evaluations) per step: what a step of each scheme costs.
STAGES = {"euler": 1, "heun": 2, "rk4": 4}


def numerics_metrics(conv: pd.DataFrame, h: float = 0.01, floor: float = 0.0) -> dict:
    """What the claims of `data/numerics_claims.csv` read of a convergence table (`kelly_convergence`,
    `sphere_convergence` rows), per experiment: `euler_error_order` (the observed order of forward
    Euler's global error over its h), `higher_over_euler_error` (the higher-order scheme's error at
    step `h` over Euler's at `h`) and `higher_over_euler_error_same_cost` (at its stages times `h`,
    the same number of field evaluations). Errors below `floor` count as `floor`."""
    out = {}
    for exp, g in conv.groupby("experiment", sort=False):
        euler = g[g["method"] == "euler"].set_index("h")["error"].clip(lower=floor)
        other = g[g["method"] != "euler"]
        method = other["method"].iloc[0]
        higher = other.set_index("h")["error"].clip(lower=floor)
        same_cost = STAGES[method] * h
        for need, where in ((h, euler), (h, higher), (same_cost, higher)):
            if not np.isclose(where.index, need).any():
                raise ValueError(f"{exp}: the convergence table has no step h = {need:g} for the claims")
        at = lambda t, x: float(t[np.isclose(t.index, x)].iloc[0])   # noqa: E731
        out[exp] = {"euler_error_order": observed_order(euler.index.to_numpy(), euler.to_numpy()),
                    "higher_over_euler_error": at(higher, h) / at(euler, h),
                    "higher_over_euler_error_same_cost": at(higher, same_cost) / at(euler, h)}
    return out


# --------------------------------------------------------------------------------------------------
# for reading: errors without the digits the CPU decides
# --------------------------------------------------------------------------------------------------

def rounded(table: pd.DataFrame, floor: float = 1e-10) -> pd.DataFrame:
    """A convergence table with its errors at 3 significant figures, and those below `floor` (the
    references' own accuracy, where the last bits of the CPU decide) shown as '< floor'."""
    out = table.copy()
    out["error"] = [f"{v:.3g}" if v >= floor else f"< {floor:g}" for v in out["error"]]
    return out


def at_most(x: float) -> str:
    """The power of ten just above x: how accurate a reference is, without its noisy digits.

    >>> at_most(3e-12)
    '< 1e-11'
    """
    return f"< 1e{int(np.ceil(np.log10(x)))}" if x > 0 else "0"


# --------------------------------------------------------------------------------------------------
# the notebook's parameters, checked before anything runs
# --------------------------------------------------------------------------------------------------

def check_parameters(*, figures_dir, workers, kelly_smooth, kelly_rough, euler_h, rk4_h, ivp_rtol,
                     error_floor, sphere_runs, sphere_h, sphere_h_ref, fine_h, loop_h,
                     compiled_sphere) -> None:
    """Every parameter of notebook 05, checked: a ValueError naming the first bad one.

    Every run the notebook will make is checked as its set-up would check it (a stable step, a
    table that fits in memory), so a bad step size stops the notebook here, not an hour later.
    """
    folder("figures_dir", figures_dir)
    positive_int("workers", workers)
    flag("compiled_sphere", compiled_sphere)
    kelly = list(kelly_rows())
    sphere = sphere_rows()
    names_in("kelly_smooth", kelly_smooth, kelly)
    names_in("kelly_rough", kelly_rough, kelly)
    for name in ("ivp_rtol", "error_floor", "sphere_h_ref"):
        positive(name, locals()[name])
    if not isinstance(sphere_runs, dict) or not sphere_runs:
        raise ValueError(f"sphere_runs must be a dict {{panel: duration}}, got {sphere_runs!r}")
    names_in("sphere_runs", list(sphere_runs), list(sphere))
    for panel, duration in sphere_runs.items():
        positive(f"sphere_runs[{panel!r}]", duration)
    steps = {"euler_h": ("euler", positive_list("euler_h", euler_h)),
             "rk4_h": ("rk4", positive_list("rk4_h", rk4_h)),
             "fine_h": ("euler", positive_list("fine_h", fine_h)),
             "loop_h": ("euler", positive_list("loop_h", loop_h))}
    for name, (method, hs) in steps.items():
        experiments = kelly if name in ("fine_h", "loop_h") else kelly_smooth + kelly_rough
        for h in hs:
            for e in experiments:
                try:
                    kelly_at(e, h, method)
                except ValueError as err:
                    raise ValueError(f"{name} = {h!r} (experiment {e}): {err}") from None
    for name, hs in (("sphere_h", positive_list("sphere_h", sphere_h)), ("fine_h", fine_h), ("loop_h", loop_h),
                     ("sphere_h_ref", [sphere_h_ref])):
        panels = list(sphere_runs) if name in ("sphere_h", "sphere_h_ref") else list(sphere)
        for h in hs:
            for p in panels:
                row = sphere[p]
                try:
                    sphere_at(p, h, "euler")
                except ValueError as err:
                    raise ValueError(f"{name} = {h!r} (panel {p}): {err}") from None
