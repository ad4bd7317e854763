"""The installed console script, one real process per command: the smoke test of the install.

Argument errors and the commands' work are tested through ``main(argv)`` in the test process
(and, where a process matters, ``python -m pareto_rovers.cli`` in test_faults); this runs the
``pareto-rovers`` script that ``pip install`` put beside the interpreter, as a user types it.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from pareto_rovers.cli import COMMANDS

pytestmark = [pytest.mark.slow, pytest.mark.timeout(60)]

SCRIPT = Path(sys.executable).with_name("pareto-rovers")


def _script() -> str:
    if SCRIPT.exists():
        return str(SCRIPT)
    found = shutil.which("pareto-rovers")
    if found is None:
        pytest.skip("the pareto-rovers console script is not installed")
    return found


def test_the_script_lists_every_command(tmp_path):
    proc = subprocess.run([_script(), "--help"], capture_output=True, text=True, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    for cmd in COMMANDS:
        assert cmd.NAME in proc.stdout, cmd.NAME
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize("name", [cmd.NAME for cmd in COMMANDS])
def test_each_command_answers_help_and_refuses_a_bad_flag(name, tmp_path):
    helped = subprocess.run(
        [_script(), name, "--help"], capture_output=True, text=True, cwd=tmp_path
    )
    assert helped.returncode == 0, helped.stderr
    assert helped.stdout.startswith(f"usage: pareto-rovers {name} ")
    refused = subprocess.run(
        [_script(), name, "--no-such-flag"], capture_output=True, text=True, cwd=tmp_path
    )
    assert refused.returncode == 2
    lines = refused.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), refused.stderr
    assert "Traceback" not in refused.stderr and refused.stdout == ""
    assert not list(tmp_path.iterdir())
