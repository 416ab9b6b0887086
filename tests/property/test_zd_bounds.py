"""Theorem 4's conclusions on the shipped systems with zero dynamics, by hypothesis:
(41) pointwise on the domain, and (47), (49) along DOP853 trajectories.

The strategies are local: tests/property/strategies.py (the simulation worker's
module) did not exist when these were written; they belong there once it does.
"""
from functools import cache

import numpy as np
import sympy as sp
from hypothesis import assume, given, settings

from analysis.systems import shipped_system
from analysis.zd_check import SLACK, bound_47, bound_49, closed_loop, gap_41, simulate
from analysis.zd_constants import _r, general_constants
from analysis.zero_dynamics import normal_form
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


@given(x=box_point("textbook"), th=thetas("textbook"))
def test_41_holds_pointwise_textbook(x, th):
    _check_41("textbook", x, th)


@given(x=box_point("heave_pitch"), th=thetas("heave_pitch"))
def test_41_holds_pointwise_heave_pitch(x, th):
    _check_41("heave_pitch", x, th)


def _trajectory(name, x0, phase):
    cl = loop(name)
    bound = np.array([float(b) for b in cl.nf.spec.theta_bound])
    tr = simulate(cl, x0, lambda t: bound * np.sin(t + phase), t_final=8.0, n_points=200)
    assume(tr.success and tr.in_domain)
    return cl, tr, float(np.sqrt(bound @ bound))


@settings(max_examples=4)
@given(x0=initial_states("textbook"), phase=phases)
def test_47_pointwise_bound_textbook(x0, phase):
    cl, tr, sup = _trajectory("textbook", x0, phase)
    assert np.all(np.abs(tr.e1) <= bound_47(cl, tr, sup) * (1 + SLACK))


@settings(max_examples=4)
@given(x0=initial_states("textbook"), phase=phases)
def test_49_integral_bound_textbook(x0, phase):
    cl, tr, _ = _trajectory("textbook", x0, phase)
    assert np.all(tr.int_e1sq <= bound_49(cl, tr) * (1 + SLACK))


@settings(max_examples=3)
@given(x0=initial_states("heave_pitch"), phase=phases)
def test_47_pointwise_bound_heave_pitch(x0, phase):
    cl, tr, sup = _trajectory("heave_pitch", x0, phase)
    assert np.all(np.abs(tr.e1) <= bound_47(cl, tr, sup) * (1 + SLACK))


@settings(max_examples=3)
@given(x0=initial_states("heave_pitch"), phase=phases)
def test_49_integral_bound_heave_pitch(x0, phase):
    cl, tr, _ = _trajectory("heave_pitch", x0, phase)
    assert np.all(tr.int_e1sq <= bound_49(cl, tr) * (1 + SLACK))
