"""benchmarks/headline.py: the README's headline table from the figures the benchmarks write.

The benchmarks themselves run for over an hour; here every row is formatted from stored
figures (as a resumed run reads them), and the README and docs/benchmarks.md are held to the
table of one run, ``benchmarks/headline.md``.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture
def headline(monkeypatch):
    monkeypatch.syspath_prepend(str(ROOT / "benchmarks"))
    import headline

    return headline


def stored(work: Path) -> None:
    """Figures as each benchmark writes them with ``--json`` (made-up numbers)."""
    hv = {"sim1": [0.9, 0.92], "sim2": [0.8, 0.82]}
    figures = {
        "bench_evaluate": {"rows": [
            {"size": "4x20", "cores": 2, "ratio_1": 2.06, "ratio_all": 4.1,
             "rate_kernel_all": 496008.0},
            {"size": "64x480", "cores": 2, "ratio_1": 5.94, "ratio_all": 8.62,
             "rate_kernel_all": 2087.4}]},
        "bench_slsqp": {"starts": 6, "median_seconds": 0.244, "per_iteration_ratio": 16.54,
                        "feasible": 6, "baseline_feasible": 3},
        "main_job": {"fresh_clone": 89.4, "installed": 61.2},
        "bench_sweep": {"tasks": 8, "seconds": {}, "speedup_vs_serial": 1.884,
                        "speedup_vs_one_process": 1.9, "identical": True},
        "bench_fronts": {"wall_seconds": 600.0,
                         "hv": {s: {m: hv[s] for m in ("weighted-sum", "epsilon-constraint",
                                                       "nsga2", "hybrid")} for s in hv}},
        "budget_slsqp": {"hv": {"30": {"weighted-sum": hv, "epsilon-constraint": hv}}},
        "budget_evolutionary": {"hv": {"30": {"nsga2": hv, "hybrid": hv},
                                       "120": {"nsga2": hv, "hybrid": hv}}},
        "bench_stress": {"trials": 1000, "seconds": {"sim2": 0.25, "swarm16": 1.65},
                         "memory_trials": 10000, "memory_gb": 0.68, "stress_all_seconds": 9.6,
                         "robust_ratio": 4.8, "toolkit_robust_ratio": 4.1},
        "bench_peers": {"seconds": 120.0, "runs": [
            {"run": r, "scenario": s, "seed": 0, "wall": 121.0, "evaluations": 9189,
             "feasible": None if r == "hybrid" else 0, "points": 0, "score": 0.95}
            for r in ("pymoo NSGA-II defaults", "optuna NSGAIISampler", "hybrid")
            for s in ("sim1", "sim2")]},
        "bench_scale": {"starts": [{"name": "swarm16", "default": {"seconds": 6.5},
                                    "plain": {"seconds": 52.0}}],
                        "nsga2_swarm16_seconds": 9.5},
        "swarm16": {"wall": 125.0, "points": [105, 163, 120, 140, 130]},
        "bench_explore": {"megabytes": 6.8, "written_seconds": 3.0,
                          "interactive_seconds": 1.52},
    }  # fmt: skip
    for name, got in figures.items():
        (work / f"{name}.json").write_text(json.dumps(got))


def test_every_row_is_made_from_the_stored_figures(headline, tmp_path):
    stored(tmp_path)
    figures = {r.key: r.measure(tmp_path) for r in headline.ROWS}
    assert set(figures) == set(headline.MEASURE_ORDER)
    assert figures["evaluate"] == (
        "64 x 480: 2,087 designs/s on 2 cores, 8.6x the numpy formulation (5.9x on one core); "
        "4 x 20: 2.1x on one core"
    )
    assert figures["slsqp"] == (
        "median 0.24 s, 16.5x faster per iteration than plain SLSQP, feasible 6/6 against 3/6"
    )
    assert figures["main_job"].startswith("61 s once installed, 89 s on a fresh clone")
    assert figures["sweep"] == "1.88x, the same bytes in `fronts.parquet`"
    assert figures["fronts"].startswith("hybrid 0.910 / 0.810, NSGA-II 0.910 / 0.810")
    assert figures["budget"].startswith("30 s: hybrid 0.910 / 0.810, NSGA-II 0.910 / 0.810, ")
    assert figures["budget"].endswith("; 120 s: hybrid 0.910 / 0.810, NSGA-II 0.910 / 0.810")
    assert "10,000 trials of 16 rovers in 0.68 GB" in figures["stress"]
    assert figures["peers"].startswith("pymoo: 0 feasible plans in 9,189 / 9,189 designs")
    assert figures["scale"] == "6.5 s (8.0x the plain form) / 9.5 s"
    assert figures["swarm16"].startswith("105-163 points on the front")
    assert figures["explore"] == "6.8 MB, interactive in 1.52 s in headless Chromium"
    started = {"mean": 16.64}
    text = headline.table(figures, started, {"mean": 16.4})
    assert "16.6 s at the start, 16.4 s at the end" in text
    assert text.count("\n| ") == 2 + len(headline.ROWS)  # the header, its rule, every row


def test_the_fresh_clone_runs_the_readmes_first_command(headline):
    readme = (ROOT / "README.md").read_text().splitlines()
    first = readme[readme.index("```bash") + 1]
    assert headline.readme_commands()[0] == first


def test_an_unknown_row_is_refused(headline, capsys):
    with pytest.raises(SystemExit) as exc:
        headline.main(["--only", "evaluate,bogus"])
    assert exc.value.code == 2
    assert "--only: unknown rows bogus" in capsys.readouterr().err


def test_figures_are_written_whole_or_not_at_all(monkeypatch, tmp_path):
    monkeypatch.syspath_prepend(str(ROOT / "benchmarks"))
    from figures_json import write_figures

    write_figures(None, {"a": 1})  # no --json: nothing written
    assert list(tmp_path.iterdir()) == []
    write_figures(tmp_path / "sub" / "f.json", {"a": 1.5})
    assert json.loads((tmp_path / "sub" / "f.json").read_text()) == {"a": 1.5}
    assert [p.name for p in (tmp_path / "sub").iterdir()] == ["f.json"]


def table_rows(text: str) -> list[str]:
    """The rows of the headline table in ``text`` (after its header)."""
    lines = text.splitlines()
    start = lines.index("| what | figure | command |") + 2
    rows = []
    for line in lines[start:]:
        if not line.startswith("| "):
            break
        rows.append(line)
    return rows


def test_the_readme_and_the_benchmarks_page_carry_one_run():
    run = (ROOT / "benchmarks" / "headline.md").read_text()
    rows = table_rows(run)
    assert len(rows) == 11
    for page in ("README.md", "docs/benchmarks.md"):
        text = (ROOT / page).read_text()
        assert table_rows(text) == rows, page
        assert run.splitlines()[0] in text, page  # the version, the date and the machine
