"""Numbers the paper reports, for side-by-side tables (README, report)."""

from __future__ import annotations

import numpy as np

__all__ = ["PAPER_WEIGHTS", "PAPER_RUNS"]

#: The paper's optimal follower weight matrices (rows: followers 1-3; columns: agents 1-4,
#: agent 4 the leader), Simulations I-III.
PAPER_WEIGHTS = {
    "sim1": np.array([[0.1, 0.1, 0.1, 0.7]] * 3),
    "sim2": np.array(
        [[0.1, 0.1, 0.2477, 0.5523], [0.3591, 0.1, 0.1, 0.4409], [0.2665, 0.1, 0.1, 0.5335]]
    ),
    "sim3": np.array(
        [[0.2067, 0.1, 0.1, 0.5933], [0.1, 0.1, 0.1, 0.7], [0.1, 0.1, 0.1478, 0.6522]]
    ),
}
#: What the paper says of every run.
PAPER_RUNS = "more than 3000 function evaluations, over 50 iterations, under 1 second"
