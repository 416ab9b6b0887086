"""Context.shared: a value computed from the parameters it is given is computed once per
process, so sweep points that differ only in sigma share the maps at the fixed sigmas;
parameters that differ anywhere else compute again."""
from __future__ import annotations

from dataclasses import replace

from analysis.params import paper
from claims import Context
from claims import _registry as R
from claims.dynamic._sim_common import at_sigma


def _ctx(**controller):
    p = paper()
    return Context(replace(p, controller=replace(p.controller, **controller)))


def test_contexts_at_two_sigmas_share_the_value_at_a_third(monkeypatch):
    monkeypatch.setattr(R, "_VALUES", R.OrderedDict())
    calls = []

    def compute(p):
        calls.append(p.controller.sigma)
        return object()
    a, b = _ctx(sigma=0.1), _ctx(sigma=0.3)
    got = [c.shared("k.0.05", at_sigma(c.params, 0.05), compute) for c in (a, b)]
    other = _ctx(sigma=0.1, gains=(2.0, 2.0, 1.5))
    got.append(other.shared("k.0.05", at_sigma(other.params, 0.05), compute))
    assert calls == [0.05, 0.05] and got[0] is got[1] and got[2] is not got[0]


def test_at_sigma_changes_only_sigma_and_keeps_the_runs_own_params():
    p = paper()
    q = at_sigma(p, 0.2)
    assert at_sigma(p, p.controller.sigma) is p and q.controller.sigma == 0.2
    assert {k: v for k, v in q.to_dict().items() if k != "controller"} == \
        {k: v for k, v in p.to_dict().items() if k != "controller"}


def test_the_process_keeps_at_most_shared_size_values(monkeypatch):
    monkeypatch.setattr(R, "_VALUES", R.OrderedDict())
    monkeypatch.setattr(R, "SHARED_SIZE", 3)
    ctx = _ctx(sigma=0.1)
    for k in range(5):
        ctx.shared(f"k{k}", ctx.params, lambda p: k)
    assert list(key for key, _ in R._VALUES) == ["k2", "k3", "k4"]
