"""(62), (63), (16): A_pvc Hurwitz, P_pd solves the Lyapunov equation, its eigenvalues."""
import sympy as sp

from analysis.symbolic.lyapunov import companion, companion_eigenvalues, eigen_bounds, hurwitz_minors, is_positive_definite, lyapunov_exact
from analysis.symbolic.model import exact
from claims import Status, Verdict, claim
from claims._audit import GAINS, comparable, design, for_design, gains_text, not_comparable, printed_comparison
from claims._format import plain_list

P_PRINTED = [[3.5, 2.5, 0.25], [2.5, 4.75, 1.5], [0.25, 1.5, 1.0]]
A_PRINTED = [[0, 1, 0], [0, 0, 1], [-1.5, -1.5, -1.5]]


def a_pvc(ctx):
    return companion([exact(n) for n in ctx.params.controller.gains])


def _matrix(rows):
    """Printed decimals as exact rationals; strings ('1/3') as written."""
    return sp.Matrix([[sp.Rational(v) if isinstance(v, str) else exact(v) for v in row] for row in rows])


@claim(id="hurwitz-62", equations=["62", "14"],
       statement="A_pvc with n1 = n2 = n3 = 1.5 is as printed in (62) and is Hurwitz.",
       printed=A_PRINTED,
       render=for_design(GAINS, lambda ctx: f"A_pvc of (14) with the design's gains {gains_text(ctx.params)} "
                                            "is Hurwitz (the paper prints (62) for n1 = n2 = n3 = 1.5)."))
def hurwitz(ctx, printed=A_PRINTED):
    a = a_pvc(ctx)
    minors = hurwitz_minors([exact(n) for n in ctx.params.controller.gains])
    stable = all(m > 0 for m in minors)
    matches = a == _matrix(printed)
    eig = companion_eigenvalues(ctx.params.controller.gains)   # exact roots, repeated ones too
    against_print = comparable(ctx, GAINS)  # (62) is printed for n = (1.5, 1.5, 1.5)
    ok = stable and (matches or not against_print)
    abscissa = design(ctx).spectral_abscissa
    return Verdict(
        Status.HOLDS if ok else Status.REFUTED,
        recomputed={"A_pvc": [[str(v) for v in a.row(i)] for i in range(a.rows)],
                    "hurwitz_minors": [str(m) for m in minors], "spectral_abscissa": abscissa},
        finding=(f"Hurwitz minors {plain_list(minors)} are all > 0 (exact Routh-Hurwitz)"
                 if stable else f"not Hurwitz: Hurwitz minors {plain_list(minors)}, "
                                f"spectral abscissa {abscissa:.4g} >= 0")
                + ("" if matches else "; A_pvc differs from the printed (62)" if against_print
                   else "; the printed (62) is for the paper's gains (parameters differ from the "
                        "paper's; printed value not comparable)"),
        evidence={"exact": True, "eigenvalues_re_im": [[v.real, v.imag] for v in eig],
                  "matches_printed_62": matches,
                  "printed_comparison": printed_comparison(ctx, GAINS, matches)})


@claim(id="lyapunov-63", equations=["63", "16"],
       statement="The printed P_pd solves A_pvc^T P + P A_pvc = -I for the A_pvc of (62).",
       printed=P_PRINTED, expect="corrected")
def lyapunov(ctx, printed=P_PRINTED):
    a = a_pvc(ctx)
    if not comparable(ctx, GAINS):  # (63) is printed for the paper's gains
        try:
            solved = lyapunov_exact(a)
        except ValueError:   # two eigenvalues of A_pvc sum to 0
            return not_comparable(None, "for these gains (16) has no unique solution (two eigenvalues of "
                                        "A_pvc sum to 0; claim lambda-16)",
                                  printed_comparison(ctx, GAINS, None), exact=True)
        return not_comparable(
            [[str(v) for v in solved.row(i)] for i in range(3)],
            f"for these gains (16) is solved exactly by P = {solved.tolist()}; "
            f"{'' if is_positive_definite(solved) else 'not '}positive definite (claim lambda-16)",
            printed_comparison(ctx, GAINS, None), exact=True)
    printed = _matrix(printed)
    residual = a.T * printed + printed * a + sp.eye(3)
    ok = residual == sp.zeros(3, 3)
    solved = lyapunov_exact(a)
    check = a.T * solved + solved * a + sp.eye(3)
    gains = sp.symbols("n1:4", real=True)
    ag = companion(list(gains))
    res_g = ag.T * printed + printed * ag + sp.eye(3)
    any_gains = sp.solve([res_g[i, j] for i in range(3) for j in range(i, 3)], gains, dict=True)
    return Verdict(
        Status.HOLDS if ok else Status.CORRECTED,
        recomputed=[[str(v) for v in solved.row(i)] for i in range(3)],
        finding=("the printed P_pd solves (16) exactly" if ok else
                 f"the printed P_pd leaves residual A^T P + P A + I = {residual.tolist()}; the solution is "
                 f"P = {solved.tolist()} (residual exactly 0)"),
        evidence={"exact": True, "printed_residual": [[str(v) for v in residual.row(i)] for i in range(3)],
                  "corrected_P": [[str(v) for v in solved.row(i)] for i in range(3)],
                  "corrected_residual": [[str(v) for v in check.row(i)] for i in range(3)],
                  "corrected_positive_definite": is_positive_definite(solved),
                  "printed_positive_definite": is_positive_definite(printed),
                  "gains_for_which_printed_P_solves_16": [{str(k): str(v) for k, v in s.items()} for s in any_gains],
                  "printed_comparison": printed_comparison(ctx, GAINS, ok)})


@claim(id="lambda-16", equations=["16"],
       statement="P_pd is positive definite, with eigenvalues lambda_min, lambda_max used in (44), (47).",
       printed=None)
def eigenvalues(ctx):
    d = design(ctx)
    try:
        solved = lyapunov_exact(a_pvc(ctx))
    except ValueError:   # two eigenvalues of A_pvc sum to 0: (16) has no unique solution
        return Verdict(
            Status.REFUTED, recomputed={"lambda_min": None, "lambda_max": None},
            finding=("(16) has no unique solution: two eigenvalues of A_pvc sum to 0 (A_pvc is not "
                     f"Hurwitz: spectral abscissa {d.spectral_abscissa:.4g}), so no P_pd exists and "
                     "Theorem 4 does not apply"),
            evidence={"exact": True, "eigenvalues_re_im": [[z.real, z.imag] for z in
                                                           companion_eigenvalues(ctx.params.controller.gains)]})
    eig = eigen_bounds(solved)
    printed = eigen_bounds(_matrix(P_PRINTED))
    pd = is_positive_definite(solved)
    return Verdict(
        Status.HOLDS if pd else Status.REFUTED,
        recomputed={"lambda_min": eig.mid(0), "lambda_max": eig.mid(-1)},
        finding=(f"the solution of (16) is positive definite (Sylvester, exact): lambda_min = {eig.mid(0):.12g}, "
                 f"lambda_max = {eig.mid(-1):.12g}; the paper prints neither" if pd else
                 f"the solution of (16) is not positive definite: lambda_min = {eig.mid(0):.6g} <= 0 "
                 f"(A_pvc is not Hurwitz: spectral abscissa {d.spectral_abscissa:.4g}), so V of (37) "
                 "is no Lyapunov function and Theorem 4 does not apply"),
        evidence={"exact": True, "enclosures": [[str(lo), str(hi)] for lo, hi in eig.intervals],
                  "enclosure_width": "1e-15 (rational root isolation of the characteristic polynomial)",
                  "printed_P_eigenvalues": [printed.mid(k) for k in range(3)],
                  "condition_number": eig.mid(-1) / eig.mid(0) if pd else None})
