"""A finished sweep read back: the reader of :mod:`pareto_rovers.storage.sweep_results`.

The reader lives in storage beside the writer
(:class:`~pareto_rovers.storage.sweep_folder.SweepFolder`); this module re-exports it under
its sweep path.
"""

from ..storage.sweep_results import RobustTables, SweepData, load_sweep

__all__ = ["SweepData", "load_sweep", "RobustTables"]
