r"""A persistent OSQP workspace for a dense QP whose size and structure never change.

:func:`qpsolvers.solve_problem` builds a new OSQP workspace at every call: it converts
the matrices to CSC, then ``osqp.OSQP().setup(...)`` equilibrates the data and computes
the symbolic and numeric factorisations of the KKT matrix. For the balance QP (9
torques, 27 inequalities and 9 bounds) that setup costs about 0.7 ms, ten times the
solve. Its structure never changes from one control step to the next — only the
values — so :class:`OsqpWorkspace` sets OSQP up once, with the *dense* sparsity pattern
(every entry stored, explicit zeros included, so that no value can ever leave the
pattern), and each later solve only updates the values in place
(``update(q=, l=, u=, Px=, Ax=)``) before ``solve()``. OSQP then warm starts from the
previous primal and dual solution (``warm_starting=True``).

**The per-step calls.** osqp 1.x's Python ``OSQP.update`` looks ``OSQP_INFTY`` up twice
through :mod:`importlib` and refreshes a cache kept for differentiation, and
``OSQP.solve`` rebuilds a namespace of every ``info`` field: together about 20 µs of a
step's 50. After ``setup`` (public), the workspace therefore calls the same methods
those two wrap — ``update_data_vec``, ``update_data_mat``, ``solve`` — on the compiled
``OSQPSolver`` the wrapper holds (``OSQP._solver``), and clamps the bounds to
``±OSQP_INFTY`` itself as ``update`` would. If that object or one of its methods is
missing (another osqp version), or with ``use_extension=False``, it uses the public
``update`` and ``solve``; both routes give the same iterates (tested).

The problem is read as qpsolvers states it (:class:`qpsolvers.Problem`,
``min ½ xᵀPx + qᵀx  s.t.  Gx ≤ h, Ax = b, lb ≤ x ≤ ub``) and handed to OSQP as its
``l ≤ A_osqp x ≤ u`` with the rows stacked as qpsolvers stacks them::

    A_osqp = [G; A; I],   l = [−∞; b; lb],   u = [h; b; ub]

and the solution is returned as a :class:`qpsolvers.Solution`, so that a caller reads
both routes the same way.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import osqp
import qpsolvers
import scipy.sparse as spa
from numpy.typing import NDArray

__all__ = ["OsqpWorkspace"]

#: What the workspace calls on ``OSQP._solver``, osqp 1.x's compiled ``OSQPSolver``.
_EXTENSION_METHODS = (
    "update_data_vec",
    "update_data_mat",
    "warm_start",
    "solve",
    "info",
    "solution",
)

#: OSQP's infinity: bounds beyond it are clamped to it (as ``OSQP.update`` does).
_OSQP_INFTY = float(osqp.constant("OSQP_INFTY"))


def _dense_csc(matrix: NDArray[np.float64]) -> spa.csc_matrix:
    """``matrix`` in CSC with every entry stored, explicit zeros included."""
    n_rows, n_cols = matrix.shape
    rows = np.tile(np.arange(n_rows), n_cols)
    indptr = np.arange(0, n_rows * n_cols + 1, n_rows)
    return spa.csc_matrix((matrix.ravel(order="F"), rows, indptr), shape=matrix.shape)


def _upper_indices(n: int) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Rows and columns of the upper triangle of an ``n × n`` matrix, column by column."""
    cols = np.concatenate([np.full(j + 1, j) for j in range(n)])
    rows = np.concatenate([np.arange(j + 1) for j in range(n)])
    return rows, cols


class OsqpWorkspace:
    """One OSQP workspace, set up on the first solve and updated in place afterwards.

    Every problem solved by one workspace must have the same shape (number of
    variables, of inequalities, of equalities, and bounds or none): that shape is the
    workspace's structure. A problem of another shape raises :class:`ValueError`; use
    one workspace per shape.

    A solve that does not end in ``OSQP_SOLVED`` (infeasible, iteration limit) leaves
    OSQP's iterate wherever it stopped — for an infeasible problem, along a diverging
    certificate. The next solve therefore warm starts from the last *solved* primal and
    dual instead (cold, from zero, if there was none). A solve that raises discards the
    workspace; the next one sets OSQP up again.

    Args:
        settings: OSQP settings (``eps_abs``, ``eps_rel``, ``polishing``,
            ``warm_starting``, ...), passed to ``setup``; ``verbose`` is off.
        use_extension: Update and solve through the compiled solver object (module
            docstring); ``False`` uses ``OSQP.update`` and ``OSQP.solve``.

    Attributes:
        setup_count: How many times OSQP was set up (1 for a healthy workspace).
    """

    def __init__(
        self, settings: dict[str, Any] | None = None, *, use_extension: bool = True
    ) -> None:
        self.settings: dict[str, Any] = {"verbose": False, **(settings or {})}
        self.use_extension = use_extension
        self.setup_count = 0
        self._solver: osqp.OSQP | None = None
        self._extension: Any = None
        self._shape: tuple[int, int, int, bool] | None = None
        self._a_osqp: NDArray[np.float64] = np.empty((0, 0))
        self._lower: NDArray[np.float64] = np.empty(0)
        self._upper: NDArray[np.float64] = np.empty(0)
        self._p_upper: NDArray[np.float64] = np.empty(0)
        self._triangle: tuple[NDArray[np.intp], NDArray[np.intp]] = (
            np.empty(0, np.intp),
            np.empty(0, np.intp),
        )
        self._last_solved: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None
        self._restart = False

    @property
    def is_set_up(self) -> bool:
        """Whether OSQP's workspace exists (the next solve only updates it)."""
        return self._solver is not None

    def reset(self) -> None:
        """Discard the workspace and its warm start: the next solve sets OSQP up again."""
        self._solver = None
        self._extension = None
        self._shape = None
        self._last_solved = None
        self._restart = False

    def solve(self, problem: qpsolvers.Problem) -> qpsolvers.Solution:
        """Solve ``problem`` (dense matrices), warm-started from the previous solution.

        Returns:
            The solution; ``found`` only if OSQP's status is ``OSQP_SOLVED``. ``extras``
            holds OSQP's ``status``, ``iterations``, ``primal_residual`` and
            ``dual_residual``.

        Raises:
            ValueError: The problem's shape differs from the workspace's, or its data
                are not finite (NaN anywhere, ±∞ in a matrix or in ``q``).
        """
        p_mat, q, g, h, a_eq, b_eq, lb, ub = problem.unpack()
        n = q.shape[0]
        n_ineq = 0 if g is None or h is None else g.shape[0]
        n_eq = 0 if a_eq is None or b_eq is None else a_eq.shape[0]
        shape = (n, n_ineq, n_eq, lb is not None or ub is not None)
        if self._shape is None:
            self._allocate(shape)
        elif shape != self._shape:
            raise ValueError(
                f"OsqpWorkspace was set up for (variables, inequalities, equalities, bounds) "
                f"= {self._shape}, got {shape}: use one workspace per problem shape"
            )
        a_osqp, lower, upper, p_upper = self._a_osqp, self._lower, self._upper, self._p_upper
        end_eq = n_ineq + n_eq
        if n_ineq:
            a_osqp[:n_ineq] = g
            upper[:n_ineq] = h
        if n_eq:
            a_osqp[n_ineq:end_eq] = a_eq
            lower[n_ineq:end_eq] = b_eq
            upper[n_ineq:end_eq] = b_eq
        if shape[3]:
            lower[end_eq:] = -np.inf if lb is None else lb
            upper[end_eq:] = np.inf if ub is None else ub
        np.clip(lower, -_OSQP_INFTY, _OSQP_INFTY, out=lower)
        np.clip(upper, -_OSQP_INFTY, _OSQP_INFTY, out=upper)
        rows, cols = self._triangle
        p_upper[:] = np.asarray(p_mat)[rows, cols]
        if not math.isfinite(
            float(p_upper.sum() + q.sum() + a_osqp.sum() + lower.sum() + upper.sum())
        ):
            raise ValueError("the QP's data are not finite (NaN, or ±∞ in P, q, G or A)")
        try:
            if self._solver is None:
                self._setup(q)
                info, x, y = self._solve_public()
            elif self._extension is not None:
                info, x, y = self._update_and_solve_extension(
                    q, lower, upper, p_upper, a_osqp.ravel(order="F")
                )
            else:
                self._solver.update(q=q, l=lower, u=upper, Px=p_upper, Ax=a_osqp.ravel(order="F"))
                if self._restart:
                    self._warm_start_from_last_solved()
                info, x, y = self._solve_public()
        except Exception:
            self.reset()
            raise
        solution = qpsolvers.Solution(problem)
        solution.found = info.status_val == osqp.SolverStatus.OSQP_SOLVED
        solution.x = np.array(x)
        y = np.array(y)
        solution.z = y[:n_ineq]
        solution.y = y[n_ineq:end_eq]
        solution.z_box = y[end_eq:]
        solution.extras = {
            "status": info.status,
            "iterations": info.iter,
            "primal_residual": info.prim_res,
            "dual_residual": info.dual_res,
        }
        if solution.found:
            self._last_solved = (solution.x, y)
        self._restart = not solution.found
        return solution

    def _solve_public(self) -> tuple[Any, NDArray[np.float64], NDArray[np.float64]]:
        result = self._solver.solve(raise_error=False)  # type: ignore[union-attr]
        return result.info, result.x, result.y

    def _update_and_solve_extension(
        self,
        q: NDArray[np.float64],
        lower: NDArray[np.float64],
        upper: NDArray[np.float64],
        p_upper: NDArray[np.float64],
        a_values: NDArray[np.float64],
    ) -> tuple[Any, NDArray[np.float64], NDArray[np.float64]]:
        """What ``OSQP.update`` + ``OSQP.solve`` do, on the extension object directly."""
        extension = self._extension
        extension.update_data_vec(q=q, l=lower, u=upper)
        extension.update_data_mat(P_x=p_upper, P_i=None, A_x=a_values, A_i=None)
        if self._restart:
            self._warm_start_from_last_solved()
        extension.solve()
        solution = extension.solution
        return extension.info, solution.x, solution.y

    def _allocate(self, shape: tuple[int, int, int, bool]) -> None:
        """Buffers of the fixed structure: ``A_osqp`` (Fortran order), ``l``, ``u``, ``P``."""
        n, n_ineq, n_eq, bounds = shape
        n_rows = n_ineq + n_eq + (n if bounds else 0)
        self._shape = shape
        self._a_osqp = np.zeros((n_rows, n), order="F")
        if bounds:
            self._a_osqp[n_ineq + n_eq :] = np.eye(n)
        self._lower = np.full(n_rows, -np.inf)
        self._upper = np.full(n_rows, np.inf)
        self._triangle = _upper_indices(n)
        self._p_upper = np.empty(self._triangle[0].size)

    def _setup(self, q: NDArray[np.float64]) -> None:
        n = q.shape[0]
        rows = self._triangle[0]
        p_csc = spa.csc_matrix(
            (self._p_upper.copy(), rows, np.concatenate([[0], np.cumsum(np.arange(1, n + 1))])),
            shape=(n, n),
        )
        solver = osqp.OSQP()
        solver.setup(p_csc, q, _dense_csc(self._a_osqp), self._lower, self._upper, **self.settings)
        self._solver = solver
        self._extension = None
        if self.use_extension:
            extension = getattr(solver, "_solver", None)
            if all(hasattr(extension, name) for name in _EXTENSION_METHODS):
                self._extension = extension
        self._last_solved = None
        self._restart = False
        self.setup_count += 1

    def _warm_start_from_last_solved(self) -> None:
        assert self._solver is not None
        if self._last_solved is None:
            m, n = self._a_osqp.shape[0], self._a_osqp.shape[1]
            self._solver.warm_start(x=np.zeros(n), y=np.zeros(m))
        else:
            self._solver.warm_start(x=self._last_solved[0], y=self._last_solved[1])
        self._restart = False
