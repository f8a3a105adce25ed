"""M-VARP on the rotation group: attitude slews of a rigid body (issue 13; paper, sections 4-5; notebook 09).

    model.py     rotation vectors, the boresight b = R e_z, the Sun cone's potential pulled back from S^2
    setups.py    rows of data/attitude_experiments.csv -> `varp.mvarp.setups.MvarpSetup`, ready to run on `SO3()`
    metrics.py   distances to the target and forbidden attitudes, the boresight's Sun angle, the subgroup offset
    figures.py   the boresight's path on the sphere with the cone; the angles against time
    report.py    what notebook 09 calls: run, draw, judge the claims of data/attitude_claims.csv

>>> from varp.attitude import attitude_setup
>>> setup = attitude_setup("cone")
>>> len(setup.sources), len(setup.terms)
(1, 1)
"""

from .model import BoresightCone, boresight, rotation
from .setups import attitude_rows, attitude_setup

__all__ = ["BoresightCone", "boresight", "rotation", "attitude_rows", "attitude_setup"]
