"""Explorers for teachers (notebooks 03 and 04): sliders that re-run one experiment of the paper with
other values of α, C_a, ℓ_a, C_r, ℓ_r and the start, redrawn in a fraction of a second.

    panel.py     the sliders, the base class (a table row + overrides -> varp's compiled run) and
                 the widget panel; without a person at a frontend, the first figure alone
    kelly.py     the Kelly robot (notebook 03): plan view and fan thrusts (eqs 22-23, 29-32)
    sphere.py    M-VARP on S^2 (notebook 04): the sphere and the distances (eqs 42, 52)
    figures.py   their two figures, updated in place

Nothing here models anything: a run is `varp.kelly.compiled.trajectory` or
`varp.mvarp.compiled.trajectory` of a set-up built by `kelly_setup` or `sphere_setup`.

>>> from varp.explorers import KellyExplorer
>>> fig = KellyExplorer("fig03").draw(alpha=0.5)
>>> [line.get_label() for line in fig.axes[1].get_lines()[:2]]
['F_R', 'F_L']
"""

from .kelly import KellyExplorer
from .panel import Explorer, Panel, Slider, explore, interactive
from .sphere import SphereExplorer

__all__ = ["Explorer", "Panel", "Slider", "explore", "interactive", "KellyExplorer", "SphereExplorer"]
