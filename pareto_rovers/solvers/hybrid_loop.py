"""The hybrid's search: one archive, operators chosen by what they recently added to it.

Each step applies one operator and offers what it found to the run's archive (the clock's):

``reach``
    SLSQP on f1 alone from a design at the archive's largest-area end; once the designs
    nearest that end were tried, from a random start. From an empty archive the loop's first
    step is this solve from the dithered initial guess (the payoff table's first start).
``settle``
    The same at the other end: f2 alone (from an empty archive: the loop's second step).
``gap``
    An epsilon-constraint SLSQP solve aimed at the archive's largest gap (normalized by the
    archive's range): the best f2 with F1 at most the gap's middle, started from the gap's
    end that meets it. A gap is tried once; a new point makes new gaps.
``nsga2``
    One generation of the main NSGA-II population (today's repair and operators), started
    from the archive's designs and random ones, and restarted from a spread of the archive
    when its last :attr:`LoopSettings.stall` generations together gain less than
    :attr:`LoopSettings.stall_gain`.
``focus``
    One generation of a population of half the size held at f1 within the top
    :attr:`LoopSettings.focus_share` of the archive's f1 range (the largest areas).
``push``
    The same held at f1 at least the largest area found so far: it climbs beyond it.

An SLSQP operator's answers join every population (evaluated again, then NSGA-II's
survival), so the evolutionary operators recombine what the solves found. On a robust
model only the evolutionary operators run (the SLSQP solves would aim at the nominal
mission's front, not at the robust one the archive holds). An operator's
credit is the hypervolume it added (in the archive's range before the step, reference 1.1)
per evaluation over its last :attr:`LoopSettings.window` steps; each available operator
gets :attr:`LoopSettings.floor` of the evaluations at least and the rest in proportion to
its credit, and the loop picks the next operator with probabilities that spend those shares
(a share divided by the operator's recent cost). An operator is tried once before any is
chosen by credit. Every choice depends on the seed and on evaluations only, never on the
clock's seconds or on the budget, so a run given a budget is the run given a larger one,
stopped.
"""

from __future__ import annotations

import dataclasses
from collections import deque
from types import SimpleNamespace
from typing import Any

import numpy as np

from ..arrays import evenly_spread
from ..hypervolume import hypervolume
from ._slsqp import slsqp_run
from .budget import Clock
from .epsilon import _solve as epsilon_solve
from .evolutionary import _pymoo_problem
from .populations import SteppedNSGA2
from .search import SearchModel
from .streams import Stream, child_rng

__all__ = [
    "OPERATORS", "LoopSettings", "LoopRecord", "search_loop", "choice_probabilities", "spread",
]  # fmt: skip

#: The loop's operators, in the order they are first tried (from an empty archive, after
#: ``reach`` and ``settle`` from the initial guess).
OPERATORS = ("nsga2", "focus", "push", "reach", "gap", "settle")


@dataclasses.dataclass(frozen=True)
class LoopSettings:
    """The loop's tuning, stored in every hybrid run's ``meta["loop"]["settings"]``.

    Attributes
    ----------
    window : int
        Steps of an operator its credit reads.
    floor : float
        Least share of the evaluations of every available operator.
    focus_share : float
        The ``focus`` population's f1 range: the top share of the archive's.
    stall : int
        Main-population generations whose gains together are less than ``stall_gain``,
        then a restart.
    stall_gain : float
        Hypervolume gain (archive range, reference 1.1) that ``stall`` generations of the
        main population must add together, or it restarts.
    end_starts : int
        Archive designs nearest an end that start ``reach`` / ``settle`` before random
        starts do.
    """

    window: int = 4
    floor: float = 0.05
    focus_share: float = 0.15
    stall: int = 10
    stall_gain: float = 1e-5
    end_starts: int = 3

    def to_dict(self) -> dict[str, Any]:
        """The settings as a plain mapping."""
        return dataclasses.asdict(self)


@dataclasses.dataclass
class LoopRecord:
    """What the loop did: one entry per step, in order.

    Attributes
    ----------
    start : int
        The clock's evaluations when the loop began.
    operators : list of str
        The operator of each step.
    evaluations : list of int
        The clock's evaluations when each step ended.
    gains : list of float
        The hypervolume each step added (the archive's range before it, reference 1.1).
    fronts : list of numpy.ndarray
        The archive's minimized objectives after each step.
    restarts : int
        Populations started again from the archive (the main one's stalls, the side ones'
        first generations excluded).
    """

    start: int = 0
    operators: list[str] = dataclasses.field(default_factory=list)
    evaluations: list[int] = dataclasses.field(default_factory=list)
    gains: list[float] = dataclasses.field(default_factory=list)
    fronts: list[np.ndarray] = dataclasses.field(default_factory=list)
    restarts: int = 0


def search_loop(
    model: SearchModel,
    target: Any,
    clock: Clock,
    *,
    seed: int,
    pop_size: int,
    evaluations: int,
    settings: LoopSettings,
    started: bool,
) -> LoopRecord:
    """Run the loop on ``clock`` until its budget is spent (without one: ``evaluations`` more).

    Parameters
    ----------
    model : SearchModel
        The problem (its gradient model for the SLSQP operators).
    target : object
        What the run was given (the pymoo problem and repair come from it).
    clock : Clock
        The run's clock: its archive is the loop's, what it holds already included.
    seed : int
        The run's seed.
    pop_size : int
        The main population (the side ones hold half, at least 4).
    evaluations : int
        Without a budget: the loop's evaluations before it ends.
    settings : LoopSettings
        The loop's tuning.
    started : bool
        The archive already holds the payoff table's optima (the loop's first two steps are
        then not the solves from the initial guess).

    Returns
    -------
    LoopRecord
    """
    loop = _Loop(model, target, clock, seed, pop_size, settings, started)
    loop.record.start = int(clock.evaluations)
    end = clock.evaluations + int(evaluations)
    while not (clock.late() if clock.budget is not None else clock.evaluations >= end):
        loop.step()
    return loop.record


def spread(X: np.ndarray, n: int) -> np.ndarray:
    """At most ``n`` of the designs ``X`` (sorted along the front): all, or spread evenly."""
    if len(X) <= n:
        return X
    return X[np.unique(evenly_spread(len(X), n))]


def choice_probabilities(history: list[list[tuple[float, int]]], floor: float) -> np.ndarray:
    """The probability of choosing each operator next, from its recent ``(gain, cost)`` steps.

    An operator's credit is its summed gain over its summed cost; its share of the
    evaluations is ``floor`` plus ``1 - n * floor`` times its credit's share of all credits
    (even shares when no operator gained); its probability is that share over its mean
    cost a step, normalized, so that choosing by it spends each share.

    Parameters
    ----------
    history : list of list of (float, int)
        Per operator, its last steps' hypervolume gains and evaluations (none empty).
    floor : float
        Least share of the evaluations of every operator.

    Returns
    -------
    numpy.ndarray
        Probabilities, summing to 1.
    """
    gains = np.maximum([sum(g for g, _ in h) for h in history], 0.0)
    costs = np.array([sum(c for _, c in h) for h in history], float)
    rates = gains / costs
    n = len(history)
    want = rates / rates.sum() if rates.sum() > 0 else np.full(n, 1.0 / n)
    want = floor + (1.0 - floor * n) * want
    p = want / (costs / [len(h) for h in history])
    return p / p.sum()


class _Loop:
    """The loop's state: populations, credits, gaps and ends tried (module docstring)."""

    def __init__(self, model, target, clock, seed, pop_size, settings, started):
        self.model, self.grad, self.clock, self.seed = model, model.gradient_model, clock, seed
        self.settings = settings
        self.problem, self.repair = _pymoo_problem(model, target)
        self.sizes = {"nsga2": pop_size, "focus": max(4, pop_size // 2)}
        self.sizes["push"] = self.sizes["focus"]
        self.pops: dict[str, SteppedNSGA2 | None] = dict.fromkeys(("nsga2", "focus", "push"))
        self.rng = child_rng(seed, Stream.LOOP, 0)
        self.history = {op: deque(maxlen=settings.window) for op in OPERATORS}
        self.stalls: deque = deque(maxlen=settings.stall)
        self.tried: set = set()
        self.randoms = {"reach": 0, "settle": 0}
        self.opened = {"reach", "settle"} if started else set()  # ends solved from the guess
        self.populations = 0
        self.solves = 0
        self.record = LoopRecord()

    # -- the archive -------------------------------------------------------------------
    def sorted_archive(self) -> tuple[np.ndarray, np.ndarray]:
        """The archive's designs and minimized objectives by F1 (largest area first)."""
        A = self.clock.archive
        order = np.argsort(A.F[:, 0], kind="stable")
        return A.X[order], A.F[order]

    def offer(self, X, F, ok, source: str) -> None:
        self.clock.offer(X, F, ok, source)

    def offer_solves(self, runs, source: str) -> None:
        """SLSQP answers: to the archive, and into every population."""
        X = np.array([r.x for r in runs])
        F = self.model.senses.minimized_columns([r.f1 for r in runs], [r.f2 for r in runs])
        ok = np.array([r.feasible for r in runs])
        if self.model.robust:  # nominal answers: the clock values them robustly
            F, ok = np.zeros((len(X), 2)), np.ones(len(X), bool)
        self.offer(X, F, ok, source)
        for pop in self.pops.values():
            if pop is not None and not self.clock.late():  # nothing joins once it is spent
                pop.inject(X, self.clock)

    # -- choosing ----------------------------------------------------------------------
    def available(self) -> list[str]:
        """The operators that can run now (a robust model: the evolutionary ones only)."""
        robust = self.model.robust
        for op in ("reach", "settle"):
            if op not in self.opened and not robust:
                return [op]
        ops = ["nsga2"] if robust else ["reach", "nsga2", "settle"]
        if len(self.clock.archive) >= 2:
            ops += ["focus", "push"]
            if not robust and self.next_gap() is not None:
                ops.append("gap")
        return [op for op in OPERATORS if op in ops]

    def choose(self, ops: list[str]) -> str:
        untried = [op for op in ops if not self.history[op]]
        if untried:
            return untried[0]
        p = choice_probabilities([list(self.history[op]) for op in ops], self.settings.floor)
        return ops[int(self.rng.choice(len(ops), p=p))]

    # -- one step ----------------------------------------------------------------------
    def step(self) -> None:
        op = self.choose(self.available())
        F0 = self.clock.archive.F
        ideal, nadir = (F0.min(axis=0), F0.max(axis=0)) if len(F0) else (None, None)
        before = hypervolume(F0, ideal, nadir) if len(F0) else 0.0
        spent = self.clock.evaluations
        getattr(self, f"_{op}")()
        F = self.clock.archive.F
        if not len(F0):
            gain = 1.0 if len(F) else 0.0
        else:
            gain = hypervolume(F, ideal, nadir) - before
        cost = max(1, self.clock.evaluations - spent)
        self.history[op].append((gain, cost))
        rec = self.record
        rec.operators.append(op)
        rec.evaluations.append(int(self.clock.evaluations))
        rec.gains.append(float(gain))
        rec.fronts.append(F.copy())
        if op == "nsga2":
            self.stalls.append(gain)
            stalled = sum(self.stalls) < self.settings.stall_gain
            if len(self.stalls) == self.settings.stall and stalled:
                X, _ = self.sorted_archive()
                half = max(1, self.sizes["nsga2"] // 2)
                self.pops["nsga2"] = self.population("nsga2", X[:: max(1, len(X) // half)])
                self.stalls.clear()
                rec.restarts += 1

    def population(self, op: str, initial: np.ndarray, floor: float | None = None):
        """A new population: ``initial`` first, then random starts of its own stream."""
        self.populations += 1
        n = self.sizes[op]
        rng = child_rng(self.seed, Stream.LOOP, self.populations)
        X0 = self.model.population_starts(n, rng)
        if len(initial):
            X0 = np.vstack([spread(initial, n), X0])[:n]
        return SteppedNSGA2(
            self.model, self.problem, self.repair, X0, int(self.rng.integers(2**31)), floor
        )

    def generation(self, op: str) -> None:
        pop = self.pops[op]
        infills = pop.step(self.clock)
        if self.clock.late():
            return
        X, known = infills.get("X"), pop.exact(infills)
        if known is None and self.model.robust:  # the clock values them robustly, once
            known = np.zeros((len(X), 2)), np.ones(len(X), bool)
        elif known is None:
            f1, f2, ok = self.model.exact(X)
            known = self.model.senses.minimized_columns(f1, f2), ok
        self.offer(X, *known, op)

    # -- the operators -----------------------------------------------------------------
    def _nsga2(self) -> None:
        if self.pops["nsga2"] is None:
            self.pops["nsga2"] = self.population("nsga2", self.sorted_archive()[0])
        self.generation("nsga2")

    def _focus(self) -> None:
        self.floored("focus", self.settings.focus_share)

    def _push(self) -> None:
        self.floored("push", 0.0)

    def floored(self, op: str, share: float) -> None:
        X, F = self.sorted_archive()
        lo, hi = float(F[0, 0]), float(F[-1, 0])
        bound = lo + share * (hi - lo)
        if self.pops[op] is None:
            self.pops[op] = self.population(op, X[F[:, 0] <= bound], bound)
        self.pops[op].set_floor(bound)
        self.generation(op)

    def next_gap(self):
        """The largest gap between neighbours along the archive not tried yet (or None)."""
        X, F = self.sorted_archive()
        if len(F) < 2:
            return None
        lo = F.min(axis=0)
        span = np.maximum(F.max(axis=0) - lo, 1e-12)
        Z = (F - lo) / span
        sizes = np.hypot(*np.diff(Z, axis=0).T)
        for i in np.argsort(-sizes, kind="stable"):
            key = ("gap", tuple(F[i]), tuple(F[i + 1]))
            if key not in self.tried:
                return i, key, X, F
        return None

    def _gap(self) -> None:
        i, key, X, F = self.next_gap()
        self.tried.add(key)
        ideal, nadir = self.model.senses.natural(np.vstack([F.min(axis=0), F.max(axis=0)]))
        scales = SimpleNamespace(ideal=ideal, nadir=nadir)
        eps = float(self.model.senses.signs[0] * 0.5 * (F[i, 0] + F[i + 1, 0]))
        # one start, warm: the epsilon solve draws nothing from its stream (the index only
        # names the solve)
        stream = (Stream.EPSILON, self.solves)
        self.solves += 1
        res = epsilon_solve(self.grad, eps, scales, X[i], 1, self.seed, stream, self.clock)
        self.offer_solves(res.runs, "gap")

    def _reach(self) -> None:
        self.alone("reach", 0)

    def _settle(self) -> None:
        self.alone("settle", 1)

    def alone(self, op: str, k: int) -> None:
        """One objective alone by SLSQP from a design near its end (first: the initial guess)."""
        if op not in self.opened:
            self.opened.add(op)
            x0 = self.grad.initial_guess(child_rng(self.seed, Stream.PAYOFF, k, 0))
        else:
            x0 = self.end_start(op, k)
        x = np.asarray(x0, float)
        scale = max(1.0, abs(float(self.grad.values(x[None]).F[0, k])))
        res = slsqp_run(self.grad, x, lambda F: F[:, k] / scale, clock=self.clock)
        self.offer_solves([res], op)

    def end_start(self, op: str, k: int) -> np.ndarray:
        """An archive design near end ``k`` not tried yet, else a random start of its own."""
        X, F = self.sorted_archive()
        n = min(len(F), self.settings.end_starts)
        order = range(n) if k == 0 else range(len(F) - 1, len(F) - 1 - n, -1)
        for i in order:
            key = (op, tuple(F[i]))
            if key not in self.tried:
                self.tried.add(key)
                return X[i]
        self.randoms[op] += 1
        rng = child_rng(self.seed, Stream.PAYOFF, k, 1 + self.randoms[op])
        return self.model.random_starts(1, rng)[0]
