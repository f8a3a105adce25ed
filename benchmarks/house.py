"""The house of varp/ in numbers: modules, lines, the largest functions, examples, private imports,
the potential's slope spelt out, and (where the `duplicates` command is on the PATH) what it finds.

    python benchmarks/house.py                 this checkout
    python benchmarks/house.py --rev ebe03cc   the package as it was at a commit (read from git)

No timing: the numbers are the code's shape, the same on every machine.
"""

from __future__ import annotations

import argparse
import ast
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from test_layout import private_imports, public_definitions  # noqa: E402  (the tests' own readings)


def functions(path: Path):
    """(qualified name, lines) of every function and method of a module."""
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.ClassDef):
            for m in node.body:
                if isinstance(m, ast.FunctionDef):
                    yield f"{node.name}.{m.name}", m.end_lineno - m.lineno + 1
        elif isinstance(node, ast.FunctionDef) and node.col_offset == 0:
            yield node.name, node.end_lineno - node.lineno + 1


def docstring_lines(path: Path) -> int:
    """How many lines of a module are docstrings (of the module, its classes and functions)."""
    tree = ast.parse(path.read_text())
    n = 0
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)) and node.body:
            first = node.body[0]
            if isinstance(first, ast.Expr) and isinstance(getattr(first, "value", None), ast.Constant) \
                    and isinstance(first.value.value, str):
                n += first.end_lineno - first.lineno + 1
    return n


def house(package: Path, label: str) -> None:
    modules = sorted(package.rglob("*.py"))
    lines = {p: len(p.read_text().splitlines()) for p in modules}
    defs = [(p, n, ">>>" in d) for p in modules for n, d in public_definitions(p)]
    slope = [f"{p.relative_to(package.parent)}:{i}" for p in modules if p.name != "potentials.py"
             for i, line in enumerate(p.read_text().splitlines(), 1)
             if "exp(-d" in line and not line.lstrip().startswith(("#", '"', "V", "u ="))
             and '"""' not in line]
    private = [(p.relative_to(package.parent), f) for p in modules for f in private_imports(p)]
    print(f"## {label}")
    docs = sum(docstring_lines(p) for p in modules)
    print(f"modules: {len(modules)} in {len({p.parent for p in modules})} folders; lines: {sum(lines.values())} "
          f"({sum(lines.values()) - docs} outside docstrings); "
          f"largest module: {max(lines.values())} lines ({max(lines, key=lines.get).relative_to(package.parent)})")
    print(f"public definitions: {len(defs)}, with a >>> example: {sum(h for *_, h in defs)} "
          f"({100 * sum(h for *_, h in defs) / len(defs):.0f} %)")
    print(f"code lines spelling exp(-d outside potentials.py: {len(slope)}" + (f" ({', '.join(slope)})" if slope else ""))
    print(f"private names imported across modules: {len(private)}"
          + (": " + ", ".join(f"{p} {f}" for p, f in private) if private else ""))
    biggest = sorted(((n, p.relative_to(package.parent), k) for p in modules for n, k in functions(p)),
                     key=lambda t: -t[2])[:8]
    print("largest functions: " + "; ".join(f"{n} ({p}) {k}" for n, p, k in biggest))
    if shutil.which("duplicates"):
        out = subprocess.run(["duplicates", "--most", "20", "--seconds", "60"], cwd=package, capture_output=True,
                             text=True).stdout
        print("duplicates in varp/:\n" + "\n".join("    " + line for line in out.splitlines()))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--rev", help="a git revision to read varp/ from (default: the working tree)")
    args = parser.parse_args()
    if not args.rev:
        house(ROOT / "varp", "working tree")
        return
    with tempfile.TemporaryDirectory() as tmp:
        archive = subprocess.run(["git", "archive", args.rev, "varp"], cwd=ROOT, capture_output=True, check=True).stdout
        subprocess.run(["tar", "-x", "-C", tmp], input=archive, check=True)
        house(Path(tmp) / "varp", f"at {args.rev}")


if __name__ == "__main__":
    main()
