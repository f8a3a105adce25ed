"""data/figures.csv, the manifest, is the one place a figure is declared: the committed files, the
experiment tables, the Makefile's batches, the gallery and `python -m varp split` all agree with it."""

import subprocess
import sys
from pathlib import Path

import pytest

from varp.manifest import MANIFEST, figures_of, paper_figures, read_manifest, split_tables
from varp.paths import DATA, ROOT
from varp.tables import read_rows

ROWS = read_manifest()


def ids_of(table: str) -> list[str]:
    rows = read_rows(DATA / table)
    return [r[next(iter(r))] for r in rows]


def test_every_committed_figure_file_is_declared_and_every_declared_file_is_committed():
    committed = subprocess.run(["git", "ls-files", "figures"], cwd=ROOT, capture_output=True, text=True,
                               check=True).stdout.split()
    declared = sorted(f"figures/{f}.{fmt}" for f, r in ROWS.items() for fmt in r["formats"])
    assert sorted(committed) == declared


def test_every_declared_row_is_in_its_experiment_table():
    for fig, r in ROWS.items():
        ids = [i for t in r["experiment_tables"] for i in ids_of(t)]
        assert set(r["rows"]) <= set(ids), f"{fig}: rows {set(r['rows']) - set(ids)} are in none of {r['experiment_tables']}"


@pytest.mark.parametrize("table", split_tables())
def test_every_row_of_a_split_table_is_drawn_by_exactly_one_figure(table):
    drawn = [i for r in ROWS.values() if r["batch"] in ("kelly", "sphere") and table in r["experiment_tables"]
             for i in r["rows"]]
    assert sorted(drawn) == sorted(ids_of(table))


def test_the_paper_figures_are_those_with_a_caption():
    captions = [r["figure"] for r in read_rows(DATA / "captions.csv")]
    assert list(paper_figures()) == captions


def test_the_claims_about_a_per_row_figure_are_about_its_declared_rows():
    for table in ("kelly_claims.csv", "sphere_claims.csv"):
        experiments = {r["experiment"] for r in read_rows(DATA / table)}
        declared = {i for r in ROWS.values() if table in r["claims_tables"] for i in r["rows"]}
        assert experiments <= declared, f"{table}: claims about undeclared experiments {experiments - declared}"


def test_make_batches_lists_the_manifests_figures():
    out = subprocess.run(["make", "-s", "--no-print-directory", "batches"], cwd=ROOT, capture_output=True,
                         text=True, check=True).stdout
    listed = {}
    for line in out.splitlines():
        name, _, *files = line.split()
        batch = name.rsplit("_", 1)[0] if name[-1].isdigit() else name
        listed.setdefault(batch, []).extend(f for f in files if f.startswith("figures/"))
    for batch, files in listed.items():
        expected = [f"figures/{f}.{fmt}" for f in figures_of(batch) for fmt in ROWS[f]["formats"]]
        assert sorted(files) == sorted(expected), batch


def test_a_bad_manifest_is_refused_naming_the_figure(tmp_path):
    text = MANIFEST.read_text()
    (tmp_path / "captions.csv").write_text("figure,caption\n")
    for name in {t for r in ROWS.values() for t in r["experiment_tables"] + r["claims_tables"]}:
        (tmp_path / name).write_text((DATA / name).read_text())
    header, first = [line for line in text.splitlines() if not line.startswith("#")][:2]
    cases = {"twice": (first, "declared twice"),
             "batch": (first.replace(",kelly,", ",kely,"), "batch 'kely'"),
             "formats": (first.replace(",png pdf,", ",pdf,"), "formats 'pdf'"),
             "notebook": (first.replace("03_kelly_experiments.ipynb", "03_kelly.ipynb"), "notebook '03_kelly.ipynb'"),
             "table": (first.replace("kelly_claims.csv", "kelly_claim.csv"), "kelly_claim.csv")}
    for case, (second, match) in cases.items():
        bad = tmp_path / "figures.csv"
        bad.write_text(f"{header}\n{first}\n{second}\n" if case == "twice" else f"{header}\n{second}\n")
        with pytest.raises(ValueError, match=match):
            read_manifest(bad)


def test_split_refuses_a_table_the_manifest_does_not_split(tmp_path):
    out = subprocess.run([sys.executable, "-m", "varp", "split", str(DATA / "maps.csv"), str(tmp_path)],
                         cwd=ROOT, capture_output=True, text=True)
    assert out.returncode != 0 and "maps.csv is not a table of data/figures.csv" in out.stderr
    assert not list(Path(tmp_path).iterdir())
