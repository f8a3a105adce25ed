"""The verdict on the paper, written from `data/` into the README: `python -m varp.results`
(`--check`: only say whether the README's section is stale).

The README's results section (between its `<!-- results -->` and `<!-- /results -->` lines) is
generated, never typed: the counts of the paper's stated claims (holds, fails, inconclusive, by
construction; how many robust to reading and to the prior), the table of the stated claims that do not
hold, each with its measured value, its other readings, its support under both priors and its main
driver, and the verdicts our geometry gets by luck. `tests/test_results.py` fails when the README's
section is not what this module writes from the committed data.

    claims_data()        every claim of every data/*_claims.csv, with its support and driver
    evaluated()          the Kelly, S^2, numerics and profile claims judged on fresh runs
                         (values, readings), written to data/claim_values.csv
    section(...)         the section's Markdown
    write(readme) / stale(readme)

Intervals are rounded outward (the lower bound down, the upper up), so a printed interval always
holds the computed one.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pandas as pd

from . import claims as C
from .io import atomic_path
from .kelly.report import KellyReport
from .mvarp.report import SphereReport
from .paths import DATA, ROOT
from .studies import integrators as N
from .studies import profiles

README = ROOT / "README.md"
#: The measured value, rule and readings of every Kelly, S^2, numerics and profile claim at our geometry
#: (what notebooks 03, 04, 05 and 07 print), for the README and the web edition: written by `write`.
VALUES = DATA / "claim_values.csv"
VALUE_COLUMNS = ["experiment", "claim", "metric", "value", "rule", "flips_at", "verdict", "readings", "agreement"]
BEGIN, END = "<!-- results -->", "<!-- /results -->"
def claims_data(data=DATA) -> pd.DataFrame:
    """One row per claim of every claims table: table, experiment, claim, kind, cls, source, verdict
    (recorded), agreement (recorded, or '' where the table does not record it), and for the Kelly and
    S^2 claims their support under each prior and their main driver (narrow prior)."""
    data = Path(data)
    rows = []
    for table, (model, _) in C.CLAIM_TABLES.items():
        for c in C.read_claims(data / f"{table}_claims.csv", model):
            rows.append(dict(table=table, experiment=c["experiment"], claim=c["claim"], kind=c["kind"],
                             cls=c["cls"], source=c["source"], verdict=c["expected"],
                             agreement=c["expected_agreement"] or ""))
    out = pd.DataFrame(rows)
    support = pd.read_csv(data / "claim_support.csv")
    for prior in ("narrow", "broad"):
        s = support[support["prior"] == prior].set_index(["experiment", "claim"])
        joined = out.join(s[["holds_fraction", "ci_low", "ci_high", "typical"]], on=["experiment", "claim"])
        out[prior] = [f"{f:.2f} {C.outward(lo, hi)}" if pd.notna(f) else "–"
                      for f, lo, hi in zip(joined["holds_fraction"], joined["ci_low"], joined["ci_high"])]
        out[f"typical_{prior}"] = joined["typical"].fillna("")
    drivers = pd.read_csv(data / "claim_drivers.csv")
    d = drivers[drivers["prior"] == "narrow"].set_index(["experiment", "claim"])
    joined = out.join(d[["driver", "cut", "below", "above"]], on=["experiment", "claim"])
    out["driver"] = [(f"{r.driver}: holds in {r.below:.2f} of draws below {r.cut:g}, {r.above:.2f} above"
                      if isinstance(r.driver, str) and r.driver != "-" else "–") for r in joined.itertuples()]
    return out


def evaluated() -> pd.DataFrame:
    """The Kelly, S^2, numerics and profile claims judged on fresh runs at our geometry (the tables
    notebooks 03, 04, 05 and 07 print): value, rule and readings for each (`VALUE_COLUMNS`)."""
    tables = []
    for report_class in (KellyReport, SphereReport):
        report = report_class(experiment="all", figures_dir=None)
        tables += [report.claims_table(e) for e in report.selected if C.claims_for(report.claims, e)]
    tables.append(C.evaluate(C.read_claims(N.NUMERICS_CLAIMS, "numerics"), N.numerics_metrics(
        N.numerics_convergence(), floor=N.NUMERICS_GRIDS["error_floor"])))
    tables.append(profiles.profile_table()[0])
    return pd.concat(tables, ignore_index=True)[VALUE_COLUMNS].astype({"value": float})


def read_values(path=VALUES) -> pd.DataFrame:
    """The committed `data/claim_values.csv`.

    >>> read_values().columns.tolist()
    ['experiment', 'claim', 'metric', 'value', 'rule', 'flips_at', 'verdict', 'readings', 'agreement']
    """
    return pd.read_csv(path, keep_default_na=False, na_values=[""], dtype={"flips_at": str})


def _values_text(values: pd.DataFrame) -> str:
    return values.to_csv(index=False, lineterminator="\n", float_format="%.6g")


def _count_line(t: pd.DataFrame) -> str:
    n = C.counts(t)
    parts = [f"{n['holds']} hold", f"{n['fails']} fail", f"{n['inconclusive']} are inconclusive"]
    if n["by construction"]:
        parts.append(f"{n['by construction']} hold by construction")
    return ", ".join(parts[:-1]) + " and " + parts[-1]


def section(data=DATA, values: pd.DataFrame | None = None) -> str:
    """The README's results section, in Markdown, from the committed data (`values`: the claims' measured
    values, by default `data/claim_values.csv`)."""
    claims = claims_data(data)
    values = read_values(Path(data) / VALUES.name) if values is None else values
    v = values.set_index(["experiment", "claim"])
    stated = claims[claims["source"] == "stated"]
    sim = stated[stated["cls"] != "construction"]
    recorded = sim[sim["agreement"] != ""]
    robust = recorded[recorded["agreement"] == "robust"]
    with_support = sim[sim["typical_narrow"].isin(["typical", "lucky"])]
    prior_robust = with_support[(with_support["typical_narrow"] == "typical") & (with_support["typical_broad"] == "typical")]
    lines = [f"Of the paper's **{len(stated)} stated claims** (a sentence of the paper each, quoted in `data/`), "
             f"{_count_line(stated)}.",
             "",
             "| verdict at our geometry | stated claims | robust to reading | typical under both priors |",
             "|---|---|---|---|"]
    for verdict in ("holds", "fails", "inconclusive"):
        n = int((sim["verdict"] == verdict).sum())
        rec = int((recorded["verdict"] == verdict).sum())
        rob = int((robust["verdict"] == verdict).sum())
        sup = int((with_support["verdict"] == verdict).sum())
        typ = int((prior_robust["verdict"] == verdict).sum())
        lines.append(f"| {verdict} | {n} | {rob} of {rec} | " + (f"{typ} of {sup} |" if sup else "– |"))
    other = claims[claims["source"] != "stated"]
    lines += ["",
              f"Robust to reading: every other fair reading of its words (`data/claim_readings.csv`) gives the "
              f"same verdict (recorded for the Kelly, S² and numerics tables). Typical under both priors: the "
              f"verdict is the one most of notebook 07's draws give, under the narrow and the broad ranges of "
              f"what the paper leaves unstated (Kelly and S² claims). Besides these, "
              f"{int((other['source'] == 'implied').sum())} claims are *implied* (a figure shows it, the text "
              f"does not say it) and {int((other['source'] == 'ours').sum())} are *ours* (variants, controls, "
              f"the future work of section 5); notebook 07 counts them apart.",
              "",
              "The stated claims that do not hold:",
              "",
              "| claim | verdict | value (rule) | other readings | support, narrow prior | broad prior | main driver (narrow) |",
              "|---|---|---|---|---|---|---|"]
    for r in sim[sim["verdict"] != "holds"].itertuples():
        key = (r.experiment, r.claim)
        if key in v.index:
            row = v.loc[key]
            value = f"{row['value']:g} ({row['rule']})"
            readings = row["readings"]
        else:
            value, readings = "–", "–"
        link = f"[{r.experiment}: {r.claim}](notebooks/{C.CLAIM_TABLES[r.table][1]}.ipynb)"
        lines.append(f"| {link} | {r.verdict} | {value} | {readings} | {r.narrow} | {r.broad} | {r.driver} |")
    lucky = []
    for prior in ("narrow", "broad"):
        found = sim[sim[f"typical_{prior}"] == "lucky"]
        names = "; ".join(f"{r.experiment} {r.claim} ({r.verdict})" for r in found.itertuples()) or "none"
        lucky.append(f"under the {prior} prior {len(found)}: {names}")
    lines += ["", "Lucky (the verdict at our geometry is not the one most draws give), " + "; and ".join(lucky) + "."]
    dependent = recorded[recorded["agreement"] != "robust"]
    lines += ["", f"Reading-dependent ({len(dependent)}): "
              + "; ".join(f"{r.experiment} {r.claim} ({r.verdict}; {r.agreement.removeprefix('reading-dependent: ')})"
                          for r in dependent.itertuples()) + "."]
    return "\n".join(lines) + "\n"


def replaced(text: str, body: str) -> str:
    """`text` (the README) with its results section replaced by `body`.

    >>> replaced(f"intro\\n{BEGIN}\\nold\\n{END}\\n", "new\\n")
    'intro\\n<!-- results -->\\nnew\\n<!-- /results -->\\n'
    >>> replaced("no section", "new\\n")
    Traceback (most recent call last):
    ...
    ValueError: the README has no <!-- results --> ... <!-- /results --> section
    """
    pattern = re.compile(re.escape(BEGIN) + r"\n.*?" + re.escape(END), re.S)
    if not pattern.search(text):
        raise ValueError(f"the README has no {BEGIN} ... {END} section")
    return pattern.sub(lambda _: f"{BEGIN}\n{body}{END}", text)


def write(readme=README, body: str | None = None, values=VALUES) -> Path:
    """Judge the claims on fresh runs into `data/claim_values.csv`, then rewrite the README's results
    section from `data/`, both atomically (with `body`, only the README, with that section).

    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     readme = Path(tmp, "README.md")
    ...     _ = readme.write_text(f"# VARP\\n{BEGIN}\\nold\\n{END}\\n")
    ...     print(write(readme, body="new\\n").read_text(), end="")
    # VARP
    <!-- results -->
    new
    <!-- /results -->
    """
    readme = Path(readme)
    if body is None:
        with atomic_path(values, ".csv") as tmp:
            Path(tmp).write_text(_values_text(evaluated()))
        body = section()
    text = replaced(readme.read_text(), body)
    with atomic_path(readme, ".md") as tmp:
        Path(tmp).write_text(text)
    return readme


def stale(readme=README, body: str | None = None, values=VALUES) -> list[str]:
    """What `write` would change: "README.md" when its results section is not what the data says,
    "claim_values.csv" when fresh runs give other values (with `body`, only the README is compared).

    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     readme = Path(tmp, "README.md")
    ...     _ = readme.write_text(f"# VARP\\n{BEGIN}\\nold\\n{END}\\n")
    ...     stale(readme, body="old\\n"), stale(readme, body="new\\n")
    ([], ['README.md'])
    """
    out = []
    if body is None:
        if _values_text(evaluated()) != Path(values).read_text():
            out.append(Path(values).name)
        body = section()
    text = Path(readme).read_text()
    if replaced(text, body) != text:
        out.append(Path(readme).name)
    return out


def main(argv) -> None:
    """The command line: no argument writes, `--check` only says what is stale; anything else shows
    the module's help.

    >>> try:
    ...     main(["--help"])
    ... except SystemExit as stop:
    ...     print(str(stop).splitlines()[0])
    The verdict on the paper, written from `data/` into the README: `python -m varp.results`
    """
    if argv == ["--check"]:
        old = stale()
        if old:
            raise SystemExit(f"stale: {', '.join(old)}; run `.venv/bin/python -m varp.results`")
        print("README.md and data/claim_values.csv are what the data and fresh runs say")
    elif not argv:
        print(f"wrote {write()}")
    else:
        raise SystemExit(__doc__)


if __name__ == "__main__":
    main(sys.argv[1:])
