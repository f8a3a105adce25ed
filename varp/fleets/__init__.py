"""Cooperative VARP (notebook 08): fleets of Kelly robots, and of agents on S^2, under section 2.2's
rule that every other vehicle is an obstacle for the i-th one. The models are `varp.kelly.fleet`
and `varp.mvarp.fleet`; this part holds the rest of a chapter:

    setups.py    data/fleet_experiments.csv -> ready-to-run fleets (walls of the arena included)
    metrics.py   the numbers the fleet claims use (worst robot, closest pair, mill order, fan limits)
    figures.py   plan views coloured by time, pair distance against time
    report.py    what notebook 08 calls: run, draw, judge, and the support over starts and headings
"""

from .setups import FleetSetup, fleet_rows, fleet_setup

__all__ = ["FleetSetup", "fleet_rows", "fleet_setup"]
