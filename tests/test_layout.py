"""The house rules of `varp/`, checked: the equation index names real functions, one room per
concern, and notebooks that hold the story rather than the code."""

import ast
import importlib
import json
import re
from pathlib import Path

import pytest

import varp

ROOT = Path(__file__).resolve().parents[1]
MODULES = sorted((ROOT / "varp").rglob("*.py"))
INDEX = re.findall(r"^    (eqs? [\d\-]+)\s+(varp\.[\w.]+)\b.*$", varp.__doc__, flags=re.M)


def resolve(dotted: str):
    """The object a dotted name names: the longest importable module, then attributes."""
    parts = dotted.split(".")
    for k in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:k]))
        except ModuleNotFoundError:
            continue
        for attr in parts[k:]:
            obj = getattr(obj, attr)
        return obj
    raise ImportError(dotted)


def equations(label: str) -> set:
    """'eq 5' -> {5}; 'eq 20-23' -> {20, 21, 22, 23}."""
    numbers = [int(n) for n in re.findall(r"\d+", label)]
    return set(range(numbers[0], numbers[-1] + 1))


@pytest.mark.parametrize("label, name", INDEX)
def test_every_name_of_the_equation_index_exists_and_cites_its_equation(label, name):
    obj = resolve(name)
    doc = obj.__doc__ or ""
    module_doc = importlib.import_module(obj.__module__).__doc__ or "" if hasattr(obj, "__module__") else ""
    cited = {int(n) for n in re.findall(r"\beqs? (\d+)", doc + module_doc)}
    cited |= {n for a, b in re.findall(r"\beqs? (\d+)-(\d+)", doc + module_doc)
              for n in range(int(a), int(b) + 1)}
    assert equations(label) & cited, f"{name}'s docstrings do not cite {label}"


def test_the_index_covers_the_equations_the_code_implements():
    covered = set().union(*(equations(label) for label, _ in INDEX))
    assert {1, 2, 4, 5, 7, 20, 21, 22, 23, 29, 30, 31, 32, 40, 42, 52, 53} <= covered


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(ROOT)))
def test_no_module_is_over_500_lines_and_only_figures_import_matplotlib(path):
    text = path.read_text()
    assert len(text.splitlines()) <= 500
    imports = [n for n in ast.walk(ast.parse(text)) if isinstance(n, (ast.Import, ast.ImportFrom))]
    names = [a.name for n in imports if isinstance(n, ast.Import) for a in n.names]
    names += [n.module or "" for n in imports if isinstance(n, ast.ImportFrom)]
    if path.name != "figures.py":
        assert not [n for n in names if n.split(".")[0] == "matplotlib"]


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(ROOT)))
def test_imports_are_at_the_top_except_optional_heavy_ones(path):
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            for inner in ast.walk(node):
                if isinstance(inner, ast.Import):
                    modules = [a.name for a in inner.names]
                elif isinstance(inner, ast.ImportFrom):
                    modules = [inner.module or ""]
                else:
                    continue
                assert all(m.split(".")[0] in ("tqdm", "distributed") for m in modules), \
                    f"{path.name}:{inner.lineno} imports {modules} inside {node.name}"


@pytest.mark.parametrize("path", sorted((ROOT / "notebooks").glob("*.ipynb")), ids=lambda p: p.name)
def test_notebook_code_cells_are_short(path):
    for cell in json.loads(path.read_text())["cells"]:
        if cell["cell_type"] != "code" or "parameters" in cell["metadata"].get("tags", []):
            continue
        assert len("".join(cell["source"]).splitlines()) <= 25, "".join(cell["source"])[:200]


def public_definitions(path: Path):
    """The public definitions of a module: its functions and classes, and the methods of its classes,
    whose names do not start with _ (with the docstring of each)."""
    tree = ast.parse(path.read_text())
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)) and not node.name.startswith("_"):
            yield node.name, ast.get_docstring(node) or ""
            if isinstance(node, ast.ClassDef):
                for m in node.body:
                    if isinstance(m, ast.FunctionDef) and not m.name.startswith("_"):
                        yield f"{node.name}.{m.name}", ast.get_docstring(m) or ""


def test_at_least_half_the_public_definitions_have_an_example():
    """ModernRobotics gives every function an example; here at least half of varp's public functions,
    classes and methods have one (`make test` runs them as doctests: --doctest-modules varp)."""
    defs = [(p, name, ">>>" in doc) for p in MODULES for name, doc in public_definitions(p)]
    with_example = sum(has for _, _, has in defs)
    assert len(defs) > 300, "the count reads the package"
    assert with_example >= 0.5 * len(defs), \
        f"{with_example} of {len(defs)} public definitions have a >>> example, fewer than half"


def _private(name: str) -> bool:
    return name.startswith("_") and not name.startswith("__")


def private_imports(path: Path) -> list[str]:
    """The private names (one leading _) a module of varp takes from another: imported by name
    (`from .compiled import _integrate`), from a private module (`from .._checks import positive`,
    `import varp._checks`), or read off an imported module (`compiled._kelly_stage`,
    `kelly.compiled._kelly_field`)."""
    tree = ast.parse(path.read_text())
    found, modules = [], set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module != "__future__":
            where = f"{'.' * node.level}{node.module or ''}"
            if any(_private(part) for part in (node.module or "").split(".")):
                found.append(f"from {where} import {', '.join(a.name for a in node.names)}")
            for a in node.names:
                if _private(a.name):
                    found.append(f"from {where} import {a.name}")
                modules.add(a.asname or a.name)
        elif isinstance(node, ast.Import):
            for a in node.names:
                if any(_private(part) for part in a.name.split(".")):
                    found.append(f"import {a.name}")
                modules.add((a.asname or a.name).split(".")[0])
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and _private(node.attr):
            base = node.value
            while isinstance(base, ast.Attribute):
                base = base.value
            if isinstance(base, ast.Name) and base.id in modules:
                found.append(ast.unparse(node))
    return found


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(ROOT)))
def test_no_module_imports_another_modules_private_name(path):
    assert private_imports(path) == []


def test_the_private_import_check_finds_both_forms(tmp_path):
    f = tmp_path / "m.py"
    f.write_text("from .compiled import _integrate, simulate\nfrom . import compiled as C\nC._step(1)\nC.run()\n"
                 "from .._checks import positive\nimport varp._checks\nimport varp\nvarp.kelly.compiled._field(1)\n")
    assert private_imports(f) == ["from .compiled import _integrate", "from .._checks import positive",
                                  "import varp._checks", "C._step", "varp.kelly.compiled._field"]


BEYOND = re.findall(r"^    (\S.*?\S)\s{2,}(varp\.[\w.]+)$", varp.__doc__.split("Beyond the paper's equations")[1], flags=re.M)


@pytest.mark.parametrize("label, name", BEYOND)
def test_every_name_beyond_the_paper_in_the_index_exists(label, name):
    assert resolve(name).__doc__


def test_the_package_index_lists_every_folder_and_shared_module():
    listed = set(re.findall(r"^    ([\w]+(?:/|\.py))\s", varp.__doc__, flags=re.M))
    folders = {p.name + "/" for p in (ROOT / "varp").iterdir() if (p / "__init__.py").is_file()}
    modules = {p.name for p in (ROOT / "varp").glob("*.py") if p.name != "__init__.py"}
    assert folders | modules <= listed, f"not in varp's index: {sorted((folders | modules) - listed)}"
    assert len(BEYOND) >= 5


def test_the_numba_cache_is_keyed_on_every_file_the_compiled_loops_compile_from():
    """Every varp module whose names a compiled module uses inside its numba functions (or hands to
    njit) is in varp.numba_cache.COMPILED_FROM, so a change to it compiles the loops afresh."""
    from varp.numba_cache import COMPILED_FROM
    found = set()
    for path in MODULES:
        text = path.read_text()
        if "njit" not in text:
            continue
        tree = ast.parse(text)
        imported = {}                      # local name -> the varp module it comes from
        folder = path.parent.relative_to(ROOT / "varp").parts
        for node in tree.body:
            if isinstance(node, ast.ImportFrom) and node.level:
                base = folder[:len(folder) - (node.level - 1)]
                target = "/".join(base + tuple((node.module or "").split("."))).strip("/")
                for a in node.names:
                    module = f"{target}/{a.name}".strip("/") if not node.module else target
                    imported[a.asname or a.name] = module
        compiled = [n for n in ast.walk(tree) if isinstance(n, ast.FunctionDef)
                    and any("njit" in ast.unparse(d) for d in n.decorator_list)]
        used = {n.id for f in compiled for n in ast.walk(f) if isinstance(n, ast.Name)}
        used |= {n.value.id for f in compiled for n in ast.walk(f)
                 if isinstance(n, ast.Attribute) and isinstance(n.value, ast.Name)}
        wrapped = {ast.unparse(c.args[0]).split(".")[0] for c in ast.walk(tree) if isinstance(c, ast.Call)
                   and isinstance(c.func, ast.Call) and "njit" in ast.unparse(c.func) and c.args}
        for name in (used | wrapped) & set(imported):
            module = imported[name]
            file = module + ".py" if (ROOT / "varp" / (module + ".py")).is_file() else None
            if file and file != str(path.relative_to(ROOT / "varp")):
                found.add(file)
    assert {"potentials.py", "batch.py", "kelly/model.py", "manifolds/compiled.py"} <= found, f"the check reads the compiled modules: {found}"
    assert found <= set(COMPILED_FROM), f"compiled in but not keyed: {sorted(found - set(COMPILED_FROM))}"
