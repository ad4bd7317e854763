"""The documentation: the README's tour runs, tables come from the declarations, no history."""

from __future__ import annotations

import contextlib
import dataclasses
import importlib.util
import io
import re

import pytest
from conftest import REPO_ROOT

from pareto_rovers.model.scenario import SCENARIO_KEYS
from pareto_rovers.solvers import METHODS, PayoffOptions, SolveOptions
from pareto_rovers.solvers.options import option_rows

DOCS = REPO_ROOT / "docs"
README = (REPO_ROOT / "README.md").read_text(encoding="utf-8")


def _hooks():
    spec = importlib.util.spec_from_file_location("docs_hooks", DOCS / "hooks.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.slow
def test_the_readme_tour_runs_and_prints_what_it_says(monkeypatch):
    block = re.search(r"```python\n(.*?)```", README, re.S).group(1)
    monkeypatch.chdir(REPO_ROOT)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(block, "README.md", "exec"), {})
    first = out.getvalue().splitlines()[0]
    assert first == "[2860.] [0.] [False]"  # as the tour's comment says


def test_the_readme_opens_with_the_two_commands_and_stays_short():
    lines = README.splitlines()
    commands = lines[lines.index("```bash") + 1 : lines.index("```bash") + 3]
    assert commands[0].startswith("python3 -m venv .venv && .venv/bin/pip install -q . &&")
    assert commands[1].startswith('python3 -m venv .venv && .venv/bin/pip install -q ".[test]"')
    assert commands[1].endswith("pytest -q")
    assert len(lines) <= 200


#: Words of a development history: they belong in CHANGELOG.md and docs/experiments.md only.
HISTORY = re.compile(
    r"this round|the round before|rounds? before|before #\d|#\d{1,3}\b|\bcommit [0-9a-f]{7}\b"
    r"|\b[0-9a-f]{7}\b \(|still short of",
    re.IGNORECASE,
)


@pytest.mark.parametrize(
    "path",
    [
        "README.md",
        *(f"docs/{p.name}" for p in sorted(DOCS.glob("*.md")) if p.name != "experiments.md"),
    ],
)
def test_user_docs_describe_the_toolkit_as_it_is(path):
    text = (REPO_ROOT / path).read_text(encoding="utf-8")
    assert not HISTORY.findall(text), path


#: The same in code, where "this round" is an SLSQP round and "#222" a CSS colour.
CODE_HISTORY = re.compile(
    r"before #\d|\(#\d{1,3}\)|issue #\d|#\d{1,3}'s|\bcommit [0-9a-f]{7}\b|the round before"
    r"|rounds? before|measured:",
    re.IGNORECASE,
)


def test_code_comments_and_configs_carry_no_history():
    """Comments and docstrings describe the code as it is: no episodes, issues or commits."""
    paths = [
        *(REPO_ROOT / "pareto_rovers").rglob("*.py"),
        *(REPO_ROOT / "benchmarks").glob("*.py"),
        *(REPO_ROOT / "configs").glob("*.toml"),
        *(REPO_ROOT / "tests").glob("*.py"),
    ]
    found = []
    for path in paths:
        if path.name == "test_docs.py":
            continue
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            if CODE_HISTORY.search(line):
                found.append(f"{path.relative_to(REPO_ROOT)}:{n}: {line.strip()}")
    assert found == []


def test_every_scenario_key_is_in_the_generated_table():
    table = _hooks().scenario_key_table()
    for key in SCENARIO_KEYS:
        assert f"| `{key}` |" in table, key
    assert (DOCS / "scenarios.md").read_text().count("<!-- scenario-keys -->") == 1


def test_every_method_and_every_option_a_user_sets_is_documented_from_the_registry():
    hooks = _hooks()
    page = (DOCS / "methods.md").read_text(encoding="utf-8")
    rendered = hooks.render(page)
    assert "<!--" not in rendered  # every marker replaced
    for name, method in METHODS.items():
        assert f"| `{name}` | {method.summary} |" in rendered, name
        for option, default, doc in option_rows(method.options):
            assert f"| `{option}` | {hooks._value(default)} | {doc} |" in rendered, (name, option)
        for f in dataclasses.fields(method.options):
            assert f"`{f.name}`" in rendered, (name, f.name)
    for cls in (PayoffOptions, SolveOptions):
        for option, _, doc in option_rows(cls):
            assert doc in rendered, option


def test_no_default_is_restated_in_prose():
    """A default is written once, in its declaration: docstrings and pages refer to it."""
    texts = {"README.md": README}
    texts.update({p.name: p.read_text() for p in DOCS.glob("*.md") if p.name != "experiments.md"})
    for m in METHODS.values():
        texts[f"{m.name} docstring"] = (getattr(m.front, "func", m.front).__doc__) or ""
    for where, text in texts.items():
        for m in METHODS.values():
            for option, default, _ in option_rows(m.options):
                spelled = re.compile(rf"``?{option}``? \(`?{re.escape(repr(default))}`?[),;:]")
                assert not spelled.search(text), (where, option)


def test_sphinx_roles_become_code_linked_where_the_page_documents_the_object():
    resolve = _hooks().resolve_roles
    page = (
        '<h2 id="pareto_rovers.errors.Terminated">Terminated</h2>'
        "<p>raises :class:<code>~pareto_rovers.errors.Terminated</code>, "
        ":func:<code>parse_scenario</code> and :mod:<code>pareto_rovers.model</code></p>"
    )
    assert resolve(page) == (
        '<h2 id="pareto_rovers.errors.Terminated">Terminated</h2>'
        '<p>raises <a href="#pareto_rovers.errors.Terminated"><code>Terminated</code></a>, '
        "<code>parse_scenario</code> and <code>pareto_rovers.model</code></p>"
    )
