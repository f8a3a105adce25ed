"""The paper's claims as computed verdicts.

A claim's reading is fixed before its run. `data/claim_kinds.csv` holds one definition per kind of
statement the paper makes ("reaches", "avoids", "wider path than", ...): a metric, an operator, a
threshold, a margin and why, one per model where units differ. A claims table in `data/` (one row per
claim) names, for each figure, the paper's words, their kind (or "not <kind>"), the reference
experiment of a comparative kind, and the verdict our reproduction reached (`expected`). Every row
uses its kind's definition unchanged; no row carries a threshold of its own.

Verdicts are holds / fails / inconclusive: a value (or, for a comparison, a ratio) within the kind's
margin of its threshold is inconclusive. By-construction kinds (a value the parameters fix whatever
the simulation does) are reported but not counted as reproduced. `evaluate` computes each verdict and
the threshold at which it would flip; `check` asserts that every verdict is the recorded one, so a
change of code or data that flips a verdict cannot pass unseen. A claim that does not reproduce stays
in the table: it is reported, not dropped.

`ClaimsReport` is what notebooks 03 and 04 share: the experiments of a data table, each run once,
turned into metrics and judged against its claims table. A part's `report.py` says how to build a
set-up from a row (`build_setup`) and how to turn a run into metrics (`compute_metrics`).
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import pandas as pd

from ._checks import folder
from .paths import DATA, FIGURES, SETTINGS
from .tables import read_rows, read_settings

OPS = {
    "<": lambda v, t: v < t,
    "<=": lambda v, t: v <= t,
    ">": lambda v, t: v > t,
    ">=": lambda v, t: v >= t,
    "==": lambda v, t: v == t,
    "in": lambda v, t: t[0] <= v <= t[1],
}
CLASSES = ("absolute", "comparative", "construction")
VERDICTS = ("holds", "fails", "inconclusive")
KIND_COLUMNS = ("kind", "model", "class", "metric", "op", "threshold", "margin", "why")
CLAIM_COLUMNS = ("experiment", "claim", "kind", "reference", "expected", "why")
KINDS = DATA / "claim_kinds.csv"


def _rows(path: Path, columns) -> list[tuple[str, dict]]:
    """(where, row) for every row of a CSV file with `#` comment lines, checking its columns."""
    return [(f"{path}, row {n}", row) for n, row in enumerate(read_rows(path, columns), start=2)]


def read_kinds(path=KINDS) -> dict:
    """The claim kinds, {(kind, model): definition}: one metric, operator, threshold and margin each.

    >>> kinds = read_kinds()
    >>> kinds[("reaches", "sphere")]["threshold"], kinds[("reaches", "kelly")]["threshold"]
    (0.1, 0.5)
    """
    path = Path(path)
    out = {}
    for where, raw in _rows(path, KIND_COLUMNS):
        for col in KIND_COLUMNS:
            if not raw[col]:
                raise ValueError(f"{where}, column {col!r}: missing value")
        op = raw["op"]
        if op not in OPS:
            raise ValueError(f"{where}, column 'op': {op!r} is not one of {list(OPS)}")
        if raw["class"] not in CLASSES:
            raise ValueError(f"{where}, column 'class': {raw['class']!r} is not one of {list(CLASSES)}")
        try:
            numbers = [float(x) for x in raw["threshold"].split()]
            margin = float(raw["margin"])
        except ValueError:
            raise ValueError(f"{where}: threshold {raw['threshold']!r} and margin {raw['margin']!r} "
                             "must be numbers") from None
        if len(numbers) != (2 if op == "in" else 1):
            raise ValueError(f"{where}, column 'threshold': {op!r} takes "
                             f"{2 if op == 'in' else 1} number(s), got {raw['threshold']!r}")
        if not 0.0 <= margin < 1.0 or (op in ("==", "in") and margin):
            raise ValueError(f"{where}, column 'margin': must be in [0, 1), and 0 for '==' and 'in', "
                             f"got {margin!r}")
        key = (raw["kind"], raw["model"])
        if key in out:
            raise ValueError(f"{where}: kind {raw['kind']!r} defined twice for model {raw['model']!r}")
        out[key] = dict(kind=raw["kind"], model=raw["model"], cls=raw["class"], metric=raw["metric"],
                        op=op, threshold=tuple(numbers) if op == "in" else numbers[0],
                        margin=margin, why=raw["why"])
    return out


#: Tables whose claims also use another model's kinds, in the same units: a fleet of Kelly robots
#: "reaches" as one robot does, and its mill is the swarm's.
KIND_FALLBACK = {"fleet": ("kelly", "swarm"), "sphere_fleet": ("sphere",)}


def kind_of(kinds: dict, name: str, model: str) -> dict:
    """The definition of kind `name` for `model`: its own, else that of a model it borrows from
    (`KIND_FALLBACK`), else the one for every model."""
    for key in [(name, model), *((name, m) for m in KIND_FALLBACK.get(model, ())), (name, "all")]:
        if key in kinds:
            return kinds[key]
    known = sorted({k for k, m in kinds if m in (model, *KIND_FALLBACK.get(model, ()), "all")})
    raise ValueError(f"kind {name!r} is not defined for model {model!r} in {KINDS.name}; known: "
                     f"{', '.join(known)}")


def read_claims(path, model: str, kinds: dict | None = None) -> list[dict]:
    """Read a claims table, each row taking its kind's definition; errors name the file, row, column.

    A row's `kind` is a kind of `data/claim_kinds.csv`, or "not <kind>" for the paper's negation of
    the same statement (the same metric and threshold; the verdict is swapped).
    """
    path = Path(path)
    kinds = read_kinds() if kinds is None else kinds
    out = []
    for where, raw in _rows(path, CLAIM_COLUMNS):
        for col in CLAIM_COLUMNS:
            if col != "reference" and not raw[col]:
                raise ValueError(f"{where}, column {col!r}: missing value")
        words = raw["kind"].split()
        negated = len(words) == 2 and words[0] == "not"
        if len(words) != (2 if negated else 1):
            raise ValueError(f"{where}, column 'kind': {raw['kind']!r} is not '<kind>' or 'not <kind>'")
        try:
            kind = kind_of(kinds, words[-1], model)
        except ValueError as err:
            raise ValueError(f"{where}, column 'kind': {err}") from None
        if (kind["cls"] == "absolute") == bool(raw["reference"]):
            raise ValueError(f"{where}, column 'reference': kind {kind['kind']!r} is {kind['cls']}, so it "
                             f"{'takes no' if kind['cls'] == 'absolute' else 'needs a'} reference "
                             f"(got {raw['reference']!r})")
        if raw["expected"] not in VERDICTS:
            raise ValueError(f"{where}, column 'expected': {raw['expected']!r} is not one of {list(VERDICTS)}")
        out.append(dict(experiment=raw["experiment"], claim=raw["claim"], kind=raw["kind"],
                        negated=negated, cls=kind["cls"], metric=kind["metric"], op=kind["op"],
                        threshold=kind["threshold"], margin=kind["margin"],
                        reference=raw["reference"], expected=raw["expected"], why=raw["why"]))
    return out


def claims_for(claims: list[dict], experiment: str) -> list[dict]:
    """The claims about one experiment."""
    return [c for c in claims if c["experiment"] == experiment]


def references(claims: list[dict]) -> set:
    """The other experiments these claims compare against."""
    return {c["reference"] for c in claims if c["reference"]}


def metrics_read(claims: list[dict], experiments) -> dict:
    """{experiment: the metrics the claims read of it}, for each of `experiments` in order: a claim
    reads its metric of its experiment and, if comparative, of its reference.

    >>> metrics_read([dict(experiment="a", metric="m", reference="b")], ["a", "b"])
    {'a': ['m'], 'b': ['m']}
    """
    out = {e: [] for e in experiments}
    for c in claims:
        for e in (c["experiment"], c["reference"]):
            if e and c["metric"] not in out[e]:
                out[e].append(c["metric"])
    return out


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


def verdict(value: float, op: str, threshold, margin: float = 0.0, negated: bool = False) -> str:
    """holds / fails / inconclusive for `value op threshold`, "not" of it when `negated`.

    A value within `margin` x |threshold| of the threshold is inconclusive: the statement is read at a
    precision the paper does not give. An undefined value (NaN: e.g. the orbit of a robot that never
    arrives) supports neither the statement nor its negation: it fails.

    >>> verdict(0.3, "<=", 0.5, 0.1), verdict(0.53, "<=", 0.5, 0.1), verdict(0.7, "<=", 0.5, 0.1)
    ('holds', 'inconclusive', 'fails')
    >>> verdict(0.7, "<=", 0.5, 0.1, negated=True), verdict(float("nan"), "<=", 0.5, negated=True)
    ('holds', 'fails')
    >>> verdict(1.0, ">=", 1.0), verdict(1.0, ">", 1.0)     # margin 0: no grey zone
    ('holds', 'fails')
    """
    if not math.isfinite(value):
        return "fails"
    if margin > 0 and op not in ("==", "in") and abs(value - threshold) <= margin * abs(threshold):
        return "inconclusive"
    ok = bool(OPS[op](value, threshold))
    return "holds" if ok != negated else "fails"


def _rule(c: dict, ref_value) -> str:
    op, t = c["op"], c["threshold"]
    text = f"in [{sig(t[0])}, {sig(t[1])}]" if op == "in" else f"{op} {sig(t)}"
    if c["reference"]:
        text = f"ratio to {c['reference']} ({shown(ref_value)}) {text}"
    if c["margin"]:
        text += f" ±{c['margin']:.0%}"
    return ("not " if c["negated"] else "") + text


def evaluate(claims: list[dict], metrics: dict) -> pd.DataFrame:
    """Judge claims on computed metrics: {experiment: {metric name: value}}.

    An absolute kind compares the metric with its threshold; a comparative (or by-construction) kind
    compares the ratio of the metric to the reference experiment's with its threshold (a factor).
    `flips_at` is the threshold at which the verdict would change: the value, or the ratio.
    """
    rows = []
    for c in claims:
        m = metrics[c["experiment"]]
        if c["metric"] not in m:
            raise ValueError(f"claim {c['claim']!r}: unknown metric {c['metric']!r}; "
                             f"known: {', '.join(sorted(m))}")
        value = float(m[c["metric"]])
        ref_value, judged = None, value
        if c["reference"]:
            ref_value = float(metrics[c["reference"]][c["metric"]])
            judged = value / ref_value if math.isfinite(ref_value) and ref_value != 0 else math.nan
        rows.append(dict(experiment=c["experiment"], claim=c["claim"], kind=c["kind"], cls=c["cls"],
                         metric=c["metric"], value=shown(value), rule=_rule(c, ref_value),
                         flips_at="-" if c["op"] in ("==", "in") else shown(judged),
                         verdict=verdict(judged, c["op"], c["threshold"], c["margin"], c["negated"]),
                         expected=c["expected"]))
    return pd.DataFrame(rows, columns=["experiment", "claim", "kind", "cls", "metric", "value", "rule",
                                       "flips_at", "verdict", "expected"])


def report(table: pd.DataFrame) -> str:
    """The table as plain text, a verdict column a reader can scan (by-construction rows marked)."""
    out = table.copy()
    out["verdict"] = [v + (" (by construction)" if c == "construction" else "")
                      for v, c in zip(out["verdict"], out["cls"])]
    out = out.drop(columns=["expected", "cls", "metric"]).rename(columns={"flips_at": "flips at"})
    with pd.option_context("display.max_colwidth", 60, "display.width", 250):
        return out.to_string(index=False)


def counts(table: pd.DataFrame) -> dict:
    """How many claims hold, fail or are inconclusive; by-construction rows counted apart."""
    sim = table[table["cls"] != "construction"]
    out = {v: int((sim["verdict"] == v).sum()) for v in VERDICTS}
    out["by construction"] = int((table["cls"] == "construction").sum())
    return out


def wilson(k: int, n: int, z: float = 1.959964) -> tuple[float, float]:
    """Wilson score interval (95 % for the default z) of a share k/n: it stays inside [0, 1] and is
    not empty at k = 0 or k = n, unlike the normal approximation.

    >>> [round(v, 4) for v in wilson(0, 10)], [round(v, 4) for v in wilson(50, 100)]
    ([0.0, 0.2775], [0.4038, 0.5962])
    """
    if n <= 0 or not 0 <= k <= n:
        raise ValueError(f"wilson needs 0 <= k <= n and n > 0, got k = {k!r}, n = {n!r}")
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    # at k = 0 (k = n) the bound is exactly 0 (1): centre - half would leave a rounding error
    return (0.0 if k == 0 else max(0.0, centre - half)), (1.0 if k == n else min(1.0, centre + half))


def support_table(held: dict) -> pd.DataFrame:
    """{(experiment, claim): [holds in draw 1, draw 2, ...]} as one row per claim: the draws, the share
    in which the claim holds and its Wilson 95 % interval (all rounded to 3 decimals)."""
    rows = []
    for (exp, claim), flags in held.items():
        n, k = len(flags), int(sum(flags))
        low, high = wilson(k, n)
        rows.append(dict(experiment=exp, claim=claim, draws=n, holds_fraction=round(k / n, 3),
                         ci_low=round(low, 3), ci_high=round(high, 3)))
    return pd.DataFrame(rows, columns=["experiment", "claim", "draws", "holds_fraction", "ci_low",
                                       "ci_high"])


def check(table: pd.DataFrame) -> None:
    """Assert that every computed verdict is the one recorded in the claims table."""
    flipped = table[table["verdict"] != table["expected"]]
    if len(flipped):
        lines = [f"  {r.experiment}: {r.claim!r} ({r.metric} = {r.value}, {r.rule}): "
                 f"now {r.verdict}, recorded {r.expected}" for r in flipped.itertuples()]
        raise AssertionError("verdicts differ from data/ claims table:\n" + "\n".join(lines))


# --------------------------------------------------------------------------------------------------
# the report base class: experiments of one table, their runs, metrics and claims
# --------------------------------------------------------------------------------------------------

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
