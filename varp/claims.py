"""The paper's claims as computed verdicts.

A claims table in `data/` (one row per claim) names, for each figure, the paper's words, the metric
that tests them, a comparison and a threshold (a number, or a multiple of the same metric in another
experiment), why that threshold, and the verdict our reproduction reached (`expected`: holds/fails).
`evaluate` computes each metric's value and whether the claim holds; `check` asserts that every
verdict is the recorded one, so a change of code or data that flips a verdict cannot pass unseen.
A claim that does not reproduce stays in the table with `holds = False`: it is reported, not dropped.

`ClaimsReport` is what notebooks 03 and 04 share: the experiments of a data table, each run once,
turned into metrics and judged against its claims table. A part's `report.py` says how to build a
set-up from a row (`build_setup`) and how to turn a run into metrics (`compute_metrics`).
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import pandas as pd

from ._checks import folder
from .paths import FIGURES, SETTINGS
from .tables import read_settings

OPS = {
    "<": lambda v, t: v < t,
    "<=": lambda v, t: v <= t,
    ">": lambda v, t: v > t,
    ">=": lambda v, t: v >= t,
    "==": lambda v, t: v == t,
    "in": lambda v, t: t[0] <= v <= t[1],
}
CLAIM_COLUMNS = ("experiment", "claim", "metric", "op", "threshold", "reference", "expected", "why")


def read_claims(path) -> list[dict]:
    """Read a claims table, checking each row; errors name the file, row and column."""
    path = Path(path)
    out = []
    with path.open(newline="") as fh:
        reader = csv.DictReader(row for row in fh if not row.lstrip().startswith("#"))
        missing = [c for c in CLAIM_COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            raise ValueError(f"{path}: missing columns {missing}")
        for line_no, raw in enumerate(reader, start=2):
            where = f"{path}, row {line_no}"
            for col in CLAIM_COLUMNS:
                if col != "reference" and not (raw.get(col) or "").strip():
                    raise ValueError(f"{where}, column {col!r}: missing value")
            op = raw["op"].strip()
            if op not in OPS:
                raise ValueError(f"{where}, column 'op': {op!r} is not one of {list(OPS)}")
            try:
                numbers = [float(x) for x in raw["threshold"].split()]
            except ValueError:
                raise ValueError(f"{where}, column 'threshold': {raw['threshold']!r} "
                                 "is not a number") from None
            if len(numbers) != (2 if op == "in" else 1):
                raise ValueError(f"{where}, column 'threshold': {op!r} takes "
                                 f"{2 if op == 'in' else 1} number(s), got {raw['threshold']!r}")
            expected = raw["expected"].strip()
            if expected not in ("holds", "fails"):
                raise ValueError(f"{where}, column 'expected': {expected!r} is not holds/fails")
            out.append(dict(experiment=raw["experiment"].strip(), claim=raw["claim"].strip(),
                            metric=raw["metric"].strip(), op=op,
                            threshold=tuple(numbers) if op == "in" else numbers[0],
                            reference=(raw.get("reference") or "").strip(),
                            expected=expected == "holds", why=raw["why"].strip()))
    return out


def claims_for(claims: list[dict], experiment: str) -> list[dict]:
    """The claims about one experiment."""
    return [c for c in claims if c["experiment"] == experiment]


def references(claims: list[dict]) -> set:
    """The other experiments these claims compare against."""
    return {c["reference"] for c in claims if c["reference"]}


def sig(x, digits: int = 4):
    """Round to `digits` significant figures, so printed numbers do not depend on a CPU's last bits."""
    if isinstance(x, bool) or x is None:
        return x
    x = float(x)
    if not math.isfinite(x) or x == 0.0:
        return x
    return round(x, digits - 1 - int(math.floor(math.log10(abs(x)))))


def shown(x):
    """A value as printed in a claims table: 3 significant figures, and 0 below 1e-3 in size.

    Three figures keep printed tables independent of a CPU's last bits; values that small (a closest
    approach of micrometres) are noise in the last bits of a long run, not information.
    """
    if isinstance(x, bool) or x is None:
        return x
    x = float(x)
    if math.isfinite(x) and abs(x) < 1e-3:
        return 0.0
    return sig(x, 3)


def _describe(op, threshold, reference, ref_value):
    if op == "in":
        return f"in [{sig(threshold[0])}, {sig(threshold[1])}]"
    if reference:
        factor = "" if threshold == 1.0 else f"{sig(threshold)} x "
        return f"{op} {factor}{reference} ({shown(ref_value * threshold)})"
    return f"{op} {sig(threshold)}"


def evaluate(claims: list[dict], metrics: dict) -> pd.DataFrame:
    """Evaluate claims against computed metrics: {experiment: {metric name: value}}.

    A metric that is undefined for the run (NaN: e.g. an arrival time for a robot that never
    arrives) makes its claim fail.
    """
    rows = []
    for c in claims:
        m = metrics[c["experiment"]]
        if c["metric"] not in m:
            raise ValueError(f"claim {c['claim']!r}: unknown metric {c['metric']!r}; "
                             f"known: {', '.join(sorted(m))}")
        value = float(m[c["metric"]])
        ref_value = None
        threshold = c["threshold"]
        if c["reference"]:
            ref_value = float(metrics[c["reference"]][c["metric"]])
            threshold = threshold * ref_value
        holds = (math.isfinite(value) and (ref_value is None or math.isfinite(ref_value))
                 and bool(OPS[c["op"]](value, threshold)))
        rows.append(dict(experiment=c["experiment"], claim=c["claim"], metric=c["metric"],
                         value=shown(value),
                         threshold=_describe(c["op"], c["threshold"], c["reference"], ref_value),
                         holds=holds, expected=c["expected"]))
    return pd.DataFrame(rows, columns=["experiment", "claim", "metric", "value", "threshold",
                                       "holds", "expected"])


def report(table: pd.DataFrame) -> str:
    """The table as plain text, with a verdict column a reader can scan."""
    shown = table.copy()
    shown["verdict"] = ["reproduced" if h else "NOT reproduced" for h in shown["holds"]]
    shown = shown.drop(columns=["expected"])
    with pd.option_context("display.max_colwidth", 60, "display.width", 200):
        return shown.to_string(index=False)


def check(table: pd.DataFrame) -> None:
    """Assert that every computed verdict is the one recorded in the claims table."""
    flipped = table[table["holds"] != table["expected"]]
    if len(flipped):
        lines = [f"  {r.experiment}: {r.claim!r} ({r.metric} = {r.value}, {r.threshold}): "
                 f"now {'holds' if r.holds else 'fails'}, recorded "
                 f"{'holds' if r.expected else 'fails'}" for r in flipped.itertuples()]
        raise AssertionError("verdicts differ from data/ claims table:\n" + "\n".join(lines))


# --------------------------------------------------------------------------------------------------
# the report base class: experiments of one table, their runs, metrics and claims
# --------------------------------------------------------------------------------------------------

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
    """

    def __init__(self, rows: dict, claims_path: Path, model: str, overrides: dict | None,
                 figures_dir, method: str):
        self.rows = rows
        self.claims_path = claims_path
        self.claims = read_claims(claims_path)
        self.settings = read_settings(SETTINGS, model)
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

    # -- shared ----------------------------------------------------------------------------------
    def select(self, selected: list) -> None:
        """Fix the selected experiments and build (and so check) their set-ups now, before any run."""
        self.selected = list(selected)
        self._setups = {e: self.build_setup(e, self.overrides) for e in self.selected}

    def is_selected(self, exp: str) -> bool:
        return exp in self.selected

    def setup(self, exp: str):
        """The set-up of `exp`: with the overrides if selected, the table's values otherwise."""
        if exp not in self._setups:
            self._setups[exp] = self.build_setup(exp, None)
        return self._setups[exp]

    def run(self, exp: str) -> pd.DataFrame:
        if exp not in self._runs:
            self._runs[exp] = self.setup(exp).simulate()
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
        """The table's rows in short, the values a reader compares with the captions."""
        out = pd.DataFrame([{c: self.rows[e][c] for c in cols} for e in self.rows], index=list(self.rows))
        for c in list_cols:
            out[c] = [" ".join(f"{v:g}" for v in vals) or "-" for vals in out[c]]
        return out
