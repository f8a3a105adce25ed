"""A notebook's papermill parameters, checked by name: a misspelt one stops the run before anything runs.

papermill injects the values a user passes (`-p alpha 0.5`) as a cell of assignments headed
`# Parameters`, right after the notebook's `parameters` cell, and only logs a warning for a name the
notebook does not have: `-p alpah 0.5` would run the table's values, silently. Each notebook's first
cell after its parameters therefore calls

    refuse_unknown_parameters(In)

with IPython's input history `In` (the sources of the cells run so far, in order), which holds both the
notebook's parameters cell and papermill's injected one. A name injected but never assigned by the
cells before it is refused with a ValueError naming it and its close matches. A run without injected
parameters (JupyterLab, nbval) has nothing to check.
"""

from __future__ import annotations

import ast
import difflib

#: The first line of the cell papermill injects (its Python translator's comment).
INJECTED = "# Parameters"


def assigned_names(source: str) -> list:
    """The names a cell's source assigns at its top level, in order (a cell that is not plain Python,
    a magic say, assigns none).

    >>> assigned_names('alpha = None   # the magnitude\\nh: float = 0.01\\nx, y = 1, 2\\n%matplotlib inline')
    []
    >>> assigned_names('alpha = None   # the magnitude\\nh: float = 0.01\\nx, y = 1, 2')
    ['alpha', 'h', 'x', 'y']
    """
    try:
        tree = ast.parse(source)
    except SyntaxError:
        return []
    names = []
    for node in tree.body:
        targets = node.targets if isinstance(node, ast.Assign) else \
            [node.target] if isinstance(node, (ast.AnnAssign, ast.AugAssign)) else []
        for target in targets:
            for leaf in ast.walk(target):
                if isinstance(leaf, ast.Name) and leaf.id not in names:
                    names.append(leaf.id)
    return names


def declared_and_injected(history) -> tuple:
    r"""(the names the cells before papermill's injected cell assign, the names it injects), or
    ([], []) when nothing was injected; `history` is IPython's `In` (its first entry is empty).

    >>> declared_and_injected(["", "alpha = None\nh = None", "# Parameters\nalpha = 0.5\n", "print(alpha)"])
    (['alpha', 'h'], ['alpha'])
    >>> declared_and_injected(["", "alpha = None"])
    ([], [])
    """
    history = [source for source in history if isinstance(source, str)]
    for k, source in enumerate(history):
        if source.lstrip().startswith(INJECTED):
            declared = [name for earlier in history[:k] for name in assigned_names(earlier)]
            return declared, assigned_names(source)
    return [], []


def unknown_parameters(history) -> list:
    r"""(name, close matches) for each parameter papermill injected that the notebook does not define.

    >>> unknown_parameters(["", "alpha = None\nbeta = None", "# Parameters\nalpah = 0.5\nbeta = 4.5\n"])
    [('alpah', ['alpha'])]
    >>> unknown_parameters(["", "alpha = None"])      # nothing injected: nothing to check
    []
    """
    return _unknown(*declared_and_injected(history))


def _unknown(declared, injected) -> list:
    return [(name, difflib.get_close_matches(name, declared, n=3, cutoff=0.6))
            for name in injected if name not in declared]


def refuse_unknown_parameters(history) -> None:
    r"""Raise a ValueError naming every injected parameter the notebook does not have (see the module).

    >>> refuse_unknown_parameters(["", "alpha = None\nh = None", "# Parameters\nalpah = 0.5\n"])
    Traceback (most recent call last):
    ...
    ValueError: unknown parameter 'alpah' (did you mean 'alpha'?): this notebook's parameters are alpha, h
    """
    declared, injected = declared_and_injected(history)
    unknown = _unknown(declared, injected)
    if not unknown:
        return
    parts = [f"{name!r}" + (f" (did you mean {' or '.join(repr(c) for c in close)}?)" if close else "")
             for name, close in unknown]
    noun = "parameter" if len(parts) == 1 else "parameters"
    raise ValueError(f"unknown {noun} {', '.join(parts)}: this notebook's parameters are {', '.join(declared)}")
