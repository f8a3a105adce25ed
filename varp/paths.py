"""Where the report's inputs and outputs live, relative to the project's root.

    DATA       data/: the experiment tables, the claims tables and the analysis settings
    FIGURES    figures/: the committed figures, exactly what `make figures` makes
    SETTINGS   data/metric_settings.csv: the analysis settings (radii, windows, ...), each with its reason

Only the set-up layers (`varp.<part>.setups`, `varp.studies.maps`) and the report drivers read these
folders; model code never touches a file.
"""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "data"
FIGURES = ROOT / "figures"
SETTINGS = DATA / "metric_settings.csv"
