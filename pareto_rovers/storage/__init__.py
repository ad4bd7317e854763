"""Storage: every byte the toolkit writes or reads (fronts, sweeps, figures, solutions).

- :mod:`.files`: atomic writes, output folders, locks;
- :mod:`.tables`: parquet with JSON metadata, JSON, CSV, package versions;
- :mod:`.fronts`: front files (schema, metadata, validated reading);
- :mod:`.sweep_folder`: a sweep's output folder (its spec, task files, assembled tables);
- :mod:`.sweep_results`: a finished sweep read back and validated (``load_sweep``);
- :mod:`.solution`: the files of a single solve;
- :mod:`.plan`: a chosen plan (plan.json and one waypoint CSV per rover);
- :mod:`.stress`: a stressed plan (stress.parquet, stress.json, its figure) and a robust
  front (robust.parquet, robust_trials.parquet, robust.json).

Nothing else in the package opens a file for writing. The names below load on first use.
"""

from .._lazy import lazy_exports

__all__ = [
    "FORMAT",
    "FRONTS_FORMAT",
    "RUN_COLUMNS",
    "ROBUST_FORMAT",
    "SOLUTION_FORMAT",
    "STRESS_FORMAT",
    "SweepFolder",
    "SweepTables",
    "TaskRecord",
    "atomic_write_bytes",
    "atomic_write_text",
    "check_writable_dir",
    "csv_text",
    "front_metadata",
    "load_front",
    "prepare_output_dir",
    "read_json",
    "read_parquet_with_meta",
    "save_figure",
    "save_front",
    "save_plan",
    "save_robust",
    "save_solution",
    "save_stress",
    "to_jsonable",
    "validate_front_table",
    "versions",
    "write_json",
    "write_parquet",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        ".files": [
            "atomic_write_bytes",
            "atomic_write_text",
            "check_writable_dir",
            "prepare_output_dir",
            "save_figure",
        ],
        ".fronts": ["FORMAT", "front_metadata", "load_front", "save_front", "validate_front_table"],
        ".plan": ["save_plan"],
        ".solution": ["SOLUTION_FORMAT", "save_solution"],
        ".stress": ["ROBUST_FORMAT", "STRESS_FORMAT", "save_robust", "save_stress"],
        ".sweep_folder": [
            "FRONTS_FORMAT",
            "RUN_COLUMNS",
            "SweepFolder",
            "SweepTables",
            "TaskRecord",
        ],
        ".tables": [
            "csv_text",
            "read_json",
            "read_parquet_with_meta",
            "to_jsonable",
            "versions",
            "write_json",
            "write_parquet",
        ],
    },
)
