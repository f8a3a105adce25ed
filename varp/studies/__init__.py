"""Beyond the paper: what the figures depend on that the paper does not show.

    integrators.py  notebook 05: forward Euler's global error and order against RK4, solve_ivp and a
                    geodesic Heun step; every claim re-judged at smaller h; loop radii against h
    maps.py         notebook 06: maps of outcomes over start points and parameters (`data/maps.csv`)
    figures.py      the figures of both notebooks
"""
