"""MkDocs hook: tables made from the toolkit's own declarations, so no default is copied.

A page writes a marker on a line of its own and the build puts the table there:

- ``<!-- scenario-keys -->``: every scenario key, its default and meaning
  (``SCENARIO_KEYS`` and the ``Scenario`` docstring);
- ``<!-- methods -->``: every method of the registry, what it does, its label and extra;
- ``<!-- options: NAME -->``: the options a user sets for method ``NAME`` (or ``payoff``,
  ``solve``), from its options class;
- ``<!-- loop-settings -->``: the hybrid's search loop settings, their defaults and meaning
  (``hybrid_loop.LoopSettings`` and its docstring).

It also turns the Sphinx roles of the numpydoc docstrings (``:class:`~a.b.C```), which
mkdocstrings leaves as they are, into code, linked where the page documents the object.

``tests/test_docs.py`` checks that every key and option appears, and how roles become code.
"""

from __future__ import annotations

import dataclasses
import json
import re
from typing import Any

MARKER = re.compile(
    r"^<!-- (scenario-keys|methods|loop-settings|options: [\w-]+) -->$", re.MULTILINE
)


def _value(v: Any) -> str:
    if v is None:
        return "(none)"
    if isinstance(v, str):
        return f'`"{v}"`'
    if isinstance(v, bool):
        return f"`{str(v).lower()}`"
    if isinstance(v, tuple | list):
        return f"`{json.dumps(v)}`"
    return f"`{v}`"


def _attribute_docs(doc: str) -> dict[str, str]:
    """``name -> first sentence`` from a numpydoc ``Attributes`` section."""
    section = doc.split("Attributes\n    ----------\n", 1)[-1]
    out, names, lines = {}, [], []
    for line in section.splitlines() + [""]:
        if line.startswith("    ") and not line.startswith("        ") and " : " in line:
            if names:
                text = " ".join(lines)
                out.update(dict.fromkeys(names, text))
            names = [n.strip() for n in line.strip().split(" : ")[0].split(",")]
            lines = []
        elif line.startswith("        "):
            lines.append(line.strip())
    if names:
        out.update(dict.fromkeys(names, " ".join(lines)))
    return out


def scenario_key_table() -> str:
    """Every scenario key: its default (or required) and meaning."""
    from pareto_rovers.model.scenario import OPTIONAL_KEYS, SCENARIO_KEYS, Scenario

    meaning = _attribute_docs(Scenario.__doc__ or "")
    rows = ["| key | default | meaning |", "| --- | --- | --- |"]
    for key, default in SCENARIO_KEYS.items():
        shown = "required" if default is None and key not in OPTIONAL_KEYS else _value(default)
        rows.append(f"| `{key}` | {shown} | {meaning.get(key, '')} |")
    return "\n".join(rows)


def methods_table() -> str:
    """Every registered method: name, what it does, how figures label it, what it needs."""
    from pareto_rovers.plots.style import method_style
    from pareto_rovers.solvers.registry import METHODS

    rows = [
        "| method | what it does | label | needs | `[robust]` |",
        "| --- | --- | --- | --- | --- |",
    ]
    for m in METHODS.values():
        needs = f'`pip install "pareto-rovers[{m.extra}]"`' if m.extra else ""
        if m.rovers_only:
            needs = (needs + "; " if needs else "") + "rover scenarios"
        robust = "optimizes it" if m.robust else "refuses it"
        label = method_style(m.name)["label"]
        rows.append(f"| `{m.name}` | {m.summary} | {label} | {needs} | {robust} |")
    return "\n".join(rows)


def options_table(name: str) -> str:
    """The options a user sets for one method (or ``payoff``, ``solve``)."""
    from pareto_rovers.solvers.options import PayoffOptions, SolveOptions, option_rows
    from pareto_rovers.solvers.registry import METHODS

    cls = {"payoff": PayoffOptions, "solve": SolveOptions}.get(name) or METHODS[name].options
    rows = ["| option | default | meaning |", "| --- | --- | --- |"]
    rows += [f"| `{n}` | {_value(d)} | {doc} |" for n, d, doc in option_rows(cls)]
    stages = [f for f in dataclasses.fields(cls) if "check" not in f.metadata]
    if name in METHODS:
        for f in stages:
            source = METHODS[name].stages.get(f.name, f.name)
            rows.append(f"| `{f.name}` | the sweep's `[methods.{source}]` | {source}'s options |")
    return "\n".join(rows)


def loop_settings_table() -> str:
    """The hybrid loop's settings: name, default and the docstring's description."""
    from pareto_rovers.solvers.hybrid_loop import LoopSettings

    doc = LoopSettings.__doc__ or ""
    rows = ["| setting | default | meaning |", "| --- | --- | --- |"]
    for f in dataclasses.fields(LoopSettings):
        m = re.search(rf"^\s*{f.name} : \w+\n((?:\s{{8,}}.+\n)+)", doc, re.MULTILINE)
        text = " ".join(m.group(1).split()) if m else ""
        rows.append(f"| `{f.name}` | {f.default} | {text} |")
    return "\n".join(rows)


def render(markdown: str) -> str:
    """Replace every marker with its table."""

    def table(m: re.Match) -> str:
        what = m.group(1)
        if what == "scenario-keys":
            return scenario_key_table()
        if what == "methods":
            return methods_table()
        if what == "loop-settings":
            return loop_settings_table()
        return options_table(what.split(": ", 1)[1])

    return MARKER.sub(table, markdown)


def on_page_markdown(markdown: str, **kwargs: Any) -> str:  # noqa: D103 - the MkDocs hook
    return render(markdown)


#: A Sphinx role as it reaches the HTML: ``:class:<code>~a.b.C</code>``.
ROLE = re.compile(r":(?:class|func|meth|attr|mod|data|exc|obj):<code>(~?)([\w.]+)</code>")


def resolve_roles(html: str) -> str:
    """Sphinx roles as code (``~`` keeps the last name), linked to the object's anchor."""

    def code(m: re.Match) -> str:
        tilde, target = m.groups()
        shown = target.rsplit(".", 1)[-1] if tilde else target
        if f'id="{target}"' in html:
            return f'<a href="#{target}"><code>{shown}</code></a>'
        return f"<code>{shown}</code>"

    return ROLE.sub(code, html)


def on_page_content(html: str, **kwargs: Any) -> str:  # noqa: D103 - the MkDocs hook
    return resolve_roles(html)
