"""What notebook 10 calls: the robot as built (`varp.studies.robot`) run, judged, drawn and saved.

>>> check_parameters(draws=0, map_points=3, figures_dir=None, write_dir=None)
Traceback (most recent call last):
...
ValueError: draws must be a whole number >= 1 (and at most 1e+100), got 0
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from .. import claims as C
from ..checks import folder, whole_number
from ..io import write_text
from ..saving import save_into
from . import figures as F
from . import robot as R

#: The machines of the support figure, in its column order, and the one the floor figure draws.
AS_BUILT = "floor"
FLOOR_BASE = "floor_ideal"
FLOOR_FIGURES = ("fig03", "fig06", "fig08", "fig10")
#: Fig 3 on fans [0, F_max] against alpha: the map's ranges (`map_points` values each, F_max spaced
#: geometrically: the law's thrusts are small after the start, so the low limits are where it changes).
MAP_ALPHA = (0.1, 1.0)
MAP_F_MAX = (0.05, 4.5)
#: Fig 3's (alpha, F_max): the caption's alpha and section 3.1's fans.
PAPER_POINT = (0.2, 4.5)


def check_parameters(draws, map_points, figures_dir, write_dir) -> tuple:
    """Notebook 10's parameters, checked before any run: draws >= 1 of the unstated values per machine,
    map_points >= 2 values of alpha and of F_max on the map, and the two folders (None: nowhere)."""
    return (whole_number("draws", draws, 1), whole_number("map_points", map_points, 2),
            folder("figures_dir", figures_dir), folder("write_dir", write_dir))


def rounded(table: pd.DataFrame) -> pd.DataFrame:
    """The support table as the notebook prints it and data/robot_support.csv holds it: values to 3
    significant figures (so that the text nbval compares does not depend on the CPU's last bits)."""
    out = table.copy()
    out["value"] = [C.sig(v, 3) if isinstance(v, float) else v for v in out["value"]]
    return out


def write_support(table: pd.DataFrame, write_dir) -> Path | None:
    """Write the support table into `write_dir` (make figures moves it to data/), atomically."""
    if write_dir is None:
        return None
    return write_text(Path(write_dir) / R.ROBOT_SUPPORT.name, rounded(table).to_csv(index=False, lineterminator="\n"))


def check_at_our_values() -> None:
    """The verdicts at our values that the tables record: on the ideal machine those of
    data/kelly_claims.csv and data/robot_claims.csv, and the floor claims of data/robot_claims.csv on the
    floor with ideal fans. A change that flips one stops the notebook, naming it."""
    machines = R.robot_machines()
    ideal, floor = R.judge_machine(machines["ideal"]), R.judge_machine(machines[FLOOR_BASE])
    C.check(ideal)
    C.check(floor[floor["kind"] == "on_floor"])


def compare_committed(table: pd.DataFrame, path=R.ROBOT_SUPPORT) -> list[str]:
    """Where this run's verdicts at our values differ from the committed data/robot_support.csv's
    (make figures writes it at full size): [] when they agree."""
    committed = pd.read_csv(path)
    a = table.set_index(["machine", "experiment", "claim"])["verdict"]
    b = committed.set_index(["machine", "experiment", "claim"])["verdict"]
    out = [f"{k}: {b.get(k, 'absent')} committed, {v} now" for k, v in a.items() if b.get(k) != v]
    out += [f"{k}: committed, not judged now" for k in b.index if k not in a.index]
    return out


def show_survival(table: pd.DataFrame, figures_dir=None):
    """The survival figure (`varp.studies.figures.robot_survival`) of the support table, saved."""
    machines = {n: m.short for n, m in R.robot_machines().items()}
    fig = F.robot_survival(table, machines, "Which of the paper's claims survive the robot as built "
                                            "(section 3.1's fans, camera and floor)")
    return save_into(figures_dir, "robot_survival.png", fig)


def fan_map(points: int) -> pd.DataFrame:
    """Fig 3 on fans [0, F_max], each fan clipped alone and torque first, on a grid of `points` alphas
    by `points` F_max, with Fig 3's own point (`PAPER_POINT`) on it.

    >>> sorted(set(fan_map(2)["alpha"])), sorted(set(fan_map(2)["F_max"]))
    ([0.1, 0.2, 1.0], [0.05, 4.5])
    """
    F_max = sorted(set(np.round(np.geomspace(*MAP_F_MAX, points), 6).tolist()) | {PAPER_POINT[1]})
    alphas = sorted(set(np.round(np.linspace(*MAP_ALPHA, points), 6).tolist()) | {PAPER_POINT[0]})
    return pd.concat([R.fan_alpha_map(F_max, alphas, allocation=a) for a in R.kelly_model.ALLOCATIONS],
                     ignore_index=True)


def show_map(table: pd.DataFrame, figures_dir=None):
    """The fan limit against alpha for Fig 3, saved."""
    fig = F.fan_alpha_map(table, PAPER_POINT, "Fig 3 on fans that push between 0 and F_max: "
                                             "where it still reaches, revolves and avoids")
    return save_into(figures_dir, "robot_fan_alpha.png", fig)


def floor_runs(machine: str = AS_BUILT, base: str = FLOOR_BASE) -> list:
    """The runs the floor figure draws: for each of `FLOOR_FIGURES`, (experiment, run, set-up, the
    `base` machine's run, floor, scale, whether it hit an edge)."""
    machines = R.robot_machines()
    m, b = machines[machine], machines[base]
    out = []
    for e in FLOOR_FIGURES:
        run, setup, metrics = R.measured(m, e)
        base_run = R.measured(b, e)[0]
        scale = R.floor_scale(R.kelly_rows()[e], *m.floor)
        out.append((e, run, setup, base_run, m.floor, scale, metrics["floor_hits"] == 1.0))
    return out


def show_floor(table: pd.DataFrame, figures_dir=None):
    """Figs 3, 6, 8 and 10 on the floor, the robot as built over the ideal one, with the verdicts of
    their claims on the robot as built (from `table`, the support table), saved."""
    machines = R.robot_machines()
    claims = table[(table["machine"] == AS_BUILT) & table["experiment"].isin(FLOOR_FIGURES)
                   & (table["kind"] != "within_fan_limits")]       # by construction on these fans: notebook 10 lists them
    fig = F.robot_floor(floor_runs(), machines[AS_BUILT].label, f"{machines[FLOOR_BASE].label}, for comparison",
                        claims, "Figs 3, 6, 8 and 10 on section 3.1's floor of 6.5 m x 7.0 m, the robot as built")
    return save_into(figures_dir, "robot_floor.png", fig)


def recovered(table: pd.DataFrame, before: str = "clipped", after: str = "allocated") -> pd.DataFrame:
    """The paper's claims whose verdict at our values the allocation changes: one row each, with the
    verdict on `before` (fans clipped alone) and on `after` (torque first).

    >>> t = pd.DataFrame({"machine": ["clipped", "allocated"], "experiment": ["fig05"] * 2, "claim": ["x"] * 2,
    ...                   "source": ["stated"] * 2, "verdict": ["fails", "holds"]})
    >>> recovered(t).to_dict("records")
    [{'experiment': 'fig05', 'claim': 'x', 'clipped': 'fails', 'allocated': 'holds'}]
    """
    wide = R.survival(table, [before, after])
    return wide[wide[before] != wide[after]].reset_index(drop=True)


def fleets(names=("ideal", "clipped", "allocated")) -> pd.DataFrame:
    """Notebook 08's fleet claims on each machine of `names` (fans and allocation only): one row per
    claim, its verdict on each, by-construction marked."""
    machines = R.robot_machines()
    tables = [R.judge_fleets(machines[n]) for n in names]
    out = tables[0][["experiment", "claim", "kind"]].copy()
    for n, t in zip(names, tables):
        out[n] = [f"{v} (by construction)" if c == "construction" else v for v, c in zip(t["verdict"], t["cls"])]
    return out


def summary(table: pd.DataFrame) -> pd.DataFrame:
    """How many of the paper's claims (stated or implied) hold on each machine at our values, and how
    many of those hold in at least half the draws; by-construction claims are counted apart.

    >>> t = pd.DataFrame({"machine": ["ideal"] * 3, "experiment": ["fig02"] * 3, "claim": ["x", "y", "z"],
    ...                   "source": ["stated", "ours", "stated"], "cls": ["absolute", "absolute", "construction"],
    ...                   "verdict": ["holds", "fails", "holds"], "holds_fraction": [0.9, 0.0, 1.0]})
    >>> summary(t).to_dict("records")
    [{'machine': 'ideal', 'claims': 1, 'hold': 1, 'fail': 0, 'inconclusive': 0, 'hold in >= half the draws': 1, 'by construction': 1}]
    """
    paper = table[table["source"] != "ours"]
    rows = []
    for name, all_of in paper.groupby("machine", sort=False):
        g = all_of[all_of["cls"] != "construction"]
        rows.append({"machine": name, "claims": len(g), "hold": int((g["verdict"] == "holds").sum()),
                     "fail": int((g["verdict"] == "fails").sum()),
                     "inconclusive": int((g["verdict"] == "inconclusive").sum()),
                     "hold in >= half the draws": int((g["holds_fraction"] >= 0.5).sum()),
                     "by construction": len(all_of) - len(g)})
    return pd.DataFrame(rows)


def _listed(wide: pd.DataFrame) -> str:
    return "; ".join(f"{e} '{c}'" for e, c in zip(wide["experiment"], wide["claim"])) or "none"


def first_cell(table: pd.DataFrame) -> str:
    """Notebook 10's first cell, written from the support table (data/robot_support.csv, which
    `make figures` computes at full size): which of the paper's claims survive which machine.
    tests/test_robot.py checks that the committed notebook's first cell is this text."""
    machines = R.robot_machines()
    s = summary(table).set_index("machine")
    draws = int(table["draws"].iloc[0])
    wide = R.survival(table[table["cls"] != "construction"])
    lost = wide[(wide["ideal"] == "holds") & (wide["camera"] != "holds")]
    gained = wide[(wide["ideal"] != "holds") & (wide["camera"] == "holds")]
    floor = wide[wide["floor"] != ""]
    floor_lost = floor[(floor["ideal"] == "holds") & (floor["floor"] != "holds")]
    rec = recovered(table)
    rows = "\n".join(f"| {machines[n].label} | {r['hold']} of {r['claims']} | {r['fail']} | {r['inconclusive']} | "
                     f"{r['hold in >= half the draws']} | {r['by construction']} |" for n, r in s.iterrows())
    return f"""# 10 · The Kelly robot as built: which of the paper's claims survive

Section 3.1 describes a real machine: two ducted fans "each capable of producing up to 4.5 N of
continuous thrust", "a lab positioning system based on overhead cameras", and a floor of
"approximately 6.5 m × 7.0 m". The law of eqs 22-23 and every figure of the paper ignore all three.
This notebook runs the paper's Kelly experiments (Figs 2-14 and our variants) on the machines of
`data/robot_experiments.csv` and re-judges every claim of `data/kelly_claims.csv` on each, on the
thrusts the fans exert.

**What survives** (from `data/robot_support.csv`: the verdicts at our values, and {draws} draws of the
unstated values per machine; `make figures` writes it, and `tests/test_robot.py` checks this cell
against it). The paper's claims (stated or implied) that hold:

| machine | hold at our values | fail | inconclusive | hold in at least half the draws | by construction, not counted |
|---|---|---|---|---|---|
{rows}

- **Held on ideal fans, lost on the robot as built** (machine (d)): {_listed(lost)}.
- **Gained on the robot as built**: {_listed(gained)}.
- **On the floor** (Figs 3, 6, 8 and 10 scaled to fit, the clock claims left out), held on ideal fans
  in the plane and lost on the robot as built on the floor: {_listed(floor_lost)}.
- **The turn-first allocation** against each fan clipped alone (machine (c) against (b)) recovers
  {_listed(rec[rec["allocated"] == "holds"])}, and loses {_listed(rec[rec["clipped"] == "holds"])}.
"""
