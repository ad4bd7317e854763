"""``pareto-rovers sweep SPEC``: run a resumable sweep of methods x seeds x problems."""

from __future__ import annotations

import argparse

from ..solvers.constants import METHOD_NAMES
from .args import add_out_argument, budget_arg, name_list, positive_int, seed_list

NAME = "sweep"
HELP = "run every method and seed on every problem of a sweep (or scenario) file"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Add the command's arguments."""
    p.add_argument("spec", metavar="SPEC.toml", help="sweep file or scenario file")
    add_out_argument(p, "results/<spec name>")
    p.add_argument("--methods", type=name_list(METHOD_NAMES), help="comma-separated methods")
    p.add_argument("--seeds", type=seed_list, help="comma-separated seeds, e.g. 0,1,2")
    p.add_argument(
        "--budget",
        type=budget_arg,
        metavar="B",
        help='every method\'s budget per run: seconds ("30s", "2min") or evaluations (an '
        "integer); over the file's",
    )
    p.add_argument("--workers", type=positive_int, default=1, help="local processes (default 1)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="a running Dask scheduler")
    p.add_argument("--resume", action="store_true", help="skip finished tasks in --out")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def run(args: argparse.Namespace) -> int:
    """Validate everything, connect, run, report; exit 1 if a task failed.

    A sweep stopped early (Ctrl-C, a stop signal, a lost scheduler, a failed write) raises
    :class:`~pareto_rovers.errors.SweepInterrupted`, which the CLI reports in one line.
    """
    import logging
    import sys
    from pathlib import Path

    from tqdm import tqdm

    from ..storage import check_writable_dir, prepare_output_dir
    from ..sweep.executors import make_executor
    from ..sweep.runner import check_output_dir, run_sweep
    from ..sweep.spec import load_spec

    budget = None if args.budget is None else args.budget.canonical()
    spec = load_spec(args.spec, methods=args.methods, seeds=args.seeds, budget=budget)
    out = args.out if args.out is not None else Path("results") / spec.name
    check_output_dir(out, spec, args.resume)
    check_writable_dir(out)
    executor = make_executor(args.workers, args.scheduler)
    if args.scheduler:  # (distributed sets its loggers' levels when it is imported)
        # the client's own log of a lost connection would repeat the one line said here
        logging.getLogger("distributed.client").setLevel(logging.CRITICAL)
    bar = tqdm(
        total=len(spec.tasks),
        unit="task",
        desc=spec.name,
        file=sys.stderr,
        disable=args.quiet,
        dynamic_ncols=True,
    )

    def started(total: int, finished: int) -> None:
        bar.update(finished)

    def done(outcome) -> None:
        bar.set_postfix_str(f"{outcome.task.task_id}: {outcome.status}", refresh=False)
        bar.update(1)

    def waiting() -> None:
        bar.write(f"waiting for another sweep writing {out} to finish", file=sys.stderr)

    try:
        prepare_output_dir(out)
        result = run_sweep(spec, out, executor, on_start=started, on_done=done, on_wait=waiting)
    finally:
        bar.close()
        executor.close()
    runs = result.runs
    print(
        f"{spec.name}: {len(runs)} tasks on {executor.description} ({result.ran} run now, "
        f"{result.skipped} already finished, {result.failed} failed) -> {out}"
    )
    for row in runs.itertuples():
        print(
            f"  {row.task_id:<48} {row.status:<7} {row.n_points:>4} points "
            f"{row.evaluations:>9} evaluations {row.seconds:8.1f} s"
        )
    for row in runs[runs["status"] == "failed"].itertuples():
        print(f"error: task {row.task_id} failed: {row.message}", file=sys.stderr)
    return 1 if result.failed else 0
