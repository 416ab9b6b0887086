"""`problem.solve(solver="CLARABEL")` for a DPP problem re-solved at many parameter values,
without cvxpy's per-solve overhead and with the same numbers.

Why: the certified region's SDPs are tiny (a dozen variables, four 3x3-5x5 PSD cones) and
are re-solved for every multiplier of a 1-D search. Even on its DPP fast path cvxpy spends
more time per solve than clarabel: it applies the parameters through a chain of small
scipy.sparse constructions and slices (`ParamConeProg.apply_parameters`), and recovers every
dual variable of the PSD cones (nothing here reads them). Clarabel's own time is the floor.

How, and why the answers are bit for bit those of `problem.solve`:
1. the first call canonicalises with cvxpy's own `get_problem_data`, which keeps the
   affine map from the parameters to the problem data (the reduced tensor of
   `ParamConeProg`, DPP);
2. every solve lets the chain's reductions update their parameters (`update_parameters`,
   as cvxpy's fast path does: nonneg parameters are re-lowered), builds cvxpy's parameter
   vector with cvxpy's function and multiplies it by the same tensor with the same sparse
   product (`reduced_mat @ vec`); the values array is then split into A (negated, as
   `ConicSolver.apply` does) and b directly instead of through scipy slices. That split is
   compared, bitwise, with cvxpy's own data at the first call: if it ever differs (another
   cvxpy), every solve goes through `problem.solve`;
3. clarabel is called as cvxpy's interface calls it (`clarabel_conif.CLARABEL.
   solve_via_data`: the empty quadratic term through `scipy.sparse.triu`, the cones by
   its `dims_to_solver_cones`, the settings by its `parse_solver_opts`), and the result is
   mapped back with `problem.unpack_results`, given only the primal part of the solution,
   so the variables' values and the status (and its errors) are cvxpy's own.

Every solve builds a new clarabel solver: an answer never depends on which values were
solved before. `problem.solve` would offer clarabel its previous solver to update, which
keeps the first data's equilibration; clarabel refuses that for these programs (their PSD
cones are chordally decomposed), so it builds a new one too and the numbers are the same.

The objective, bounds and quadratic term must not depend on the parameters (they are taken
from the first call); the problems here satisfy that, `Resolver` refuses others.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import clarabel
import cvxpy as cp
import cvxpy.settings as s
import numpy as np
import scipy.sparse as sps
from cvxpy.cvxcore.python import canonInterface
from cvxpy.reductions.solvers.conic_solvers.clarabel_conif import CLARABEL, dims_to_solver_cones
from cvxpy.reductions.solvers.conic_solvers.conic_solver import ConicSolver

from analysis.systems.sos import Solve, solve

SOLVER = "CLARABEL"


def assign(param: cp.Parameter, value) -> None:
    """param.value = value, skipped when the value is already that (cvxpy validates every
    assignment, which costs about a tenth of a solve; most parameters of a search keep
    their value from one solve to the next)."""
    if param.value is None or not np.array_equal(param.value, value):
        param.value = value


@dataclass(frozen=True)
class _Primal:
    """Clarabel's solution without its dual part (`z` None): cvxpy's CLARABEL.invert then
    recovers no dual variable, only the primal ones."""
    x: np.ndarray
    status: object
    obj_val: float
    solve_time: float
    iterations: int
    z: None = None

    @classmethod
    def of(cls, solution) -> "_Primal":
        return cls(solution.x, solution.status, solution.obj_val, solution.solve_time,
                   solution.iterations)


class _Affine:
    """The problem data as an affine map of the parameter values (cvxpy's own tensor)."""

    def __init__(self, data: dict, chain):
        prog = data[s.PARAM_PROB]
        self.prog, self.chain, self.data = prog, chain, data
        self.tensor = prog.reduced_A.reduced_mat
        indices, indptr, shape = prog.reduced_A.problem_data_index
        self.cut = int(indptr[-2])   # values after it are the offset column, b
        self.indices, self.indptr = indices, indptr
        self.shape = (int(shape[0]), int(shape[1]) - 1)
        c = data[s.C]
        self.P = sps.triu(sps.csc_array((c.size, c.size))).tocsc()
        self.cones = dims_to_solver_cones(data[ConicSolver.DIMS])

    def parameter_free(self) -> bool:
        """The objective c, the bounds and P do not depend on the parameters."""
        q = sps.csc_array(self.prog.q)
        return (q[:, :-1].count_nonzero() == 0 and self.prog.P is None
                and self.prog.lb_tensor is None and self.prog.ub_tensor is None)

    def at(self, problem: cp.Problem) -> dict:
        """The data at the problem's current parameter values."""
        for reduction in self.chain.reductions:
            reduction.update_parameters(problem)
        prog = self.prog
        vec = canonInterface.get_parameter_vector(
            prog.total_param_size, prog.param_id_to_col, prog.param_id_to_size,
            lambda i: np.array(prog.id_to_param[i].value))
        flat = self.tensor @ vec
        A = sps.csc_array((-flat[:self.cut], self.indices[:self.cut], self.indptr[:-1]),
                          shape=self.shape)
        b = np.zeros(self.shape[0])
        b[self.indices[self.cut:]] = flat[self.cut:]
        return {**self.data, s.A: A, s.B: b}

    def solve(self, data: dict):
        """clarabel on `data`, called as cvxpy's CLARABEL.solve_via_data calls it (a new
        solver; no quadratic term: `parameter_free` checked P is None)."""
        A, b = data[s.A], data[s.B]
        if np.isnan(A.data).any() or np.isnan(b).any():
            raise ValueError("problem data contain NaN")   # as cvxpy's own check refuses
        settings = CLARABEL.parse_solver_opts(False, {})
        return clarabel.DefaultSolver(self.P, data[s.C], A, b, self.cones, settings).solve()

    def matches(self, problem: cp.Problem) -> bool:
        """`at` reproduces cvxpy's own data bit for bit (at the current values)."""
        mine, theirs = self.at(problem), self.data
        A, B = mine[s.A], theirs[s.A]
        return (A.shape == B.shape and np.array_equal(A.indices, B.indices)
                and np.array_equal(A.indptr, B.indptr)
                and A.data.tobytes() == B.data.tobytes()
                and mine[s.B].tobytes() == np.asarray(theirs[s.B], float).tobytes())


class Resolver:
    """Solve `problem` (DPP, parameters set by the caller before each call) with clarabel,
    canonicalised once; the outcome of each call is `analysis.systems.sos.solve`'s."""

    def __init__(self, problem: cp.Problem):
        self.problem = problem
        self._affine: _Affine | None = None
        self._inverse = None
        self._plain = False   # the fast path does not apply: plain problem.solve

    @property
    def fast(self) -> bool:
        """The fast path is in use (after the first call)."""
        return self._affine is not None

    def __call__(self) -> Solve:
        if self._plain:
            return solve(self.problem, SOLVER)
        t0 = time.perf_counter()
        try:
            self._solve()
            status = self.problem.status
        except cp.error.SolverError as exc:
            status = f"solver error: {exc}"
        return Solve(status=str(status), solver=SOLVER, seconds=time.perf_counter() - t0)

    def _solve(self) -> None:
        problem = self.problem
        for p in problem.parameters():
            if p.value is None:
                raise cp.error.ParameterError(f"parameter {p.name()} has no value")
        if self._affine is None:
            data, chain, inverse = problem.get_problem_data(SOLVER, solver_opts={})
            fits = s.PARAM_PROB in data and data[s.PARAM_PROB].reduced_A.problem_data_index
            affine = _Affine(data, chain) if fits else None
            if affine is None or not affine.parameter_free() or not affine.matches(problem):
                self._plain = True
                solution = chain.solve_via_data(problem, data, True, False, {})
                problem.unpack_results(solution, chain, inverse)
                return
            self._affine, self._inverse = affine, inverse
        affine = self._affine
        solution = affine.solve(affine.at(problem))
        problem.unpack_results(_Primal.of(solution), affine.chain, self._inverse)
