"""Communication graphs: who each follower hears, and whether the leader reaches everyone.

Agents are ``0 .. m-1``; agent ``m-1`` is the leader. ``neighbours[i, j]`` is True when agent
``i`` hears agent ``j``; the diagonal is always True (every follower weighs its own heading) and
the leader's row is ignored (the leader listens to no one).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

__all__ = [
    "NAMED_TOPOLOGIES",
    "neighbour_matrix",
    "neighbour_slots",
    "unreachable_followers",
    "leader_hops",
    "leader_ward_weights",
]

NAMED_TOPOLOGIES = ("complete", "ring", "line", "star")


def neighbour_matrix(topology: str | Sequence[Sequence[int]], m: int) -> np.ndarray:
    """Return the ``(m, m)`` boolean matrix of who hears whom.

    Parameters
    ----------
    topology : str or m x m nested sequence of 0/1
        ``"complete"`` (every follower hears every agent, the leader included), ``"ring"``
        (agents ``i-1`` and ``i+1`` modulo ``m``), ``"line"`` (``i-1`` and ``i+1`` where they
        exist), ``"star"`` (each follower hears only the leader), or an explicit matrix whose
        row ``i`` lists whom agent ``i`` hears.
    m : int
        Number of agents.

    Returns
    -------
    numpy.ndarray
        Boolean ``(m, m)`` matrix with a True diagonal; the leader's row holds only its
        diagonal.
    """
    if isinstance(topology, str):
        a = np.zeros((m, m), dtype=bool)
        idx = np.arange(m)
        if topology == "complete":
            a[:] = True
        elif topology == "ring":
            a[idx, (idx - 1) % m] = True
            a[idx, (idx + 1) % m] = True
        elif topology == "line":
            a[idx[1:], idx[:-1]] = True
            a[idx[:-1], idx[1:]] = True
        elif topology == "star":
            a[:, m - 1] = True
        else:
            raise ValueError(f"unknown topology {topology!r}")
    else:
        a = np.asarray(topology, dtype=bool).copy()
        if a.shape != (m, m):
            raise ValueError(f"topology matrix must be {m} x {m}, got shape {a.shape}")
    a[m - 1, :] = False
    np.fill_diagonal(a, True)
    return a


def unreachable_followers(neighbours: np.ndarray) -> list[int]:
    """Followers that no chain of "hears" links connects to the leader.

    Information flows from ``j`` to ``i`` when ``i`` hears ``j``. A follower the leader's
    heading cannot reach is steered by the others alone and never follows the leader.

    Parameters
    ----------
    neighbours : numpy.ndarray
        Output of :func:`neighbour_matrix`.

    Returns
    -------
    list of int
        Indices of unreachable followers, ascending (empty when all are reached).
    """
    return [int(i) for i in np.flatnonzero(np.isinf(leader_hops(neighbours)))]


def leader_hops(neighbours: np.ndarray) -> np.ndarray:
    """``(m,)`` how many "hears" links the leader's heading takes to reach each agent.

    The leader is 0 hops from itself, a follower that hears it 1; ``inf`` for a follower no
    chain reaches (:func:`unreachable_followers`).
    """
    m = neighbours.shape[0]
    hops = np.full(m, np.inf)
    hops[m - 1] = 0
    frontier = [m - 1]
    while frontier:  # breadth first: each layer one hop further
        nxt = []
        for j in frontier:
            for i in np.flatnonzero(neighbours[:, j]):
                if np.isinf(hops[i]):
                    hops[i] = hops[j] + 1
                    nxt.append(int(i))
        frontier = nxt
    return hops


def leader_ward_weights(neighbours: np.ndarray) -> np.ndarray | None:
    """``(m-1, m)`` weights that pass the leader's heading on fastest, or ``None``.

    Each follower's weight is shared equally among the neighbours one hop nearer the leader
    than itself (:func:`leader_hops`); its own and its other neighbours' weights are 0 (a
    repair lifts them to the weight bounds). ``None`` when every follower hears the leader
    (there, all weight on the leader is one corner of the design space, not a start that
    reaches feasibility sooner).
    """
    m = neighbours.shape[0]
    hops = leader_hops(neighbours)
    if np.all(hops[: m - 1] <= 1):
        return None
    W = np.zeros((m - 1, m))
    for i in range(m - 1):
        nearer = [j for j in np.flatnonzero(neighbours[i]) if hops[j] == hops[i] - 1]
        W[i, nearer] = 1.0 / len(nearer)
    return W


def neighbour_slots(neighbours: np.ndarray, f: int) -> tuple[np.ndarray, np.ndarray]:
    """The consensus sum's neighbour slots: ``(D, f)`` agent indices and whether each is used.

    Slot ``k`` holds every follower's ``k``-th neighbour in agent order (its own heading
    included); a follower with fewer than ``D`` neighbours repeats itself, unused.
    """
    slots = [np.flatnonzero(neighbours[i]) for i in range(f)]
    D = max(len(sl) for sl in slots)
    idx = np.array([[sl[k] if k < len(sl) else i for i, sl in enumerate(slots)] for k in range(D)])
    used = np.array([[k < len(sl) for sl in slots] for k in range(D)])
    return idx, used
