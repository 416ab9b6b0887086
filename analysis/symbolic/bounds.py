"""The constants of Theorem 4: m11, m22, N1, N2, the radius r, the rate alpha*,
omega1, omega2 (Eqs. (22a)-(22c), (23d), (23e), (43)-(44)).

Functions work on floats and on exact sympy numbers alike.
"""
from __future__ import annotations

import sympy as sp


def m11(delta, phi_xi_sup, p_norm):
    """Eq. (22b): delta - (2 delta ||Phi_xi|| ||P_pd||)^2 - 1/4."""
    return delta - (2 * delta * phi_xi_sup * p_norm) ** 2 - sp.Rational(1, 4)


def m22(mu, m3, m4, lk, phi_eta_sup, *, as_printed: bool = False):
    """m22 as the proof's (41) derives it: mu m3 - (mu m4 L_k)^2 - (mu m4 ||Phi_eta||)^2.

    as_printed=True gives (22c) as printed, with an extra L_k in the last term.
    """
    last = (mu * lk * m4 * phi_eta_sup) if as_printed else (mu * m4 * phi_eta_sup)
    return mu * m3 - (mu * m4 * lk) ** 2 - last**2


def n1(disturbance_bound):
    """Eq. (23e): (1/2) (sup ||theta_d + theta_u||)^2."""
    return sp.Rational(1, 2) * disturbance_bound**2


def n2(m11_value, m22_value=None):
    """Eq. (22a): min{m11, m22}; m22 is vacuous (None) when there are no zero dynamics."""
    return m11_value if m22_value is None else sp.Min(m11_value, m22_value)


def radius(n1_value, n2_value):
    """r = sqrt(N1 / N2), stated before (23d)."""
    return sp.sqrt(n1_value / n2_value)


def alpha_star(n1_value, n2_value, omega2, ball_radius):
    """Eq. (23d)/(52): N2/omega2 - N1/(omega2 R^2) for a ball of radius R."""
    return n2_value / omega2 - n1_value / (omega2 * ball_radius**2)


def omegas(sigma, delta, lam_min, lam_max, mu=None, m1=None, m2=None, *, as_printed=False):
    """(omega1, omega2) with omega1 ||y||^2 <= V <= omega2 ||y||^2 (Eqs. (43)-(44)).

    Derived: omega1 = min{sigma delta lam_min, mu m1}, omega2 = max{sigma delta lam_max, mu m2}.
    as_printed=True takes the paper's min for omega2 and its k1, k2 as m1, m2 (no mu on k1).
    With no zero dynamics (m1 = m2 = None) only the e_bar terms remain.
    """
    lo, hi = sigma * delta * lam_min, sigma * delta * lam_max
    if m1 is None:
        return lo, hi
    if as_printed:
        return sp.Min(lo, m1), sp.Min(hi, mu * m2)
    return sp.Min(lo, mu * m1), sp.Max(hi, mu * m2)


def delta_maximising_m11(phi_xi_sup, p_norm):
    """argmax_delta m11 = 1 / (2 c), c = (2 ||Phi_xi|| ||P||)^2 (m11 is a concave parabola)."""
    c = (2 * phi_xi_sup * p_norm) ** 2
    return 1 / (2 * c)


def delta_for_m11(target, phi_xi_sup, p_norm):
    """The smaller root delta of m11(delta) = target, or None if target exceeds max m11."""
    c = (2 * phi_xi_sup * p_norm) ** 2
    disc = 1 - 4 * c * (target + sp.Rational(1, 4))
    if disc < 0:
        return None
    return (1 - sp.sqrt(disc)) / (2 * c)


def mu_maximising_m22(m3, m4, lk, phi_eta_sup):
    """argmax_mu of the derived m22 (a concave parabola in mu)."""
    return m3 / (2 * m4**2 * (lk**2 + phi_eta_sup**2))
