"""Every Python command-line tool of the project answers --help with exit 0 and a description
that ends in a whole sentence: none stops mid-sentence (argparse given the first line of a
docstring), none fails on a stray `%`. The tools are the executables with a Python shebang that
use argparse under launch/scripts, src/*/scripts, src/*/nodes, hardware_mocks/nodes and
tests/scripts, and cogfactory with each of its commands. No roscore: --help exits before any
node starts."""
import os
import re
import subprocess
import sys
from pathlib import Path
from typing import List

import pytest

REPO = Path(__file__).resolve().parents[2]
TOOL_DIRS = ("launch/scripts", "src/*/scripts", "src/*/nodes", "hardware_mocks/nodes",
             "tests/scripts")
# what a finished description may end with: a full stop, a closing bracket or quote
SENTENCE_END = tuple(".!?)]`\"'")


def python_clis() -> List[Path]:
    tools = []
    for pattern in TOOL_DIRS:
        for path in sorted(REPO.glob(f"{pattern}/*")):
            if not path.is_file() or path.suffix not in ("", ".py"):
                continue
            text = path.read_text(encoding="utf-8", errors="replace")
            if text.startswith("#!") and "python" in text.splitlines()[0] and \
                    "argparse" in text:
                tools.append(path)
    return tools


def run_help(argv: List[str]) -> str:
    result = subprocess.run(argv + ["--help"], capture_output=True, text=True, timeout=60,
                            check=False, env=dict(os.environ, COLUMNS="100"))
    assert result.returncode == 0, f"{' '.join(argv)} --help: exit {result.returncode}: " \
                                   f"{result.stderr.strip()[-400:]}"
    return result.stdout


def description(help_text: str) -> str:
    """The text between argparse's usage block and its argument sections."""
    blocks = help_text.split("\n\n")
    body = [b for b in blocks[1:] if not re.match(
        r"(positional arguments|options|optional arguments|[a-z ]+):\n", b)]
    return "\n\n".join(body).strip()


def assert_complete(name: str, text: str) -> None:
    assert text, f"{name} --help has no description"
    assert text.endswith(SENTENCE_END), \
        f"{name} --help stops mid-sentence: ...{text[-80:]!r}"


def test_the_tools_are_found():
    names = {p.name for p in python_clis()}
    assert {"generate_launch", "wait_for_factory", "factory_recorder", "rviz_snapshot",
            "mock_nxt_brick", "fault_matrix"} <= names


@pytest.mark.parametrize("path", python_clis(), ids=lambda p: str(p.relative_to(REPO)))
def test_help_of_every_python_tool_is_complete(path):
    assert_complete(path.name, description(run_help([sys.executable, str(path)])))


def cogfactory_commands() -> List[str]:
    from factory_planning.cli import build_parser
    parser = build_parser()
    subparsers = next(a for a in parser._actions if a.dest == "command")
    return sorted(subparsers.choices)


@pytest.mark.parametrize("command", [""] + cogfactory_commands())
def test_help_of_cogfactory_and_each_command_is_complete(command):
    argv = [sys.executable, str(REPO / "src" / "factory_planning" / "scripts" / "cogfactory")]
    argv += [command] if command else []
    text = run_help(argv)
    described = description(text)
    if described:
        assert_complete(f"cogfactory {command}", described)
    if not command:        # the command list: each command's one-line help is whole
        listing = text.split("positional arguments:", 1)[1].split("\n\n", 1)[0]
        for name, line in re.findall(r"^    ([a-z-]+) +(.+)$", listing, re.M):
            assert not re.search(r"\b(a|an|the|of|to|and|or|on|in|with|for)$", line), \
                f"cogfactory --help: {name}: {line!r} stops mid-sentence"
