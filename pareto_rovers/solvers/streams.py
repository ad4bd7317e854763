"""Random streams: one independent, reproducible generator per subproblem of a run.

A subproblem is named by ``(purpose, index, part)``: the :class:`Stream` it serves (a payoff
solve, a weighted-sum point, ...), its index within that purpose (the objective, the point
k) and the part of it (0: the dithered initial guess, 1: the random starts). Its generator is
``default_rng(SeedSequence(entropy))`` with the entropy of :func:`stream_entropy`: the run's
seed, then a stream number that encodes purpose and index, then the part.

Stream numbers follow one table (:data:`STREAM_NUMBERS`): each purpose numbers its first
indices from its own base, in ranges that do not overlap (fixed, so that stored results
reproduce bit for bit); an index beyond its purpose's range gets the overflow
entropy ``[seed, OVERFLOW, purpose, index, part]``, longer than any numbered one. Distinct
subproblems therefore get distinct entropy by construction, however many points a front has,
and a subproblem's stream does not depend on the order in which subproblems or tasks run.
"""

from __future__ import annotations

import enum

import numpy as np

from .constants import MAX_SEED

__all__ = ["Stream", "STREAM_NUMBERS", "OVERFLOW", "MAX_SEED", "stream_entropy", "child_rng"]


class Stream(enum.IntEnum):
    """What a random stream is for (its value enters the overflow entropy: never reused)."""

    #: The payoff table; index: the objective optimized alone (0 or 1). Parts 2 on: the
    #: hybrid loop's random starts of that objective alone, one each.
    PAYOFF = 0
    #: A lone weighted-sum solve (``solve_weighted_sum``, ``pareto-rovers solve``).
    SOLVE = 1
    #: Point k of a weighted-sum front.
    WEIGHTED_SUM = 2
    #: Point k of an epsilon-constraint front.
    EPSILON = 3
    #: The initial population of an evolutionary run (one per run: index and part 0).
    POPULATION = 4
    #: The hybrid's search loop; index 0: its operator choices and pymoo seeds, index k:
    #: the random starts of the k-th population it starts.
    LOOP = 8


#: Per purpose: (first stream number, how many indices are numbered).
#: The ranges [first, first + count) are disjoint; the population's entropy is
#: ``[seed, 2000]`` (its number alone, no part), a number no range holds.
STREAM_NUMBERS: dict[Stream, tuple[int, int]] = {
    Stream.PAYOFF: (0, 2),
    Stream.SOLVE: (10, 1),
    Stream.WEIGHTED_SUM: (11, 990),
    Stream.EPSILON: (1001, 999),
    Stream.POPULATION: (2000, 1),
    Stream.LOOP: (2003, 997),
}
#: Second entropy word of an index beyond its purpose's numbered range (no number is it).
OVERFLOW = 2**32 - 1


def stream_entropy(seed: int, purpose: Stream, index: int = 0, part: int = 0) -> tuple[int, ...]:
    """The entropy of one subproblem's stream (see the module docstring).

    Raises
    ------
    ValueError
        A negative seed, index or part, or a seed of :data:`MAX_SEED` or more.
    """
    purpose, seed, index, part = Stream(purpose), int(seed), int(index), int(part)
    if min(seed, index, part) < 0 or seed >= MAX_SEED:
        raise ValueError(
            f"seed must be in [0, 2**32) and index, part >= 0, got {seed}, {index}, {part}"
        )
    first, count = STREAM_NUMBERS[purpose]
    if purpose is Stream.POPULATION:
        if index == part == 0:
            return (seed, first)
    elif index < count:
        return (seed, first + index, part)
    return (seed, OVERFLOW, int(purpose), index, part)


def child_rng(seed: int, purpose: Stream, index: int = 0, part: int = 0) -> np.random.Generator:
    """The generator of one subproblem: ``default_rng(SeedSequence(stream_entropy(...)))``.

    Parameters
    ----------
    seed : int
        The run's seed, ``>= 0``.
    purpose : Stream
        What the stream is for.
    index : int
        Which one of that purpose (objective, point), ``>= 0``.
    part : int
        Which part of it (0: initial-guess dither, 1: random starts), ``>= 0``.
    """
    entropy = stream_entropy(seed, purpose, index, part)
    return np.random.default_rng(np.random.SeedSequence(list(entropy)))
