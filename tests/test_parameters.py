"""A misspelt papermill parameter stops every notebook in its first cells, naming the close match
(varp/parameters.py), instead of running the table's values silently."""

import json
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

from varp.parameters import assigned_names, unknown_parameters

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))


def parameters_cell(path):
    code = [c for c in nbformat.read(path, 4).cells if c.cell_type == "code"]
    k = next(k for k, c in enumerate(code) if "parameters" in c.metadata.get("tags", []))
    return k, code


def misspelt(name: str) -> str:
    """The name with its last two letters swapped (alpha -> alpah)."""
    return name[:-2] + name[-1] + name[-2]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_every_notebook_checks_its_parameter_names_first(path):
    k, code = parameters_cell(path)
    assert k == 0 and "refuse_unknown_parameters(In)" in code[1].source
    declared = assigned_names(code[0].source)
    assert declared, "the parameters cell assigns its parameters"
    history = ["", code[0].source, "# Parameters\n" + "".join(f"{misspelt(n)} = 1\n" for n in declared[:1])]
    assert unknown_parameters(history) == [(misspelt(declared[0]), [declared[0]])]


def test_the_close_matches_are_named_and_known_names_pass():
    history = ["", "alpha = None\nCa_T = None\nCr_T = None", "# Parameters\nalpha = 0.5\nCa_t = 2\nbeta = 1\n"]
    assert unknown_parameters(history) == [("Ca_t", ["Ca_T"]), ("beta", [])]
    assert unknown_parameters(["", "alpha = None", "# Parameters\nalpha = 0.5\n"]) == []


@pytest.mark.parametrize("path", [pytest.param(p, marks=[] if p.name.startswith("03") else pytest.mark.slow)
                                  for p in NOTEBOOKS], ids=lambda p: p.name)
def test_papermill_refuses_a_misspelt_parameter_in_the_first_cells(tmp_path, path):
    k, code = parameters_cell(path)
    name = assigned_names(code[0].source)[0]
    out = tmp_path / path.name
    res = subprocess.run([sys.executable, "-m", "papermill", "--cwd", str(ROOT / "notebooks"), "--no-progress-bar",
                          str(path), str(out), "-p", misspelt(name), "1"], capture_output=True, text=True, timeout=300)
    assert res.returncode != 0
    assert f"unknown parameter '{misspelt(name)}' (did you mean '{name}'?)" in res.stderr, res.stderr[-2000:]
    cells = [c for c in json.loads(out.read_text())["cells"] if c["cell_type"] == "code"]
    failed = [i for i, c in enumerate(cells) if any(o.get("output_type") == "error" for o in c.get("outputs", []))]
    assert failed == [2], failed     # parameters, papermill's injected cell, then this check: nothing else ran


@pytest.mark.parametrize("build, experiment, overrides, message", [
    ("kelly", "fig03", {"lr_O": -1}, r"\(experiment fig03\): lr_O must be > 0 where Cr_O = 3.0 is non-zero, got -1.0"),
    ("kelly", "fig03", {"Cr_T": 1, "lr_T": -2}, r"lr_T must be > 0 where Cr_T = 1.0 is non-zero, got -2.0"),
    ("kelly", "fig03", {"Cr_O": -1}, r"Cr_O must be >= 0, got -1.0"),
    ("sphere", "fig17", {"lr_O": 0}, r"\(panel fig17\): lr_O must be > 0 where Cr_O = 2.0 is non-zero, got 0.0"),
    ("sphere", "fig17", {"la_T": -1}, r"la_T must be > 0 where Ca_T = 5.0 is non-zero, got -1.0"),
])
def test_a_bad_magnitude_is_named_as_the_user_typed_it(build, experiment, overrides, message):
    from varp.kelly.setups import kelly_setup
    from varp.mvarp.setups import sphere_setup
    with pytest.raises(ValueError, match=message):
        (kelly_setup if build == "kelly" else sphere_setup)(experiment, overrides)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_help_notebook_gives_every_parameters_type(path):
    """`papermill --help-notebook` reads each parameter's annotation (`alpha: float = None  # ...`)."""
    from papermill.inspection import inspect_notebook
    found = inspect_notebook(str(path))
    assert found and set(found) == set(assigned_names(parameters_cell(path)[1][0].source))
    untyped = [name for name, p in found.items() if p["inferred_type_name"] in ("None", "Unknown type")]
    assert untyped == []
