#!/usr/bin/env python3
"""Does the set-up install everything the project uses? (`make test` runs this as a pytest.)

Every Python module that the project's nodes, scripts, tools, libraries and tests import, and
every shared library that its built binaries and extension modules link, must come from

- the project itself (its source tree, catkin devel space, generated message modules),
- the standard library (built into the interpreter),
- a PyPI distribution pinned in requirements.txt (installed into .venv), or
- a Debian package that apt-packages.txt installs, directly or as a Depends / Pre-Depends of a
  listed package (followed recursively over the installed packages; Recommends are not
  installed, the Makefile uses --no-install-recommends). Essential and Priority: required
  packages count as installed: every Debian 12 system has them.

Anything else was on this machine by chance (another package's Recommends, an earlier install,
pip into /usr/local) and would be missing on a freshly installed one. Each such finding is one
line naming the module or library, the file that imports or links it, the package providing it
and the fix. Imports are read with `ast` (no project file is imported); modules are located with
importlib in the running interpreter (run it with the venv's Python, devel/setup.bash sourced).

    .venv/bin/python tests/scripts/setup_check.py [--root DIR]   # exit 1 when something is missing
"""
from __future__ import annotations

import argparse
import ast
import importlib.machinery
import importlib.metadata
import importlib.util
import os
import re
import subprocess
import sys
import sysconfig
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, Iterable, List, Mapping, Optional, Sequence, Set, Tuple

SOURCE_DIRS = ("src", "launch", "hardware_mocks", "tests", "config")
SHEBANG = re.compile(rb"^#!.*\bpython[0-9.]*\b")
# Calls in an `except ImportError` handler that mean the import is required after all.
FATAL_CALLS = {"exit", "_exit", "abort", "fail", "skip", "signal_shutdown", "logfatal"}
PACKAGE_NAME = re.compile(r"[a-z0-9][a-z0-9+.-]+")      # Debian policy 5.6.1
LDD_CHUNK = 40          # binaries per ldd call
# `python3 -m venv` puts these into every venv (ensurepip, from python3-venv's bundled wheels).
VENV_BOOTSTRAP = {"pip", "setuptools"}


# ----------------------------------------------------------------------------------------------
# What the project uses


@dataclass(frozen=True)
class Import:
    module: str          # dotted, e.g. "sensor_msgs.msg.Image" (a name, or a submodule)
    file: Path
    line: int
    optional: bool       # inside try/except ImportError with a real fallback


@dataclass(frozen=True)
class Link:
    soname: str
    path: Optional[str]  # None: ldd says "not found"
    file: Path           # the binary or .so linking it


def is_python_file(path: Path) -> bool:
    if path.suffix == ".py":
        return True
    if path.suffix or not path.is_file():
        return False
    with open(path, "rb") as stream:
        return bool(SHEBANG.match(stream.readline(200)))


def python_sources(root: Path, dirs: Sequence[str] = SOURCE_DIRS) -> List[Path]:
    """All *.py files and extension-less Python scripts (by shebang) under root/dirs."""
    found = []
    for name in dirs:
        for dirpath, dirnames, filenames in os.walk(root / name):
            dirnames[:] = sorted(d for d in dirnames
                                 if d != "__pycache__" and not d.startswith("."))
            for filename in sorted(filenames):
                path = Path(dirpath) / filename
                if is_python_file(path):
                    found.append(path)
    return found


def _handler_is_fallback(handler: ast.ExceptHandler) -> bool:
    """True if an ImportError handler carries on without the module (no raise, exit, skip)."""
    for node in ast.walk(ast.Module(body=handler.body, type_ignores=[])):
        if isinstance(node, ast.Raise):
            return False
        if isinstance(node, ast.Call):
            func = node.func
            name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", "")
            if name in FATAL_CALLS:
                return False
    return True


def _catches_import_error(handler: ast.ExceptHandler) -> bool:
    kinds = handler.type
    names = kinds.elts if isinstance(kinds, ast.Tuple) else [kinds]
    return any(isinstance(n, ast.Name) and n.id in ("ImportError", "ModuleNotFoundError")
               for n in names)


class _ImportCollector(ast.NodeVisitor):
    def __init__(self, path: Path) -> None:
        self.path = path
        self.optional = False           # inside the body of a try with an ImportError fallback
        self.found: List[Import] = []

    def visit_Try(self, node: ast.Try) -> None:  # noqa: N802 (ast.NodeVisitor's name)
        fallback = any(_catches_import_error(h) and _handler_is_fallback(h)
                       for h in node.handlers)
        outer, self.optional = self.optional, self.optional or fallback
        for stmt in node.body:
            self.visit(stmt)
        self.optional = outer
        for stmt in [*node.handlers, *node.orelse, *node.finalbody]:
            self.visit(stmt)

    def visit_Import(self, node: ast.Import) -> None:  # noqa: N802
        self.found += [Import(a.name, self.path, node.lineno, self.optional) for a in node.names]

    def visit_ImportFrom(self, node: ast.ImportFrom) -> None:  # noqa: N802
        if node.level or not node.module or node.module == "__future__":
            return                      # relative imports are the project's own
        # `from a import b`: b may be a submodule (resolved if it is) or a name in a.
        self.found += [Import(node.module if a.name == "*" else f"{node.module}.{a.name}",
                              self.path, node.lineno, self.optional) for a in node.names]


def imports_of(path: Path, source: Optional[str] = None) -> List[Import]:
    """Absolute imports of one file, anywhere in it. Raises SyntaxError."""
    text = source if source is not None else path.read_text(encoding="utf-8", errors="replace")
    collector = _ImportCollector(path)
    collector.visit(ast.parse(text, filename=str(path)))
    return collector.found


def project_names(root: Path, sources: Iterable[Path]) -> Set[str]:
    """Top-level module names that belong to the project: catkin package names (their
    generated message modules), Python packages and modules in the source tree."""
    names = set()
    for package_xml in root.glob("**/package.xml"):
        if "catkin_ws" in package_xml.relative_to(root).parts:
            continue
        match = re.search(r"<name>\s*([\w-]+)\s*</name>", package_xml.read_text())
        if match:
            names.add(match.group(1))
    for path in sources:
        if path.suffix == ".py":
            names.add(path.parent.name if path.name == "__init__.py" else path.stem)
    return names


def parse_ldd(text: str, files: Sequence[Path]) -> List[Link]:
    """ldd output for one or several files (several: each block opens with `file:`)."""
    links: List[Link] = []
    by_name = {str(f): f for f in files}
    current: Optional[Path] = files[0] if len(files) == 1 else None
    for raw in text.splitlines():
        line = raw.strip()
        if not raw.startswith(("\t", " ")) and line.endswith(":") and line[:-1] in by_name:
            current = by_name[line[:-1]]
            continue
        if current is None or not line or "=>" not in line and not line.startswith("/"):
            continue          # linux-vdso.so.1, "statically linked", "not a dynamic executable"
        if "=>" in line:
            soname, target = (part.strip() for part in line.split("=>", 1))
            target = re.sub(r"\s*\(0x[0-9a-f]+\)$", "", target)
            links.append(Link(soname, None if target == "not found" else target, current))
        else:
            path = re.sub(r"\s*\(0x[0-9a-f]+\)$", "", line)
            links.append(Link(os.path.basename(path), path, current))
    return links


def elf_files(directory: Path) -> List[Path]:
    found = []
    for dirpath, dirnames, filenames in os.walk(directory):
        dirnames.sort()
        for filename in sorted(filenames):
            path = Path(dirpath) / filename
            if path.is_symlink() or not path.is_file():
                continue
            with open(path, "rb") as stream:
                if stream.read(4) == b"\x7fELF":
                    found.append(path)
    return found


def linked_libraries(binaries: Sequence[Path]) -> List[Link]:
    links: List[Link] = []
    for start in range(0, len(binaries), LDD_CHUNK):
        chunk = list(binaries[start:start + LDD_CHUNK])
        run = subprocess.run(["ldd", *map(str, chunk)], capture_output=True, text=True,
                             check=False)
        links += parse_ldd(run.stdout, chunk)
    return links


# ----------------------------------------------------------------------------------------------
# What the set-up installs


@dataclass
class DebPackage:
    depends: List[List[str]] = field(default_factory=list)  # Pre-Depends + Depends, alternatives
    provides: List[str] = field(default_factory=list)
    base: bool = False                                      # Essential: yes or Priority: required


def parse_relations(text: str) -> List[List[str]]:
    """`a (>= 1), b:any | c` -> [["a"], ["b", "c"]] (versions, arch qualifiers dropped)."""
    groups = []
    for group in text.split(","):
        names = [re.sub(r"\(.*?\)|\[.*?\]|<.*?>", "", alt).strip().split(":")[0]
                 for alt in group.split("|")]
        names = [n for n in names if n]
        if names:
            groups.append(names)
    return groups


STATUS_FORMAT = ("${Package}\t${db:Status-Abbrev}\t${Essential}\t${Priority}\t${Pre-Depends}\t"
                 "${Depends}\t${Provides}\n")


def parse_status(text: str) -> Dict[str, DebPackage]:
    """dpkg-query -W -f=STATUS_FORMAT output -> the installed packages (status `?i`)."""
    installed: Dict[str, DebPackage] = {}
    for line in text.splitlines():
        name, status, essential, priority, pre, dep, provides = line.split("\t")
        if status[1:2] != "i":
            continue                     # not installed, or only its config files left
        package = installed.setdefault(name, DebPackage())   # one line per architecture
        package.depends += parse_relations(pre) + parse_relations(dep)
        package.provides += [group[0] for group in parse_relations(provides)]
        package.base = package.base or essential == "yes" or priority == "required"
    return installed


class Debian:
    """The machine's dpkg database and apt index (one dpkg-query call, cached dpkg -S)."""

    def __init__(self) -> None:
        self._owners: Dict[str, Set[str]] = {}
        self._installed: Optional[Dict[str, DebPackage]] = None

    def installed(self) -> Dict[str, DebPackage]:
        if self._installed is None:
            self._installed = parse_status(subprocess.run(
                ["dpkg-query", "-W", f"-f={STATUS_FORMAT}"],
                capture_output=True, text=True, check=True).stdout)
        return self._installed

    def owners(self, paths: Iterable[str]) -> Dict[str, Set[str]]:
        """Packages owning each path (dpkg -S, one call for all paths not asked before)."""
        paths = list(paths)
        wanted = sorted({p for p in paths if p not in self._owners})
        if wanted:
            for path in wanted:
                self._owners[path] = set()
            out = subprocess.run(["dpkg-query", "-S", *wanted], capture_output=True, text=True,
                                 check=False).stdout
            for line in out.splitlines():
                if line.startswith("diversion by") or ": " not in line:
                    continue
                packages, path = line.split(": ", 1)
                if path in self._owners:
                    self._owners[path].update(p.strip().split(":")[0]
                                              for p in packages.split(","))
        return {p: self._owners.get(p, set()) for p in paths}

    def known(self, name: str) -> bool:
        """Is `name` a package in the apt index (installable)?"""
        return subprocess.run(["apt-cache", "show", "--no-all-versions", name],
                              capture_output=True, check=False).returncode == 0


def listed_packages(apt_list: Path) -> List[str]:
    """The lines as the Makefile's `apt` target reads them: one name a line, `#` lines skipped."""
    lines = (line.strip() for line in apt_list.read_text().splitlines())
    return [line for line in lines if line and not line.startswith("#")]


def closure(listed: Iterable[str], installed: Mapping[str, DebPackage]) -> Set[str]:
    """Packages that installing `listed` (and the base system) puts on a machine: Depends and
    Pre-Depends, recursively, through the installed packages; for alternatives, the first
    installed one (a virtual name: its installed providers)."""
    providers: Dict[str, List[str]] = {}
    for name, package in installed.items():
        for virtual in package.provides:
            providers.setdefault(virtual, []).append(name)
    todo = [n for n in listed if n in installed] + [n for n, p in installed.items() if p.base]
    seen: Set[str] = set()
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        for group in installed[name].depends:
            for alternative in group:
                chosen = [alternative] if alternative in installed else providers.get(alternative)
                if chosen:
                    todo += chosen
                    break
    return seen


def pinned_distributions(requirements: Path) -> Set[str]:
    names = set()
    for line in requirements.read_text().splitlines():
        match = re.match(r"\s*([A-Za-z0-9][A-Za-z0-9._-]*)", line.split("#", 1)[0])
        if match:
            names.add(normalize_distribution(match.group(1)))
    return names


def normalize_distribution(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def usrmerge_variants(path: str) -> List[str]:
    """dpkg records /lib/x/libc.so.6 or /usr/lib/x/libfoo.so: ask for both spellings."""
    variants = {path, os.path.realpath(path)}
    for p in list(variants):
        for short in ("/lib", "/lib64", "/bin", "/sbin"):
            if p.startswith(short + "/"):
                variants.add("/usr" + p)
            elif p.startswith("/usr" + short + "/"):
                variants.add(p[len("/usr"):])
    return sorted(variants)


# ----------------------------------------------------------------------------------------------
# Locating modules


@dataclass(frozen=True)
class Located:
    kind: str            # "builtin", "file", "missing"
    path: Optional[str] = None
    name: str = ""       # the deepest module found (e.g. "matplotlib.pyplot")


def locate(module: str, local_dir: Path, search_path: Optional[List[str]] = None) -> Located:
    """Where `module` would be imported from, without executing any module: the top-level name
    with importlib (after the importing file's own directory, as `python file` / pytest put it
    on sys.path), deeper names over the parent package's directories only."""
    parts = module.split(".")
    top = parts[0]
    if top in sys.builtin_module_names or importlib.machinery.FrozenImporter.find_spec(top):
        return Located("builtin", name=top)
    spec = importlib.machinery.PathFinder.find_spec(top, [str(local_dir)])
    if spec is None:
        try:
            spec = (importlib.util.find_spec(top) if search_path is None
                    else importlib.machinery.PathFinder.find_spec(top, search_path))
        except (ImportError, ValueError):
            spec = None
    if spec is None:
        return Located("missing", name=top)
    best = Located("file", spec.origin, top) if spec.has_location else None
    name = top
    for part in parts[1:]:
        if not spec.submodule_search_locations:
            break
        sub = importlib.machinery.PathFinder.find_spec(part, list(spec.submodule_search_locations))
        if sub is None:
            break                            # a name defined in the package, not a submodule
        spec, name = sub, f"{name}.{part}"
        if sub.has_location:
            best = Located("file", sub.origin, name)
    if best is None:                         # a namespace package with no file of its own
        locations = list(spec.submodule_search_locations or [])
        return Located("file", locations[0] if locations else None, name)
    return best


# ----------------------------------------------------------------------------------------------
# The check


@dataclass(frozen=True)
class Finding:
    what: str            # "python module diagnostic_msgs" / "shared library libfoo.so.1"
    users: Tuple[str, ...]  # "tests/test/x_check:12", ...
    problem: str         # "comes from python3-diagnostic-msgs, which apt-packages.txt does not ..."
    fix: str

    def line(self) -> str:
        more = f" and {len(self.users) - 1} more" if len(self.users) > 1 else ""
        return f"{self.what} (used by {self.users[0]}{more}) {self.problem}: {self.fix}"


@dataclass
class Setup:
    root: Path
    listed: List[str]
    installed_by_setup: Set[str]
    pinned: Set[str]
    venv: Path
    debian: Debian

    @classmethod
    def of(cls, root: Path, debian: Optional[Debian] = None,
           apt_list: Optional[Path] = None) -> "Setup":
        debian = debian or Debian()
        listed = listed_packages(apt_list or root / "apt-packages.txt")
        return cls(root, listed, closure(listed, debian.installed()),
                   pinned_distributions(root / "requirements.txt"), root / ".venv", debian)

    def not_installed(self) -> List[str]:
        installed = self.debian.installed()
        return [name for name in self.listed if name not in installed]


def _rel(path: Path, root: Path) -> str:
    try:
        return str(path.relative_to(root))
    except ValueError:
        return str(path)


def _under(path: str, directory: Path) -> bool:
    return os.path.abspath(path).startswith(str(directory) + os.sep)


def _stdlib_dirs() -> List[Path]:
    paths = sysconfig.get_paths()
    return [Path(paths[k]) for k in ("stdlib", "platstdlib")]


def _deb_verdict(setup: Setup, owners: Set[str]) -> Optional[Tuple[str, str]]:
    """None if one of the owners is installed by the set-up, else (problem, fix)."""
    if owners & setup.installed_by_setup:
        return None
    choice = sorted(owners)[0]
    return (f"comes from the Debian package {choice}, which apt-packages.txt neither lists nor "
            f"pulls in as a dependency", f"add {choice} to apt-packages.txt")


def check_imports(setup: Setup, imports: Sequence[Import], project: Set[str],
                  search_path: Optional[List[str]] = None,
                  distributions: Optional[Mapping[str, List[str]]] = None) -> List[Finding]:
    root = setup.root
    if distributions is None:
        distributions = importlib.metadata.packages_distributions()
    stdlib = _stdlib_dirs()
    located: Dict[Tuple[str, Path], Located] = {}
    for imp in imports:
        key = (imp.module, imp.file.parent)
        if key not in located:
            located[key] = locate(imp.module, imp.file.parent, search_path)
    files = [loc.path for loc in located.values()
             if loc.kind == "file" and loc.path and not _under(loc.path, root)]
    owners = setup.debian.owners(v for p in files for v in usrmerge_variants(p))
    problems: Dict[Tuple[str, str, str], List[str]] = {}
    missing: Dict[str, Tuple[str, str]] = {}
    for imp in imports:
        loc = located[(imp.module, imp.file.parent)]
        top = imp.module.split(".")[0]
        verdict: Optional[Tuple[str, str]] = None
        if loc.kind == "builtin":
            continue
        if loc.kind == "missing":
            if top in project or imp.optional:
                continue
            if top not in missing:
                missing[top] = _missing_module(setup, top)
            verdict = missing[top]
        elif loc.path is None or (_under(loc.path, root) and not _under(loc.path, setup.venv)):
            continue                                        # the project's own
        elif _under(loc.path, setup.venv):
            dists = distributions.get(top, [])
            if not any(normalize_distribution(d) in setup.pinned | VENV_BOOTSTRAP
                       for d in dists):
                dist = dists[0] if dists else top
                verdict = (f"is installed in .venv by pip ({dist}) but requirements.txt does "
                           "not pin it", f"add {dist}=={_version(dist)} to requirements.txt")
        else:
            own = set().union(*(owners[v] for v in usrmerge_variants(loc.path)))
            if own:
                verdict = _deb_verdict(setup, own)
            elif not any(_under(loc.path, d) for d in stdlib) or "-packages" in loc.path:
                verdict = (f"is {loc.path}, which no Debian package, requirements.txt or the "
                           "project provides (installed by hand?)",
                           "install it through apt-packages.txt or requirements.txt")
        if verdict and not imp.optional:
            what = f"python module {loc.name or top}"
            users = problems.setdefault((what, *verdict), [])
            user = f"{_rel(imp.file, root)}:{imp.line}"
            if user not in users:
                users.append(user)
    return [Finding(what, tuple(users), problem, fix)
            for (what, problem, fix), users in sorted(problems.items())]


def _version(dist: str) -> str:
    try:
        return importlib.metadata.version(dist)
    except importlib.metadata.PackageNotFoundError:
        return "VERSION"


def _missing_module(setup: Setup, top: str) -> Tuple[str, str]:
    if normalize_distribution(top) in setup.pinned:
        return ("is not installed although requirements.txt pins it", "run make setup")
    guess = "python3-" + top.lower().replace("_", "-")
    if guess in setup.listed:
        return (f"is not installed although apt-packages.txt lists {guess}",
                "run make setup")
    if setup.debian.known(guess):
        return (f"is not installed on this machine; the Debian package {guess} provides it",
                f"add {guess} to apt-packages.txt")
    return ("is not installed on this machine",
            f"find its Debian package (`apt-file search /{top}/`) and add it to apt-packages.txt,"
            " or pin it in requirements.txt")


def check_links(setup: Setup, links: Sequence[Link]) -> List[Finding]:
    root = setup.root
    paths = [link.path for link in links if link.path and not _under(link.path, root)]
    owners = setup.debian.owners(v for p in paths for v in usrmerge_variants(p))
    problems: Dict[Tuple[str, str, str], List[str]] = {}
    for link in links:
        verdict = None
        if link.path is None:
            verdict = ("is not found on this machine",
                       f"find its Debian package (`apt-file search {link.soname}`) and add it to "
                       "apt-packages.txt")
        elif not _under(link.path, root):
            own = set().union(*(owners[v] for v in usrmerge_variants(link.path)))
            verdict = (_deb_verdict(setup, own) if own else
                       (f"is {link.path}, which no Debian package provides (installed by hand?)",
                        "install it through a package in apt-packages.txt"))
        if verdict:
            user = _rel(link.file, root)
            users = problems.setdefault((f"shared library {link.soname}", *verdict), [])
            if user not in users:
                users.append(user)
    return [Finding(what, tuple(users), problem, fix)
            for (what, problem, fix), users in sorted(problems.items())]


def setup_findings(setup: Setup) -> List[Finding]:
    """Packages that apt-packages.txt lists but this machine lacks: nothing else can be judged
    for them (their dependencies are unknown to dpkg)."""
    malformed = [Finding(f"line '{name}'", ("apt-packages.txt",),
                         "is not one Debian package name (the Makefile reads the whole line)",
                         "put one name a line and comments on lines of their own")
                 for name in setup.listed if not PACKAGE_NAME.fullmatch(name)]
    return malformed + [Finding(f"Debian package {name}", ("apt-packages.txt",),
                                "is listed but not installed", "run make setup")
                        for name in setup.not_installed() if PACKAGE_NAME.fullmatch(name)]


def python_findings(setup: Setup) -> Tuple[List[Finding], int, int]:
    """Findings, number of files read, number of imports checked."""
    sources = python_sources(setup.root)
    imports: List[Import] = []
    findings: List[Finding] = []
    for path in sources:
        try:
            imports += imports_of(path)
        except SyntaxError as err:
            findings.append(Finding(f"python file {_rel(path, setup.root)}",
                                    (f"{_rel(path, setup.root)}:{err.lineno}",),
                                    f"does not parse ({err.msg})", "fix the syntax"))
    project = project_names(setup.root, sources)
    return findings + check_imports(setup, imports, project), len(sources), len(imports)


def library_findings(setup: Setup) -> Tuple[List[Finding], int, int]:
    """Findings, number of binaries read, number of links checked."""
    binaries = elf_files(setup.root / "catkin_ws" / "devel" / "lib")
    links = linked_libraries(binaries)
    return check_links(setup, links), len(binaries), len(links)


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--root", type=Path, default=Path(__file__).resolve().parents[2],
                        help="repository root (default: this file's repository)")
    parser.add_argument("--apt-packages", type=Path, metavar="FILE",
                        help="package list to judge (default: ROOT/apt-packages.txt)")
    args = parser.parse_args(argv)
    try:
        setup = Setup.of(args.root.resolve(), apt_list=args.apt_packages)
    except OSError as err:             # no apt-packages.txt / requirements.txt, no dpkg-query
        print(f"setup check: {err.filename}: {err.strerror}; run it in the repository "
              "(--root) on a Debian system", file=sys.stderr)
        return 2
    findings = setup_findings(setup)
    py, n_files, n_imports = python_findings(setup)
    libs, n_binaries, n_links = library_findings(setup)
    for finding in findings + py + libs:
        print(finding.line())
    print(f"setup check: {n_imports} imports in {n_files} Python files, {n_links} links of "
          f"{n_binaries} binaries; {len(setup.installed_by_setup)} Debian packages installed by "
          f"the set-up; {len(findings + py + libs)} problem(s)")
    return 1 if findings or py or libs else 0


if __name__ == "__main__":
    sys.exit(main())
