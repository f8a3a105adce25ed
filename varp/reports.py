"""The report base class: the experiments of one table, their runs, metrics and claims.

`ClaimsReport` is what notebooks 03, 04, 08 and 09 share: the experiments of a data table, each run
once, turned into metrics and judged against its claims table (`varp.claims`). A part's `report.py`
says how to build a set-up from a row (`build_setup`) and how to turn a run into metrics
(`compute_metrics`). `varp.claims` re-exports both names.
"""

from __future__ import annotations

import re
import tempfile
from pathlib import Path

import pandas as pd

from .checks import folder
from .claims import check, claims_for, evaluate, read_claims, references, report
from .paths import FIGURES, SETTINGS
from .tables import read_settings

def run_folder(selected, overrides: dict) -> str:
    """The folder a run with overrides writes into, named after the run: its experiments, then each
    override as the user gave it, by name.

    >>> run_folder(["fig03"], {"alpha": 0.5}), run_folder(["fig06"], {"obstacles_x": "10 11", "Cr_O": 2})
    ('fig03_alpha=0.5', 'fig06_Cr_O=2_obstacles_x=10,11')
    """
    text = "_".join(selected) + "".join(f"_{k}={v}" for k, v in sorted(overrides.items()))
    return re.sub(r"[^A-Za-z0-9._=,+-]", "-", re.sub(r"\s+", ",", text.strip()))

class ClaimsReport:
    """Experiments of one table, their runs, metrics and claims.

    Parameters
    ----------
    rows : dict
        The table's rows, {id: row}.
    claims_path : Path
        Its claims table.
    model : str
        Its rows of data/metric_settings.csv.
    overrides : dict
        Values replacing the table's for the selected experiments (None entries are ignored).
    figures_dir : path or None
        Where figures are saved (None: not saved). With overrides it must not be `figures/`.
    method : str
        The integrator every run uses.
    settings_model : str, optional
        Whose rows of data/metric_settings.csv the metrics use (default: `model`'s).

    A part subclasses it with `build_setup`, `simulate` and `compute_metrics`; the examples' `toy_report`
    is a whole one (its class `_Toy`, below: a run is two positions, its metric a barrier crossing).

    >>> report = toy_report()
    >>> report.select(["a"])
    >>> report.claims_table("a")[["claim", "value", "verdict"]]
               claim  value verdict
    0  never crosses    0.0   holds
    """

    def __init__(self, rows: dict, claims_path: Path, model: str, overrides: dict | None,
                 figures_dir, method: str, settings_model: str | None = None):
        self.rows = rows
        self.claims_path = claims_path
        self.claims = read_claims(claims_path, model)
        self.settings = read_settings(SETTINGS, settings_model or model)
        self.method = method
        self.overrides = {k: v for k, v in (overrides or {}).items() if v is not None}
        self.figures_dir = Path(figures_dir) if folder("figures_dir", figures_dir) is not None else None
        if (self.overrides and self.figures_dir is not None
                and self.figures_dir.resolve() == FIGURES.resolve()):
            raise ValueError("a run with overridden parameters must not write into the committed "
                             f"figures/ folder; pass figures_dir under build/ (got {figures_dir!r})")
        for c in self.claims:
            if c["experiment"] not in self.rows:
                raise ValueError(f"{claims_path}: claim about unknown experiment {c['experiment']!r}")
        self.selected = []
        self._setups = {}
        self._runs = {}
        self._metrics = {}

    # -- what a subclass provides ----------------------------------------------------------------
    def build_setup(self, exp: str, overrides: dict | None):
        """The set-up of experiment `exp` with `overrides` applied: a subclass provides it.

        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as tmp:                  # a claims table with no claims
        ...     claims = Path(tmp, "claims.csv")
        ...     _ = claims.write_text("experiment,claim,kind,reference,source,expected,why\\n")
        ...     report = ClaimsReport({"a": {}}, claims, "kelly", None, None, "euler")
        >>> report.build_setup("a", None)
        Traceback (most recent call last):
        ...
        NotImplementedError
        """
        raise NotImplementedError

    def compute_metrics(self, run, setup) -> dict:
        """The metrics {name: value} of a run of `setup`: a subclass provides them.

        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as tmp:                  # a claims table with no claims
        ...     claims = Path(tmp, "claims.csv")
        ...     _ = claims.write_text("experiment,claim,kind,reference,source,expected,why\\n")
        ...     report = ClaimsReport({"a": {}}, claims, "kelly", None, None, "euler")
        >>> report.compute_metrics(pd.DataFrame({"x": [0.0]}), None)
        Traceback (most recent call last):
        ...
        NotImplementedError
        """
        raise NotImplementedError

    def simulate(self, setup):
        """One run of a set-up: its own `simulate()` (the model) unless a subclass has a faster twin.

        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as tmp:                  # a claims table with no claims
        ...     claims = Path(tmp, "claims.csv")
        ...     _ = claims.write_text("experiment,claim,kind,reference,source,expected,why\\n")
        ...     report = ClaimsReport({"a": {}}, claims, "kelly", None, None, "euler")
        >>> from types import SimpleNamespace
        >>> report.simulate(SimpleNamespace(simulate=lambda: pd.DataFrame({"x": [0.0, 1.0]})))
             x
        0  0.0
        1  1.0
        """
        return setup.simulate()

    # -- shared ----------------------------------------------------------------------------------
    def select(self, selected: list) -> None:
        """Fix the selected experiments and build (and so check) their set-ups now, before any run. A
        run with overrides saves its figures in a folder of its own under `figures_dir`, named after
        it (`run_folder`), so that it never overwrites the figure of another run.

        >>> report = toy_report(overrides={"x0": -2.0}, figures_dir="build/toy")
        >>> report.select(["a"])
        >>> report.selected, report.figures_dir.as_posix()
        (['a'], 'build/toy/a_x0=-2.0')
        """
        self.selected = list(selected)
        self._setups = {e: self.build_setup(e, self.overrides) for e in self.selected}
        if self.overrides and self.figures_dir is not None:
            self.figures_dir = self.figures_dir / run_folder(self.selected, self.overrides)

    def is_selected(self, exp: str) -> bool:
        """Whether `exp` is among the selected experiments (`select`).

        >>> report = toy_report()
        >>> report.select(["a"])
        >>> report.is_selected("a"), report.is_selected("b")
        (True, False)
        """
        return exp in self.selected

    def setup(self, exp: str):
        """The set-up of `exp`: with the overrides if selected, the table's values otherwise.

        >>> report = toy_report(overrides={"x0": -2.0})
        >>> report.select(["a"])
        >>> report.setup("a"), report.setup("b")
        ({'x0': -2.0}, {'x0': -0.5})
        """
        if exp not in self._setups:
            self._setups[exp] = self.build_setup(exp, None)
        return self._setups[exp]

    def run(self, exp: str) -> pd.DataFrame:
        """The run of `exp` (`simulate` of its set-up), made once and then kept.

        >>> report = toy_report()
        >>> report.run("b")
             x
        0 -0.5
        1  0.5
        >>> report.run("b") is report.run("b")
        True
        """
        if exp not in self._runs:
            self._runs[exp] = self.simulate(self.setup(exp))
        return self._runs[exp]

    def metrics(self, exp: str) -> dict:
        """The metrics of `exp`'s run (`compute_metrics`), computed once and then kept.

        >>> report = toy_report()
        >>> report.metrics("a"), report.metrics("b")
        ({'barrier_crossings': 0.0}, {'barrier_crossings': 1.0})
        """
        if exp not in self._metrics:
            self._metrics[exp] = self.compute_metrics(self.run(exp), self.setup(exp))
        return self._metrics[exp]

    def claims_table(self, exp: str) -> pd.DataFrame:
        """The claims about `exp` judged on its metrics and those of the experiments they compare with.

        >>> report = toy_report()
        >>> report.claims_table("a")[["claim", "rule", "verdict"]]
                   claim    rule verdict
        0  never crosses  == 0.0   holds
        """
        mine = claims_for(self.claims, exp)
        needed = {exp} | references(mine)
        return evaluate(mine, {e: self.metrics(e) for e in needed})

    def provenance(self, exp: str) -> str:
        """Which of `exp`'s values the paper states and which we chose, and why.

        >>> rows = {"a": {"stated": ["alpha", "h"], "chosen": ["theta0"], "why": "the paper gives no start"}}
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as tmp:                  # a claims table with no claims
        ...     claims = Path(tmp, "claims.csv")
        ...     _ = claims.write_text("experiment,claim,kind,reference,source,expected,why\\n")
        ...     report = ClaimsReport(rows, claims, "kelly", None, None, "euler")
        >>> print(report.provenance("a"))
        stated by the paper: alpha h
        chosen by us:        theta0
        why: the paper gives no start
        """
        row = self.rows[exp]
        return (f"stated by the paper: {' '.join(row['stated'])}\n"
                f"chosen by us:        {' '.join(row['chosen'])}\n"
                f"why: {row['why']}")

    def overridden_title(self, title: str) -> str:
        """`title`, followed by the overridden values when there are any.

        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as tmp:                  # a claims table with no claims
        ...     claims = Path(tmp, "claims.csv")
        ...     _ = claims.write_text("experiment,claim,kind,reference,source,expected,why\\n")
        ...     report = ClaimsReport({"a": {}}, claims, "kelly", {"alpha": 2}, None, "euler")
        >>> report.overridden_title("Fig 3")
        'Fig 3  [overridden: alpha=2]'
        """
        if self.overrides:
            title += "  [overridden: " + ", ".join(f"{k}={v}" for k, v in self.overrides.items()) + "]"
        return title

    def judge(self, table: pd.DataFrame) -> None:
        """Print the claims table; hold it to the recorded verdicts unless parameters were changed.

        >>> report = toy_report()
        >>> report.judge(report.claims_table("a"))
        experiment verdict         claim source          kind  value   rule flips at readings agreement
                 a   holds never crosses   ours never_crosses    0.0 == 0.0        -        -    robust
        """
        print(report(table))
        if self.overrides:
            print(f"verdicts not checked against {self.claims_path.name}: parameters overridden")
        else:
            check(table)

    def parameter_table(self, cols: list, list_cols=()) -> pd.DataFrame:
        """The table's rows in short, the values a reader compares with the captions. With overrides,
        a selected row shows the values its run uses, and a last column names what was overridden.

        >>> rows = {"a": {"alpha": 1.0, "lr_O": [0.5, 1.0]}, "b": {"alpha": 2.0, "lr_O": []}}
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as tmp:                  # a claims table with no claims
        ...     claims = Path(tmp, "claims.csv")
        ...     _ = claims.write_text("experiment,claim,kind,reference,source,expected,why\\n")
        ...     report = ClaimsReport(rows, claims, "kelly", None, None, "euler")
        >>> report.parameter_table(["alpha", "lr_O"], ("lr_O",))
           alpha   lr_O
        a    1.0  0.5 1
        b    2.0      -
        """
        rows = {e: self.setup(e).row if self.overrides and self.is_selected(e) else self.rows[e] for e in self.rows}
        out = pd.DataFrame([{c: rows[e][c] for c in cols} for e in rows], index=list(rows))
        for c in list_cols:
            out[c] = [" ".join(f"{v:g}" for v in vals) or "-" for vals in out[c]]
        if self.overrides:
            out["overridden"] = [", ".join(f"{k}={rows[e][k]}" for k in rows[e].get("overridden", ())) or "-"
                                 for e in rows]
        return out


class _Toy(ClaimsReport):
    """The report of the examples (the class docstring's Toy): a run is two positions 1 apart, and its
    one metric whether it crosses a barrier at x = 0."""

    def build_setup(self, exp, overrides):
        return {**self.rows[exp], **(overrides or {})}

    def simulate(self, setup):
        return pd.DataFrame({"x": [setup["x0"], setup["x0"] + 1.0]})

    def compute_metrics(self, run, setup):
        return {"barrier_crossings": float(run["x"].iloc[0] < 0 < run["x"].iloc[-1])}


def toy_report(overrides=None, figures_dir=None) -> ClaimsReport:
    """The examples' report: rows a (x0 = 0.5) and b (x0 = -0.5), one claim "a never crosses".

    >>> toy_report().metrics("b")
    {'barrier_crossings': 1.0}
    """
    with tempfile.TemporaryDirectory() as tmp:
        claims = Path(tmp, "claims.csv")
        claims.write_text("experiment,claim,kind,reference,source,expected,why\n"
                          "a,never crosses,never_crosses,,ours,holds,a toy claim\n")
        return _Toy({"a": {"x0": 0.5}, "b": {"x0": -0.5}}, claims, "kelly", overrides, figures_dir, "euler")
