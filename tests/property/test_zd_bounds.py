"""Theorem 4's conclusions on the shipped systems with zero dynamics, by hypothesis:
(41) pointwise on the domain, and (47), (49) along DOP853 trajectories, for each
shipped system (strategies: the zero-dynamics section of tests/property/strategies.py).
"""
from functools import cache

import numpy as np
import pytest
import sympy as sp
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from analysis.systems.files import shipped_system
from analysis.systems.check import SLACK, bound_47, bound_49, closed_loop, gap_41, simulate
from analysis.systems.constants import _r, general_constants
from analysis.systems.zero_dynamics import normal_form
from tests.property.strategies import box_point, initial_states, phases, thetas

NAMES = ("textbook", "heave_pitch")


@cache
def loop(name):
    nf = normal_form(shipped_system(name))
    gc = general_constants(nf)
    return closed_loop(nf, gc)


@cache
def gap_function(name):
    cl = loop(name)
    gap = gap_41(cl, _r(cl.gc.m22))
    scale = sum(x**2 for x in list(cl.ebar) + list(cl.nf.eta) + list(cl.theta))
    return (sp.lambdify([cl.nf.spec.system.states, cl.theta], gap, "numpy"),
            sp.lambdify([cl.nf.spec.system.states, cl.theta], scale, "numpy"))




def _check_41(name, x, th):
    gap, scale = gap_function(name)
    # float evaluation of a polynomial/trig expression: relative error ~1e-12 of its terms
    assert gap(np.array(x), np.array(th)) <= 1e-9 * (1 + scale(np.array(x), np.array(th)))


@pytest.mark.parametrize("name", NAMES)
@given(data=st.data())
def test_41_holds_pointwise(name, data):
    _check_41(name, data.draw(box_point(name)), data.draw(thetas(name)))


def _trajectory(name, x0, phase):
    cl = loop(name)
    bound = np.array([float(b) for b in cl.nf.spec.theta_bound])
    tr = simulate(cl, x0, lambda t: bound * np.sin(t + phase), t_final=8.0, n_points=200)
    assume(tr.success and tr.in_domain)
    return cl, tr, float(np.sqrt(bound @ bound))


@pytest.mark.parametrize("name", NAMES)
@settings(max_examples=4)
@given(data=st.data())
def test_47_pointwise_bound(name, data):
    cl, tr, sup = _trajectory(name, data.draw(initial_states(name)), data.draw(phases))
    assert np.all(np.abs(tr.e1) <= bound_47(cl, tr, sup) * (1 + SLACK))


@pytest.mark.parametrize("name", NAMES)
@settings(max_examples=4)
@given(data=st.data())
def test_49_integral_bound(name, data):
    cl, tr, _ = _trajectory(name, data.draw(initial_states(name)), data.draw(phases))
    assert np.all(tr.int_e1sq <= bound_49(cl, tr) * (1 + SLACK))
