"""varp.attitude: the Sun cone's pulled-back gradient, the set-ups' checks, M-VARP on SO(3) with a term."""

import numpy as np
import pytest

from varp.attitude import BoresightCone, attitude_setup, boresight, rotation
from varp.attitude.metrics import subgroup_offset
from varp.manifolds import SO3, Euclidean, Sphere
from varp.manifolds.so3 import hat
from varp.mvarp import simulate
from varp.mvarp.metrics import positions, velocities
from varp.mvarp.model import ControlField, potential
from varp.potentials import Source

G = SO3()


@pytest.mark.parametrize("w", [(0.3, -0.2, 0.5), (1.0, 1.2, -0.4), (-2.0, 0.1, 0.3)])
def test_cone_force_is_minus_the_gradient_of_its_potential(w):
    """<-grad V, R xi^> = -d/ds V(R exp(s xi^)) at s = 0, for three directions, by central differences."""
    cone = BoresightCone(sun=(0.2, -0.7, 0.6), Cr=3.0, lr=0.4, cone_deg=20.0)
    R = rotation(w)
    force = cone.force(G, R)
    assert np.allclose(G.project(R, force), force)            # a tangent vector at R
    for xi in np.eye(3):
        V = (R.reshape(3, 3) @ hat(xi)).ravel()
        eps = 1e-6
        dV = (cone.potential(G, G.exp(R, eps * V)) - cone.potential(G, G.exp(R, -eps * V))) / (2 * eps)
        assert float(G.inner(R, force, V)) == pytest.approx(-float(dV), rel=1e-6, abs=1e-9)


def test_cone_potential_is_the_sphere_source_at_the_boresight():
    cone = BoresightCone(sun=(0.0, 0.0, 2.0), Cr=2.0, lr=0.5, cone_deg=10.0)     # normalised to e_z
    R = rotation((0.4, 0.0, 0.0))
    b = boresight(R)
    S2 = Sphere(2)
    expect = potential(S2, [Source((0.0, 0.0, 1.0), Ca=0.0, la=1.0, Cr=2.0, lr=0.5)], b)
    assert float(cone.potential(G, R)) == pytest.approx(float(expect), rel=1e-12)
    assert np.allclose(cone.force(G, np.eye(3).ravel()), 0.0)                    # b on the Sun: no direction


@pytest.mark.parametrize("kw, match", [
    (dict(sun=(0.0, 0.0, 0.0)), r"sun = \[0\.0, 0\.0, 0\.0\] has no direction"),
    (dict(cone_deg=95.0), r"cone_deg must be below 90 degrees"),
    (dict(lr=0.0), r"lr must be > 0"),
    (dict(Cr=-1.0), r"Cr must be >= 0"),
])
def test_cone_refuses_bad_values(kw, match):
    args = dict(sun=(1.0, 0.0, 0.0), Cr=1.0, lr=0.2, cone_deg=20.0) | kw
    with pytest.raises(ValueError, match=match):
        BoresightCone(**args)


def test_a_cone_term_on_another_manifold_is_refused():
    cone = BoresightCone(sun=(1.0, 0.0, 0.0), Cr=1.0, lr=0.2, cone_deg=20.0)
    with pytest.raises(ValueError, match=r"terms\[0\]: a boresight cone acts on attitudes"):
        ControlField(Euclidean(2), [Source((1.0, 0.0), Ca=1.0)], 0.5, terms=[cone])
    with pytest.raises(ValueError, match=r"terms\[0\] = 3 is not a potential term"):
        ControlField(G, [], 0.5, terms=[3])


@pytest.mark.parametrize("overrides, match", [
    ({"forbidden_rotvecs": "0.1 0.2"}, r"forbidden_rotvecs.*not a multiple of 3"),
    ({"w0": "0.1 0.2"}, r"column 'w0': needs 3 numbers"),
    ({"sun": "0 0 0"}, r"sun = \[0\.0, 0\.0, 0\.0\] has no direction"),
    ({"alpha": "x"}, r"parameter alpha .*'x' is not a number"),
    ({"bogus": 1}, r"override 'bogus' is not a parameter"),
])
def test_attitude_setup_refuses_bad_overrides(overrides, match):
    with pytest.raises(ValueError, match=match):
        attitude_setup("cone", overrides)


def test_subgroup_start_stays_on_the_subgroup_until_it_arrives():
    """Before the first pass through the target the motion is the one-parameter subgroup, to rounding."""
    setup = attitude_setup("subgroup")
    run = setup.simulate(steps=600)             # 6 s: the first arrival is at 7.9 s
    assert subgroup_offset(run, setup) < 1e-12
    off = attitude_setup("slew")
    assert subgroup_offset(off.simulate(steps=600), off) > 1e-3   # started off the axis: it leaves


def test_cone_keeps_the_boresight_out_where_the_unguarded_slew_goes_in():
    guarded, bare = attitude_setup("cone"), attitude_setup("subgroup")
    a = guarded.scene["cone"].sun_angle(positions(guarded.simulate(steps=1200)))
    b = bare.scene["cone"].sun_angle(positions(bare.simulate(steps=1200)))
    theta = np.radians(guarded.scene["cone"].cone_deg)
    assert a.min() > theta > b.min()


def test_simulate_with_a_term_matches_the_field_by_hand():
    """One eq 52 step with the cone term: exp, then transport of (1 - h mu) v + h u, u including -grad V_cone."""
    s = attitude_setup("cone")
    run = simulate(s.manifold, s.sources, s.x0, s.v0, s.alpha, s.mu, 1, s.h, terms=s.terms)
    field = ControlField(s.manifold, s.sources, s.alpha, s.terms)
    x0, v0 = np.array(s.x0), np.array(s.v0)
    x1 = G.exp(x0, s.h * v0)
    v1 = G.transport(x0, x1, (1 - s.h * s.mu) * v0 + s.h * field(x0, v0))
    assert np.allclose(positions(run)[1], x1, atol=1e-15)
    assert np.allclose(velocities(run)[1], v1, atol=1e-15)
