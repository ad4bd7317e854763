"""A cheap problem whose sweep tasks take a known short time: for the stop-and-resume tests.

``timed_problem:Timed`` in a sweep's ``scenarios`` (with ``tests/`` on ``PYTHONPATH``) is
ZDT1 on four variables whose every batch evaluation also waits :data:`DELAY` seconds. An
NSGA-II task of :data:`N_GEN` generations makes about twenty such batches, so it takes about
half a second whatever the machine: long enough for a signal to land mid-sweep, short enough
that a whole sweep of :data:`SEEDS` seeds takes a few seconds. Its fronts are deterministic,
so a resumed sweep can still be compared byte for byte with an undisturbed one.
"""

from __future__ import annotations

import time

import numpy as np
from pymoo.core.problem import Problem

#: Seconds every batch evaluation waits.
DELAY = 0.025
#: NSGA-II generations of a task, and the seeds of the sweep.
N_GEN = 8
SEEDS = list(range(8))

#: The sweep the stop tests run and resume (``scenarios`` relative to ``tests/``).
SPEC = f"""\
[sweep]
scenarios = ["timed_problem:Timed"]
methods = ["nsga2"]
seeds = {SEEDS}

[methods.nsga2]
pop_size = 10
n_gen = {N_GEN}
"""


class Timed(Problem):
    """ZDT1 (four variables) that takes :data:`DELAY` seconds a batch."""

    def __init__(self) -> None:
        super().__init__(n_var=4, n_obj=2, xl=0.0, xu=1.0)

    def _evaluate(self, x, out, *args, **kwargs):
        time.sleep(DELAY)
        f1 = x[:, 0]
        g = 1.0 + 9.0 * np.mean(x[:, 1:], axis=1)
        out["F"] = np.column_stack([f1, g * (1.0 - np.sqrt(f1 / g))])
