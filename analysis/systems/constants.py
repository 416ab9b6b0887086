"""Theorem 4's hypotheses for a general system, found by optimisation and certified.

V0 (23a)-(23c) is sought as V0 = eta^T P eta: with (23a) and (23c) required for
all eta, a polynomial V0 cannot have degree > 2 (||grad V0|| <= m4 ||eta||
forbids faster growth), so the quadratic form is no loss. (23b) becomes the SOS
condition  -2 eta^T P N(eta) - m3 ||eta||^2 D(eta)  SOS,  with q22(eta, 0) = N/D
and D certified positive by its own SOS program. P is normalised by P <= I
(m3 and m4 scale together with P). Then m1 = lam_min(P), m2 = lam_max(P),
m4 = 2 lam_max(P), each as an exact rational enclosure.

L_k (17), sup||Phi_xi||, sup||Phi_eta|| are rigorous interval upper bounds on
the system's domain box; N2 via (22a)-(22c) is then a rational lower bound.
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import cvxpy as cp
import numpy as np
import sympy as sp

from analysis.symbolic import bounds
from analysis.symbolic.interval import sup_frobenius
from analysis.symbolic.lyapunov import companion, eigen_bounds, lyapunov_exact
from analysis.systems.sos import GramCheck, frac, recheck, solve, sos_constraints
from analysis.systems.zero_dynamics import NormalForm, diffeomorphism_certified, rational_parts

# Lower bound on P's eigenvalues in the program, so P stays definite after rounding.
P_FLOOR = 1e-3
# Relative back-offs of m3 (and d0) tried in turn before the exact check: they buy
# the Gram matrix a positive margin larger than the 1e-9 rounding of the decision values.
BACKOFFS = (1e-6, 1e-4, 1e-2)
# An m3 below this is within the solvers' accuracy (about 1e-8) of zero: not evidence of m3 > 0.
M3_MIN = 1e-7


@dataclass(frozen=True)
class V0Certificate:
    """The outcome of the (23a)-(23c) program and its exact re-verification."""
    status: str
    solver: str
    seconds: float
    verified: bool
    reason: str
    p: tuple[tuple[Fraction, ...], ...] = ()
    m1: Fraction | None = None
    m2: Fraction | None = None
    m3: Fraction | None = None
    m4: Fraction | None = None
    d0: Fraction | None = None
    backoff: float | None = None
    checks: tuple[GramCheck, ...] = ()
    n_monomials: int = 0


def _sym(k):
    ps = {}
    for i in range(k):
        for j in range(i, k):
            ps[i, j] = ps[j, i] = sp.Symbol(f"P_{i}{j}")
    return sp.Matrix(k, k, lambda i, j: ps[i, j]), sorted(set(ps.values()), key=str)


def _denominator_certificate(den, syms, solver):
    """(d0, check, status): den - d0 SOS with d0 > 0 maximal; exact re-check."""
    if den.is_number:
        return (Fraction(int(den.p), int(den.q)) if den > 0 else None), None, "constant"
    d0s = sp.Symbol("d0")
    d0 = cp.Variable()
    cons, q, gs = sos_constraints(den - d0s, syms, {d0s: d0})
    prob = cp.Problem(cp.Maximize(d0), cons + [d0 <= float(den.subs({s: 0 for s in syms}))])
    sol = solve(prob, solver)
    if sol.status != "optimal" or d0.value is None or d0.value <= 0:
        return None, None, sol.status
    for b in BACKOFFS:
        d0r = frac(d0.value * (1 - b))
        chk = recheck(q.value, den - sp.Rational(d0r.numerator, d0r.denominator), syms, gs,
                      den - float(d0.value))
        if chk.exact_psd:
            return d0r, chk, sol.status
    return None, chk, sol.status


def v0_certificate(nf: NormalForm, solver: str = "CLARABEL") -> V0Certificate:
    """Maximise m3 over quadratic V0 subject to (23b) as SOS; re-verify exactly."""
    return v0_program(nf.q22_zero, nf.eta_symbols, solver)


def v0_program(q22_zero: sp.MatrixBase, syms, solver: str = "CLARABEL") -> V0Certificate:
    """(23a)-(23c) for the vector field eta' = q22_zero(eta), shape (k, 1), rational in syms."""
    k = len(syms)
    num, den = rational_parts(q22_zero, syms)
    eta = sp.Matrix(syms)
    psym, _ = _sym(k)
    m3s = sp.Symbol("m3")
    target = sp.expand((-2 * eta.T * psym * num)[0] - m3s * (eta.T * eta)[0] * den)
    pv = cp.Variable((k, k), symmetric=True)
    m3 = cp.Variable()
    decision = {m3s: m3}
    for i in range(k):
        for j in range(i, k):
            decision[psym[i, j]] = pv[i, j]
    cons, q, gs = sos_constraints(target, syms, decision)
    cons += [pv >> P_FLOOR * np.eye(k), pv << np.eye(k)]
    sol = solve(cp.Problem(cp.Maximize(m3), cons), solver)
    base = dict(status=sol.status, solver=solver, seconds=sol.seconds, n_monomials=gs.size)
    if sol.status != "optimal":
        return V0Certificate(verified=False, reason=f"solver status {sol.status}", **base)
    if m3.value is None or m3.value <= M3_MIN:
        return V0Certificate(verified=False, reason=f"best m3 = {m3.value} is not > {M3_MIN} "
                             "(solver accuracy)", **base)
    pr = [[frac(pv.value[i, j]) for j in range(k)] for i in range(k)]
    pr = [[(pr[i][j] + pr[j][i]) / 2 for j in range(k)] for i in range(k)]
    pexact = sp.Matrix(k, k, lambda i, j: sp.Rational(pr[i][j].numerator, pr[i][j].denominator))
    eig = eigen_bounds(pexact)
    m1, m2 = eig.min[0], eig.max[1]
    if m1 <= 0:
        return V0Certificate(verified=False, reason="rounded P is not positive definite", **base)
    d0, dchk, dstatus = _denominator_certificate(den, syms, solver)
    if d0 is None:
        return V0Certificate(verified=False, reason=f"D(eta) > 0 not certified ({dstatus})", **base)
    subs = {psym[i, j]: pexact[i, j] for i in range(k) for j in range(k)}
    solver_target = target.subs({s: float(decision[s].value) for s in decision})
    chk = None
    for b in BACKOFFS:
        m3r = frac(m3.value * (1 - b))
        if m3r <= 0:
            break
        exact_target = target.subs(subs).subs(m3s, sp.Rational(m3r.numerator, m3r.denominator))
        chk = recheck(q.value, sp.expand(exact_target), syms, gs, solver_target)
        if chk.exact_psd:
            checks = (chk,) + ((dchk,) if dchk else ())
            return V0Certificate(verified=True, reason="exact rational Gram matrices PSD",
                                 p=tuple(tuple(row) for row in pr), m1=m1, m2=m2, m3=m3r,
                                 m4=2 * m2, d0=d0, backoff=b, checks=checks, **base)
    if chk is None:
        return V0Certificate(verified=False, reason="m3 rounds to <= 0", **base)
    return V0Certificate(verified=False, reason=f"exact Gram matrix not PSD (least pivot "
                         f"{chk.least_pivot:.3g}, numeric min eig {chk.min_eig:.3g})",
                         checks=(chk,), **base)


def lipschitz_bound(nf: NormalForm, cells: int = 6) -> Fraction:
    """L_k of (17): sup over the domain box of ||d q22 / d e_bar||_F (a rigorous upper bound).

    Valid for pairs (eta, e_bar), (eta, 0) whose segment stays in the image of the box.
    """
    return sup_frobenius(nf.dq_debar, nf.spec.box, cells)


def _r(x: Fraction) -> sp.Rational:
    return sp.Rational(x.numerator, x.denominator)


@dataclass(frozen=True)
class GeneralConstants:
    """The constants of Theorem 4 for one system; Fractions are certified bounds.

    m11, m22, N2 are lower bounds; L_k, the Phi suprema and p_norm are upper bounds.
    m22 is (41)'s derived form; m22_printed is (22c) as printed at the same mu.
    """
    name: str
    r: int
    n_eta: int
    p_pd: sp.ImmutableMatrix
    lam_min: Fraction
    lam_max: Fraction
    phi_xi_sup: Fraction
    phi_eta_sup: Fraction
    lk: Fraction
    diffeomorphism: bool
    certificate: V0Certificate | None
    delta: Fraction
    mu: Fraction | None
    m11: Fraction
    m22: Fraction | None
    m22_printed: Fraction | None
    n1: Fraction
    n2: Fraction
    radius: float
    alpha_star: sp.Expr
    omega1: Fraction
    omega2: Fraction


def general_constants(nf: NormalForm, solver: str = "CLARABEL", cells: int = 6) -> GeneralConstants:
    """Certified constants and N2 with delta, mu maximising N2 (Eqs. (16), (17), (22a)-(23e))."""
    spec = nf.spec
    p_pd = lyapunov_exact(companion(list(spec.gains)))
    eig = eigen_bounds(p_pd)
    lam_min, lam_max = eig.min[0], eig.max[1]
    phi_xi = sup_frobenius(nf.phi_xi, spec.box, cells)
    c = (2 * phi_xi * lam_max) ** 2
    n1 = Fraction(1, 2) * sum((Fraction(int(b.p), int(b.q)) ** 2 for b in spec.theta_bound),
                              Fraction(0))
    if nf.n_eta == 0:
        cert, lk, phi_eta, mu, m22 = None, Fraction(0), Fraction(0), None, None
        m22p = None
    else:
        cert = v0_certificate(nf, solver)
        lk = lipschitz_bound(nf, cells)
        phi_eta = sup_frobenius(nf.phi_eta, spec.box, cells)
    if nf.n_eta and cert.verified:
        m3, m4 = cert.m3, cert.m4
        mu = frac(m3 / (2 * m4**2 * (lk**2 + phi_eta**2)), 10**12)
        m22 = mu * m3 - (mu * lk * m4) ** 2 - (mu * m4 * phi_eta) ** 2
        m22p = mu * m3 - (mu * lk * m4) ** 2 - (mu * lk * m4 * phi_eta) ** 2
    elif nf.n_eta:
        mu, m22, m22p = None, None, None
    if c > 0:
        delta = frac(1 / (2 * c), 10**12)
    else:  # m11 = delta - 1/4 grows without bound: take the least delta with m11 >= m22
        delta = (m22 if m22 is not None else Fraction(1)) + Fraction(1, 4)
    m11 = delta - (2 * delta * phi_xi * lam_max) ** 2 - Fraction(1, 4)
    if nf.n_eta and m22 is None:
        n2 = Fraction(0)  # no certified m22: N2 unknown; callers report inconclusive
    else:
        n2 = m11 if m22 is None else min(m11, m22)
    sigma = Fraction(int(spec.sigma.p), int(spec.sigma.q))
    lo, hi = sigma * delta * lam_min, sigma * delta * lam_max
    if cert is not None and cert.verified:
        omega1, omega2 = min(lo, mu * cert.m1), max(hi, mu * cert.m2)
    else:
        omega1, omega2 = lo, hi
    if n2 > 0:
        radius = sp.sqrt(_r(n1) / _r(n2))
        alpha = sp.simplify(bounds.alpha_star(_r(n1), _r(n2), _r(omega2), radius))
        radius_f = float(radius)
    else:
        alpha, radius_f = sp.nan, 0.0
    return GeneralConstants(
        name=spec.name, r=nf.r, n_eta=nf.n_eta, p_pd=sp.ImmutableMatrix(p_pd),
        lam_min=lam_min, lam_max=lam_max, phi_xi_sup=phi_xi, phi_eta_sup=phi_eta, lk=lk,
        diffeomorphism=diffeomorphism_certified(nf, cells), certificate=cert, delta=delta,
        mu=mu, m11=m11, m22=m22, m22_printed=m22p, n1=n1, n2=n2, radius=radius_f,
        alpha_star=alpha, omega1=omega1, omega2=omega2)


def linearisation_unstable(nf: NormalForm) -> tuple[bool, list[str]]:
    """Whether d q22(eta, 0)/d eta at 0 has an eigenvalue with positive real part.

    If so no C^1 V0 with (23a)-(23b) exists: (23a)-(23b) make eta = 0 asymptotically
    stable, which an unstable linearisation forbids (Lyapunov's indirect method).
    """
    syms = nf.eta_symbols
    jac = nf.q22_zero.jacobian(syms).subs({s: 0 for s in syms})
    try:   # exact roots of the characteristic polynomial (repeated roots included)
        lam = sp.Symbol("lam")
        eig = list(sp.Poly(jac.charpoly(lam).as_expr(), lam).all_roots())
        return any(sp.re(sp.N(e, 30)) > 0 for e in eig), [str(e) for e in eig]
    except Exception:   # non-rational entries: numpy's eigenvalues, which cannot fail to converge
        import numpy as np
        values = np.linalg.eigvals(np.array(jac.evalf(), dtype=float))
        return bool((values.real > 0).any()), [str(complex(v)) for v in values]
