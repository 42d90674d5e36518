"""The README's commands run as written, in order, from a checkout's top directory: each exits 0
and writes the file or folder it names (-o, --png, --plot). They run in a scratch directory
holding a copy of the checkout's configs/ and a link to its .venv/, so out/ starts empty, as on
a fresh clone once `make run` has made the environment; bash runs each line as written
(redirections included)."""

from __future__ import annotations

import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

from tests.conftest import ROOT


def readme_commands() -> list[str]:
    text = (ROOT / "README.md").read_text()
    block = text.split("## Commands", 1)[1].split("```sh", 1)[1].split("```", 1)[0]
    return [line.split("  #")[0].strip() for line in block.splitlines() if line.strip()]


def _written(args: list[str]) -> list[str]:
    """The paths a command says it writes."""
    flags = ("-o", "--output", "--png", "--envelope", "--plot")
    return [args[i + 1] for i, a in enumerate(args[:-1]) if a in flags]


def test_every_readme_command_runs_as_written(tmp_path):
    commands = readme_commands()
    assert len(commands) >= 8 and all(c.startswith(".venv/bin/loadcalc ") for c in commands)
    shutil.copytree(ROOT / "configs", tmp_path / "configs")
    (tmp_path / ".venv").symlink_to(ROOT / ".venv")
    (tmp_path / "out").mkdir()
    bindir = Path(sys.executable).parent
    env = dict(os.environ, PATH=f"{bindir}{os.pathsep}{os.environ.get('PATH', '')}")
    for command in commands:
        args = shlex.split(command)
        done = subprocess.run(
            ["bash", "-c", command],
            cwd=tmp_path,
            env=env,
            capture_output=True,
            text=True,
            timeout=600,
            check=False,
        )
        assert done.returncode == 0, f"{command}\n{done.stdout[-1500:]}\n{done.stderr[-1500:]}"
        redirected = args[args.index(">") + 1 :][:1] if ">" in args else []
        for path in _written(args) + redirected:
            assert (tmp_path / path).exists(), f"{command}: wrote no {path}"
        assert not re.search(r"Traceback", done.stderr), command
