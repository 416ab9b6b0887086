"""The example sessions of the documentation are what the commands print today: each
```console block of docs/using.md is replayed (`cat` a file the block shows, `cp`, and
`reproduce ...; echo "exit $?"` through the command line in this process) and its output
compared line by line, a `...` line standing for any lines."""
from __future__ import annotations

import re
import shlex
import shutil
from pathlib import Path

import pytest

from reproduce.cli import main

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "using.md"
_BLOCK = re.compile(r"^```console\n(.*?)^```", re.M | re.S)


def _steps(block: str) -> list[tuple[str, list[str]]]:
    """(command, the lines it printed) for each `$ ` line of a block."""
    steps = []
    for line in block.splitlines():
        if line.startswith("$ "):
            steps.append((line[2:], []))
        elif steps:
            steps[-1][1].append(line.rstrip())
    return steps


def _matches(expected: list[str], printed: list[str]) -> bool:
    """Whether printed equals expected, each `...` of expected standing for any lines."""
    pattern = "\n".join(".*?" if line == "..." else re.escape(line) for line in expected)
    return re.fullmatch(pattern.replace("\n.*?\n", "(?:\n.*?)?\n"), "\n".join(printed), re.S) is not None


BLOCKS = _BLOCK.findall(DOC.read_text())


@pytest.mark.parametrize("block", BLOCKS, ids=[f"block{i + 1}" for i in range(len(BLOCKS))])
def test_a_documented_session_prints_what_the_commands_print(block, tmp_path, capsys, monkeypatch):
    for rel in ("tests",):   # the fixtures a block names by their path in the repository
        (tmp_path / rel).symlink_to(ROOT / rel)
    monkeypatch.chdir(tmp_path)
    for command, expected in _steps(block):
        argv = shlex.split(command.split(";")[0])
        if argv[0] == "cat":
            Path(argv[1]).write_text("\n".join(expected) + "\n")
            continue
        if argv[0] == "cp":
            shutil.copy(argv[1], argv[2])
            continue
        assert argv[0] == "reproduce" and command.endswith('; echo "exit $?"'), command
        code = main(argv[1:])
        printed = [line.rstrip() for line in capsys.readouterr().out.splitlines()] + [f"exit {code}"]
        assert _matches(expected, printed), f"$ {command}\n" + "\n".join(printed)


def test_an_elision_stands_for_lines_and_nothing_else():
    assert _matches(["a", "...", "b"], ["a", "x", "y", "b"]) and _matches(["a", "...", "b"], ["a", "b"])
    assert not _matches(["a", "...", "b"], ["a", "x", "c"]) and not _matches(["a", "b"], ["a", "c"])
