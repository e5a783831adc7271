"""Nonlinear-equation solvers of Pham (1979): Brown's method and Brown–Gearhart deflation.

Pham solves the forward kinematics of his work table (§5.2.3) and the numerical
variants of bilateral sensing with K. M. Brown's quadratically convergent
Newton-like method based on Gaussian elimination (SIAM J. Numer. Anal. 6(4),
1969, ref. [77] of the thesis), coded in the Fortran subroutines NLNEQ and UPDAX of
Appendix A, and looks for further roots by the deflation of Brown & Gearhart
(Numer. Math. 16, 1971, ref. [92]).

:func:`brown` is a line-by-line port of NLNEQ/UPDAX for any system
``F: R^n -> R^n``. One iteration (a *sweep*) works through the equations in order:
equation ``i`` is linearised (forward differences) in the variables not yet
eliminated, with the earlier eliminated variables re-expressed through them (UPDAX)
during every perturbation — the defining feature of Brown's method; the variable
with the largest partial derivative is then eliminated and the new point is used at
once for the next equation. The listing's constants are the defaults (Appendix A, NLNEQ):

=============================  ==========  ==========================================
argument                       NLNEQ name  meaning
=============================  ==========  ==========================================
``residual_tol = 1e-5``        EPS         converged when every ``|f_i| < EPS`` in a sweep
``relative_step_tol = 5e-6``   ERS         ... or ``|Δx_j| ≤ ERS·|x_j|`` on 3 sweeps in a row
``min_step = 1e-6``            PREC        smallest finite-difference step
``min_derivative = 1e-7``      DELTA       smallest usable pivot ``|∂f_i/∂x_j|``
``max_iterations = 30``        STOP        passes before ERROR 2 (no convergence)
``first_step_factor = 1e-3``   FACTR       step ``Δx_j = min(max|f|, x_j·FACTR)``, ×10 per retry
=============================  ==========  ==========================================

A pivot that stays below DELTA with FACTR > 1 is the listing's ERROR 3 (singular
Jacobian). Both failures raise :class:`ConvergenceError`, which carries the
iteration count and the residual.

Deviations from the listing, all outside its normal path: the relative-change test
is written ``|x_last − x| ≤ ERS·|x|`` (the listing divides by ``x_j``, which fails
at ``x_j = 0``); the retry after a too-small pivot recomputes every free derivative
(the listing does not reset its counter FOUND there, so it would recompute only the
first); FMAX, PREC and DELTA are undeclared, hence single precision, in the listing
and are double here; CONVG and XLAST, uninitialised in the listing, start as "no
previous iterate", so the first sweep never counts as a small step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from forceasm.validation import as_array, count, function, positive, real

#: NLNEQ's constants (Appendix A): EPS, ERS, PREC, DELTA, STOP and the first FACTR.
NLNEQ_CONSTANTS = {
    "residual_tol": 1e-5,
    "relative_step_tol": 5e-6,
    "min_step": 1e-6,
    "min_derivative": 1e-7,
    "max_iterations": 30,
    "first_step_factor": 1e-3,
}
#: NLNEQ declares convergence by step size after this many consecutive small-step sweeps.
SMALL_STEP_SWEEPS = 3


class ConvergenceError(RuntimeError):
    """A solver stopped without a root.

    Attributes: ``iterations`` (passes over the equations made), ``residual``
    (max ``|f_i|`` at ``x``), ``x`` (the last iterate) and ``reason``
    (``"max_iterations"``, ``"singular_jacobian"``, ``"non_finite"``; callers may add
    their own, e.g. the work table's ``"infeasible_root"``).
    """

    def __init__(self, message: str, *, iterations: int, residual: float, x, reason: str):
        super().__init__(f"{message} (after {iterations} iterations, residual {residual:.3g})")
        self.iterations = iterations
        self.residual = residual
        self.x = np.array(x, dtype=float)
        self.reason = reason


@dataclass(frozen=True)
class BrownResult:
    """A root found by :func:`brown`.

    ``iterations`` counts the passes over the equations (NLNEQ's loop index NOIT,
    the count that STOP bounds), including the pass in which convergence was
    detected; ``printed_iterations`` is NLNEQ's ITNO, the smaller number it prints in
    "CONVERGED IN n ITERATIONS" (passes whose step was not yet small);
    ``converged_by`` is ``"residual"`` (all ``|f_i| < EPS``) or ``"step"`` (three
    small-step passes); ``residual`` is max ``|f_i(x)|``; ``evaluations`` counts
    component evaluations ``f_i(x)``.
    """

    x: np.ndarray
    iterations: int
    printed_iterations: int
    converged_by: str
    residual: float
    evaluations: int


def brown(
    fun: Callable | None,
    x0,
    *,
    component: Callable[[list, int], float] | None = None,
    residual_tol: float = NLNEQ_CONSTANTS["residual_tol"],
    relative_step_tol: float = NLNEQ_CONSTANTS["relative_step_tol"],
    min_step: float = NLNEQ_CONSTANTS["min_step"],
    min_derivative: float = NLNEQ_CONSTANTS["min_derivative"],
    max_iterations: int = NLNEQ_CONSTANTS["max_iterations"],
    first_step_factor: float = NLNEQ_CONSTANTS["first_step_factor"],
) -> BrownResult:
    """Solve ``F(x) = 0`` by Brown's method exactly as NLNEQ/UPDAX do (Pham 1979, App. A).

    Parameters
    ----------
    fun : callable ``fun(x) -> (n,)``, or None
        The system. Ignored if ``component`` is given.
    x0 : (n,) array_like
        Initial guess (Pham's work table uses ``π/2`` for all six angles).
    component : callable ``component(x, i) -> float``, optional
        Equation ``i`` (0-based) alone, ``x`` a list of floats; Brown's method
        evaluates one equation at a time, so this is cheaper than ``fun``.
    residual_tol, relative_step_tol, min_step, min_derivative, max_iterations, first_step_factor
        NLNEQ's EPS, ERS, PREC, DELTA, STOP and first FACTR (see the module docstring).

    Returns
    -------
    BrownResult

    Raises
    ------
    ConvergenceError
        After ``max_iterations`` sweeps (ERROR 2), on a singular Jacobian (ERROR 3)
        or on a non-finite residual.

    Examples
    --------
    >>> res = brown(lambda x: [x[0] ** 2 + x[1] ** 2 - 4.0, x[0] - x[1]], [1.0, 0.5])
    >>> np.round(res.x, 5), res.converged_by, res.residual < 1e-5
    (array([1.41421, 1.41421]), 'residual', True)
    """
    if component is not None:
        function(component, "component")
    elif fun is not None:
        function(fun, "fun")
    x = [float(v) for v in as_array(x0, "x0", (None,))]
    n = len(x)
    if n == 0:
        raise ValueError("x0 must have at least one component")
    for name, val in (("residual_tol", residual_tol), ("relative_step_tol", relative_step_tol),
                      ("min_step", min_step), ("min_derivative", min_derivative),
                      ("first_step_factor", first_step_factor)):
        positive(val, name)
    max_iterations = count(max_iterations, "max_iterations", minimum=1, maximum=100_000)
    if component is None:
        if fun is None:
            raise ValueError("give fun(x) -> (n,) or component(x, i) -> float")
        f_vec = fun
        m = np.shape(f_vec(np.asarray(x)))
        if m != (n,):
            # Brown's method eliminates one variable per equation: any equation beyond
            # the n-th would be silently ignored, a missing one is an IndexError.
            raise ValueError(f"fun must return {n} equations for {n} unknowns (the length of x0), "
                             f"got shape {m}")

        def component(xs, i):
            return float(np.asarray(f_vec(np.asarray(xs)), dtype=float)[i])

    evaluations = 0

    def evaluate(i: int) -> float:
        nonlocal evaluations
        evaluations += 1
        value = component(x, i)
        if not math.isfinite(value):
            raise ConvergenceError(f"equation {i} is not finite at x = {x}", iterations=sweep,
                                   residual=math.inf, x=x, reason="non_finite")
        return value

    # elimination record of the current sweep: pivot, constant, (free index, coefficient)...
    pivots: list[int] = []
    constants: list[float] = []
    coefficients: list[list[tuple[int, float]]] = []

    def back_substitute(m: int) -> None:
        """UPDAX: re-express the first ``m`` eliminated variables, last first."""
        for level in range(m - 1, -1, -1):
            value = constants[level]
            for j, c in coefficients[level]:
                value -= c * x[j]
            x[pivots[level]] = value

    itno = 0
    sweep = 0
    small_steps = 0
    x_last: list[float] | None = None
    for sweep in range(1, int(max_iterations) + 1):
        pivots.clear()
        constants.clear()
        coefficients.clear()
        free = list(range(n))
        f_max = 0.0
        n_zero = 0
        for i in range(n):
            f = evaluate(i)
            if abs(f) < residual_tol:
                n_zero += 1
            if n_zero == n:
                return _result(x, sweep, itno, "residual", component, evaluations)
            f_max = max(f_max, abs(f))
            factor = first_step_factor
            while True:
                if factor > 1.0:
                    raise ConvergenceError("singular Jacobian; try a different initial guess",
                                           iterations=sweep, residual=_residual(component, x), x=x,
                                           reason="singular_jacobian")
                derivatives = []
                best, best_j = min_derivative, -1
                for j in free:
                    x_j = x[j]
                    dx = max(min(f_max, x_j * factor), min_step)
                    x[j] = x_j + dx
                    back_substitute(i)
                    derivative = (evaluate(i) - f) / dx
                    x[j] = x_j
                    derivatives.append(derivative)
                    if abs(derivative) >= abs(best):  # NLNEQ keeps the last of equal maxima
                        best, best_j = derivative, j
                if abs(best) > min_derivative and best_j >= 0:
                    break
                factor *= 10.0
            # eliminate x[best_j]: x_J = c - Σ_{j free} (d_j/d_J) x_j  (linearised f_i = 0)
            free_after = [j for j in free if j != best_j]
            coefs = [(j, d / best) for j, d in zip(free, derivatives) if j != best_j]
            constant = (-f + sum(d * x[j] for j, d in zip(free, derivatives) if j != best_j)) / best + x[best_j]
            pivots.append(best_j)
            constants.append(constant)
            coefficients.append(coefs)
            free = free_after
            back_substitute(i + 1)
        if x_last is not None and all(abs(xl - xj) <= relative_step_tol * abs(xj) for xl, xj in zip(x_last, x)):
            small_steps += 1
            if small_steps >= SMALL_STEP_SWEEPS:
                return _result(x, sweep, itno, "step", component, evaluations)
            continue
        small_steps = 0
        x_last = list(x)
        itno += 1
    raise ConvergenceError("maximum number of iterations exceeded without convergence", iterations=sweep,
                           residual=_residual(component, x), x=x, reason="max_iterations")


def _residual(component, x) -> float:
    values = [abs(component(list(x), i)) for i in range(len(x))]
    return max(values) if all(math.isfinite(v) for v in values) else math.inf


def _result(x, sweeps, itno, how, component, evaluations) -> BrownResult:
    return BrownResult(np.array(x), sweeps, itno, how, _residual(component, x), evaluations)


def deflate(fun: Callable, roots: Sequence, *, ord=np.inf) -> Callable:
    """Brown–Gearhart norm deflation: ``f*(x) = f(x) / Π_r ‖x − r‖`` (Pham 1979, §5.2.3; ref. [92]).

    Pham uses the uniform norm (``ord=inf``): ``f*_k = f_k / max_j |x_j − r_j|``.
    ``fun`` maps ``(n,) -> (n,)``; the deflated function has the same signature.

    >>> g = deflate(lambda x: np.array([x[0] ** 2 - 1.0]), [[1.0]])
    >>> float(g(np.array([-1.0]))[0]), float(g(np.array([3.0]))[0])
    (0.0, 4.0)
    """
    ord = _norm_order(ord)
    function(fun, "fun")
    known = [as_array(r, "root", (None,)) for r in _roots(roots)]

    def deflated(x):
        x = np.asarray(x, dtype=float)
        scale = 1.0
        for r in known:
            scale *= np.linalg.norm(x - r, ord=ord)
        return np.asarray(fun(x), dtype=float) / scale

    return deflated


def _norm_order(ord):
    """``ord`` if it is a vector-norm order of ``np.linalg.norm``: a number ≥ 1 or ``inf``."""
    if isinstance(ord, (str, bytes, bool)) or np.ndim(ord) != 0 or not real(ord, "ord") >= 1:
        raise ValueError(f"ord must be a vector-norm order >= 1 or inf (np.linalg.norm), got {ord!r}")
    return ord


def _roots(roots) -> list:
    if isinstance(roots, (str, bytes)) or np.ndim(roots) == 0:
        raise TypeError(f"roots must be a sequence of points (n,), got {type(roots).__name__}")
    return list(roots)


def deflate_component(component: Callable[[list, int], float], roots: Sequence, *, ord=np.inf) -> Callable:
    """:func:`deflate` for a one-equation-at-a-time ``component(x, i)`` as :func:`brown` takes.

    >>> g = deflate_component(lambda x, i: x[0] ** 2 - 1.0, [[1.0]])
    >>> g([-1.0], 0), g([3.0], 0)
    (0.0, 4.0)
    """
    ord = _norm_order(ord)
    function(component, "component")
    known = [as_array(r, "root", (None,)) for r in _roots(roots)]

    def deflated(x, i):
        scale = 1.0
        for r in known:
            scale *= float(np.linalg.norm(np.asarray(x) - r, ord=ord))
        return component(x, i) / scale

    return deflated


def deflation_roots(
    component: Callable[[list, int], float],
    x0,
    *,
    max_roots: int = 20,
    distinct_tol: float = 1e-6,
    ord=np.inf,
    **brown_options,
) -> list[BrownResult]:
    """Roots found by Brown's method from one start, deflating each one found (Pham §5.2.3).

    Each round solves the system deflated by every root so far, from the same
    ``x0``, then polishes the result with Brown on the undeflated system (a deflated
    residual below EPS does not make an undeflated one). The search stops at the
    first round that fails to converge or returns a known root (closer than
    ``distinct_tol`` in the uniform norm), or after ``max_roots`` roots.

    Returns the roots in the order found (the first is the plain Brown root).

    >>> roots = deflation_roots(lambda x, i: x[0] ** 2 - 1.0, [0.5])   # x² = 1 from 0.5
    >>> sorted(round(float(r.x[0]), 4) for r in roots)
    [-1.0, 1.0]
    """
    function(component, "component")
    max_roots = count(max_roots, "max_roots", minimum=1, maximum=1000)
    positive(distinct_tol, "distinct_tol")
    found: list[BrownResult] = []
    for _ in range(int(max_roots)):
        try:
            deflated = brown(None, x0, component=deflate_component(component, [r.x for r in found], ord=ord),
                             **brown_options)
            root = brown(None, deflated.x, component=component, **brown_options)
        except ConvergenceError:
            break
        if any(np.linalg.norm(root.x - r.x, ord=np.inf) < distinct_tol for r in found):
            break
        found.append(root)
    return found


def central_difference_jacobian(fun: Callable, x, step=1e-6) -> np.ndarray:
    """Jacobian ``∂fun/∂x`` by central differences, ``(f(x + hᵢeᵢ) − f(x − hᵢeᵢ)) / 2hᵢ``.

    ``step`` is a scalar or one step per component of ``x``. The columns follow the
    components of ``x``; ``fun`` may return any shape, which becomes the leading axes.

    >>> central_difference_jacobian(lambda v: np.array([v[0] * v[1], v[1] ** 2]), [2.0, 3.0])
    array([[3., 2.],
           [0., 6.]])
    """
    function(fun, "fun")
    x = as_array(x, "x")
    step = as_array(step, "step")
    try:
        steps = np.broadcast_to(step, x.shape)
    except ValueError as exc:
        raise ValueError(f"step must be a scalar or one step per component of x {x.shape}, "
                         f"got shape {step.shape}") from exc
    if np.any(steps <= 0):
        raise ValueError(f"step must be positive, got {step}")
    cols = []
    for i in range(x.size):
        e = np.zeros_like(x)
        e.flat[i] = steps.flat[i]
        cols.append((fun(x + e) - fun(x - e)) / (2 * steps.flat[i]))
    return np.stack(cols, axis=-1)
