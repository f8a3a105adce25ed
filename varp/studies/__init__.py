"""Beyond the paper: what the figures depend on that the paper does not show.

    integrators.py   notebook 05: forward Euler's global error and order against RK4, solve_ivp and a
                     geodesic Heun step; every claim re-judged at smaller h; loop radii against h
    maps.py          notebook 06: maps of outcomes over start points and parameters (`data/maps.csv`)
    adaptive.py      notebook 06: maps refined where their outcome changes
    support.py       notebook 07: every claim re-judged over the unstated values (`data/unstated_priors.csv`)
    profiles.py      notebook 07: other potential profiles
    placement.py     notebook 03: the obstacles moved a little
    swarm_scans.py   notebook 01: the swarm's phase diagram and size scans
    energy.py        notebook 09: the energy balance of eq 43 and its claims
    robot.py         notebook 10: the Kelly experiments on the robot as built (`data/robot_experiments.csv`):
                     fans that only push, the turn-first allocation, the camera, the floor
    robot_report.py  notebook 10: what it calls (run, judge, draw, save; its first cell)
    figures.py       the figures of these studies
"""
