"""The set-up installs what the project uses (tests/scripts/setup_check.py on this tree).

Fails naming each Python module or shared library that is on this machine (or missing) without
apt-packages.txt or requirements.txt installing it, with the file using it and the fix.
Run with the workspace's Python and catkin_ws/devel/setup.bash sourced, as `make test` does.
"""
from pathlib import Path
from typing import List

import pytest
import setup_check as sc

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def setup() -> sc.Setup:
    return sc.Setup.of(ROOT)


def fail_with(findings: List[sc.Finding]) -> None:
    """One line per finding; the first also counts the rest (the summary shows only it)."""
    if findings:
        lines = [finding.line() for finding in findings]
        if len(lines) > 1:
            lines[0] += f" [+{len(lines) - 1} more below]"
        pytest.fail("\n".join(lines), pytrace=False)


def test_every_listed_debian_package_is_installed(setup: sc.Setup):
    fail_with(sc.setup_findings(setup))


def test_python_imports_come_from_the_setup(setup: sc.Setup):
    findings, files, imports = sc.python_findings(setup)
    assert files > 0 and imports > 0, f"no Python file found under {ROOT}"
    fail_with(findings)


def test_linked_libraries_come_from_the_setup(setup: sc.Setup):
    findings, binaries, links = sc.library_findings(setup)
    assert binaries > 0, f"no binary under {ROOT}/catkin_ws/devel/lib: build the workspace first"
    fail_with(findings)
