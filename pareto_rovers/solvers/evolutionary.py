"""Evolutionary fronts with pymoo: NSGA-II and friends, an archive, a convergence trace.

On rovers the weight rows and the target hold by construction (:class:`RoverRepair`, which
turns and bends a whole leader path towards the target before closing it, so that crossover
and mutation keep smooth paths smooth), so every point the archive keeps is exactly feasible
once its spacing constraints hold. Rovers also get
:class:`~pareto_rovers.solvers.operators.PathBlend` crossover (SBX on the weights, whole
leader paths blended), which keeps smooth paths smooth.
The front of a run is the feasible non-dominated set of *every* design the run evaluated (an
external archive), not only of its last population.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
import pandas as pd
from pymoo.algorithms.moo.moead import MOEAD
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.algorithms.moo.nsga3 import NSGA3
from pymoo.algorithms.moo.sms import SMSEMOA
from pymoo.core.callback import Callback
from pymoo.core.population import Population
from pymoo.core.problem import Problem
from pymoo.core.termination import Termination
from pymoo.optimize import minimize
from pymoo.util.ref_dirs import get_reference_directions

from ..front import Front, nondominated_mask
from ..hypervolume import bounds_of, hypervolume
from ..model.problem import RoverProblem
from ..model.repair import RoverRepair
from ..model.scenario import Scenario
from .budget import Clock
from .operators import PathBlend
from .options import EvolutionaryOptions
from .rover_search import RoverSearchModel
from .search import SearchModel
from .search_models import search_model
from .streams import Stream, child_rng

__all__ = ["ALGORITHMS", "evolve_front"]

#: The pymoo algorithms ``evolve_front`` runs.
ALGORITHMS = ("nsga2", "nsga3", "moead", "smsemoa", "agemoea2")

#: MOEA/D has no constraint handling: it sees ``F + MOEAD_PENALTY * CV * (1 + |F|)``, large
#: enough that any violation costs more than any objective gains.
MOEAD_PENALTY = 1e3


def evolve_front(
    target: Scenario | Problem | SearchModel,
    *,
    algorithm: str = "nsga2",
    seed: int = 0,
    initial: np.ndarray | None = None,
    **options: Any,
) -> Front:
    """Run a pymoo algorithm and return the feasible non-dominated front it found.

    Parameters
    ----------
    target : Scenario, pymoo Problem or SearchModel
        The problem (rovers get :class:`~pareto_rovers.model.repair.RoverRepair`).
    algorithm : {"nsga2", "nsga3", "moead", "smsemoa", "agemoea2"}
        pymoo algorithm. MOEA/D has no constraint handling in pymoo; on constrained problems
        it runs on a penalized copy (``F + MOEAD_PENALTY * CV * (1 + |F|)``) and the archive
        keeps only truly feasible points. ``agemoea2`` needs numba
        (``pip install "pareto-rovers[agemoea2]"``).
    seed : int
        Seed of the initial population and of pymoo's own generator.
    initial : numpy.ndarray, optional
        Designs placed first in the initial population, for a run that starts from designs
        known to be good (as the hybrid does); the rest is sampled
        (:meth:`~pareto_rovers.solvers.search.SearchModel.population_starts`; rovers: random
        weights, pulled leader-ward where some follower does not hear the leader, and a
        random-walk leader path closed on the target).
    **options
        :class:`~pareto_rovers.solvers.options.EvolutionaryOptions`. With a ``budget`` the
        run goes generation after generation until it is spent (``n_gen`` is not used).

    Returns
    -------
    Front
        With ``meta`` (options, evaluations, seconds, message, generations), ``trace``: one
        row per generation with ``generation``, ``evaluations``, ``hv`` (hypervolume of the
        archive so far, normalized by the final archive's ideal and nadir, reference 1.1),
        ``n_points``, ``operator`` (the algorithm); and ``progress``: the archive at fixed
        fractions of the run.

    Raises
    ------
    OptionError
        An unknown option or a bad value.
    ValueError
        An unknown algorithm.
    """
    if algorithm not in ALGORITHMS:
        raise ValueError(f"unknown algorithm {algorithm!r} (choose from {', '.join(ALGORITHMS)})")
    opts = EvolutionaryOptions.from_mapping(options)
    return _evolve(target, algorithm, opts, seed, initial=initial)


def _evolve(
    target: Scenario | Problem | SearchModel,
    algorithm: str,
    opts: EvolutionaryOptions,
    seed: int,
    *,
    initial: np.ndarray | None = None,
) -> Front:
    """:func:`evolve_front` with its options resolved."""
    t0 = time.perf_counter()
    model = search_model(target)
    clock = Clock(opts.spend, model.n_var)
    problem, repair = _pymoo_problem(model, target)
    X0 = _initial_population(model, opts.pop_size, seed, initial)
    penalized = algorithm == "moead" and problem.has_constraints()
    run_problem = _Penalized(problem) if penalized else problem
    algo = _make_algorithm(algorithm, opts.pop_size, X0, repair, _crossover(model))
    archive = _Archive(model, clock)
    res = minimize(
        run_problem,
        algo,
        ("n_gen", opts.n_gen) if clock.budget is None else _UntilSpent(archive),
        seed=int(seed),
        callback=archive,
        verbose=False,
        copy_algorithm=False,
        copy_termination=False,  # its clock is the run's own, not a copy
    )
    n_eval = int(res.algorithm.evaluator.n_eval)
    meta: dict[str, Any] = {
        "options": {"algorithm": algorithm, **opts.to_dict()},
        "evaluations": n_eval,
        "seconds": time.perf_counter() - t0,
        "penalized": penalized,
        "generations": len(archive.rows),
    }
    if initial is not None:
        meta["options"]["n_initial"] = int(len(np.atleast_2d(initial)))
    if not archive.rows and clock.late():
        meta["message"] = (
            f"the budget ran out before the first generation ended ({n_eval} evaluations "
            "spent): nothing of it is kept; a larger budget keeps what it finds"
        )
    elif not len(archive.X):
        meta["message"] = f"no feasible point found in {n_eval} evaluations"
    return model.front(
        archive.X,
        method=algorithm,
        seed=seed,
        meta=meta,
        trace=archive.trace(algorithm),
        progress=clock.progress(model.senses),
    )


def _pymoo_problem(model: SearchModel, target) -> tuple[Problem, Any]:
    if model.robust:  # the robust quantiles, the nominal repair
        return model.problem, RoverRepair(model.scenario, smooth=True)
    if isinstance(model, RoverSearchModel):
        return RoverProblem(model.scenario), RoverRepair(model.scenario, smooth=True)
    return model.problem, None


def _crossover(model: SearchModel):
    """Rovers: SBX on the weights, whole leader paths blended; else pymoo's default."""
    if isinstance(model, RoverSearchModel):
        return PathBlend(model.layout.n_weights)
    return None


def _initial_population(model: SearchModel, n: int, seed: int, initial) -> np.ndarray:
    seeds = np.zeros((0, model.n_var)) if initial is None else np.atleast_2d(initial)[:n]
    rest = model.population_starts(n - len(seeds), child_rng(seed, Stream.POPULATION))
    return np.vstack([seeds, rest]) if len(rest) else np.asarray(seeds, float)


def _make_algorithm(name: str, pop_size: int, X0: np.ndarray, repair, crossover=None):
    common: dict[str, Any] = {"sampling": X0}
    if repair is not None:
        common["repair"] = repair
    if crossover is not None:
        common["crossover"] = crossover
    if name == "nsga2":
        return NSGA2(pop_size=pop_size, eliminate_duplicates=True, **common)
    if name == "smsemoa":
        return SMSEMOA(pop_size=pop_size, eliminate_duplicates=True, **common)
    if name == "agemoea2":
        try:
            from pymoo.algorithms.moo.age2 import AGEMOEA2
        except Exception as e:  # pymoo raises a bare Exception when numba is missing
            raise ValueError("agemoea2 needs numba: pip install 'pareto-rovers[agemoea2]'") from e
        return AGEMOEA2(pop_size=pop_size, eliminate_duplicates=True, **common)
    ref_dirs = get_reference_directions("das-dennis", 2, n_partitions=pop_size - 1)
    if name == "nsga3":
        return NSGA3(ref_dirs=ref_dirs, pop_size=pop_size, eliminate_duplicates=True, **common)
    return MOEAD(ref_dirs=ref_dirs, n_neighbors=min(15, pop_size - 1), **common)


class _Floored(Problem):
    """A problem with one more inequality: minimized ``F[:, 0] <= bound``, scaled by it.

    The hybrid's side populations hold their selection with it
    (:class:`~pareto_rovers.solvers.populations.SteppedNSGA2`); ``bound`` may move.
    """

    def __init__(self, inner: Problem, bound: float) -> None:
        super().__init__(
            n_var=inner.n_var, n_obj=inner.n_obj, n_ieq_constr=inner.n_ieq_constr + 1,
            n_eq_constr=inner.n_eq_constr, xl=inner.xl, xu=inner.xu,
        )  # fmt: skip
        self.inner, self.bound = inner, bound

    def _evaluate(self, x, out, *args, **kwargs):
        r = self.inner.evaluate(x, return_as_dictionary=True)
        floor = ((r["F"][:, 0] - self.bound) / max(1.0, abs(self.bound)))[:, None]
        out["F"] = r["F"]
        out["G"] = floor if r.get("G") is None else np.hstack([r["G"], floor])
        if r.get("H") is not None:
            out["H"] = r["H"]


class _Penalized(Problem):
    """An unconstrained copy of a problem: objectives plus a constraint-violation penalty."""

    def __init__(self, inner: Problem) -> None:
        super().__init__(n_var=inner.n_var, n_obj=inner.n_obj, xl=inner.xl, xu=inner.xu)
        self.inner = inner

    def _evaluate(self, x, out, *args, **kwargs):
        r = self.inner.evaluate(x, return_as_dictionary=True)
        cv = np.zeros(len(x))
        if r.get("G") is not None:
            # summed along contiguous rows: the same bits whatever the batch and G's layout
            cv += np.ascontiguousarray(np.clip(r["G"], 0, None)).sum(axis=1)
        if r.get("H") is not None:
            cv += np.abs(r["H"]).sum(axis=1)
        F = np.asarray(r["F"], float)
        out["F"] = F + MOEAD_PENALTY * cv[:, None] * (1.0 + np.abs(F))


class _UntilSpent(Termination):
    """pymoo termination: after the generation in which the clock's budget is spent.

    pymoo updates its termination before its callback, so the generation's evaluations are
    spent here first (:meth:`_Archive.spend` counts each evaluation once).
    """

    def __init__(self, archive: _Archive) -> None:
        super().__init__()
        self.archive = archive

    def _update(self, algorithm) -> float:
        clock = self.archive.spend(algorithm)
        return 1.0 if clock.exhausted() else min(0.99, clock.fraction())


class _Archive(Callback):
    """Every generation: fold the evaluated designs into a feasible non-dominated archive.

    The designs are evaluated exactly (the model's feasibility rule), each once where pymoo
    hands over the offspring (the first population, then every generation's offspring), and
    offered to the run's clock too, with the generation's evaluations spent on it; a
    generation that ends once the run's whole budget is spent is not kept
    (:meth:`Clock.offer`).
    """

    def __init__(self, model: SearchModel, clock: Clock) -> None:
        super().__init__()
        self.model = model
        self.clock = clock
        self.X = np.zeros((0, model.n_var))
        self.F = np.zeros((0, 2))
        self.rows: list[tuple[int, int, np.ndarray]] = []
        self._paid = 0
        self._offered = False

    def notify(self, algorithm) -> None:  # noqa: D102 - pymoo hook
        self.spend(algorithm)
        if self.clock.late():  # a generation past the whole budget: not kept (Clock.offer)
            return
        # each design once where pymoo hands over a generation's offspring: the first
        # population, then the offspring (a later population holds only designs offered
        # before: the same archive, the same arrivals); else (MOEA/D) the population
        off = algorithm.off
        if not isinstance(off, Population) or not self._offered:
            parts = [algorithm.pop]  # pymoo's first offspring are the first population
        else:
            parts = [off]
        self._offered = True
        X = np.vstack([p.get("X") for p in parts if len(p)])
        f1, f2, ok = self.model.exact(X)
        F_all = self.model.senses.minimized_columns(f1, f2)
        if not self.clock.offer(X, F_all, ok):  # a time budget ran out meanwhile
            return
        X = np.vstack([self.X, X[ok]])
        F = np.vstack([self.F, F_all[ok]])
        keep = nondominated_mask(F)
        self.X, self.F = X[keep], F[keep]
        self.rows.append((int(algorithm.n_iter), self._paid, self.F.copy()))

    def spend(self, algorithm) -> Clock:
        """Spend on the clock what pymoo evaluated since the last call; the clock."""
        n_eval = int(algorithm.evaluator.n_eval)
        self.clock.spend(n_eval - self._paid)
        self._paid = n_eval
        return self.clock

    def trace(self, algorithm: str) -> pd.DataFrame:
        """One row per generation; its ``operator`` is ``algorithm``."""
        gens = [g for g, _, _ in self.rows]
        evals = [e for _, e, _ in self.rows]
        sizes = [len(F) for _, _, F in self.rows]
        if len(self.F):
            ideal, nadir = bounds_of(self.F)
            hv = [hypervolume(F, ideal, nadir) if len(F) else 0.0 for _, _, F in self.rows]
        else:
            hv = [0.0] * len(self.rows)
        return pd.DataFrame(
            {
                "generation": gens,
                "evaluations": evals,
                "hv": hv,
                "n_points": sizes,
                "operator": [algorithm] * len(gens),
            }  # fmt: skip
        ).astype({"generation": "int64", "evaluations": "int64", "n_points": "int64"})
