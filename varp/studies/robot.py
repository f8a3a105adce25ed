"""The paper's Kelly experiments on the robot as built (notebook 10, issue 26): which claims of Figs 2-14
survive fans that only push and stop at 4.5 N, a camera that sees late and noisily, and section 3.1's
floor of about 6.5 m x 7.0 m.

A *machine* is a row of `data/robot_experiments.csv`: the fans' limits (F_min, F_max) and how a request
they cannot meet is met (`varp.kelly.model.allocated_thrusts`), the camera the law sees the robot
through (`varp.kelly.sensing.Camera`), and the floor the scene is scaled to fit. `Machine.setup` turns a
row of `data/kelly_experiments.csv` into that machine's set-up; `judge_machine` runs every experiment
of the machine and judges the claims of `data/kelly_claims.csv` (and of `data/robot_claims.csv`, this
study's own) on the thrusts the fans *exert*; `support` re-judges them over the unstated values
(`data/unstated_priors.csv`, models kelly and robot); `fan_alpha_map` asks, for Fig 3, which fan limits
and alphas still reach, orbit and avoid.

On the floor (`floor_scene`), every length of the scene is scaled by one factor s, the largest that
keeps its start, target and obstacles `floor_margin` inside the floor's edges, and the scene is
centred on the floor. The magnitudes C scale with their ranges l, so that k = C/l, and with it the
gradient at corresponding points, is unchanged: the law asks the same thrusts there, and the robot
(whose mass and friction are not scaled) turns as wide as before in a scene s times smaller. An edge
met by the robot's body (its half-width r_f from its centre) is a collision: the run stops there
(`on_floor`). Kinds that read the clock against a time the paper states (`CLOCK_KINDS`) are not
carried to the floor, whose shorter route changes the time and not the claim.

>>> machines = robot_machines()
>>> list(machines)
['ideal', 'clipped', 'allocated', 'camera', 'floor_ideal', 'floor']
>>> machines["floor"].fan_limits, machines["floor"].allocation, machines["floor"].camera.rate_hz
((0.0, 4.5), 'torque_first', 20.0)
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np
import pandas as pd

from .. import claims as C
from ..batch import map_tasks
from ..checks import choice, finite_real, positive, whole_number
from ..paths import DATA, SETTINGS
from ..tables import read_settings, read_table
from ..kelly import model as kelly_model
from ..kelly.compiled import trajectory
from ..kelly.metrics import metrics as kelly_metrics
from ..kelly.sensing import Camera
from ..kelly.setups import kelly_rows, kelly_setup, scene_overrides
from ..trajectory import outside_share
from ..fleets import metrics as fleet_metrics
from ..fleets.setups import fleet_rows, fleet_setup
from . import support as S

ROBOT_TABLE = DATA / "robot_experiments.csv"
ROBOT_CLAIMS = DATA / "robot_claims.csv"
ROBOT_SUPPORT = DATA / "robot_support.csv"
CAMERA = ("camera_hz", "latency", "sigma_xy", "sigma_theta", "camera_seed")
FLOOR = ("floor_width", "floor_depth", "floor_margin")
ROBOT_SCHEMA = {"label": "str", "short": "str", "F_min": "floats", "F_max": "floats", "allocation": "str",
                **{c: "floats" for c in CAMERA + FLOOR}, "experiments": "str"}
#: Kinds that compare a time with one the paper states ("around t = 200 s"): not judged on the floor,
#: whose route is shorter by the scale factor while the clock is not.
CLOCK_KINDS = ("around_time",)
#: The random stream of the camera's and the floor's draws (`varp.studies.support.draw_values`): apart
#: from the scene's (stream 10), so that the two sets of values are independent.
ROBOT_STREAM = 12


@dataclass(frozen=True)
class Machine:
    """One machine of `data/robot_experiments.csv`: fans, allocation, camera and floor.

    >>> m = robot_machines()["clipped"]
    >>> m.fan_limits, m.allocation, m.camera, m.floor, m.fans_as_built
    ((0.0, 4.5), 'clip', None, None, True)
    """

    name: str
    label: str
    short: str                   # the label of a figure's column
    fan_limits: tuple
    allocation: str
    camera: Camera | None
    floor: tuple | None          # (width, depth, margin), m
    experiments: tuple

    @property
    def fans_as_built(self) -> bool:
        """Whether the fans cannot leave section 3.1's [0, F_max]: the fan-limit claims then hold by
        construction."""
        return self.fan_limits[0] >= 0.0 and self.fan_limits[1] <= kelly_model.KELLY.F_max

    def setup(self, experiment: str, overrides: dict | None = None, rows: dict | None = None):
        """The `KellySetup` of `experiment` on this machine (its scene scaled to the floor, if any),
        with `overrides` of the table's values applied first (the support study's draws).

        >>> s = robot_machines()["floor"].setup("fig03")
        >>> s.fan_limits, s.allocation, round(s.target.position[0], 6), round(s.target.la, 6)
        ((0.0, 4.5), 'torque_first', 5.5, 1.875)
        """
        rows = _shared()[0] if rows is None else rows
        base = kelly_setup(experiment, overrides, rows=rows)
        if self.floor is not None:
            base = kelly_setup(experiment, {**(overrides or {}), **floor_scene(base.row, *self.floor)}, rows=rows)
        return replace(base, fan_limits=self.fan_limits, allocation=self.allocation, camera=self.camera)


def _optional(row: dict, name: str, where: str):
    values = row[name]
    if len(values) > 1:
        raise ValueError(f"{where}, column {name!r}: one value or none, got {len(values)}")
    return values[0] if values else None


def robot_machines(path=ROBOT_TABLE) -> dict:
    """Every machine of `data/robot_experiments.csv`, checked: {name: `Machine`}."""
    rows = read_table(path, ROBOT_SCHEMA, id_column="machine", descriptive=("label", "short", "experiments"))
    known = kelly_rows()
    out = {}
    for name, row in rows.items():
        where = f"{path} (machine {name})"
        lo, hi = (_optional(row, c, where) for c in ("F_min", "F_max"))
        if (lo is None) != (hi is None):
            raise ValueError(f"{where}: F_min and F_max are both blank (ideal fans) or both set")
        fans = kelly_model.IDEAL_FANS if lo is None else kelly_model.check_fan_limits((lo, hi))
        allocation = choice(f"{where}, column 'allocation'", row["allocation"], kelly_model.ALLOCATIONS)
        cam = [_optional(row, c, where) for c in CAMERA]
        if any(v is None for v in cam) and any(v is not None for v in cam):
            raise ValueError(f"{where}: the camera columns {list(CAMERA)} are all blank or all set")
        camera = None if cam[0] is None else Camera(*cam[:4], seed=int(cam[4]))
        floor = [_optional(row, c, where) for c in FLOOR]
        if any(v is None for v in floor) and any(v is not None for v in floor):
            raise ValueError(f"{where}: the floor columns {list(FLOOR)} are all blank or all set")
        exps = tuple(known) if row["experiments"] == "all" else tuple(row["experiments"].split())
        unknown = [e for e in exps if e not in known]
        if unknown:
            raise ValueError(f"{where}, column 'experiments': {unknown} are not rows of data/kelly_experiments.csv")
        out[name] = Machine(name, row["label"], row["short"], fans, allocation, camera,
                            None if floor[0] is None else tuple(positive(c, v) for c, v in zip(FLOOR, floor)), exps)
    return out


def _scene_points(row: dict) -> tuple[list, list]:
    """The x's and the y's of a Kelly row's scene: its start, its target and its obstacles."""
    return ([row["start_x"], row["target_x"], *row["obstacles_x"]],
            [row["start_y"], row["target_y"], *row["obstacles_y"]])


def floor_scale(row: dict, width: float, depth: float, margin: float) -> float:
    """The factor s that fits a Kelly row's scene (start, target, obstacles) on a floor `width` x `depth`
    m with `margin` m to spare at every edge: the largest s with the scaled box inside.

    >>> floor_scale(kelly_rows()["fig03"], 6.5, 7.0, 1.0)      # a 12 m x 12 m scene on 4.5 m x 5 m
    0.375
    """
    xs, ys = _scene_points(row)
    room_x, room_y = width - 2.0 * margin, depth - 2.0 * margin
    if room_x <= 0 or room_y <= 0:
        raise ValueError(f"floor_margin = {margin!r} leaves no room on a floor of {width!r} m x {depth!r} m")
    spans = [(max(v) - min(v), room) for v, room in ((xs, room_x), (ys, room_y))]
    return min(room / span for span, room in spans if span > 0)


def floor_scene(row: dict, width: float, depth: float, margin: float) -> dict:
    """Overrides that scale a Kelly row's scene by `floor_scale` about its box's centre and put that
    centre on the floor's (whose corner is (0, 0)): positions and ranges l times s, magnitudes C times s
    (k = C/l, the gradient at corresponding points, unchanged). The floor itself is the machine's.

    >>> over = floor_scene(kelly_rows()["fig03"], 6.5, 7.0, 1.0)
    >>> over["start_x"], over["start_y"], over["target_x"], over["la_T"], over["lr_O"], over["Ca_T"]
    (1.0, 1.25, 5.5, 1.875, '0.1875', 1.5)
    """
    s = floor_scale(row, width, depth, margin)
    xs, ys = _scene_points(row)
    cx, cy = 0.5 * (max(xs) + min(xs)), 0.5 * (max(ys) + min(ys))
    X = lambda x: 0.5 * width + s * (x - cx)     # noqa: E731
    Y = lambda y: 0.5 * depth + s * (y - cy)     # noqa: E731
    out = {"start_x": X(row["start_x"]), "start_y": Y(row["start_y"]),
           "target_x": X(row["target_x"]), "target_y": Y(row["target_y"])}
    for name in ("Ca_T", "la_T", "Cr_T", "lr_T"):
        out[name] = row[name] * s
    if row["obstacles_x"]:
        out["obstacles_x"] = " ".join(repr(X(x)) for x in row["obstacles_x"])
        out["obstacles_y"] = " ".join(repr(Y(y)) for y in row["obstacles_y"])
        for name in ("Cr_O", "lr_O"):
            out[name] = " ".join(repr(v * s) for v in row[name])
    return out


def on_floor(run: pd.DataFrame, floor: tuple, half_width: float) -> tuple[pd.DataFrame, float]:
    """The run up to its first collision with the floor's edges (the robot's centre nearer an edge than
    its `half_width`), and its clearance over half-width: min over that run of the distance to the
    nearest edge, divided by `half_width` (< 1: it hit the edge).

    >>> run = pd.DataFrame({"x": [1.0, 0.5, 0.05, 0.01], "y": [1.0, 1.0, 1.0, 1.0]})
    >>> cut, clearance = on_floor(run, (6.5, 7.0, 1.0), 0.1)
    >>> len(cut), round(clearance, 6)
    (3, 0.5)
    """
    width, depth = floor[:2]
    x, y = run["x"].to_numpy(), run["y"].to_numpy()
    clearance = np.minimum(np.minimum(x, width - x), np.minimum(y, depth - y))
    hit = np.flatnonzero(clearance < half_width)
    end = len(run) if len(hit) == 0 else int(hit[0]) + 1
    return run.iloc[:end].reset_index(drop=True), float(clearance[:end].min() / half_width)


def as_exerted(run: pd.DataFrame) -> pd.DataFrame:
    """The run with the thrusts the fans exert as F_R, F_L (the applied columns of a limited run): what
    the paper's thrust plots show, and what its claims about the thrusts read.

    >>> run = pd.DataFrame({"FR": [-0.3], "FL": [5.0], "FR_applied": [0.0], "FL_applied": [4.5]})
    >>> as_exerted(run)[["FR", "FL"]].to_numpy().tolist()
    [[0.0, 4.5]]
    """
    if "FR_applied" not in run:
        return run
    return run.assign(FR=run["FR_applied"], FL=run["FL_applied"])


@lru_cache(maxsize=None)
def _shared() -> tuple:
    """What every run and draw of the study reads, read once per process: the Kelly table's rows, the
    machines, the Kelly metric settings and the narrow priors of models kelly and robot."""
    return (kelly_rows(), robot_machines(), read_settings(SETTINGS, "kelly"),
            S.read_priors("kelly", prior="narrow"), S.read_priors("robot", prior="narrow"))


@lru_cache(maxsize=None)
def _claims() -> tuple:
    """The claims of `data/kelly_claims.csv`, then this study's (`data/robot_claims.csv`)."""
    return tuple(C.read_claims(DATA / "kelly_claims.csv", "kelly")), tuple(C.read_claims(ROBOT_CLAIMS, "kelly"))


def claims_on(machine: Machine) -> list[dict]:
    """The claims judged on `machine`: those of its experiments whose references it runs too, less the
    clock kinds on a floor; the floor's own claims (kind on_floor) only on a floor.

    >>> ms = robot_machines()
    >>> len(claims_on(ms["ideal"])) > len(claims_on(ms["floor"]))
    True
    """
    paper, ours = _claims()
    out = []
    for c in (*paper, *ours):
        words = c["kind"].split()
        if c["experiment"] not in machine.experiments or (c["reference"] and c["reference"] not in machine.experiments):
            continue
        if machine.floor is not None and words[-1] in CLOCK_KINDS:
            continue
        if words[-1] == "on_floor" and machine.floor is None:
            continue
        out.append(c)
    return out


def measured(machine: Machine, experiment: str, overrides: dict | None = None, names=None) -> tuple:
    """(run as exerted, set-up, metrics) of one experiment on `machine`: the Kelly metrics read on the
    exerted thrusts, with the fan-limit share and, on a floor, the run cut at its first collision and
    its clearance."""
    rows, _, settings = _shared()[:3]
    setup = machine.setup(experiment, overrides, rows)
    run = as_exerted(trajectory(setup))
    extra = {}
    if machine.floor is not None:
        run, extra["floor_clearance_over_half_width"] = on_floor(run, machine.floor, setup.robot.r_f)
        extra["floor_hits"] = float(extra["floor_clearance_over_half_width"] < 1.0)
    extra["thrust_outside_limits_share"] = outside_share(run[["FR", "FL"]].to_numpy(), 0.0, setup.robot.F_max)
    names = None if names is None else [n for n in names if n not in extra]
    return run, setup, {**kelly_metrics(run, setup, settings, names), **extra}


def judge_machine(machine: Machine, overrides: dict | None = None) -> pd.DataFrame:
    """Every claim of `claims_on(machine)` judged on its runs (`overrides`: {experiment: overrides}),
    a `varp.claims.evaluate` table with the machine's name, and by-construction marks: a fan-limit
    claim on fans that cannot leave [0, F_max] holds whatever the law asks."""
    claims = claims_on(machine)
    experiments = sorted({c["experiment"] for c in claims} | C.references(claims))
    needed = C.metrics_read(claims, experiments)
    if machine.floor is not None:         # whether each run hits an edge is read for every claim
        needed = {e: list(dict.fromkeys([*needed.get(e, []), "floor_hits"])) for e in experiments}
    found = {e: measured(machine, e, (overrides or {}).get(e), names)[2] for e, names in needed.items()}
    return crashed(_judged(machine, claims, found), claims, found)


def _judged(machine: Machine, claims: list, found: dict) -> pd.DataFrame:
    """`varp.claims.evaluate` of `claims` on the metrics `found`, with the machine's name, and its
    fan-limit claims marked by construction where its fans cannot leave [0, F_max]."""
    table = C.evaluate(claims, found)
    table.insert(0, "machine", machine.name)
    built = [c["kind"] == "within_fan_limits" and machine.fans_as_built for c in claims]
    table.loc[built, "cls"] = "construction"
    return table


def crashed(table: pd.DataFrame, claims: list, found: dict) -> pd.DataFrame:
    """A run that hits the floor's edge reproduces nothing of its figure: every claim about it, or
    comparing with it, fails (its floor claim says why), except those fixed by the parameters alone.

    >>> t = pd.DataFrame({"experiment": ["fig08", "fig08"], "kind": ["not reaches", "on_floor"], "cls": ["absolute"] * 2,
    ...                   "verdict": ["holds", "fails"], "rule": ["not <= 0.5", "== 0.0"]})
    >>> cs = [{"experiment": "fig08", "reference": ""}] * 2
    >>> crashed(t, cs, {"fig08": {"floor_hits": 1.0}})[["verdict", "rule"]].values.tolist()
    [['fails', 'not <= 0.5; the run hit the floor edge: fails'], ['fails', '== 0.0']]
    """
    hit = {e for e, m in found.items() if m.get("floor_hits") == 1.0}
    if not hit:
        return table
    table = table.copy()
    for i, c in enumerate(claims):
        if (c["experiment"] in hit or c["reference"] in hit) and table.at[i, "kind"] != "on_floor" \
                and table.at[i, "cls"] != "construction":
            table.at[i, "verdict"] = "fails"
            table.at[i, "rule"] = f"{table.at[i, 'rule']}; the run hit the floor edge: fails"
    return table


def draw_overrides(machine: Machine, seed: int) -> tuple:
    """One draw of the unstated values (narrow priors, models kelly and robot): the machine with its
    camera and floor margin redrawn, and each experiment's scene overrides.

    >>> m, over = draw_overrides(robot_machines()["floor"], 3)
    >>> m.camera.seed, round(1 / m.camera.rate_hz / 0.01) * 0.01 == round(1 / m.camera.rate_hz, 9), sorted(over)[:2]
    (3, True, ['fig03', 'fig06'])
    """
    rows, _, _, priors, robot_priors = _shared()
    values = S.draw_values(priors, seed)
    drawn = S.draw_values(robot_priors, seed, stream=ROBOT_STREAM)
    steps = {rows[e]["h"] for e in machine.experiments}
    if len(steps) != 1:
        raise ValueError(f"machine {machine.name!r}: its experiments have steps {sorted(steps)}; a camera's frames "
                         "are whole steps of one h")
    h = steps.pop()
    if machine.camera is not None:
        period = max(1, round(1.0 / (drawn["camera_hz"] * h)))        # a whole number of steps per frame
        machine = replace(machine, camera=Camera(1.0 / (period * h), round(drawn["latency"] / h) * h,
                                                 drawn["sigma_xy"], drawn["sigma_theta"], seed=int(seed)))
    if machine.floor is not None:
        machine = replace(machine, floor=(*machine.floor[:2], drawn["floor_margin"]))
    over = {e: scene_overrides(rows[e], S.applying(priors, values, e), e) for e in machine.experiments}
    return machine, over


def judge_draw(name: str, seed: int) -> list[str]:
    """The primary verdict of every claim on machine `name` in draw `seed` (`draw_overrides`)."""
    machine, over = draw_overrides(_shared()[1][name], seed)
    return judge_machine(machine, over)["verdict"].tolist()


def support(names=None, draws: int = 100, *, seed: int = 0, workers: int = 2, progress=None) -> pd.DataFrame:
    """Each machine's claims judged at our values and in `draws` draws of the unstated ones: one row per
    (machine, claim) with the verdict at our values, the share of draws in which it holds (a Wilson 95 %
    interval), and whether it holds by construction.

    >>> support(["ideal"], draws=0)
    Traceback (most recent call last):
    ...
    ValueError: draws must be a whole number >= 1 (and at most 1e+100), got 0
    """
    machines = robot_machines()
    names = list(machines) if names is None else [choice("machine", n, tuple(machines)) for n in names]
    draws = whole_number("draws", draws, 1)
    seed = whole_number("seed", seed, 0)
    tasks = [(n, seed + i) for n in names for i in range(draws)]
    verdicts = map_tasks(judge_draw, tasks, workers=workers, progress=progress, label="robot", unit="draw")
    out = []
    for k, n in enumerate(names):
        table = judge_machine(machines[n])
        mine = verdicts[k * draws:(k + 1) * draws]
        held = {(r.experiment, r.claim): [v[i] == "holds" for v in mine] for i, r in enumerate(table.itertuples())}
        shares = C.support_table(held)
        table = table.merge(shares, on=["experiment", "claim"])
        out.append(table)
    out = pd.concat(out, ignore_index=True)
    out["typical"] = [S.typical(v, f) for v, f in zip(out["verdict"], out["holds_fraction"])]
    return out[["machine", "experiment", "claim", "source", "kind", "cls", "metric", "value", "rule", "verdict",
                "draws", "holds_fraction", "ci_low", "ci_high", "typical"]]


def survival(table: pd.DataFrame, machines=None) -> pd.DataFrame:
    """The paper's claims (stated or implied) against the machines: one row per claim, one column per
    machine, each cell its verdict at our values ('' where the machine does not judge it).

    >>> t = pd.DataFrame({"machine": ["ideal", "clipped"], "experiment": ["fig02"] * 2, "claim": ["x"] * 2,
    ...                   "source": ["stated"] * 2, "verdict": ["holds", "fails"]})
    >>> survival(t).to_dict("records")
    [{'experiment': 'fig02', 'claim': 'x', 'ideal': 'holds', 'clipped': 'fails'}]
    """
    paper = table[table["source"] != "ours"]
    machines = list(dict.fromkeys(paper["machine"])) if machines is None else list(machines)
    wide = paper.pivot_table(index=["experiment", "claim"], columns="machine", values="verdict",
                             aggfunc="first", sort=False).reindex(columns=machines).fillna("")
    wide.columns.name = None
    return wide.reset_index()


def fan_alpha_map(F_max_values, alphas, experiment: str = "fig03", allocation: str = "torque_first") -> pd.DataFrame:
    """For `experiment` (Fig 3) on fans [0, F_max] allocated by `allocation`, for every F_max and alpha:
    whether it reaches the target, keeps revolving round it and avoids the obstacle (the kinds reaches,
    revolves, avoids of data/claim_kinds.csv): one row per (F_max, alpha) with each verdict.

    >>> m = fan_alpha_map([4.5], [0.2], allocation="clip")
    >>> m[["allocation", "F_max", "alpha", "reaches", "revolves", "avoids"]].to_dict("records")
    [{'allocation': 'clip', 'F_max': 4.5, 'alpha': 0.2, 'reaches': 'holds', 'revolves': 'holds', 'avoids': 'holds'}]
    >>> fan_alpha_map([4.5], [0.2])["revolves"].tolist()     # torque first: it reaches, and wanders
    ['fails']
    """
    kinds = C.read_kinds()
    tests = {k: C.kind_of(kinds, k, "kelly") for k in ("reaches", "revolves", "avoids")}
    allocation = choice("allocation", allocation, kelly_model.ALLOCATIONS)
    F_max_values = [positive("F_max", finite_real("F_max", F)) for F in F_max_values]
    alphas = [positive("alpha", finite_real("alpha", a)) for a in alphas]
    if not F_max_values or not alphas:
        raise ValueError(f"F_max_values and alphas need a value each at least, got {len(F_max_values)} and "
                         f"{len(alphas)}")
    out = []
    for F_max in F_max_values:
        machine = Machine("map", "map", "map", (0.0, F_max), allocation, None, None, (experiment,))
        for alpha in alphas:
            m = measured(machine, experiment, {"alpha": alpha}, [d["metric"] for d in tests.values()])[2]
            out.append(dict(allocation=allocation, F_max=F_max, alpha=alpha, **{k: C.verdict(m[d["metric"]], d["op"], d["threshold"],
                                                                        d["margin"]) for k, d in tests.items()}))
    table = pd.DataFrame(out)
    table["all_hold"] = (table[list(tests)] == "holds").all(axis=1)
    return table


def judge_fleets(machine: Machine) -> pd.DataFrame:
    """The claims of notebook 08's fleets (`data/fleet_claims.csv`) judged with `machine`'s fans and
    allocation (a fleet has no camera or floor here: those are refused), marked by construction where a
    fan-limit claim cannot fail on fans as built.

    >>> judge_fleets(robot_machines()["camera"])
    Traceback (most recent call last):
    ...
    ValueError: the fleets run with fans and an allocation only; machine 'camera' has a camera
    """
    if machine.camera is not None or machine.floor is not None:
        raise ValueError(f"the fleets run with fans and an allocation only; machine {machine.name!r} has "
                         + ("a camera" if machine.camera is not None else "a floor"))
    claims = C.read_claims(DATA / "fleet_claims.csv", "fleet")
    needed = C.metrics_read(claims, sorted({c["experiment"] for c in claims} | C.references(claims)))
    settings = _shared()[2]
    rows = fleet_rows()
    found = {}
    for e, names in needed.items():
        setup = replace(fleet_setup(e, rows=rows), fan_limits=machine.fan_limits, allocation=machine.allocation)
        found[e] = fleet_metrics.metrics(setup.simulate(), setup, settings, names)
    return _judged(machine, claims, found)


__all__ = ["Machine", "robot_machines", "floor_scale", "floor_scene", "on_floor", "as_exerted",
           "claims_on", "measured", "judge_machine", "judge_fleets", "draw_overrides", "support", "survival", "fan_alpha_map"]
