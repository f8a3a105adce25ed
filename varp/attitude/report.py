"""What notebook 09 calls: the attitude slews run, drawn and judged (data/attitude_claims.csv). (The energy
analysis's claims are the energy study's, `varp.studies.energy.energy_claims`.)

>>> report = AttitudeReport(figures_dir=None)
>>> report.selected
['slew', 'subgroup', 'forbidden', 'cone']
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .. import claims as C
from ..saving import save_into
from ..paths import DATA
from .figures import boresight_figure
from .metrics import metrics, subgroup_offset, target_distance
from .setups import attitude_rows, attitude_setup

ATTITUDE_CLAIMS = DATA / "attitude_claims.csv"


class AttitudeReport(C.ClaimsReport):
    """Every row of data/attitude_experiments.csv, run once by eq 52 on SO3(); metrics use the S^2
    settings (the same arrival radius in rad)."""

    def __init__(self, figures_dir=None, method: str = "euler"):
        super().__init__(attitude_rows(), ATTITUDE_CLAIMS, "so3", None, figures_dir, method, settings_model="sphere")
        self.select(list(self.rows))

    def build_setup(self, exp, overrides):
        return attitude_setup(exp, overrides, method=self.method)

    def compute_metrics(self, run, setup):
        return metrics(run, setup, self.settings)

    def parameters(self) -> pd.DataFrame:
        cols = ["alpha", "mu", "steps", "h", "w0", "Ca_T", "la_T", "Cr_O", "lr_O", "cone_deg", "Cr_sun", "lr_sun"]
        out = self.parameter_table(cols, ("w0",))
        out["forbidden"] = [len(self.rows[e]["forbidden_rotvecs"]) // 3 for e in self.rows]
        return out

    def show(self, figure_name: str = "attitude_slews.png"):
        """Run, draw and judge every slew; returns the Figure."""
        items = [(e, self.run(e), self.setup(e)) for e in self.selected]
        table = pd.concat([self.claims_table(e) for e in self.selected], ignore_index=True)
        fig = boresight_figure(items, "M-VARP on SO(3): four slews from the identity (eq 52, h = 0.01)", table)
        save_into(self.figures_dir, figure_name, fig)
        self.judge(table)
        return fig

    def subgroup_growth(self, exp: str = "subgroup") -> pd.DataFrame:
        """The off-subgroup part of log(R0^T R(t)) before and after the first arrival: rounding, then
        its growth (a transverse instability of the motion through the target)."""
        run, setup = self.run(exp), self.setup(exp)
        d = target_distance(run, setup)
        arrive = int(np.argmax(d <= self.settings["arrival_radius"]))
        rows = []
        for label, part in (("before arrival", run.iloc[:arrive + 1]), ("to 10 s after", run.iloc[:arrive + 1001]),
                            ("whole run", run)):
            offset = subgroup_offset(part, setup)
            rows.append({"stretch": label, "t_end": round(float(part["t"].iloc[-1]), 2),
                         "max offset (rad)": C.sig(offset, 2) if offset > 1e-9 else "< 1e-9 (rounding)"})
        return pd.DataFrame(rows)
