"""Theorem 4 on systems with nontrivial zero dynamics (the shipped analysis/systems/*.toml).

For each system: the normal form, V0 and m1..m4 (23a)-(23c) by SOS, L_k (17),
N2 > 0 with delta, mu maximising it (22a)-(22c), r and alpha* (23d), (41) with
m22 as printed and as derived, (23b) under the paper's reference, and (47), (49)
on trajectories. Regulation reading (y_t = 0) except in the tracking claim: see
analysis.systems.zero_dynamics. These systems do not depend on --params (only the
tracking claim reads params.reference); their data are their TOML files.
"""
from __future__ import annotations

import functools

import numpy as np
import sympy as sp

from analysis.symbolic.lie import error_dynamics_residual
from analysis.systems.sos import ldl_psd
from analysis.systems.files import shipped_name, shipped_system
from analysis.systems.check import (SLACK, bound_47, bound_49, closed_loop, gap_41, quadratic_forms_41,
                               simulate, tracking_23b_search)
from analysis.systems.constants import _r, general_constants, linearisation_unstable
from analysis.symbolic.interval import DomainError
from analysis.systems.zero_dynamics import (ZeroDynamicsError, diffeomorphism_certified, normal_form,
                                     tracking_zero_dynamics)
from claims import Status, Verdict, claim
from claims._format import count

SEED = 5  # initial states and disturbance phases of the trajectory claim


def _q(x) -> float:
    return float(x)


def analysed(spec):
    nf = normal_form(spec)
    return nf, general_constants(nf)


def _where(spec):
    box = {str(s): [str(lo), str(hi)] for s, lo, hi in spec.domain}
    return box or "all of R^n"


def _held(spec):
    return Status.CONDITIONAL if spec.domain else Status.HOLDS


def _guarded(fn):
    """A system outside what the suite supports gives `inconclusive` with the reason."""
    @functools.wraps(fn)
    def wrapped(spec, *args, **kwargs):
        try:
            return fn(spec, *args, **kwargs)
        except (DomainError, ZeroDynamicsError) as exc:
            return Verdict(Status.INCONCLUSIVE, recomputed=None, finding=f"unsupported: {exc}",
                           evidence={"reason": str(exc)})
    return wrapped


@_guarded
def normal_form_verdict(spec, pre=None) -> Verdict:
    nf = pre[0] if pre else normal_form(spec)
    residual, _ = error_dynamics_residual(spec.system, list(spec.gains), spec.sigma)
    exact34 = residual == sp.zeros(*residual.shape)
    diffeo = diffeomorphism_certified(nf)
    ok = exact34 and diffeo
    return Verdict(
        _held(spec) if ok else Status.REFUTED,
        recomputed={"r": nf.r, "n": spec.system.n, "eta": [str(e) for e in nf.eta],
                    "q22_zero": [str(v) for v in nf.q22_zero], "Phi_eta": [str(v) for v in nf.phi_eta],
                    "det_jacobian": str(sp.simplify(nf.jacobian.det())), "residual_34b_zero": exact34,
                    "diffeomorphism_on_domain": diffeo},
        finding=(f"r = {nf.r} < n = {spec.system.n}; eta = {list(nf.eta)} with L_g eta = 0; Phi "
                 f"certified a diffeomorphism on the domain; (34b) exact" if ok else
                 "the normal form fails: " + ("(34b) residual nonzero" if not exact34 else
                                              "det dPhi/dx not certified nonzero on the domain")),
        evidence={"domain": _where(spec), "source": spec.source,
                  "method": "exact Lie derivatives; det of d(xi, eta)/dx enclosed by interval "
                            "arithmetic on the box; (34b) residual simplified to 0"})


@_guarded
def v0_verdict(spec, pre=None) -> Verdict:
    nf, gc = pre or analysed(spec)
    unstable, eig = linearisation_unstable(nf)
    if unstable:
        return Verdict(Status.REFUTED, recomputed={"linearisation_eigenvalues": eig},
                       finding=f"d q22(eta,0)/d eta at 0 has eigenvalues {eig}: eta = 0 is unstable, "
                               "so no V0 with (23a)-(23b) exists",
                       evidence={"counterexample": {"eta": "any small eta along the unstable eigenvector"},
                                 "method": "Lyapunov's indirect method"})
    cert = gc.certificate
    base = {"solver": cert.solver, "solver_status": cert.status,
            "n_monomials": cert.n_monomials}
    if not cert.verified:
        return Verdict(Status.INCONCLUSIVE, recomputed=base,
                       finding=f"no certified V0: {cert.reason}", evidence={"reason": cert.reason})
    rec = {**base, "P0": [[str(x) for x in row] for row in cert.p], "m1": str(cert.m1),
           "m2": str(cert.m2), "m3": str(cert.m3), "m4": str(cert.m4),
           "m_float": [_q(cert.m1), _q(cert.m2), _q(cert.m3), _q(cert.m4)],
           "denominator_lower_bound": str(cert.d0), "backoff": cert.backoff}
    return Verdict(
        _held(spec), recomputed=rec,
        finding=(f"V0 = eta' P0 eta certified: m1 = {_q(cert.m1):.6g}, m2 = {_q(cert.m2):.6g}, "
                 f"m3 = {_q(cert.m3):.6g}, m4 = {_q(cert.m4):.6g} (exact rational Gram matrices PSD)"),
        evidence={"gram_checks": [c.__dict__ for c in cert.checks],
                  "tolerance": "numeric checks are reported; the verdict rests on the exact "
                               "projection and LDL^T of the rationalised Gram matrices",
                  "why_quadratic": "(23a), (23c) for all eta force deg V0 <= 2 for polynomial V0",
                  "domain": "(23a)-(23c) for all eta of the rational field q22(eta, 0); the normal "
                            f"form itself holds on {_where(spec)}"})


@_guarded
def lk_verdict(spec, pre=None) -> Verdict:
    nf, gc = pre or analysed(spec)
    return Verdict(
        _held(spec),
        recomputed={"L_k": str(gc.lk), "L_k_float": _q(gc.lk), "dq22_debar": [str(v) for v in nf.dq_debar]},
        finding=f"L_k = {_q(gc.lk):.6g} bounds ||d q22/d e_bar|| on the domain (interval arithmetic)",
        evidence={"domain": _where(spec), "sigma": str(spec.sigma),
                  "method": "d q22/d e_bar = (dq/dx)(dPhi/dx)^{-1} diag(sigma^{1-i}); sup of the "
                            "Frobenius norm by outward-rounded intervals on a 6^d grid of cells",
                  "note": "e_i = sigma^{1-i} e_bar_i, so L_k grows like sigma^{1-r} as sigma -> 0"})


@_guarded
def n2_verdict(spec, pre=None) -> Verdict:
    nf, gc = pre or analysed(spec)
    cert = gc.certificate
    if cert is None or not cert.verified:
        return Verdict(Status.INCONCLUSIVE, recomputed=None,
                       finding="N2 not computed: (23a)-(23c) not certified",
                       evidence={"reason": cert.reason if cert else "no zero dynamics"})
    positive = gc.n2 > 0
    widths = [float(hi - lo) / 2 for _, lo, hi in spec.domain]
    outside = bool(widths) and gc.radius > max(widths)
    rec = {"N2": str(gc.n2), "N2_float": _q(gc.n2), "m11": _q(gc.m11), "m22": _q(gc.m22),
           "delta": _q(gc.delta), "mu": _q(gc.mu), "L_k": _q(gc.lk), "phi_xi_sup": _q(gc.phi_xi_sup),
           "phi_eta_sup": _q(gc.phi_eta_sup), "N1": _q(gc.n1), "r": gc.radius,
           "alpha_star": str(gc.alpha_star), "omega1": _q(gc.omega1), "omega2": _q(gc.omega2)}
    return Verdict(
        _held(spec) if positive else Status.REFUTED, recomputed=rec,
        finding=(f"N2 = min(m11, m22) = {_q(gc.n2):.6g} > 0 (exact rational lower bound; delta, mu "
                 f"maximise it), r = sqrt(N1/N2) = {gc.radius:.6g}, alpha* = {gc.alpha_star}"
                 + (" (B_r exceeds the domain box: the ball conclusion is empty there)" if outside else "")
                 if positive else f"N2 = {_q(gc.n2):.6g} <= 0: the theorem gives no bound"),
        evidence={"alpha_star_note": "with r = sqrt(N1/N2), (23d) is N2/w2 - N1/(w2 r^2) = 0 identically",
                  "m22_form": "(41) as derived: mu m3 - (mu m4 L_k)^2 - (mu m4 ||Phi_eta||)^2",
                  "maximisers": "delta = 1/(2c), c = (2 ||Phi_xi|| ||P||)^2; mu = m3/(2 m4^2 (L_k^2 + ||Phi_eta||^2))",
                  "domain": _where(spec), "ball_exceeds_domain": outside,
                  "domain_half_widths": widths})


@_guarded
def m22_verdict(spec, pre=None) -> Verdict:
    """(41) near the origin with m22 as printed (22c) and as derived, exactly."""
    nf, gc = pre or analysed(spec)
    cl = closed_loop(nf, gc)
    out = {}
    for label, q in zip(("derived", "printed"), quadratic_forms_41(cl, [_r(gc.m22), _r(gc.m22_printed)])):
        psd, _ = ldl_psd([[-sp.Rational(v) for v in q.row(i)] for i in range(q.rows)]) \
            if all(v.is_Rational for v in q) else (None, None)
        out[label] = (psd, q)
    derived_ok, printed_ok = out["derived"][0], out["printed"][0]
    rec = {"m22_derived": _q(gc.m22), "m22_printed": _q(gc.m22_printed), "L_k": _q(gc.lk),
           "derived_nsd_at_origin": derived_ok, "printed_nsd_at_origin": printed_ok}
    if derived_ok is None or printed_ok is None:
        return Verdict(Status.INCONCLUSIVE, recomputed=rec, finding="quadratic part not rational",
                       evidence={})
    if printed_ok:
        return Verdict(_held(spec), recomputed=rec,
                       finding="(41) with (22c) as printed holds to second order at the origin "
                               f"(L_k = {_q(gc.lk):.4g} >= 1 makes the printed m22 the smaller)",
                       evidence={"method": "exact LDL^T of minus the quadratic part of the (41) gap"})
    q = np.array(out["printed"][1], dtype=float)
    w, v = np.linalg.eigh(q)
    direction = v[:, -1] * 1e-3
    xs = list(spec.system.states)
    point = {s: sp.nsimplify(direction[k], rational=True) for k, s in enumerate(xs)}
    lin = (sp.diag(*([spec.sigma ** i for i in range(nf.r)] + [1] * nf.n_eta))
           * nf.jacobian.subs({x: 0 for x in xs})).inv()
    xpt = lin * sp.Matrix([point[s] for s in xs])
    th = {t: sp.nsimplify(direction[len(xs) + j], rational=True) for j, t in enumerate(cl.theta)}
    at = {**dict(zip(xs, xpt)), **th}
    gap_printed = gap_41(cl, _r(gc.m22_printed)).subs(at)
    gap_derived = gap_41(cl, _r(gc.m22)).subs(at)
    return Verdict(
        Status.CORRECTED if (gap_printed > 0 and derived_ok) else Status.REFUTED, recomputed=rec,
        finding=(f"(41) fails with (22c) as printed (extra L_k = {_q(gc.lk):.4g} < 1 in its last term): "
                 f"V' exceeds the bound by {float(gap_printed):.3g} at a point near 0; with m22 as "
                 "(39)-(40) derive it the quadratic part is negative semidefinite"),
        evidence={"counterexample": {"x": [str(v) for v in xpt], "theta": [str(v) for v in th.values()],
                                     "gap_printed": float(gap_printed), "gap_derived": float(gap_derived)},
                  "corrected": "m22 = mu m3 - (mu m4 L_k)^2 - (mu m4 ||Phi_eta||)^2",
                  "constants": {"delta": str(gc.delta), "mu": str(gc.mu), "m11": str(gc.m11),
                                "P0": [[str(x) for x in row] for row in gc.certificate.p],
                                "V": "sigma delta e_bar' P_pd e_bar + mu eta' P0 eta, e_bar_i = "
                                     "sigma^(i-1) L_f^(i-1) h (y_t = 0)"},
                  "largest_eigenvalue_printed": float(w[-1]),
                  "rerun": _rerun(spec, "41-m22")})


def _claim_of(spec, what: str) -> str | None:
    """The id of a shipped system's claim `what` (zd-<name>-<what>), as _register names
    them (another system's id would send the reader to the wrong record); None for a
    user's file, which has no registered claims."""
    name = shipped_name(spec.origin)
    return None if name is None else f"zd-{name}-{what}"


def _rerun(spec, what: str) -> str:
    """A shipped system's claim; a user's file through `reproduce system`; else the origin
    (a System built in code)."""
    claim_id = _claim_of(spec, what)
    return (f"reproduce claim {claim_id}" if claim_id else
            f"reproduce system {spec.origin}" if spec.origin.endswith(".toml") else spec.origin)


@_guarded
def tracking_verdict(spec, pre=None, amplitude=1.0, frequency=0.1) -> Verdict:
    """(23b) under the paper's reference y_t = A sin(w t) instead of y_t = 0."""
    nf, gc = pre or analysed(spec)
    if gc.certificate is None or not gc.certificate.verified:
        return Verdict(Status.INCONCLUSIVE, recomputed=None, finding="no certified V0",
                       evidence={})
    q_track, c = tracking_zero_dynamics(nf)
    worst = tracking_23b_search(nf, gc, q_track, c, amplitude, frequency)
    rec = {"q_at_e_bar_0": [str(v) for v in q_track], "max_found": worst.value,
           "eta": [str(v) for v in worst.eta], "t": str(worst.t)}
    if worst.value > 0:
        return Verdict(
            Status.REFUTED, recomputed=rec,
            finding=(f"with y_t = {amplitude} sin({frequency} t) the zero dynamics at e_bar = 0 are "
                     f"q(c(t), eta) = {list(q_track)} (c = y_t derivatives): (23b) fails, grad V0' q + "
                     f"m3||eta||^2 = {worst.value:.3g} > 0 at eta = {[str(v) for v in worst.eta]}, "
                     f"t = {float(worst.t):.4g}"),
            evidence={"counterexample": rec, "why": "q22(eta, e_bar) = q(xi, eta) in (17) drops the "
                      "reference: at e_bar = 0, xi = (y_t, ..., y_t^(r-1)), not 0, so eta = 0 is not an "
                      "equilibrium when q depends on xi at eta = 0",
                      "V0": f"the certified V0 of {_claim_of(spec, 'v0-23abc') or '(23a)-(23c)'}; any V0 "
                            "fails near eta = 0 since grad V0(0) = 0 while q(c(t), 0) != 0 at some t",
                      "rerun": _rerun(spec, "23b-tracking")})
    return Verdict(_held(spec), recomputed=rec,
                   finding=f"(23b) holds at every sampled eta, t under y_t = {amplitude} sin({frequency} t)",
                   evidence={"method": "eta = +-r e_k, r in {1e-3, 1e-2, 1e-1}, 64 times per period"})


@_guarded
def trajectories_verdict(spec, pre=None, n_runs: int = 3, t_final: float = 10.0) -> Verdict:
    """(47) and (49) along closed-loop trajectories from seeded small initial states."""
    nf, gc = pre or analysed(spec)
    cl = closed_loop(nf, gc)
    rng = np.random.default_rng(SEED)
    bound = np.array([float(b) for b in spec.theta_bound])
    sup = float(np.sqrt(bound @ bound))
    worst47, worst49, runs, left = -np.inf, -np.inf, [], 0
    for _ in range(n_runs):
        x0 = rng.uniform(-0.01, 0.01, spec.system.n)
        phase = rng.uniform(0, 2 * np.pi, bound.size)
        tr = simulate(cl, x0, lambda t: bound * np.sin(t + phase), t_final)
        if not (tr.success and tr.in_domain):
            left += 1
            continue
        r47 = float(np.max((np.abs(tr.e1) - bound_47(cl, tr, sup)) / (bound_47(cl, tr, sup))))
        r49 = float(np.max((tr.int_e1sq - bound_49(cl, tr)) / bound_49(cl, tr)))
        worst47, worst49 = max(worst47, r47), max(worst49, r49)
        runs.append({"x0": x0.tolist(), "phase": phase.tolist(), "max_rel_47": r47, "max_rel_49": r49,
                     "max_abs_e1": float(np.abs(tr.e1).max()), "bound47_end": float(bound_47(cl, tr, sup)[-1])})
    if not runs:
        return Verdict(Status.INCONCLUSIVE, recomputed={"left_domain": left},
                       finding="every trajectory left the certified domain", evidence={})
    ok = worst47 <= SLACK and worst49 <= SLACK
    return Verdict(
        _held(spec) if ok else Status.REFUTED,
        recomputed={"worst_relative_47": worst47, "worst_relative_49": worst49, "runs": len(runs),
                    "left_domain": left},
        finding=(f"(47) and (49) hold on {count(len(runs), 'trajectory')} (worst relative excess over the "
                 f"bound, negative below it: {worst47:.3g} for (47), {worst49:.3g} for (49)); (47) at t_end is {runs[0]['bound47_end']:.3g} vs max|e1| "
                 f"{runs[0]['max_abs_e1']:.3g}" if ok else
                 f"(47)/(49) violated: worst relative excess {max(worst47, worst49):.3g}"),
        evidence={"runs": runs, "tolerance": f"relative slack {SLACK}: DOP853 rtol 1e-10",
                  "seed": SEED, "t_final": t_final, "disturbance": "theta_i = bound_i sin(t + phase_i)",
                  "reference": "y_t = 0 (regulation reading)"})


TABLE = [  # (id suffix, equations, verdict function, statement)
    ("normal-form", ["3", "5", "6", "7", "8", "34b"], normal_form_verdict,
     "The normal form (5)-(8) exists with L_g eta = 0 and (34b) holds."),
    ("v0-23abc", ["23a", "23b", "23c"], v0_verdict,
     "There is V0 with m1||eta||^2 <= V0 <= m2||eta||^2, grad V0' q22(eta,0) <= -m3||eta||^2, "
     "||grad V0|| <= m4||eta||."),
    ("lk-17", ["17"], lk_verdict,
     "Assumption 1: ||q22(eta, e_bar) - q22(eta, 0)|| <= L_k ||e_bar||."),
    ("n2", ["22a", "22b", "22c", "23d", "23e"], n2_verdict,
     "N2 = min{m11, m22} > 0 for suitable delta, mu; r = sqrt(N1/N2); rate alpha*/2."),
    ("41-m22", ["41", "22c"], m22_verdict,
     "(41) V' <= -m11||e_bar||^2 - m22||eta||^2 + ||theta||^2/2 with m22 as printed in (22c)."),
    ("23b-tracking", ["23b", "17", "34a"], tracking_verdict,
     "(23b) holds for q22(eta, 0) when the reference is the paper's y_t = sin 0.1t."),
    ("47-49", ["47", "49"], trajectories_verdict,
     "The bounds (47) and (49) hold along closed-loop trajectories."),
]


def _analysed_or_none(spec):
    try:
        return analysed(spec)
    except (DomainError, ZeroDynamicsError):
        return None  # each verdict function reports the reason


def _verdict(fn, spec, pre, reference):
    if fn is tracking_verdict:
        return fn(spec, pre, reference.amplitude, reference.frequency)
    return fn(spec, pre)


def system_verdicts(spec, reference):
    """Every zero-dynamics check on a user's system file: [(suffix, equations, statement, Verdict)].

    A user's system may break a check in ways the shipped ones cannot (a q22 singular at
    e_bar = 0, say): such a check is `inconclusive` naming the error, never a traceback."""
    try:
        pre = _analysed_or_none(spec)
    except Exception:       # reported by each check below, which meets the same error
        pre = None
    return [(suffix, eqs, statement, _contained(fn, spec, pre, reference))
            for suffix, eqs, fn, statement in TABLE]


def _contained(fn, spec, pre, reference) -> Verdict:
    try:
        return _verdict(fn, spec, pre, reference)
    except Exception as exc:
        first = (str(exc).splitlines() or [""])[0][:120]
        return Verdict(Status.INCONCLUSIVE, None,
                       f"could not be evaluated for this system: {type(exc).__name__}: {first} "
                       "(a singular or non-polynomial term where the check needs it finite?)")


def _register(name: str, expect: dict[str, str]):
    def spec_fn(ctx):
        return ctx.memo(f"zd.spec.{name}", lambda: shipped_system(name))

    def pre_fn(ctx):
        return ctx.memo(f"zd.analysed.{name}", lambda: _analysed_or_none(spec_fn(ctx)))
    for suffix, eqs, fn, statement in TABLE:
        def check(ctx, fn=fn):
            return _verdict(fn, spec_fn(ctx), pre_fn(ctx), ctx.params.reference)
        check.__module__ = __name__
        claim(id=f"zd-{name}-{suffix}", kind="system", equations=eqs, statement=f"[{name}] {statement}",
              printed=None if suffix != "41-m22" else "(22c): mu m3 - (mu L_k m4)^2 - (mu L_k m4 ||Phi_eta||)^2",
              expect=expect.get(suffix))(check)


_register("textbook", {"41-m22": "corrected", "23b-tracking": "refuted"})
_register("heave_pitch", {})
