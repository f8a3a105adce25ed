"""The report base class: the experiments of one table, their runs, metrics and claims.

`ClaimsReport` is what notebooks 03, 04, 08 and 09 share: the experiments of a data table, each run
once, turned into metrics and judged against its claims table (`varp.claims`). A part's `report.py`
says how to build a set-up from a row (`build_setup`) and how to turn a run into metrics
(`compute_metrics`). `varp.claims` re-exports both names.
"""

from __future__ import annotations

import re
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
        raise NotImplementedError

    def compute_metrics(self, run, setup) -> dict:
        raise NotImplementedError

    def simulate(self, setup):
        """One run of a set-up: its own `simulate()` (the model) unless a subclass has a faster twin."""
        return setup.simulate()

    # -- shared ----------------------------------------------------------------------------------
    def select(self, selected: list) -> None:
        """Fix the selected experiments and build (and so check) their set-ups now, before any run. A
        run with overrides saves its figures in a folder of its own under `figures_dir`, named after
        it (`run_folder`), so that it never overwrites the figure of another run."""
        self.selected = list(selected)
        self._setups = {e: self.build_setup(e, self.overrides) for e in self.selected}
        if self.overrides and self.figures_dir is not None:
            self.figures_dir = self.figures_dir / run_folder(self.selected, self.overrides)

    def is_selected(self, exp: str) -> bool:
        return exp in self.selected

    def setup(self, exp: str):
        """The set-up of `exp`: with the overrides if selected, the table's values otherwise."""
        if exp not in self._setups:
            self._setups[exp] = self.build_setup(exp, None)
        return self._setups[exp]

    def run(self, exp: str) -> pd.DataFrame:
        if exp not in self._runs:
            self._runs[exp] = self.simulate(self.setup(exp))
        return self._runs[exp]

    def metrics(self, exp: str) -> dict:
        if exp not in self._metrics:
            self._metrics[exp] = self.compute_metrics(self.run(exp), self.setup(exp))
        return self._metrics[exp]

    def claims_table(self, exp: str) -> pd.DataFrame:
        mine = claims_for(self.claims, exp)
        needed = {exp} | references(mine)
        return evaluate(mine, {e: self.metrics(e) for e in needed})

    def provenance(self, exp: str) -> str:
        row = self.rows[exp]
        return (f"stated by the paper: {' '.join(row['stated'])}\n"
                f"chosen by us:        {' '.join(row['chosen'])}\n"
                f"why: {row['why']}")

    def overridden_title(self, title: str) -> str:
        if self.overrides:
            title += "  [overridden: " + ", ".join(f"{k}={v}" for k, v in self.overrides.items()) + "]"
        return title

    def judge(self, table: pd.DataFrame) -> None:
        """Print the claims table; hold it to the recorded verdicts unless parameters were changed."""
        print(report(table))
        if self.overrides:
            print(f"verdicts not checked against {self.claims_path.name}: parameters overridden")
        else:
            check(table)

    def parameter_table(self, cols: list, list_cols=()) -> pd.DataFrame:
        """The table's rows in short, the values a reader compares with the captions. With overrides,
        a selected row shows the values its run uses, and a last column names what was overridden."""
        rows = {e: self.setup(e).row if self.overrides and self.is_selected(e) else self.rows[e] for e in self.rows}
        out = pd.DataFrame([{c: rows[e][c] for c in cols} for e in rows], index=list(rows))
        for c in list_cols:
            out[c] = [" ".join(f"{v:g}" for v in vals) or "-" for vals in out[c]]
        if self.overrides:
            out["overridden"] = [", ".join(f"{k}={rows[e][k]}" for k in rows[e].get("overridden", ())) or "-"
                                 for e in rows]
        return out
