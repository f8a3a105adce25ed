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

Each claim is also judged under its kind's other fair readings (`data/claim_readings.csv`): a claim
is robust when they all give its verdict, reading-dependent otherwise. Its `source` says whether the
paper states it, implies it, or it is ours (a variant, a control, a study beyond the paper).

`ClaimsReport` (varp/reports.py, re-exported here) is what notebooks 03 and 04 share.
"""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from .paths import DATA
from .tables import read_rows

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
READING_COLUMNS = ("kind", "model", "reading", "class", "metric", "op", "threshold", "margin", "why")
CLAIM_COLUMNS = ("experiment", "claim", "kind", "reference", "source", "expected", "why")
#: Where a claim comes from: a sentence of the paper (quoted in `why`), what a figure shows but the
#: text does not say, or ours (a variant, a control, a study beyond the paper).
SOURCES = ("stated", "implied", "ours")
KINDS = DATA / "claim_kinds.csv"
READINGS = DATA / "claim_readings.csv"
#: Every claims table of data/ (`<table>_claims.csv`): the model whose kinds it reads, and the notebook
#: that judges it. Notebook 07, varp.results and the web edition read this one list.
CLAIM_TABLES = {"kelly": ("kelly", "03_kelly_experiments"), "sphere": ("sphere", "04_sphere_mvarp"),
                "swarm": ("swarm", "01_levine_swarm"), "fleet": ("fleet", "08_cooperative_varp"),
                "sphere_fleet": ("sphere_fleet", "08_cooperative_varp"),
                "attitude": ("so3", "09_lie_groups_and_energy"), "energy": ("energy", "09_lie_groups_and_energy"),
                "corridor": ("kelly", "06_maps"), "numerics": ("numerics", "05_numerical_study"),
                "profile": ("profile", "07_unstated_parameters"), "robot": ("kelly", "10_robot_as_built")}


def _rows(path: Path, columns) -> list[tuple[str, dict]]:
    """(where, row) for every row of a CSV file with `#` comment lines, checking its columns."""
    return [(f"{path}, row {n}", row) for n, row in enumerate(read_rows(path, columns), start=2)]


def _definition(where: str, raw: dict, columns) -> dict:
    """One measurement of a kind (its primary definition or a reading), checked: a metric, an
    operator, a threshold (two numbers for 'in') and a margin in [0, 1) (0 for '==' and 'in')."""
    for col in columns:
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
    return dict(kind=raw["kind"], model=raw["model"], cls=raw["class"], metric=raw["metric"], op=op,
                threshold=tuple(numbers) if op == "in" else numbers[0], margin=margin, why=raw["why"])


def read_kinds(path=KINDS, readings=READINGS) -> dict:
    """The claim kinds, {(kind, model): definition}: one metric, operator, threshold and margin each,
    and `readings`, the kind's other fair readings of `data/claim_readings.csv` (a list, maybe empty).

    >>> kinds = read_kinds()
    >>> kinds[("reaches", "sphere")]["threshold"], kinds[("reaches", "kelly")]["threshold"]
    (0.1, 0.5)
    >>> [r["reading"] for r in kinds[("straight", "kelly")]["readings"]]
    ['five-degrees', 'twenty-degrees']
    """
    path = Path(path)
    out = {}
    for where, raw in _rows(path, KIND_COLUMNS):
        key = (raw["kind"], raw["model"])
        if key in out:
            raise ValueError(f"{where}: kind {raw['kind']!r} defined twice for model {raw['model']!r}")
        out[key] = _definition(where, raw, KIND_COLUMNS)
        out[key].update(history=raw.get("history", ""), readings=[])
    if readings is None:
        return out
    readings = Path(readings)
    for where, raw in _rows(readings, READING_COLUMNS):
        key = (raw["kind"], raw["model"])
        if key not in out:
            raise ValueError(f"{where}: reading {raw['reading']!r} of kind {raw['kind']!r}, which "
                             f"{path.name} does not define for model {raw['model']!r}")
        reading = _definition(where, raw, READING_COLUMNS)
        reading["reading"] = raw["reading"]
        if any(r["reading"] == raw["reading"] for r in out[key]["readings"]):
            raise ValueError(f"{where}: reading {raw['reading']!r} of {raw['kind']!r} given twice")
        if out[key]["cls"] == "absolute" and reading["cls"] != "absolute":
            raise ValueError(f"{where}: kind {raw['kind']!r} is absolute, so its claims have no reference "
                             f"for the {reading['cls']} reading {raw['reading']!r}")
        out[key]["readings"].append(reading)
    return out


#: Tables whose claims also use another model's kinds, in the same units: a fleet of Kelly robots
#: "reaches" as one robot does, and its mill is the swarm's.
KIND_FALLBACK = {"fleet": ("kelly", "swarm"), "sphere_fleet": ("sphere",)}


def kind_of(kinds: dict, name: str, model: str) -> dict:
    """The definition of kind `name` for `model`: its own, else that of a model it borrows from
    (`KIND_FALLBACK`), else the one for every model.

    >>> kind_of(read_kinds(), "reaches", "fleet")["threshold"]       # a fleet reaches as a Kelly robot
    0.5
    """
    for key in [(name, model), *((name, m) for m in KIND_FALLBACK.get(model, ())), (name, "all")]:
        if key in kinds:
            return kinds[key]
    known = sorted({k for k, m in kinds if m in (model, *KIND_FALLBACK.get(model, ()), "all")})
    raise ValueError(f"kind {name!r} is not defined for model {model!r} in {KINDS.name}; known: "
                     f"{', '.join(known)}")


def read_claims(path, model: str, kinds: dict | None = None) -> list[dict]:
    """Read a claims table, each row taking its kind's definition; errors name the file, row, column.

    A row's `kind` is a kind of `data/claim_kinds.csv`, or "not <kind>" for the paper's negation of
    the same statement (the same metric and threshold; the verdict is swapped). Its `source` is one of
    `SOURCES`. Each claim carries its kind's `readings` (data/claim_readings.csv), judged beside the
    kind's own definition.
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
        if raw["source"] not in SOURCES:
            raise ValueError(f"{where}, column 'source': {raw['source']!r} is not one of {list(SOURCES)}")
        agreed = raw.get("agreement", "")
        if agreed and agreed != "robust" and not agreed.startswith("reading-dependent: "):
            raise ValueError(f"{where}, column 'agreement': {agreed!r} is not 'robust' or "
                             "'reading-dependent: <readings>'")
        out.append(dict(experiment=raw["experiment"], claim=raw["claim"], kind=raw["kind"],
                        negated=negated, cls=kind["cls"], metric=kind["metric"], op=kind["op"],
                        threshold=kind["threshold"], margin=kind["margin"], readings=kind["readings"],
                        reference=raw["reference"], source=raw["source"], expected=raw["expected"],
                        expected_agreement=agreed or None, why=raw["why"]))
    return out


def claims_for(claims: list[dict], experiment: str) -> list[dict]:
    """The claims about one experiment.

    >>> claims_for([dict(experiment="a"), dict(experiment="b")], "b")
    [{'experiment': 'b'}]
    """
    return [c for c in claims if c["experiment"] == experiment]


def references(claims: list[dict]) -> set:
    """The other experiments these claims compare against.

    >>> references([dict(reference=""), dict(reference="fig08a")])
    {'fig08a'}
    """
    return {c["reference"] for c in claims if c["reference"]}


def metrics_read(claims: list[dict], experiments) -> dict:
    """{experiment: the metrics the claims read of it}, for each of `experiments` in order: a claim
    reads its metric of its experiment and, if comparative, of its reference.

    >>> metrics_read([dict(experiment="a", metric="m", reference="b", cls="comparative", op="<",
    ...                    threshold=1.0, margin=0.0)], ["a", "b"])
    {'a': ['m'], 'b': ['m']}
    """
    out = {e: [] for e in experiments}
    for c in claims:
        for d in _measurements(c):
            for e in (c["experiment"], c["reference"] if d["cls"] != "absolute" else ""):
                if e and d["metric"] not in out[e]:
                    out[e].append(d["metric"])
    return out


def _measurements(c: dict) -> list[dict]:
    """A claim's kind definition (its primary reading) and then each of its other readings."""
    return [dict(reading="primary", cls=c["cls"], metric=c["metric"], op=c["op"], threshold=c["threshold"],
                 margin=c["margin"]), *c.get("readings", ())]


def sig(x, digits: int = 4):
    """Round to `digits` significant figures, so printed numbers do not depend on a CPU's last bits.

    >>> sig(0.123456), sig(98765.4), sig(0.0)
    (0.1235, 98770.0, 0.0)
    """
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

    >>> shown(0.0004), shown(2.71828)
    (0.0, 2.72)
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


def _rule(c: dict, ref_value, negated: bool) -> str:
    op, t = c["op"], c["threshold"]
    text = f"in [{sig(t[0])}, {sig(t[1])}]" if op == "in" else f"{op} {sig(t)}"
    if c["cls"] != "absolute":
        text = f"ratio to {c['reference']} ({shown(ref_value)}) {text}"
    if c["margin"]:
        text += f" ±{c['margin']:.0%}"
    return ("not " if negated else "") + text


def judged(c: dict, d: dict, metrics: dict) -> tuple:
    """One measurement `d` of claim `c` (its primary definition or a reading) on computed metrics:
    (value, the reference's value or None, what is compared with the threshold, verdict).

    A comparative reading compares the ratio to the reference's value. A reference whose value is
    undefined or 0 (a reference run that never arrives) leaves the comparison undecided: inconclusive,
    unless the claim's own value is undefined too, which fails as an absolute value does.

    >>> c, d = dict(experiment="a", reference="b", negated=False), dict(cls="comparative", metric="w", op=">",
    ...                                                                 threshold=1.0, margin=0.1)
    >>> judged(c, d, {"a": {"w": 3.0}, "b": {"w": 2.0}})
    (3.0, 2.0, 1.5, 'holds')
    """
    m = metrics[c["experiment"]]
    if d["metric"] not in m:
        raise ValueError(f"claim {c['claim']!r}: unknown metric {d['metric']!r}; known: {', '.join(sorted(m))}")
    value = float(m[d["metric"]])
    if d["cls"] == "absolute":
        return value, None, value, verdict(value, d["op"], d["threshold"], d["margin"], c["negated"])
    ref_value = float(metrics[c["reference"]][d["metric"]])
    if not math.isfinite(ref_value) or ref_value == 0.0:
        return value, ref_value, math.nan, "inconclusive" if math.isfinite(value) else "fails"
    ratio = value / ref_value
    return value, ref_value, ratio, verdict(ratio, d["op"], d["threshold"], d["margin"], c["negated"])


def verdicts(c: dict, metrics: dict) -> dict:
    """{reading: verdict} of claim `c` on computed metrics, its kind's own definition ("primary")
    first, then each of its other readings.

    >>> c = dict(experiment="a", negated=False, cls="absolute", metric="m", op="<=", threshold=0.5, margin=0.0,
    ...          readings=[dict(reading="tight", cls="absolute", metric="m", op="<=", threshold=0.25, margin=0.0)])
    >>> verdicts(c, {"a": {"m": 0.3}})
    {'primary': 'holds', 'tight': 'fails'}
    """
    return {d["reading"]: judged(c, d, metrics)[3] for d in _measurements(c)}


def agreement(verdicts: dict) -> str:
    """"robust" when every reading gives the primary's verdict, else "reading-dependent: " and the
    readings that disagree.

    >>> agreement({"primary": "holds", "tight": "holds"}), agreement({"primary": "holds", "tight": "fails"})
    ('robust', 'reading-dependent: tight')
    """
    first = verdicts["primary"]
    other = [r for r, v in verdicts.items() if v != first]
    return "robust" if not other else "reading-dependent: " + ", ".join(other)


TABLE_COLUMNS = ["experiment", "claim", "source", "kind", "cls", "metric", "value", "rule", "flips_at",
                 "verdict", "readings", "agreement", "expected", "expected_agreement"]


def evaluate(claims: list[dict], metrics: dict) -> pd.DataFrame:
    """Judge claims on computed metrics: {experiment: {metric name: value}}.

    An absolute kind compares the metric with its threshold; a comparative (or by-construction) kind
    compares the ratio of the metric to the reference experiment's with its threshold (a factor).
    `flips_at` is the threshold at which the verdict would change: the value, or the ratio. Every
    claim is judged under its kind's definition (`verdict`) and under each of the kind's other readings
    (`readings`: "name: verdict (value)"); `agreement` says whether they all agree.
    """
    rows = []
    for c in claims:
        found = {}
        text = []
        for d in _measurements(c):
            value, ref_value, compared, v = judged(c, d, metrics)
            found[d["reading"]] = v
            if d["reading"] == "primary":
                primary = dict(value=shown(value), rule=_rule({**d, "reference": c["reference"]}, ref_value,
                                                                c["negated"]),
                               flips_at="-" if d["op"] in ("==", "in") else shown(compared))
            else:
                text.append(f"{d['reading']}: {v} ({shown(compared)})")
        rows.append(dict(experiment=c["experiment"], claim=c["claim"], source=c.get("source", "stated"),
                         kind=c["kind"], cls=c["cls"], metric=c["metric"], **primary,
                         verdict=found["primary"], readings="; ".join(text) or "-",
                         agreement=agreement(found), expected=c["expected"],
                         expected_agreement=c.get("expected_agreement")))
    return pd.DataFrame(rows, columns=TABLE_COLUMNS)


def report(table: pd.DataFrame) -> str:
    """The table as plain text, a verdict column a reader can scan (by-construction rows marked), with
    each claim's other readings and whether they agree."""
    out = table.copy()
    out["verdict"] = [v + (" (by construction)" if c == "construction" else "")
                      for v, c in zip(out["verdict"], out["cls"])]
    out = out.drop(columns=["expected", "expected_agreement", "cls", "metric"]).rename(columns={"flips_at": "flips at"})
    # the verdict next to the experiment, so a narrow page (the web edition's notebooks) shows it unscrolled
    out = out[["experiment", "verdict", *(c for c in out.columns if c not in ("experiment", "verdict"))]]
    with pd.option_context("display.max_colwidth", 80, "display.width", 400):
        return out.to_string(index=False)


def counts(table: pd.DataFrame) -> dict:
    """How many claims hold, fail or are inconclusive; by-construction rows counted apart.

    >>> counts(pd.DataFrame(dict(verdict=["holds", "fails", "holds"], cls=["absolute", "absolute", "construction"])))
    {'holds': 1, 'fails': 1, 'inconclusive': 0, 'by construction': 1}
    """
    sim = table[table["cls"] != "construction"]
    out = {v: int((sim["verdict"] == v).sum()) for v in VERDICTS}
    out["by construction"] = int((table["cls"] == "construction").sum())
    return out


def counts_by_source(table: pd.DataFrame) -> pd.DataFrame:
    """One row per source (stated, implied, ours): how many claims hold, fail, are inconclusive or hold
    by construction, and how many of them are robust to reading. `table` has the columns source, cls,
    verdict and agreement (a claims table, or the recorded verdicts)."""
    rows = []
    for source in SOURCES:
        t = table[table["source"] == source]
        row = dict(source=source, **counts(t), claims=len(t))
        row["robust to reading"] = int((t["agreement"] == "robust").sum())
        rows.append(row)
    return pd.DataFrame(rows).set_index("source")


def outward(low: float, high: float, digits: int = 2) -> str:
    """An interval rounded outward to `digits` decimals (the lower bound down, the upper up), so that
    the printed interval always holds the computed one.

    >>> outward(0.137, 0.245), outward(0.0, 1.0)
    ('[0.13, 0.25]', '[0.00, 1.00]')
    """
    f = 10 ** digits
    return f"[{math.floor(low * f + 1e-9) / f:.{digits}f}, {math.ceil(high * f - 1e-9) / f:.{digits}f}]"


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
    in which the claim holds and its Wilson 95 % interval (all rounded to 3 decimals).

    >>> support_table({("fig08", "reaches"): [True, True, False]})
      experiment    claim  draws  holds_fraction  ci_low  ci_high
    0      fig08  reaches      3           0.667   0.208    0.939
    """
    rows = []
    for (exp, claim), flags in held.items():
        n, k = len(flags), int(sum(flags))
        low, high = wilson(k, n)
        rows.append(dict(experiment=exp, claim=claim, draws=n, holds_fraction=round(k / n, 3),
                         ci_low=round(low, 3), ci_high=round(high, 3)))
    return pd.DataFrame(rows, columns=["experiment", "claim", "draws", "holds_fraction", "ci_low",
                                       "ci_high"])


def check(table: pd.DataFrame) -> None:
    """Assert that every computed verdict is the one recorded in the claims table, and, where the table
    records it (column `agreement`), whether its readings agree.

    >>> check(pd.DataFrame(dict(experiment=["a"], verdict=["holds"], expected=["holds"])))   # all as recorded
    """
    lines = differences(table)
    if lines:
        raise AssertionError("verdicts differ from data/ claims table:\n" + "\n".join(lines))


def differences(table: pd.DataFrame) -> list[str]:
    """Where a computed verdict, or its readings' agreement, is not the one the claims table records:
    one line each (empty when all are).

    >>> differences(pd.DataFrame([dict(experiment="a", claim="reaches", metric="m", value=0.7, rule="<= 0.5",
    ...                                verdict="fails", expected="holds")]))
    ["  a: 'reaches' (m = 0.7, <= 0.5): now fails, recorded holds"]
    """
    flipped = table[table["verdict"] != table["expected"]]
    lines = [f"  {r.experiment}: {r.claim!r} ({r.metric} = {r.value}, {r.rule}): "
             f"now {r.verdict}, recorded {r.expected}" for r in flipped.itertuples()]
    if "expected_agreement" in table:
        recorded = table[table["expected_agreement"].notna()]
        moved = recorded[recorded["agreement"] != recorded["expected_agreement"]]
        lines += [f"  {r.experiment}: {r.claim!r}: readings now {r.agreement} ({r.readings}), recorded "
                  f"{r.expected_agreement}" for r in moved.itertuples()]
    return lines


# The report base class lives in varp/reports.py; its names are varp.claims' too.
from .reports import ClaimsReport, run_folder  # noqa: E402, F401
