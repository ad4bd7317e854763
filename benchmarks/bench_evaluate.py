"""Evaluations per second: vectorized ``RoverProblem.evaluate`` against the plain reference.

Run from the repository root::

    python benchmarks/bench_evaluate.py [--designs 10000] [--reference-designs 500]

Both sides compute objectives and constraints of the same random designs of
``configs/sim2.toml`` (T = 30). The vectorized problem evaluates the whole batch at once; the
reference (``tests/reference_model.py``) loops over designs one at a time and is timed on a
subset. Rates are per design, the median over a few interleaved repeats; the goal is a
ratio >= 50.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
for _p in (REPO / "tests", REPO):
    if str(_p) not in sys.path:
        sys.path.insert(0, str(_p))

import reference_model as ref  # noqa: E402
from figures_json import add_json_flag, write_figures  # noqa: E402

from pareto_rovers import RoverProblem, load_scenario, repair_weights  # noqa: E402

GOAL = 50.0


def _seconds(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=str(REPO / "configs" / "sim2.toml"))
    parser.add_argument("--designs", type=int, default=10_000)
    parser.add_argument("--reference-designs", type=int, default=500)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--seed", type=int, default=0)
    add_json_flag(parser)
    args = parser.parse_args(argv)

    scenario = load_scenario(args.scenario)
    problem = RoverProblem(scenario)
    rng = np.random.default_rng(args.seed)
    X = rng.uniform(problem.xl, problem.xu, (args.designs, problem.n_var))
    X = repair_weights(scenario, X)
    mapping = ref.load_reference_scenario(args.scenario)
    subset = [list(map(float, x)) for x in X[: args.reference_designs]]

    # warm up both, and check they agree on the subset
    out = problem.evaluate(X[:200], return_as_dictionary=True)
    check = [ref.reference_evaluate(mapping, x) for x in subset[:50]]
    f2_err = max(abs(out["F"][i, 1] - c["f2"]) / max(1.0, c["f2"]) for i, c in enumerate(check))
    agree = all(
        c["ambiguous"] or out["F"][i, 0] == -c["f1"] or abs(out["F"][i, 0] + c["f1"]) < 1e-9
        for i, c in enumerate(check)
    )

    def vectorized():
        res = problem.evaluate(X, return_as_dictionary=True)
        assert res["F"].shape == (len(X), 2) and res["G"].shape[0] == len(X)

    def reference():
        for x in subset:
            ref.reference_evaluate(mapping, x)

    # Interleaved repeats, so that a busy machine slows both sides alike.
    t_vecs, t_refs = [], []
    for _ in range(args.repeats):
        t_vecs.append(_seconds(vectorized))
        t_refs.append(_seconds(reference))
    t_vec, t_ref = statistics.median(t_vecs), statistics.median(t_refs)
    rate_vec = len(X) / t_vec
    rate_ref = len(subset) / t_ref
    ratio = rate_vec / rate_ref
    per_repeat = sorted(
        (len(X) / a) / (len(subset) / b) for a, b in zip(t_vecs, t_refs, strict=True)
    )

    print(f"scenario: {scenario.name} (T = {scenario.steps}, m = {scenario.n_agents}, ", end="")
    print(f"{problem.n_var} variables, {problem.n_ieq_constr} + {problem.n_eq_constr} constraints)")
    print(f"agreement on 50 designs: f1 {'ok' if agree else 'MISMATCH'}, f2 rel err {f2_err:.1e}")
    print(
        f"vectorized RoverProblem.evaluate: {len(X)} designs in {t_vec * 1e3:.1f} ms "
        f"(median of {args.repeats}) -> {rate_vec:,.0f} evaluations/s"
    )
    print(
        f"reference per-candidate loop:     {len(subset)} designs in {t_ref * 1e3:.1f} ms "
        f"(median of {args.repeats}) -> {rate_ref:,.0f} evaluations/s"
    )
    print(f"per-repeat speed-ups: {', '.join(f'{r:.1f}x' for r in per_repeat)}")
    verdict = "met" if ratio >= GOAL else "NOT met"
    print(f"speed-up: {ratio:,.1f}x (goal >= {GOAL:g}x: {verdict})")
    write_figures(
        args.json,
        {"scenario": scenario.name, "designs": len(X), "seconds": t_vec, "speedup": ratio,
         "agree": bool(agree)},
    )  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
