"""Unit tests of tests/scripts/setup_check.py on made-up trees and a fake dpkg database."""
from pathlib import Path
from typing import Dict, Iterable, Set

import pytest
import setup_check as sc
from setup_check import DebPackage, Import, Link


class FakeDebian(sc.Debian):
    """dpkg and apt-cache answered from dictionaries."""

    def __init__(self, installed: Dict[str, DebPackage], owners: Dict[str, Set[str]],
                 known: Iterable[str] = ()) -> None:
        super().__init__()
        self._installed = installed
        self._fake_owners = owners
        self._known = set(known)
        self.asked: list = []

    def owners(self, paths: Iterable[str]) -> Dict[str, Set[str]]:
        paths = list(paths)
        self.asked.append(paths)
        return {p: self._fake_owners.get(p, set()) for p in paths}

    def known(self, name: str) -> bool:
        return name in self._known


def deb(*depends: str, provides: Iterable[str] = (), base: bool = False) -> DebPackage:
    return DebPackage(sc.parse_relations(", ".join(depends)), list(provides), base)


@pytest.fixture
def tree(tmp_path: Path):
    """A project root with a venv, and a 'system' site directory outside it."""
    root = tmp_path / "proj"
    (root / "tests").mkdir(parents=True)
    (root / "apt-packages.txt").write_text("# list\n  python3-listed\n\n")
    (root / "requirements.txt").write_text("clingo==5.8.3   # pinned\nRuff_Tool==1\n")
    venv_site = root / ".venv" / "lib" / "site-packages"
    venv_site.mkdir(parents=True)
    system = tmp_path / "system"
    system.mkdir()
    return root, venv_site, system


def write(path: Path, text: str = "") -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def make_setup(root: Path, installed: Dict[str, DebPackage], owners: Dict[str, Set[str]],
               known: Iterable[str] = ()) -> sc.Setup:
    return sc.Setup.of(root, FakeDebian(installed, owners, known))


def check(setup: sc.Setup, system: Path, venv_site: Path, imports, project=(),
          distributions=None):
    return sc.check_imports(setup, imports, set(project), [str(venv_site), str(system)],
                            distributions or {})


# --- Debian relations and the closure -------------------------------------------------------

def test_relations_drop_versions_arch_and_profiles():
    assert sc.parse_relations("libc6 (>= 2.34), python3:any, a | b (<< 2) [amd64], c <!nocheck>"
                              ) == [["libc6"], ["python3"], ["a", "b"], ["c"]]
    assert sc.parse_relations("") == []


def test_status_keeps_installed_packages_only():
    text = ("a\tii \tno\toptional\tpre\tb, c | d\tvirt (= 1)\n"
            "a\tii \tno\toptional\t\te\t\n"          # second architecture of a
            "gone\trc \tno\toptional\t\tx\t\n"
            "core\tii \tyes\trequired\t\t\t\n")
    installed = sc.parse_status(text)
    assert sorted(installed) == ["a", "core"]
    assert installed["a"].depends == [["pre"], ["b"], ["c", "d"], ["e"]]
    assert installed["a"].provides == ["virt"]
    assert installed["core"].base and not installed["a"].base


def test_closure_follows_depends_recursively_through_installed_alternatives_and_providers():
    installed = {
        "top": deb("mid", "missing-alt | other"),
        "mid": deb("leaf", "virtual-mta"),
        "leaf": deb(),
        "other": deb(),
        "exim": deb(provides=["virtual-mta"]),
        "unrelated": deb(),                   # installed, e.g. as someone's Recommends
        "essential": deb("essential-dep", base=True),
        "essential-dep": deb(),
    }
    assert sc.closure(["top", "not-installed"], installed) == {
        "top", "mid", "leaf", "other", "exim", "essential", "essential-dep"}


def test_closure_takes_the_first_installed_alternative_only():
    installed = {"top": deb("a | b"), "a": deb(), "b": deb()}
    assert sc.closure(["top"], installed) == {"top", "a"}


def test_usrmerge_variants_ask_for_both_spellings():
    assert "/usr/lib/x86_64-linux-gnu/libc.so.6" in sc.usrmerge_variants(
        "/lib/x86_64-linux-gnu/libc.so.6")
    assert "/lib/x86_64-linux-gnu/libz.so.1" in sc.usrmerge_variants(
        "/usr/lib/x86_64-linux-gnu/libz.so.1")


# --- Reading the project ---------------------------------------------------------------------

def test_python_files_are_py_files_and_python_shebang_scripts(tmp_path: Path):
    write(tmp_path / "src" / "a.py")
    write(tmp_path / "src" / "node", "#!/usr/bin/env python3\nimport os\n")
    write(tmp_path / "src" / "run", "#!/usr/bin/env bash\necho\n")
    write(tmp_path / "src" / "data.yaml", "#!/usr/bin/env python3\n")
    write(tmp_path / "src" / "__pycache__" / "a.py")
    write(tmp_path / "other" / "b.py")
    found = sc.python_sources(tmp_path, ("src",))
    assert [p.name for p in found] == ["a.py", "node"]


def test_imports_are_read_from_the_whole_file_without_relative_or_future_ones():
    source = ("from __future__ import annotations\n"
              "import os.path, yaml\n"
              "from . import sibling\n"
              "from sensor_msgs.msg import Image, CameraInfo\n"
              "from pkg import *\n"
              "def f():\n"
              "    import numpy as np\n")
    found = sc.imports_of(Path("x.py"), source)
    assert [(i.module, i.line, i.optional) for i in found] == [
        ("os.path", 2, False), ("yaml", 2, False), ("sensor_msgs.msg.Image", 4, False),
        ("sensor_msgs.msg.CameraInfo", 4, False), ("pkg", 5, False), ("numpy", 7, False)]


@pytest.mark.parametrize("handler, optional", [
    ("    cv2 = None\n", True),
    ("    HAVE_CV = False\n    print('no cv2')\n", True),
    ("    raise SystemExit('install python3-opencv')\n", False),
    ("    sys.exit(2)\n", False),
    ("    pytest.skip('no cv2')\n", False),           # a skip hides the missing package
    ("    rospy.logfatal('no cv2')\n", False),
])
def test_guarded_import_is_optional_only_with_a_real_fallback(handler: str, optional: bool):
    source = f"try:\n    import cv2\nexcept ImportError:\n{handler}"
    assert [i.optional for i in sc.imports_of(Path("x.py"), source)] == [optional]


def test_an_import_guarded_against_other_errors_is_required():
    source = "try:\n    import cv2\nexcept KeyError:\n    cv2 = None\nimport yaml\n"
    assert [i.optional for i in sc.imports_of(Path("x.py"), source)] == [False, False]


def test_ldd_output_of_several_files():
    a, b = Path("/ws/devel/lib/p/node"), Path("/ws/devel/lib/libp.so")
    text = (f"{a}:\n"
            "\tlinux-vdso.so.1 (0x00007ffd)\n"
            "\tlibp.so => /ws/devel/lib/libp.so (0x00007f01)\n"
            "\tlibpcl_io.so.1.13 => /lib/x86_64-linux-gnu/libpcl_io.so.1.13 (0x00007f02)\n"
            "\tlibgone.so.3 => not found\n"
            "\t/lib64/ld-linux-x86-64.so.2 (0x00007f03)\n"
            f"{b}:\n"
            "\tstatically linked\n")
    links = sc.parse_ldd(text, [a, b])
    assert [(link.soname, link.path, link.file) for link in links] == [
        ("libp.so", "/ws/devel/lib/libp.so", a),
        ("libpcl_io.so.1.13", "/lib/x86_64-linux-gnu/libpcl_io.so.1.13", a),
        ("libgone.so.3", None, a),
        ("ld-linux-x86-64.so.2", "/lib64/ld-linux-x86-64.so.2", a)]
    single = sc.parse_ldd("\tlibz.so.1 => /lib/libz.so.1 (0x1)\n", [b])
    assert [(link.soname, link.file) for link in single] == [("libz.so.1", b)]


def test_project_names_are_catkin_packages_and_source_modules(tmp_path: Path):
    write(tmp_path / "src" / "msgs" / "package.xml", "<package><name>my_msgs</name></package>")
    init = write(tmp_path / "src" / "lib" / "my_lib" / "__init__.py")
    helper = write(tmp_path / "tests" / "helpers.py")
    assert sc.project_names(tmp_path, [init, helper]) == {"my_msgs", "my_lib", "helpers"}


# --- Judging Python imports ------------------------------------------------------------------

def test_module_of_a_package_the_setup_installs_passes(tree):
    root, venv_site, system = tree
    origin = write(system / "listed_mod" / "__init__.py")
    setup = make_setup(root, {"python3-listed": deb("python3-dep"), "python3-dep": deb()},
                       {str(origin): {"python3-dep"}})
    user = root / "tests" / "t.py"
    assert check(setup, system, venv_site, [Import("listed_mod.thing", user, 3, False)]) == []


def test_module_of_a_package_outside_the_setup_is_named_with_its_package_and_the_fix(tree):
    root, venv_site, system = tree
    origin = write(system / "diagnostic_msgs" / "msg" / "__init__.py")
    write(system / "diagnostic_msgs" / "__init__.py")
    setup = make_setup(root, {"python3-listed": deb(), "python3-diagnostic-msgs": deb()},
                       {str(origin): {"python3-diagnostic-msgs"}})
    users = [Import("diagnostic_msgs.msg.DiagnosticArray", root / "tests" / "a_check", 13, False),
             Import("diagnostic_msgs.msg.DiagnosticStatus", root / "tests" / "a_check", 13, False),
             Import("diagnostic_msgs.msg", root / "tests" / "b.py", 4, False)]
    findings = check(setup, system, venv_site, users)
    assert [f.line() for f in findings] == [
        "python module diagnostic_msgs.msg (used by tests/a_check:13 and 1 more) comes from the "
        "Debian package python3-diagnostic-msgs, which apt-packages.txt neither lists nor pulls "
        "in as a dependency: add python3-diagnostic-msgs to apt-packages.txt"]


def test_submodule_is_judged_by_its_own_file(tree):
    root, venv_site, system = tree
    write(system / "ns" / "a.py")                       # ns: a namespace package of two
    other = write(system / "ns" / "b.py")
    setup = make_setup(root, {"python3-listed": deb(), "python3-b": deb()},
                       {str(system / "ns" / "a.py"): {"python3-listed"}, str(other): {"python3-b"}})
    user = root / "tests" / "t.py"
    assert check(setup, system, venv_site, [Import("ns.a", user, 1, False)]) == []
    [finding] = check(setup, system, venv_site, [Import("ns.b", user, 2, False)])
    assert finding.fix == "add python3-b to apt-packages.txt"


def test_missing_module_names_the_debian_package_apt_knows(tree):
    root, venv_site, system = tree
    setup = make_setup(root, {"python3-listed": deb()}, {}, known=["python3-diagnostic-msgs"])
    user = root / "tests" / "x_check"
    [finding] = check(setup, system, venv_site, [Import("diagnostic_msgs.msg", user, 13, False)])
    assert finding.line() == (
        "python module diagnostic_msgs (used by tests/x_check:13) is not installed on this "
        "machine; the Debian package python3-diagnostic-msgs provides it: add "
        "python3-diagnostic-msgs to apt-packages.txt")


def test_missing_module_that_the_setup_lists_asks_for_make_setup(tree):
    root, venv_site, system = tree
    setup = make_setup(root, {}, {})
    user = root / "tests" / "t.py"
    findings = check(setup, system, venv_site,
                     [Import("listed", user, 1, False), Import("clingo", user, 2, False)])
    assert [(f.what, f.fix) for f in findings] == [("python module clingo", "run make setup"),
                                                    ("python module listed", "run make setup")]
    assert [f.line() for f in sc.setup_findings(setup)] == [
        "Debian package python3-listed (used by apt-packages.txt) is listed but not installed: "
        "run make setup"]


def test_a_line_the_makefile_cannot_read_is_refused(tree):
    root, _, _ = tree
    (root / "apt-packages.txt").write_text("python3-listed   # trailing comment\n")
    setup = make_setup(root, {"python3-listed": deb()}, {})
    assert [f.line() for f in sc.setup_findings(setup)] == [
        "line 'python3-listed   # trailing comment' (used by apt-packages.txt) is not one Debian "
        "package name (the Makefile reads the whole line): put one name a line and comments on "
        "lines of their own"]


def test_missing_project_module_and_optional_module_pass(tree):
    root, venv_site, system = tree
    setup = make_setup(root, {"python3-listed": deb()}, {})
    user = root / "tests" / "t.py"
    imports = [Import("my_msgs.msg", user, 1, False), Import("fancy", user, 2, True)]
    assert check(setup, system, venv_site, imports, project={"my_msgs"}) == []


def test_modules_next_to_the_importing_file_are_the_projects(tree):
    root, venv_site, system = tree
    write(root / "tests" / "helpers.py")
    write(system / "helpers.py")                 # shadowed, as sys.path[0] shadows it
    setup = make_setup(root, {"python3-listed": deb()}, {})
    user = root / "tests" / "t.py"
    assert check(setup, system, venv_site, [Import("helpers", user, 1, False)]) == []


def test_venv_module_must_be_pinned_in_requirements(tree):
    root, venv_site, system = tree
    write(venv_site / "clingo" / "__init__.py")
    write(venv_site / "ruff_tool.py")
    write(venv_site / "cffi" / "__init__.py")
    write(venv_site / "setuptools" / "__init__.py")
    setup = make_setup(root, {"python3-listed": deb()}, {})
    user = root / "tests" / "t.py"
    dists = {"clingo": ["clingo"], "ruff_tool": ["ruff-tool"], "cffi": ["cffi"],
             "setuptools": ["setuptools"]}
    imports = [Import(m, user, n, False) for n, m in
               enumerate(["clingo", "ruff_tool", "cffi", "setuptools"], 1)]
    [finding] = check(setup, system, venv_site, imports, distributions=dists)
    assert finding.what == "python module cffi"
    assert finding.fix.startswith("add cffi==") and finding.fix.endswith(" to requirements.txt")


def test_module_no_package_owns_is_refused(tree):
    root, venv_site, system = tree
    write(system / "handmade.py")                 # e.g. `sudo pip install` into /usr/local
    setup = make_setup(root, {"python3-listed": deb()}, {})
    [finding] = check(setup, system, venv_site, [Import("handmade", root / "t.py", 1, False)])
    assert "which no Debian package, requirements.txt or the project provides" in finding.problem


def test_builtin_modules_pass_without_asking_dpkg(tree):
    root, venv_site, system = tree
    setup = make_setup(root, {"python3-listed": deb()}, {})
    assert check(setup, system, venv_site, [Import("sys", root / "t.py", 1, False)]) == []


# --- Judging shared libraries ----------------------------------------------------------------

def test_libraries_judged_by_owner_with_usrmerge_and_project_libraries_pass(tree):
    root, _, _ = tree
    binary = root / "catkin_ws" / "devel" / "lib" / "p" / "node"
    installed = {"python3-listed": deb("libpcl-io1.13"), "libpcl-io1.13": deb(),
                 "libfreenect0.5": deb()}
    owners = {"/lib/x86_64-linux-gnu/libpcl_io.so.1.13": {"libpcl-io1.13"},
              "/usr/lib/x86_64-linux-gnu/libfreenect.so.0.5": {"libfreenect0.5"}}
    setup = make_setup(root, installed, owners)
    links = [Link("libp.so", str(root / "catkin_ws" / "devel" / "lib" / "libp.so"), binary),
             Link("libpcl_io.so.1.13", "/usr/lib/x86_64-linux-gnu/libpcl_io.so.1.13", binary),
             Link("libfreenect.so.0.5", "/usr/lib/x86_64-linux-gnu/libfreenect.so.0.5", binary),
             Link("libfreenect.so.0.5", "/usr/lib/x86_64-linux-gnu/libfreenect.so.0.5", binary),
             Link("libgone.so.3", None, binary)]
    assert [f.line() for f in sc.check_links(setup, links)] == [
        "shared library libfreenect.so.0.5 (used by catkin_ws/devel/lib/p/node) comes from the "
        "Debian package libfreenect0.5, which apt-packages.txt neither lists nor pulls in as a "
        "dependency: add libfreenect0.5 to apt-packages.txt",
        "shared library libgone.so.3 (used by catkin_ws/devel/lib/p/node) is not found on this "
        "machine: find its Debian package (`apt-file search libgone.so.3`) and add it to "
        "apt-packages.txt"]
    asked = setup.debian.asked[-1]
    assert not any(p.startswith(str(root)) for p in asked)     # project files: no dpkg -S


def test_elf_files_skip_scripts_and_symlinks(tmp_path: Path):
    (tmp_path / "p").mkdir()
    (tmp_path / "p" / "node").write_bytes(b"\x7fELF\x02rest")
    write(tmp_path / "p" / "relay", "#!/usr/bin/env python3\n")
    (tmp_path / "libp.so").symlink_to(tmp_path / "p" / "node")
    assert sc.elf_files(tmp_path) == [tmp_path / "p" / "node"]
