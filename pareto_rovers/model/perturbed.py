"""The perturbed mission: heading noise, lost links and lost rovers over many trials at once.

Next to :func:`~pareto_rovers.model.swarm.simulate`, :func:`simulate_trials` runs a batch of
designs under :class:`Perturbation` in ``trials`` random trials each, as one vectorized batch
of ``designs x trials`` (designs x trials x agents x steps). Trial ``k`` draws from its own
random streams, named by the seed and ``k`` alone, so the same seed gives the same trials in
any process, chunk or batch size, and every design meets the same trials (common random
numbers). The conventions are those of docs/model.md ("The perturbed mission"):

- heading noise: rover ``a``'s executed heading at step ``t = 1 .. T`` is its commanded one
  plus ``N(0, heading_noise**2)``; a follower's command is the weighted average of the
  headings its neighbours (itself included) executed; the positions integrate the executed
  headings, and ``h`` of the returned trajectory holds them (f2 is taken on them);
- link loss: at each step each directed edge ``i <- j`` (``j != i`` in ``N_i``) of every
  follower is down with probability ``link_loss``, independently; a follower moves the weight
  of its down edges to its own heading, so its row still sums to one;
- rover loss: ``rover_loss = K`` distinct rovers (followers only, unless ``leader_can_fail``)
  stop at a step ``s`` drawn uniformly from ``0 .. T-1``: a lost rover's last move is step
  ``s`` (``s = 0``: it never moves), it stays where it is and keeps the heading it last
  executed, and from step ``s`` on its neighbours hear it no more (their edges to it are down,
  as above). Objectives and constraints are those of the nominal model, on every rover
  (what a trial counts of a lost rover's spacing:
  :func:`pareto_rovers.model.trial_measures.measure`).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .design import DesignLayout
from .perturbation import Perturbation, PerturbationError
from .scenario import Scenario
from .swarm import Trajectory, integrate_positions, neighbour_slots

__all__ = [
    "TrialDraws",
    "draw_trials",
    "Trials",
    "simulate_trials",
    "drop_down_edges",
    "trial_rng",
    "TRIAL_STREAM",
]

#: Second entropy word of a trial's random streams (``[seed, TRIAL_STREAM, trial, kind]``):
#: a number no solver stream uses (theirs are below 2**32 - 1, see
#: :mod:`pareto_rovers.solvers.streams`), so trials never share bits with a run's starts.
TRIAL_STREAM = 2**32 - 2
#: The ``kind`` word of each perturbation's stream: one stream per kind, so switching one
#: perturbation on leaves the others' draws as they were.
_NOISE, _LINKS, _ROVERS = 0, 1, 2


def trial_rng(seed: int, trial: int, kind: int) -> np.random.Generator:
    """The generator of one perturbation in one trial (``kind``: 0 noise, 1 links, 2 rovers)."""
    entropy = [int(seed), TRIAL_STREAM, int(trial), int(kind)]
    return np.random.default_rng(np.random.SeedSequence(entropy))


@dataclasses.dataclass(frozen=True)
class Trials:
    """Designs simulated in perturbed trials.

    Attributes
    ----------
    trajectory : Trajectory
        ``n = designs * trials``, design-major: column ``d * trials + k`` is design ``d`` in
        trial ``first_trial + k``; ``h`` holds the executed headings, ``weights`` the designs'
        nominal weights (their rows sum to one as the design's do).
    X : numpy.ndarray
        ``(designs * trials, n_var)``: each design repeated per trial (for the constraints).
    designs, trials, first_trial : int
        The batch's shape and the number of its first trial.
    stop : numpy.ndarray
        ``(trials, m)`` int: the step at which each rover stopped, ``T`` for one that did not.
    """

    trajectory: Trajectory
    X: np.ndarray
    designs: int
    trials: int
    first_trial: int
    stop: np.ndarray


@dataclasses.dataclass(frozen=True, eq=False)
class TrialDraws:
    """The random draws of some trials of a perturbation, ready for any designs.

    Attributes
    ----------
    perturbation : Perturbation
        What they perturb.
    first_trial, trials : int
        Which trials.
    noise : numpy.ndarray or None
        ``(T, m, trials)`` heading noise (radians), ``None`` without noise.
    up : numpy.ndarray or None
        ``(T, f, m, trials)`` bool: each follower edge up at each step, ``None`` when none
        is ever down (no link or rover loss).
    stop : numpy.ndarray
        ``(trials, m)`` int: the step each rover stopped at, ``T`` for one that did not.
    """

    perturbation: Perturbation
    first_trial: int
    trials: int
    noise: np.ndarray | None
    up: np.ndarray | None
    stop: np.ndarray


def draw_trials(
    scenario: Scenario,
    perturbation: Perturbation,
    *,
    trials: int,
    seed: int = 0,
    first_trial: int = 0,
) -> TrialDraws:
    """Draw trials ``first_trial .. first_trial + trials - 1`` (each from its own streams).

    Raises
    ------
    PerturbationError
        ``trials`` below 1, or a perturbation the scenario cannot take.
    """
    if not isinstance(trials, int) or isinstance(trials, bool) or trials < 1:
        raise PerturbationError("trials", f"must be an integer >= 1, got {trials!r}")
    perturbation.check(scenario)
    T, m, f = scenario.steps, scenario.n_agents, scenario.n_followers
    ks = range(first_trial, first_trial + trials)
    p = perturbation
    noise = None
    if p.heading_noise > 0:
        noise = np.stack([trial_rng(seed, k, _NOISE).standard_normal((T, m)) for k in ks])
        noise *= p.heading_noise
    edges = scenario.neighbours[:f] & ~np.eye(m, dtype=bool)[:f]  # (f, m) directed edges i <- j
    up = np.ones((trials, T, f, m), bool) if p.link_loss > 0 or p.rover_loss else None
    if p.link_loss > 0:
        draws = np.stack([trial_rng(seed, k, _LINKS).random((T, f, m)) for k in ks])
        up &= ~((draws < p.link_loss) & edges)
    stop = np.full((trials, m), T, dtype=np.int64)
    if p.rover_loss:
        pool = m if p.leader_can_fail else f
        for r, k in enumerate(ks):
            rng = trial_rng(seed, k, _ROVERS)
            lost = rng.choice(pool, size=p.rover_loss, replace=False)
            stop[r, lost] = rng.integers(0, T, size=p.rover_loss)
        # from its stop on nobody hears a lost rover: h(t+1) is made of headings at t >= stop
        t = np.arange(T)
        up &= ~(t[None, :, None] >= stop[:, None, :])[:, :, None, :]
    return TrialDraws(
        perturbation=p,
        first_trial=int(first_trial),
        trials=int(trials),
        noise=None if noise is None else np.ascontiguousarray(noise.transpose(1, 2, 0)),
        up=None if up is None else np.ascontiguousarray(up.transpose(1, 2, 3, 0)),
        stop=stop,
    )


def simulate_trials(
    scenario: Scenario,
    X: np.ndarray,
    perturbation: Perturbation,
    *,
    trials: int,
    seed: int = 0,
    first_trial: int = 0,
    draws: TrialDraws | None = None,
) -> Trials:
    """Simulate designs in perturbed trials ``first_trial .. first_trial + trials - 1``.

    With a nominal perturbation (nothing perturbed) every trial is
    :func:`~pareto_rovers.model.swarm.simulate`'s trajectory, bit for bit.

    Parameters
    ----------
    scenario : Scenario
        The mission.
    X : numpy.ndarray
        ``(designs, n_var)`` designs (one ``(n_var,)`` vector is one design).
    perturbation : Perturbation
        What goes wrong (checked against the scenario).
    trials : int
        Trials per design, ``>= 1``.
    seed : int
        Seed of the trials' random streams.
    first_trial : int
        Number of the first trial (a chunk of a larger run draws the trials it stands for).
    draws : TrialDraws, optional
        These trials' draws, drawn once (:func:`draw_trials`) for many calls; they must be
        of ``perturbation``, ``trials`` and ``first_trial`` (``seed`` is then not used).

    Returns
    -------
    Trials
    """
    if draws is None:
        draws = draw_trials(scenario, perturbation, trials=trials, seed=seed,
                            first_trial=first_trial)  # fmt: skip
    elif (draws.perturbation, draws.trials, draws.first_trial) != (
        perturbation,
        trials,
        first_trial,
    ):
        raise ValueError("draws are of other trials or another perturbation")
    layout = DesignLayout(scenario)
    X = layout.as_batch(X)
    d, T, m = X.shape[0], scenario.steps, scenario.n_agents
    n = d * trials
    W = layout.weights(X)  # (d, f, m)
    Wn = np.repeat(W, trials, axis=0)  # (n, f, m), design-major
    h = np.zeros((T + 1, m, n))
    h[1:, m - 1] = np.repeat(layout.headings(X), trials, axis=0).T
    # per-trial arrays, trials last, over every design (design-major columns)
    eps = None if draws.noise is None else np.tile(draws.noise, d)  # (T, m, n)
    mask = None if draws.up is None else np.tile(draws.up, d)  # (T, f, m, n)
    moving = None  # (T, m, n): whether a rover moves at steps 1 .. T
    if perturbation.rover_loss:
        moving = np.tile(np.arange(1, T + 1)[:, None, None] <= draws.stop.T[None], d)
    _perturbed_consensus(h, Wn, scenario.neighbours, eps, mask, moving)
    x, y = integrate_positions(scenario, h, moving)
    tr = Trajectory(h=h, x=x, y=y, weights=Wn)
    return Trials(tr, np.repeat(X, trials, axis=0), d, trials, first_trial, draws.stop)


def drop_down_edges(w: np.ndarray, up: np.ndarray, own: np.ndarray) -> np.ndarray:
    """Slot weights with each follower's down edges moved onto its own heading.

    Parameters
    ----------
    w : numpy.ndarray
        ``(D, f, n)`` weights per neighbour slot (see
        :func:`~pareto_rovers.model.swarm.neighbour_slots`).
    up : numpy.ndarray
        ``(D, f, n)`` bool: whether each slot's edge is up (own slots are kept whatever it says).
    own : numpy.ndarray
        ``(D, f)`` bool: the slot of each follower's own heading (one per follower).

    Returns
    -------
    numpy.ndarray
        A new ``(D, f, n)`` array: down edges 0, their weight added to the own slot, so each
        follower's weights still sum to what they summed to.
    """
    up = up | own[:, :, None]
    wt = np.where(up, w, 0.0)
    dropped = (w - wt).sum(axis=0)  # (f, n): the down edges' weight, summed in slot order
    wt[own.argmax(axis=0), np.arange(w.shape[1])] += dropped
    return wt


def _perturbed_consensus(h, W, neighbours, eps, mask, moving) -> None:
    """Fill the followers' headings of ``h`` in place and add the noise to every executed one.

    The sums run over the same neighbour slots, in the same order, as the nominal consensus
    (same bits when nothing is perturbed). ``eps`` ``(T, m, n)`` noise of steps ``1 .. T``;
    ``mask`` ``(T, f, m, n)`` edges up at each step (``None``: all); ``moving`` ``(T, m, n)``
    whether a rover still moves at steps ``1 .. T`` (``None``: all do).
    """
    T, f = h.shape[0] - 1, W.shape[1]
    idx, used = neighbour_slots(neighbours, f)
    D = len(idx)
    rows = np.arange(f)
    w = np.where(used[:, :, None], W[:, rows[None, :], idx].transpose(1, 2, 0), 0.0)  # (D, f, n)
    own = (idx == rows[None, :]) & used  # (D, f): the slot of each follower's own heading
    for t in range(T):
        prev = h[t]
        wt = w if mask is None else drop_down_edges(w, mask[t][rows[None, :], idx], own)
        acc = wt[0] * prev[idx[0]]
        for k in range(1, D):
            acc += wt[k] * prev[idx[k]]
        h[t + 1, :f] = acc
        if eps is not None:
            h[t + 1] += eps[t]
        if moving is not None:  # a lost rover keeps the heading it last executed
            h[t + 1] = np.where(moving[t], h[t + 1], h[t])
