"""The SLSQP engine the front methods share (internal: its knobs are the methods' settings).

SLSQP on a search model: one simulation per design, batched finite differences, multistart.

scipy's SLSQP asks for the objective, its gradient, the constraints and their Jacobians at
the same points. :class:`BatchedProblem` answers all of them from one batch evaluation per
point: the base design alone for values, the base plus its ``n_var`` forward-perturbed copies
(one vectorized call) for every derivative at once.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import NamedTuple

import numpy as np
from scipy.optimize import OptimizeResult, minimize
from threadpoolctl import threadpool_limits

from .budget import Clock
from .search import SearchDerivatives, SearchModel, SearchValues

__all__ = ["BatchedProblem", "slsqp_run", "multistart", "SLSQP_OPTIONS"]

#: Objective of minimized objectives: ``(n, 2) -> (n,)``.
Scalar = Callable[[np.ndarray], np.ndarray]
#: Extra inequalities on minimized objectives: ``(n, 2) -> (n, q)``, wanted ``>= 0``.
Extra = Callable[[np.ndarray], np.ndarray]

SLSQP_OPTIONS = {"maxiter": 300, "ftol": 1e-9}
#: Working-set solves per round at most; the last shows SLSQP every constraint.
MAX_WORKING_SOLVES = 6
_FD_REL = np.sqrt(np.finfo(float).eps)


class BatchedProblem:
    """Objective, constraints and their derivatives for SLSQP from shared batch evaluations.

    Parameters
    ----------
    model : SearchModel
        The problem.
    scalar : callable
        Minimized objectives ``(n, 2)`` to the scalar to minimize ``(n,)``.
    extra : callable, optional
        Extra inequality constraints on the objectives (epsilon constraints), ``>= 0``.
    anchor : optional
        The model's anchor for this round (:meth:`SearchModel.anchor`).
    active : numpy.ndarray, optional
        Indices of the model's inequality constraints SLSQP is shown (the working set);
        ``None`` shows every one. The extra constraints are always shown.
    """

    def __init__(
        self,
        model: SearchModel,
        scalar: Scalar,
        extra: Extra | None = None,
        anchor=None,
        active: np.ndarray | None = None,
    ) -> None:
        self.model = model
        self.anchor = anchor
        self.scalar = scalar
        self.extra = extra
        self.active = active
        self.n_designs = 0
        self.n_batches = 0
        self._base_key: bytes | None = None
        self._base: SearchValues | None = None
        self._jac_key: bytes | None = None
        self._jac: dict[str, np.ndarray] = {}

    def _evaluate(self, X: np.ndarray) -> SearchValues:
        self.n_designs += len(X)
        self.n_batches += 1
        return self.model.values(X, self.anchor)

    def _extra(self, F: np.ndarray) -> np.ndarray:
        return np.zeros((len(F), 0)) if self.extra is None else self.extra(F)

    def _shown(self, ineq: np.ndarray) -> np.ndarray:
        """The working set's columns of the model's inequalities."""
        return ineq if self.active is None else ineq[:, self.active]

    def base(self, x: np.ndarray) -> SearchValues:
        """Values at ``x`` (cached for the last point)."""
        key = np.asarray(x, float).tobytes()
        if key != self._base_key:
            self._base = self._evaluate(np.asarray(x, float)[None])
            self._base_key = key
        return self._base

    def _jacobians(self, x: np.ndarray) -> dict[str, np.ndarray]:
        x = np.asarray(x, float)
        key = x.tobytes()
        if key == self._jac_key:
            return self._jac
        if self.model.exact_derivatives:
            exact = self.model.derivatives(x, self.anchor, self.active, self.base(x).state)
            self._jac, self._jac_key = self._chain(x, exact), key
            return self._jac
        hi = self.model.upper
        h = _FD_REL * np.maximum(1.0, np.abs(x))
        h = np.where(x + h > hi, -h, h)
        X = np.vstack([x, x + np.diag(h)])
        v = self._evaluate(X)
        self._base = SearchValues(v.F[:1], v.F[:1], v.eq[:1], v.ineq[:1])
        self._base_key = key
        s = self.scalar(v.F_smooth)
        ineq = np.concatenate([self._shown(v.ineq), self._extra(v.F_smooth)], axis=1)
        self._jac = {
            "fun": (s[1:] - s[0]) / h,
            "eq": ((v.eq[1:] - v.eq[0]) / h[:, None]).T,
            "ineq": ((ineq[1:] - ineq[0]) / h[:, None]).T,
        }
        self._jac_key = key
        return self._jac

    def _chain(self, x: np.ndarray, d: SearchDerivatives) -> dict[str, np.ndarray]:
        """Jacobians from the model's exact derivatives.

        The scalar and the extra constraints are functions of the two objectives: they are
        differentiated in objective space and chained with the objectives' derivatives.
        """
        F0 = self.base(x).F_smooth
        self.n_designs += 1  # the tangents: about one simulation
        self.n_batches += 1
        eps = 1e-7 * np.maximum(1.0, np.abs(F0[0]))
        Fp, Fm = F0 + np.diag(eps), F0 - np.diag(eps)
        ds = (self.scalar(Fp) - self.scalar(Fm)) / (2 * eps)  # (2,)
        dx_extra = (self._extra(Fp) - self._extra(Fm)) / (2 * eps)[:, None]  # (2, q)
        return {
            "fun": ds @ d.F,
            "eq": d.eq,
            "ineq": np.vstack([d.ineq, dx_extra.T @ d.F]),
        }

    def fun(self, x: np.ndarray) -> float:
        """Scalar objective at ``x``."""
        return float(self.scalar(self.base(x).F)[0])

    def grad(self, x: np.ndarray) -> np.ndarray:
        """Gradient of the objective (from the smooth objectives)."""
        return self._jacobians(x)["fun"]

    def eq(self, x: np.ndarray) -> np.ndarray:
        """Equality constraints at ``x``."""
        return self.base(x).eq[0]

    def eq_jac(self, x: np.ndarray) -> np.ndarray:
        """Jacobian of the equality constraints."""
        return self._jacobians(x)["eq"]

    def ineq(self, x: np.ndarray) -> np.ndarray:
        """Inequality constraints (``>= 0``) at ``x``, the extra ones last."""
        b = self.base(x)
        return np.concatenate([self._shown(b.ineq)[0], self._extra(b.F)[0]])

    def ineq_jac(self, x: np.ndarray) -> np.ndarray:
        """Jacobian of the inequality constraints."""
        return self._jacobians(x)["ineq"]

    def constraints(self, x0: np.ndarray) -> list[dict]:
        """The constraint dictionaries scipy's SLSQP takes (empty kinds left out)."""
        probe = self.base(x0)
        out = []
        if probe.eq.shape[1]:
            out.append({"type": "eq", "fun": self.eq, "jac": self.eq_jac})
        if self._shown(probe.ineq).shape[1] or self.extra is not None:
            out.append({"type": "ineq", "fun": self.ineq, "jac": self.ineq_jac})
        return out


def slsqp_run(
    model: SearchModel,
    x0: np.ndarray,
    scalar: Scalar,
    extra: Extra | None = None,
    *,
    options: dict | None = None,
    max_rounds: int = 4,
    extra_check: Extra | None = None,
    clock: Clock | None = None,
) -> OptimizeResult:
    """SLSQP from ``x0`` in rounds, each answer polished and evaluated exactly.

    Each round holds the model's non-smooth parts at their value where the round starts
    (:meth:`SearchModel.anchor`; the rover cell count) so SLSQP sees a smooth problem; the
    next round starts from the polished answer, until the anchor repeats or ``max_rounds``.
    Models without an anchor run one round. The best round on the exact objectives wins.
    ``extra_check`` (default ``extra``) judges the exact answer against the extra constraints;
    a search may use a tighter ``extra`` than the one it is judged by. With a ``clock``
    whose budget runs out, SLSQP stops at its current iterate, which is polished and judged
    as any answer, and no further round starts; the evaluations are spent on the clock.

    Returns
    -------
    scipy.optimize.OptimizeResult
        ``x`` (polished), ``fun`` (exact scalar at ``x``), ``f1``, ``f2`` (natural units),
        ``feasible`` (the model's feasibility rule at ``x``), ``extra_ok``,
        ``extra_violation`` (how far the exact answer misses the extra constraints, 0 when
        met), ``success``, ``status`` and ``message`` (what SLSQP said of the winning round's
        last solve, scipy's meaning), ``nit`` (iterations over all rounds and working-set
        solves), ``nfev`` (designs simulated), ``nbatch`` (vectorized calls), ``rounds``,
        ``seconds``.
    """
    if model.robust:
        raise ValueError(
            f"SLSQP solves the nominal mission; {model.name} has a [robust] table (optimize it "
            "with an evolutionary method or the hybrid)"
        )
    t0 = time.perf_counter()
    opts = dict(SLSQP_OPTIONS, **(options or {}))
    x = np.clip(np.asarray(x0, float), model.lower, model.upper)
    bounds = list(zip(model.lower, model.upper, strict=True))
    best, nit, nfev, nbatch, seen = None, 0, 0, 0, []
    for _ in range(max_rounds):
        anchor = model.anchor(x)
        seen.append(anchor)
        res, used = _working_set_solve(model, x, scalar, extra, anchor, bounds, opts, clock, nfev)
        x = model.polish(res.x)
        f1, f2, ok = model.exact(x[None])
        F = model.senses.minimized_columns(f1, f2)
        check = extra_check or extra
        miss = 0.0 if check is None else float(max(0.0, -np.min(check(F)[0], initial=0.0)))
        cand = OptimizeResult(
            x=x,
            fun=float(scalar(F)[0]),
            f1=float(f1[0]),
            f2=float(f2[0]),
            feasible=bool(ok[0]),
            extra_ok=miss <= 1e-9,
            extra_violation=miss,
            success=bool(res.success),
            status=int(res.status),
            message=str(res.message),
        )
        nit += used.nit
        nfev += used.n_designs + 1  # + the exact evaluation of the answer
        nbatch += used.n_batches + 1
        if best is None or _rank(cand) < _rank(best):
            best = cand
        if anchor is None or model.anchor(x) in seen or (clock and clock.exhausted()):
            break
    best.update(nit=nit, nfev=nfev, nbatch=nbatch, rounds=len(seen))
    if clock is not None:
        clock.spend(nfev)
    best.seconds = time.perf_counter() - t0
    return best


class _Used(NamedTuple):
    """What one round's SLSQP solves cost: iterations, designs simulated, batches, solves."""

    nit: int
    n_designs: int
    n_batches: int
    solves: int


def _working_set_solve(
    model: SearchModel,
    x: np.ndarray,
    scalar: Scalar,
    extra,
    anchor,
    bounds,
    opts,
    clock: Clock | None = None,
    paid: int = 0,
) -> tuple[OptimizeResult, _Used]:
    """SLSQP on a working set of the model's inequalities, grown until nothing is left out.

    The working set starts with the model's :meth:`~SearchModel.working_set` at ``x`` (the
    constraints near binding there); after each solve every constraint is evaluated at the
    answer, the working set of the answer joins, and SLSQP runs again from the answer, until
    nothing joins (at most :data:`MAX_WORKING_SOLVES` solves; the last one shows every
    constraint). The solves share the round's ``maxiter``: a round costs at most that many
    iterations, with or without a working set. Models without a
    :attr:`~SearchModel.working_margin` show every constraint at once. The exact feasibility
    check of the polished answer, on every constraint, follows in the caller. With a
    ``clock``, every iteration checks the budget (counting ``paid`` and this solve's designs
    as spent) and a spent budget ends the solve at its current iterate.
    """
    margin = model.working_margin
    active = None if margin is None else model.working_set(_slack(model, x, anchor))
    budget = int(opts.get("maxiter", 100))
    nit = n_designs = n_batches = solves = 0
    while True:
        bp = BatchedProblem(model, scalar, extra, anchor, active)
        callback = None if clock is None else _budget_callback(clock, bp, paid + n_designs)
        # SLSQP's subproblems call BLAS; threaded BLAS both thrashes on these tiny matrices
        # and changes the summation order, so results would depend on the thread count.
        with threadpool_limits(limits=1, user_api="blas"):
            res = minimize(
                bp.fun,
                x,
                jac=bp.grad,
                method="SLSQP",
                bounds=bounds,
                constraints=bp.constraints(x),
                options={**opts, "maxiter": budget - nit},
                callback=callback,
            )
        solves += 1
        nit += int(res.nit)
        n_designs += bp.n_designs + (active is not None)
        n_batches += bp.n_batches + (active is not None)
        if active is None or nit >= budget or (clock is not None and clock.exhausted()):
            break
        joining = np.setdiff1d(model.working_set(_slack(model, res.x, anchor)), active)
        if not len(joining):
            break
        x = res.x
        # the last allowed solve shows every constraint
        last = solves + 1 >= MAX_WORKING_SOLVES
        active = None if last else np.union1d(active, joining)
    return res, _Used(nit, n_designs, n_batches, solves)


def _budget_callback(clock: Clock, bp: BatchedProblem, paid: int):
    """An SLSQP callback that stops the solve when ``clock``'s budget is spent."""

    def callback(intermediate_result):  # scipy's new-style callback
        clock.in_flight(paid + bp.n_designs)
        if clock.exhausted():
            raise StopIteration  # scipy ends the solve at this iterate

    return callback


def _slack(model: SearchModel, x: np.ndarray, anchor) -> np.ndarray:
    """The model's inequality constraints (``>= 0`` is met) at one design."""
    return model.values(np.asarray(x, float)[None], anchor).ineq[0]


def _rank(r: OptimizeResult) -> tuple:
    """Sort key: feasible first, then the smallest miss of the extra constraints, then fun.

    An epsilon solve that cannot reach its bound thus keeps the nearest answer, not the one
    that gave up the most f1.
    """
    return (not r.feasible, 0.0 if r.extra_ok else r.extra_violation, r.fun)


def multistart(
    model: SearchModel,
    starts: Sequence[np.ndarray],
    scalar: Scalar,
    extra: Extra | None = None,
    *,
    options: dict | None = None,
    max_rounds: int = 4,
    extra_check: Extra | None = None,
    clock: Clock | None = None,
) -> OptimizeResult:
    """Run :func:`slsqp_run` from every start and keep the best.

    The best is the feasible run meeting the extra constraints with the lowest exact scalar;
    failing that, the feasible run that misses them least; failing that, the infeasible run
    ranked the same way. Ties go to the earlier start, so the choice is deterministic.
    With a ``clock``, no start begins once its budget is spent (the first always does).

    Returns
    -------
    scipy.optimize.OptimizeResult
        The best run's fields (its ``nit``, ``success``, ``message``), with ``nfev`` and
        ``seconds`` summed over all runs, and added: ``nit_total`` (iterations summed over
        all runs), ``runs`` (every run) and ``best_start`` (its index).
    """
    if not len(starts):
        raise ValueError("multistart needs at least one start")
    runs = []
    for x0 in starts:
        if runs and clock is not None and clock.exhausted():
            break
        runs.append(
            slsqp_run(
                model,
                x0,
                scalar,
                extra,
                options=options,
                max_rounds=max_rounds,
                extra_check=extra_check,
                clock=clock,
            )
        )

    best = min(range(len(runs)), key=lambda i: (*_rank(runs[i]), i))
    out = OptimizeResult(runs[best])
    out.runs = runs
    out.best_start = best
    out.nfev = int(sum(r.nfev for r in runs))
    out.nit_total = int(sum(r.nit for r in runs))
    out.seconds = float(sum(r.seconds for r in runs))
    return out
