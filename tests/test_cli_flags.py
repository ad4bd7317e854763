"""One spelling per flag: DIR, --scenario, --out and the point choice mean the same everywhere."""

from __future__ import annotations

import json
import re
import shlex
from pathlib import Path

import pytest
from conftest import REPO_ROOT, TINY_SPEC, copy_sweep

from pareto_rovers.analysis.rules import DEFAULT_CHOICE
from pareto_rovers.cli import COMMANDS, build_parser, main

COMMANDS_DIR = REPO_ROOT / "pareto_rovers" / "commands"


@pytest.fixture(scope="module")
def two(tiny_built, tmp_path_factory) -> Path:
    """A sweep of two scenarios (Simulation I and ZDT1)."""
    return copy_sweep(tiny_built, tmp_path_factory.mktemp("two"))


@pytest.fixture(scope="module")
def one(tmp_path_factory) -> Path:
    """A sweep of one scenario (Simulation I)."""
    root = tmp_path_factory.mktemp("one")
    spec = root / "one.toml"
    spec.write_text(TINY_SPEC.replace(', "pymoo:zdt1"', ""))
    out = root / "one"
    cheap = ["--methods", "weighted-sum", "--seeds", "0"]  # one front to choose from
    assert main(["sweep", str(spec), "--out", str(out), "--quiet", *cheap]) == 0
    return out


def _files(folder: Path) -> set[str]:
    return {p.relative_to(folder).as_posix() for p in folder.rglob("*")}


def _one_line(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


# -- declared once ----------------------------------------------------------------------


def _actions(option: str) -> dict[str, object]:
    """Each command's argparse action for ``option`` (``"dir"`` for the positional)."""
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    found = {}
    for name, parser in sub.choices.items():
        for action in parser._actions:
            if option in action.option_strings or (option == "dir" and action.dest == "dir"):
                found[name] = action
    return found


@pytest.mark.parametrize("option", ["dir", "--scenario", "--out", "--by", "--point"])
def test_a_shared_flag_has_one_spelling_and_one_meaning(option):
    actions = _actions(option)
    assert len(actions) >= 2, option
    spelled = {(a.metavar, getattr(a.type, "__name__", None)) for a in actions.values()}
    assert len(spelled) == 1, (option, spelled)
    if option != "--out":  # --out's help names each command's default folder
        assert len({a.help for a in actions.values()}) == 1, option
    assert all(not a.required for a in actions.values()) or option == "dir"


def test_the_shared_flags_are_declared_in_args_only():
    declared = re.compile(r"add_argument\(\s*\"(dir|--scenario|--out|--by|--point)\"")
    for path in COMMANDS_DIR.glob("*.py"):
        if path.name != "args.py":
            assert not declared.search(path.read_text()), path.name


def test_every_command_with_a_sweep_folder_takes_dir_and_out():
    readers = {"compare", "pick", "export", "stress", "explore", "plot", "animate", "report"}
    assert set(_actions("dir")) == readers
    assert set(_actions("--out")) == readers - {"pick"} | {"sweep", "solve"}
    assert set(_actions("--scenario")) == {"pick", "export", "stress", "explore", "plot",
                                           "animate"}  # fmt: skip


def test_the_default_choice_is_worded_once():
    [by] = {a.help for a in _actions("--by").values()}
    assert by.endswith(f"(default: {DEFAULT_CHOICE})")
    for page in ("explore.md", "stress.md"):
        assert DEFAULT_CHOICE.replace("a1", "`a1`") in (REPO_ROOT / "docs" / page).read_text()


# -- --out is a folder ------------------------------------------------------------------

OUT = {
    "sweep": ["sweep", "spec.toml"],
    "solve": ["solve", "sim1.toml"],
    "compare": ["compare", "d"],
    "plot": ["plot", "d"],
    "explore": ["explore", "d"],
    "animate": ["animate", "d"],
    "export": ["export", "d"],
    "stress": ["stress", "d"],
    "report": ["report", "d"],
}


@pytest.mark.parametrize("command", list(OUT))
@pytest.mark.parametrize("name", ["page.html", "swarm.GIF", "front.png", "plan.json"])
def test_an_out_that_names_a_file_is_refused(command, name, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main([*OUT[command], "--out", name]) == 2
    line = _one_line(capsys)
    assert "--out" in line and "is a folder" in line and repr(name) in line, line
    assert not list(tmp_path.iterdir())


def test_out_says_what_it_holds():
    helps = {name: a.help for name, a in _actions("--out").items()}
    assert "explore.html" in helps["explore"] and "swarm_<scenario>.gif" in helps["animate"]
    assert "report.html" in helps["report"] and "(default DIR" in helps["report"]


@pytest.mark.slow
def test_explore_animate_and_report_write_into_their_out_folder(one, tmp_path, capsys):
    out = tmp_path / "new" / "folder"
    assert main(["explore", str(one), "--out", str(out)]) == 0
    assert main(["animate", str(one), "--out", str(out)]) == 0
    assert main(["report", str(one), "--out", str(out)]) == 0
    names = _files(out)
    assert {"explore.html", "swarm_sim1.gif", "report.html", "figures/paths_sim1.png"} <= names
    assert not (one / "report.html").exists() and not (one / "explore.html").exists()
    srcs = re.findall(r"<img src='([^']+)'", (out / "report.html").read_text())
    assert len(srcs) >= 5 and all((out / s).is_file() for s in srcs), srcs


@pytest.mark.slow  # animate draws and writes a whole GIF
def test_report_shows_the_gif_animate_wrote_by_default(one, tmp_path, capsys):
    assert main(["animate", str(one)]) == 0
    assert (one / "figures" / "swarm_sim1.gif").is_file()
    out = tmp_path / "elsewhere"
    assert main(["report", str(one), "--out", str(out)]) == 0
    srcs = re.findall(r"<img src='([^']+)'", (out / "report.html").read_text())
    gif = [s for s in srcs if s.endswith("swarm_sim1.gif")]
    assert gif and (out / gif[0]).resolve() == (one / "figures" / "swarm_sim1.gif").resolve()
    assert all((out / s).is_file() for s in srcs)


# -- --scenario -------------------------------------------------------------------------


def test_a_command_that_needs_one_scenario_takes_the_only_one(one, tmp_path, capsys):
    assert main(["pick", str(one)]) == 0
    assert capsys.readouterr().out.startswith("sim1: f1 = ")
    assert main(["export", str(one), "--out", str(tmp_path / "plan")]) == 0
    plan = json.loads((tmp_path / "plan" / "plan.json").read_text())
    assert plan["scenario"] == "sim1" and plan["rule"] == "a1=0.5"
    stressed = tmp_path / "stressed"
    assert main(["stress", str(one), "--trials", "4", "--out", str(stressed)]) == 0
    assert (stressed / "stress.json").is_file()


@pytest.mark.slow
@pytest.mark.parametrize("command", ["pick", "export", "animate", "stress"])
def test_a_command_that_needs_one_scenario_refuses_several(two, command, capsys):
    before = _files(two)
    assert main([command, str(two)]) == 2
    line = _one_line(capsys)
    assert line.startswith("error: --scenario: ") and "(sim1, zdt1)" in line, line
    assert ("--all" in line) == (command == "stress")
    assert _files(two) == before


@pytest.mark.parametrize("command", ["pick", "export", "animate", "stress", "explore", "plot"])
def test_an_unknown_scenario_is_refused_everywhere_alike(two, command, capsys):
    before = _files(two)
    assert main([command, str(two), "--scenario", "sim9"]) == 2
    line = _one_line(capsys)
    assert line == f"error: --scenario: 'sim9' is not in {two} (has sim1, zdt1)", line
    assert _files(two) == before


# -- compare --at -----------------------------------------------------------------------


@pytest.mark.parametrize("argv", [["--budget", "10s"], ["--budget"], ["--budget", "--at", "5"]])
def test_compare_budget_is_refused_naming_at(two, argv, capsys):
    before = _files(two)
    assert main(["compare", str(two), *argv]) == 2
    line = _one_line(capsys)
    assert "argument --budget" in line and "--at B" in line, line
    assert _files(two) == before


def test_compare_at_takes_a_budget(capsys):
    args = build_parser().parse_args(["compare", "d", "--at", "30s"])
    assert args.at.seconds == 30.0
    assert main(["compare", "d", "--at", "soon"]) == 2
    assert "argument --at" in _one_line(capsys)


# -- the documented command lines parse -------------------------------------------------


def _documented_command_lines() -> list[tuple[str, str]]:
    """``(page, arguments)`` of every ``pareto-rovers`` line in the pages' shell blocks."""
    pages = [REPO_ROOT / "README.md"]
    pages += [p for p in sorted((REPO_ROOT / "docs").glob("*.md")) if p.name != "experiments.md"]
    found = []
    for page in pages:
        shell, lines = False, []
        for line in page.read_text().splitlines():
            if line.startswith("```"):
                shell = line.strip() in ("```bash", "```sh", "```console") and not shell
                continue
            if shell:
                lines.append(line)
        for line in "\n".join(lines).replace("\\\n", " ").splitlines():
            for part in line.split("&&"):
                m = re.search(r"(?:^|/)pareto-rovers (.*)", part.split(" #", 1)[0].strip())
                if m:
                    found.append((page.name, m.group(1)))
    return found


def test_every_documented_command_line_parses():
    lines = _documented_command_lines()
    names = {line.split()[0] for _, line in lines}
    assert {"sweep", "compare", "explore", "export", "pick", "stress"} <= names
    parser = build_parser()
    for page, line in lines:
        args = parser.parse_args(shlex.split(line))
        assert args.command in {c.NAME for c in COMMANDS}, (page, line)
