"""A second, independent test for each rule a claim hangs on that a mutation probe found guarded by a
single test case: the H-stability boundary C l^2 = 1, the grey band of a negated claim, and the capture
radius of the S^2 batch. Each is checked here against its definition, not against the code's own
arithmetic."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate

from varp.claims import verdict
from varp.mvarp import compiled as mc
from varp.mvarp.setups import sphere_setup
from varp.swarm.model import h_stable


# --- H-stability: the sign of the pair potential's integral (D'Orsogna et al. 2006) -------------------

def pair_integral(C, l) -> float:
    """int_{R^2} V(|x|) dx for V(r) = C e^{-r/l} - e^{-r} (C_a = l_a = 1), by quadrature."""
    value, _ = integrate.quad(lambda r: (C * math.exp(-r / l) - math.exp(-r)) * 2 * math.pi * r, 0.0, math.inf,
                              limit=200)
    return value


@settings(max_examples=80, deadline=None)
@given(st.floats(0.05, 0.95), st.floats(0.02, 50.0))
def test_h_stable_is_the_sign_of_the_pair_potentials_integral(l, C):
    if abs(C * l * l - 1.0) < 0.02:
        return                                     # too near the boundary for the quadrature to tell
    assert h_stable(C, l) == (pair_integral(C, l) > 0.0)


def test_h_stability_flips_across_the_boundary_on_either_side():
    for l in (0.1, 0.25, 0.5, 0.9):
        C = 1.0 / (l * l)
        assert not h_stable(C * 0.99, l) and h_stable(C * 1.01, l)


# --- a negated claim's band: the same grey zone as the claim, the opposite verdict outside it ---------

@settings(max_examples=200, deadline=None)
@given(value=st.floats(-10.0, 10.0), threshold=st.floats(0.1, 5.0), margin=st.sampled_from([0.0, 0.05, 0.1, 0.25]),
       op=st.sampled_from(["<=", "<", ">=", ">"]))
def test_a_negated_claim_is_inconclusive_exactly_where_the_claim_is_and_opposite_elsewhere(value, threshold, margin, op):
    plain = verdict(value, op, threshold, margin)
    negated = verdict(value, op, threshold, margin, negated=True)
    near = margin > 0 and abs(value - threshold) <= margin * abs(threshold)
    assert (plain == "inconclusive") == near == (negated == "inconclusive")
    if not near:
        assert {plain, negated} == {"holds", "fails"}
        below = value < threshold if op in ("<=", "<") else value > threshold
        assert (plain == "holds") == (below or (value == threshold and op in ("<=", ">=")))


def test_an_undefined_value_supports_neither_a_claim_nor_its_negation():
    for negated in (False, True):
        assert verdict(float("nan"), "<=", 1.0, 0.1, negated=negated) == "fails"


# --- the capture radius: the first step from which the run stays within it ---------------------------

@pytest.mark.parametrize("panel", ["fig15b", "fig17", "fig20d"])
def test_capture_step_is_the_first_step_from_which_the_run_stays_within_the_radius(panel):
    setup = sphere_setup(panel)
    run = mc.trajectory(setup)
    x = run[["x1", "x2", "x3"]].to_numpy()
    d = np.arccos(np.clip(x @ np.asarray(setup.target.position, dtype=float), -1.0, 1.0))
    for radius in (0.05, 0.2, 0.5, 1.0):
        outside = np.flatnonzero(d > radius)
        expected = math.nan if d[-1] > radius else (0 if outside.size == 0 else int(outside[-1]) + 1)
        got = mc.batch(setup, arrival_radius=0.1, capture_radius=radius, stop_on=(), workers=1,
                       progress=False).iloc[0]["capture_step"]
        if math.isnan(expected):
            assert math.isnan(got), (panel, radius)
        else:
            assert got == run["step"].iloc[expected], (panel, radius, got, expected)
