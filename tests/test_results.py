"""The README's results section is written from data/ (`python -m varp.results`) and must be current."""

import ast

import nbformat
import pytest

from varp import results as R
from varp.paths import ROOT
from varp.studies import integrators as N


@pytest.mark.slow
def test_the_readmes_results_section_and_the_values_are_what_fresh_runs_say():
    assert not R.stale(), "stale: run `.venv/bin/python -m varp.results`"


def test_the_readmes_results_section_is_what_the_committed_data_says():
    assert not R.stale(body=R.section()), "README.md's results section is stale: run `.venv/bin/python -m varp.results`"


def test_the_recorded_values_are_of_the_recorded_claims_with_their_verdicts():
    values = R.read_values().set_index(["experiment", "claim"])
    claims = R.claims_data().set_index(["experiment", "claim"])
    assert values.index.is_unique and values.index.isin(claims.index).all()
    assert (values["verdict"] == claims.loc[values.index, "verdict"]).all()
    assert set(claims[claims["table"].isin(["kelly", "sphere", "numerics", "profile"])].index) == set(values.index)


def test_the_section_separates_the_papers_claims_and_can_go_stale(tmp_path):
    body = R.section()
    claims = R.claims_data()
    stated = claims[claims["source"] == "stated"]
    assert f"**{len(stated)} stated claims**" in body
    failing = stated[(stated["verdict"] != "holds") & (stated["cls"] != "construction")]
    assert body.count("| [") == len(failing)                 # one row per stated claim that does not hold
    assert not any(f"{r.experiment}: {r.claim}]" in body for r in claims[claims["source"] != "stated"].itertuples())
    readme = tmp_path / "README.md"
    readme.write_text(f"x\n{R.BEGIN}\nold\n{R.END}\ny\n")
    assert R.stale(readme, body) == ["README.md"]
    R.write(readme, body)
    assert not R.stale(readme, body) and readme.read_text().startswith(f"x\n{R.BEGIN}\n") and readme.read_text().endswith(f"{R.END}\ny\n")


def test_the_readme_is_short():
    assert len((ROOT / "README.md").read_text().splitlines()) <= 125


def test_the_numerics_claims_are_recorded_from_notebook_05s_own_grids():
    """`varp.results` re-runs notebook 05's convergence study with `NUMERICS_GRIDS`: they must be its defaults."""
    nb = nbformat.read(ROOT / "notebooks" / "05_numerical_study.ipynb", 4)
    cell = next(c for c in nb.cells if "parameters" in c.metadata.get("tags", []))
    defaults = {}
    for node in ast.parse(cell.source).body:
        if isinstance(node, ast.AnnAssign):
            defaults[node.target.id] = ast.literal_eval(node.value)
    for name, value in N.NUMERICS_GRIDS.items():
        assert defaults[name] == value, name
