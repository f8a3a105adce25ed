"""The verdict on the paper, written from `data/` into the README: `python -m varp.results`
(`--check`: only say whether the README's section is stale).

The README's results section (between its `<!-- results -->` and `<!-- /results -->` lines) is
generated, never typed: the counts of the paper's stated claims (holds, fails, inconclusive, by
construction; how many robust to reading and to the prior), the table of the stated claims that do not
hold, each with its measured value, its other readings, its support under both priors and its main
driver, and the verdicts our geometry gets by luck. `tests/test_results.py` fails when the README's
section is not what this module writes from the committed data.

    claims_data()        every claim of every data/*_claims.csv, with its support and driver
    evaluated()          the Kelly, S^2 and numerics claims judged on fresh runs (values, readings)
    section(...)         the section's Markdown
    write(readme) / stale(readme)

Intervals are rounded outward (the lower bound down, the upper up), so a printed interval always
holds the computed one.
"""

from __future__ import annotations

import math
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

README = ROOT / "README.md"
BEGIN, END = "<!-- results -->", "<!-- /results -->"
#: Each claims table and the model whose kinds it reads (as notebook 07 lists them).
TABLES = {"kelly": "kelly", "sphere": "sphere", "swarm": "swarm", "numerics": "numerics", "profile": "profile",
          "fleet": "fleet",
          "sphere_fleet": "sphere_fleet", "attitude": "so3", "energy": "energy", "corridor": "kelly"}
#: The notebook that judges each table, for the links.
NOTEBOOK = {"kelly": "03_kelly_experiments", "sphere": "04_sphere_mvarp", "swarm": "01_levine_swarm",
            "numerics": "05_numerical_study", "profile": "07_unstated_parameters", "fleet": "08_cooperative_varp", "sphere_fleet": "08_cooperative_varp",
            "attitude": "09_lie_groups_and_energy", "energy": "09_lie_groups_and_energy", "corridor": "06_maps"}


def outward(low: float, high: float, digits: int = 2) -> str:
    """An interval rounded outward to `digits` decimals.

    >>> outward(0.137, 0.245), outward(0.0, 1.0)
    ('[0.13, 0.25]', '[0.00, 1.00]')
    """
    f = 10 ** digits
    return f"[{math.floor(low * f + 1e-9) / f:.{digits}f}, {math.ceil(high * f - 1e-9) / f:.{digits}f}]"


def claims_data(data=DATA) -> pd.DataFrame:
    """One row per claim of every claims table: table, experiment, claim, kind, cls, source, verdict
    (recorded), agreement (recorded, or '' where the table does not record it), and for the Kelly and
    S^2 claims their support under each prior and their main driver (narrow prior)."""
    data = Path(data)
    rows = []
    for table, model in TABLES.items():
        for c in C.read_claims(data / f"{table}_claims.csv", model):
            rows.append(dict(table=table, experiment=c["experiment"], claim=c["claim"], kind=c["kind"],
                             cls=c["cls"], source=c["source"], verdict=c["expected"],
                             agreement=c["expected_agreement"] or ""))
    out = pd.DataFrame(rows)
    support = pd.read_csv(data / "claim_support.csv")
    for prior in ("narrow", "broad"):
        s = support[support["prior"] == prior].set_index(["experiment", "claim"])
        joined = out.join(s[["holds_fraction", "ci_low", "ci_high", "typical"]], on=["experiment", "claim"])
        out[prior] = [f"{f:.2f} {outward(lo, hi)}" if pd.notna(f) else "–"
                      for f, lo, hi in zip(joined["holds_fraction"], joined["ci_low"], joined["ci_high"])]
        out[f"typical_{prior}"] = joined["typical"].fillna("")
    drivers = pd.read_csv(data / "claim_drivers.csv")
    d = drivers[drivers["prior"] == "narrow"].set_index(["experiment", "claim"])
    joined = out.join(d[["driver", "cut", "below", "above"]], on=["experiment", "claim"])
    out["driver"] = [(f"{r.driver}: holds in {r.below:.2f} of draws below {r.cut:g}, {r.above:.2f} above"
                      if isinstance(r.driver, str) and r.driver != "-" else "–") for r in joined.itertuples()]
    return out


def evaluated() -> pd.DataFrame:
    """The Kelly, S^2 and numerics claims judged on fresh runs at our geometry (the tables notebooks 03,
    04 and 05 print): value, rule and readings for each, keyed by experiment and claim."""
    tables = []
    for report_class in (KellyReport, SphereReport):
        report = report_class(experiment="all", figures_dir=None)
        tables += [report.claims_table(e) for e in report.selected if C.claims_for(report.claims, e)]
    tables.append(C.evaluate(C.read_claims(N.NUMERICS_CLAIMS, "numerics"), N.numerics_metrics(
        N.numerics_convergence(), floor=N.NUMERICS_GRIDS["error_floor"])))
    return pd.concat(tables, ignore_index=True)


def _count_line(t: pd.DataFrame) -> str:
    n = C.counts(t)
    parts = [f"{n['holds']} hold", f"{n['fails']} fail", f"{n['inconclusive']} are inconclusive"]
    if n["by construction"]:
        parts.append(f"{n['by construction']} hold by construction")
    return ", ".join(parts[:-1]) + " and " + parts[-1]


def section(data=DATA, values: pd.DataFrame | None = None) -> str:
    """The README's results section, in Markdown, from the committed data (and `values`, the claims
    judged on fresh runs: `evaluated()`, computed when not given)."""
    claims = claims_data(data)
    values = evaluated() if values is None else values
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
        link = f"[{r.experiment}: {r.claim}](notebooks/{NOTEBOOK[r.table]}.ipynb)"
        lines.append(f"| {link} | {r.verdict} | {value} | {readings} | {r.narrow} | {r.broad} | {r.driver} |")
    for prior in ("narrow", "broad"):
        lucky = sim[sim[f"typical_{prior}"] == "lucky"]
        names = "; ".join(f"{r.experiment} {r.claim} ({r.verdict})" for r in lucky.itertuples()) or "none"
        lines += ["", f"Lucky under the {prior} prior ({len(lucky)}: the verdict at our geometry is not the one "
                      f"most draws give): {names}."]
    dependent = recorded[recorded["agreement"] != "robust"]
    lines += ["", f"Reading-dependent ({len(dependent)}): "
              + "; ".join(f"{r.experiment} {r.claim} ({r.verdict}; {r.agreement.removeprefix('reading-dependent: ')})"
                          for r in dependent.itertuples()) + "."]
    return "\n".join(lines) + "\n"


def replaced(text: str, body: str) -> str:
    """`text` (the README) with its results section replaced by `body`."""
    pattern = re.compile(re.escape(BEGIN) + r"\n.*?" + re.escape(END), re.S)
    if not pattern.search(text):
        raise ValueError(f"the README has no {BEGIN} ... {END} section")
    return pattern.sub(lambda _: f"{BEGIN}\n{body}{END}", text)


def write(readme=README, body: str | None = None) -> Path:
    """Rewrite the README's results section from `data/`, atomically."""
    readme = Path(readme)
    text = replaced(readme.read_text(), section() if body is None else body)
    with atomic_path(readme, ".md") as tmp:
        Path(tmp).write_text(text)
    return readme


def stale(readme=README, body: str | None = None) -> bool:
    """Whether the README's results section differs from what `write` would put there."""
    text = Path(readme).read_text()
    return replaced(text, section() if body is None else body) != text


def main(argv) -> None:
    if argv == ["--check"]:
        if stale():
            raise SystemExit("README.md: its results section is stale; run `.venv/bin/python -m varp.results`")
        print("README.md: the results section is what data/ says")
    elif not argv:
        print(f"wrote {write()}")
    else:
        raise SystemExit(__doc__)


if __name__ == "__main__":
    main(sys.argv[1:])
