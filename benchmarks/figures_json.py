"""How a benchmark hands its figures to ``benchmarks/headline.py``: one JSON file, atomically.

Every benchmark behind a README headline figure takes ``--json PATH`` and writes the figures it
printed there (numbers, not prose); ``headline.py`` runs the benchmarks and writes the table.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path


def add_json_flag(parser: argparse.ArgumentParser) -> None:
    """Add ``--json PATH``: also write the printed figures to this JSON file."""
    parser.add_argument("--json", type=Path, help="also write the figures to this JSON file")


def write_figures(path: Path | None, figures: dict) -> None:
    """Write ``figures`` to ``path`` (nothing when ``path`` is None), temp file then rename."""
    if path is None:
        return
    from pareto_rovers.storage.files import atomic_write_text

    atomic_write_text(path, json.dumps(figures, indent=1, sort_keys=True))
