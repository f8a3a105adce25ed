"""A re-run with overrides shows what it ran: the figure's parameter line and the printed tables carry
the run's values, the overridden ones marked, and its figures go to a folder of its own."""

import subprocess
import sys
from pathlib import Path

import matplotlib.text
import nbformat
import pytest

from varp.kelly.report import KellyReport
from varp.mvarp.report import SphereReport

ROOT = Path(__file__).resolve().parents[1]


def texts(fig) -> str:
    """Every text of a figure, its whitespace runs made one space (a header wraps long lines)."""
    return " ".join(" ".join(t.get_text() for t in fig.findobj(matplotlib.text.Text)).split())


def test_a_kelly_rerun_shows_the_alpha_it_ran(capsys):
    report = KellyReport("fig03", {"alpha": 0.5}, None)
    table = report.parameters()
    assert table.loc["fig03", "alpha"] == 0.5 and table.loc["fig03", "overridden"] == "alpha=0.5"
    assert table.loc["fig04", "overridden"] == "-"               # rows not run keep the table's values
    line = texts(report.show("fig03"))
    assert r"$\alpha$ = 0.5*" in line and "(* set by this run)" in line and r"$\alpha$ = 0.2" not in line
    assert "verdicts not checked" in capsys.readouterr().out


def test_a_value_we_chose_and_the_user_set_is_marked_as_theirs():
    line = texts(KellyReport("fig03", {"start_x": 1.0, "start_y": 2.0}, None).show("fig03"))
    assert "start (1, 2)*" in line                        # no longer our choice: no dagger
    line = texts(KellyReport("fig03", {"start_x": 1.0}, None).show("fig03"))
    assert "start (1, 0)†*" in line                       # y is still ours, x the run's


def test_a_sphere_rerun_marks_its_overridden_values():
    line = texts(SphereReport("fig17", {"alpha": 3.0, "h": 0.005}, None).show("fig17"))
    assert r"$\alpha$ = 3*" in line and "$h$ = 0.005*" in line


def test_a_table_run_marks_nothing():
    assert "*" not in texts(KellyReport("fig02", {}, None).show("fig02"))


def test_a_rerun_saves_into_a_folder_named_after_it(tmp_path):
    """(The README's example below writes the file itself; here only where each run would write.)"""
    assert KellyReport("fig03", {"alpha": 0.5}, tmp_path).figures_dir == tmp_path / "fig03_alpha=0.5"
    assert SphereReport("fig17", {"alpha": 3.0, "h": 0.005}, tmp_path).figures_dir == tmp_path / "fig17_alpha=3.0_h=0.005"
    assert KellyReport("fig02", {}, tmp_path).figures_dir == tmp_path          # a table run: make figures' folder
    assert KellyReport("fig03", {"alpha": None}, tmp_path).figures_dir == tmp_path   # None overrides nothing


@pytest.mark.slow
def test_the_readmes_rerun_example(tmp_path):
    """The README's command, as a user types it: the printed table says alpha = 0.5 for fig03, and the
    figure lands in its own folder."""
    out = tmp_path / "fig03_alpha05.ipynb"
    res = subprocess.run([sys.executable, "-m", "papermill", "--cwd", str(ROOT / "notebooks"), "--no-progress-bar",
                          str(ROOT / "notebooks" / "03_kelly_experiments.ipynb"), str(out),
                          "-p", "experiment", "fig03", "-p", "alpha", "0.5", "-p", "figures_dir", str(tmp_path)],
                         capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr[-3000:]
    cells = [c for c in nbformat.read(out, 4).cells if c.cell_type == "code"]
    printed = "".join(o.get("text", "") for c in cells for o in c.get("outputs", []))
    line = next(line for line in printed.splitlines() if line.startswith("fig03 "))
    assert "0.5" in line.split() and line.rstrip().endswith("alpha=0.5")
    assert (tmp_path / "fig03_alpha=0.5" / "fig03.png").exists()
