"""Fixed weights: how much of the front the optimized weights add.

The ``fixed-weights`` method holds the followers' weights at a matrix chosen by a rule and
optimizes only the leader's path, with the hybrid (its SLSQP stages, then its search loop)
on the scenario with ``fixed_weights``. Its
points are stored as designs of the original scenario (the fixed weights written out), so
``compare`` sets them against the methods that optimize the weights too.

Rules (:func:`fixed_weight_matrix`):

- ``"metropolis"``: ``w_ij = 1 / (1 + max(d_i, d_j))`` on every edge ``j`` in ``N_i``,
  ``j != i``, the rest on the diagonal; ``d_a`` is the degree of agent ``a`` in the
  communication graph taken as undirected (``a`` hears or is heard by), the leader included.
- ``"uniform"``: ``1 / |N_i|`` on every entry of ``N_i`` (the paper's initial guess).
- ``"paper"``: the paper's reported matrix of the scenario's simulation (``sim1``, ``sim2``
  or ``sim3``, the paper's four-agent complete graph).
- a matrix: ``(m-1) x m``, rows followers, columns agents.

The matrix must satisfy the scenario's weight bounds and rows (it is checked as the
scenario's ``fixed_weights`` key is).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..errors import InputError
from ..front import Front
from ..model.design import DesignLayout
from ..model.paper import PAPER_WEIGHTS
from ..model.scenario import Scenario
from .hybrid import hybrid_front
from .options import FixedWeightsOptions, OptionError, PayoffOptions
from .rover_search import RoverSearchModel
from .search_models import search_model

__all__ = ["check_fixed_weights", "fixed_weight_matrix", "fixed_weights_front", "fixed_scenario"]


def fixed_weight_matrix(scenario: Scenario, rule: str | Any) -> np.ndarray:
    """The ``(m-1, m)`` weight matrix a rule gives for a scenario (see the module docstring).

    Raises
    ------
    ValueError
        ``"paper"`` for a scenario that is not one of the paper's, or a matrix of the wrong
        shape.
    """
    s = scenario
    f, m = s.n_followers, s.n_agents
    nb = np.asarray(s.neighbours, dtype=bool)
    if isinstance(rule, str) and rule == "uniform":
        return nb[:f] / nb[:f].sum(axis=1, keepdims=True)
    if isinstance(rule, str) and rule == "metropolis":
        heard = nb | nb.T
        np.fill_diagonal(heard, False)
        d = heard.sum(axis=1)
        W = np.zeros((f, m))
        for i in range(f):
            for j in np.flatnonzero(nb[i]):
                if j != i:
                    W[i, j] = 1.0 / (1.0 + max(d[i], d[j]))
            W[i, i] = 1.0 - W[i].sum()
        return W
    if isinstance(rule, str) and rule == "paper":
        W = PAPER_WEIGHTS.get(s.name)
        if W is None or W.shape != (f, m):
            raise ValueError(
                f'"paper" weights exist for the paper\'s sim1, sim2 and sim3, not {s.name!r}'
            )
        return np.array(W, dtype=float)
    W = np.asarray(rule, dtype=float)
    if W.shape != (f, m):
        raise ValueError(f"a weight matrix for {s.name} must be {f} x {m}, got {W.shape}")
    return W


def fixed_scenario(scenario: Scenario, rule: str | Any) -> Scenario:
    """The scenario with the rule's weights held fixed.

    Raises
    ------
    ValueError
        The rule gives no matrix for the scenario, or one its bounds or rows refuse.
    """
    if scenario.fixed_weights is not None or scenario.symmetric_weights:
        raise ValueError("fixed-weights needs a scenario whose weights are free variables")
    W = fixed_weight_matrix(scenario, rule)
    try:
        return scenario.replace(fixed_weights=[list(map(float, r)) for r in W])
    except InputError as e:
        raise ValueError(f"the {rule if isinstance(rule, str) else 'given'} weights: "
                         f"{e.reason}") from None  # fmt: skip


def check_fixed_weights(scenario: Scenario, options: FixedWeightsOptions) -> None:
    """Refuse, before anything runs, a scenario the options' weight rule cannot fix.

    Parameters
    ----------
    scenario : Scenario
        A rover scenario.
    options : FixedWeightsOptions
        The method's resolved options.

    Raises
    ------
    OptionError
        Naming ``weights``, with :func:`fixed_scenario`'s reason.
    """
    try:
        fixed_scenario(scenario, options.weights)
    except ValueError as e:
        raise OptionError("weights", str(e)) from None


def fixed_weights_front(
    target: Scenario | RoverSearchModel,
    *,
    seed: int = 0,
    payoff_starts: int = PayoffOptions.starts,
    **options: Any,
) -> Front:
    """The hybrid's front of the leader's path with the weights held fixed.

    Parameters
    ----------
    target : Scenario or RoverSearchModel
        A rover scenario with free weights.
    seed : int
        Seed of every stage.
    payoff_starts : int
        SLSQP starts per objective of the hybrid's payoff table.
    **options
        :class:`~pareto_rovers.solvers.options.FixedWeightsOptions`: ``weights``,
        ``hybrid`` (the hybrid's options, as a mapping) and ``budget`` (when set, the
        hybrid's budget).

    Returns
    -------
    Front
        Method ``"fixed-weights"``, designs of ``target`` (the fixed weights written out);
        ``meta`` as the hybrid's, with the matrix under ``fixed_weights``.

    Raises
    ------
    OptionError
        An unknown option or a bad value.
    ValueError
        A rule without a matrix for ``target``, or one its bounds refuse.
    """
    opts = FixedWeightsOptions.from_mapping(options)
    if isinstance(target, RoverSearchModel):
        target = target.scenario
    if not isinstance(target, Scenario):
        raise ValueError("fixed-weights runs on rover scenarios only")
    fixed = fixed_scenario(target, opts.weights)
    hybrid = opts.hybrid.to_dict()
    if opts.budget is not None:  # its budget is its hybrid's
        hybrid["budget"] = opts.budget
    inner = hybrid_front(fixed, seed=seed, payoff_starts=payoff_starts, **hybrid)
    W = np.array(fixed.fixed_weights)
    headings = inner.X  # the fixed scenario's designs are heading variables only
    X = DesignLayout(target).encode(np.broadcast_to(W, (len(headings), *W.shape)), headings)
    meta = {**inner.meta, "options": opts.to_dict(), "fixed_weights": W.tolist()}
    meta.pop("message", None)
    return search_model(target).front(  # a robust scenario's front: its robust values
        X, method="fixed-weights", seed=seed, meta=meta, trace=inner.trace,
        progress=inner.progress,
    )  # fmt: skip
