"""The machines file of `factory.launch machines:=FILE`: which computer runs each team's nodes
(planner, executor, perception, the drivers of its robots) and the mediator's. Turned into
roslaunch `<machine>` tags by `factory_bringup.factory_launch`; a team that is not listed runs
where roslaunch runs.

    team1:    {host: 192.168.1.11, user: lab, env-loader: /home/lab/cogfactory/env.sh}
    mediator: {host: 192.168.1.10, user: lab, env-loader: /home/lab/cogfactory/env.sh}

Keys of an entry are roslaunch's `<machine>` attributes: `host` (its `address`, required),
`user`, `env-loader` (required unless the host is this computer), `ssh-port` and `timeout`
[s]. ROS-free; every refusal is one line `FILE: KEY: what is wrong; how to fix it`.
"""
from __future__ import annotations

import ipaddress
import re
from dataclasses import dataclass
from typing import Any, Dict, Iterable, Optional

import yaml

MEDIATOR = "mediator"
KEYS = ("host", "user", "env-loader", "ssh-port", "timeout")
LOCAL_HOSTS = ("localhost", "localhost.localdomain", "ip6-localhost")
HOST_RE = re.compile(r"^[A-Za-z0-9]([A-Za-z0-9.-]*[A-Za-z0-9])?$")
USER_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_.-]*$")


class MachinesError(Exception):
    """A machines file that cannot be used (one line for the operator)."""


@dataclass(frozen=True)
class Machine:
    """One roslaunch `<machine>`: named after the team (or `mediator`) it hosts."""
    name: str
    host: str
    user: str = ""                  # empty: the ssh default (the operator's user)
    env_loader: str = ""            # empty only for this computer
    ssh_port: int = 22
    timeout: Optional[float] = None  # [s] roslaunch's wait for the remote side; None: default

    @property
    def local(self) -> bool:
        return is_local_host(self.host)


def is_local_host(host: str) -> bool:
    """True for the loopback names and addresses (roslaunch starts those without ssh)."""
    if host.lower() in LOCAL_HOSTS:
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def load_machines(path: str, teams: Iterable[str]) -> Dict[str, Machine]:
    """The machines of a file by team name (and `mediator`); raises MachinesError."""
    try:
        with open(path, encoding="utf-8") as stream:
            text = stream.read()
    except OSError as err:
        raise MachinesError(f"{path}: cannot read the machines file ({err.strerror}); "
                            "check the path given as machines:=") from None
    return parse_machines(text, teams, path)


def parse_machines(text: str, teams: Iterable[str], source: str = "<machines>"
                   ) -> Dict[str, Machine]:
    teams = list(teams)
    try:
        document = yaml.safe_load(text)
    except yaml.YAMLError as err:
        where = getattr(err, "problem_mark", None)
        line = f" at line {where.line + 1}" if where is not None else ""
        raise MachinesError(f"{source}: not valid YAML{line} "
                            f"({getattr(err, 'problem', None) or 'syntax error'})") from None
    if document is None:
        return {}
    if not isinstance(document, dict):
        raise MachinesError(f"{source}: expected a mapping of team (or {MEDIATOR}) to "
                            f"{{host, user, env-loader}}, found {_kind(document)}")
    allowed = teams + [MEDIATOR]
    machines: Dict[str, Machine] = {}
    for key, entry in document.items():
        if key not in allowed:
            raise MachinesError(f"{source}: {key}: unknown team; the scenario's teams are "
                                f"{', '.join(teams)} (or {MEDIATOR} for the mediator)")
        machines[key] = _machine(source, key, entry)
    return machines


def _machine(source: str, name: str, entry: Any) -> Machine:
    where = f"{source}: {name}"
    if not isinstance(entry, dict):
        raise MachinesError(f"{where}: expected {{host: ADDRESS, user: NAME, env-loader: "
                            f"FILE}}, found {_kind(entry)}")
    unknown = sorted(set(map(str, entry)) - set(KEYS))
    if unknown:
        raise MachinesError(f"{where}: unknown key {unknown[0]}; an entry takes "
                            f"{', '.join(KEYS)}")
    host = entry.get("host")
    if host is None:
        raise MachinesError(f"{where}: no host; give host: ADDRESS (a name or IP address "
                            "this computer reaches by ssh)")
    if not isinstance(host, str) or not _valid_host(host):
        raise MachinesError(f"{where}.host: {host!r} is not a host name or IP address")
    user = entry.get("user", "")
    if not isinstance(user, str) or (user and not USER_RE.match(user)):
        raise MachinesError(f"{where}.user: {user!r} is not a user name")
    env_loader = entry.get("env-loader", "")
    if not isinstance(env_loader, str) or (env_loader and not env_loader.startswith("/")):
        raise MachinesError(f"{where}.env-loader: {env_loader!r} is not an absolute path; "
                            "give the script on that computer that sets up ROS and runs its "
                            "arguments (e.g. its checkout's catkin_ws/devel/env.sh)")
    if not env_loader and not is_local_host(host):
        raise MachinesError(f"{where}: no env-loader for remote host {host}; give env-loader: "
                            "the script on that computer that sets up ROS (e.g. its "
                            "checkout's catkin_ws/devel/env.sh, see docs/operator.md)")
    port = entry.get("ssh-port", 22)
    if isinstance(port, bool) or not isinstance(port, int) or not 1 <= port <= 65535:
        raise MachinesError(f"{where}.ssh-port: {port!r} is not a port number (1..65535)")
    timeout = entry.get("timeout")
    if timeout is not None and (isinstance(timeout, bool) or not isinstance(timeout, (int, float))
                                or timeout <= 0):
        raise MachinesError(f"{where}.timeout: {timeout!r} is not a number of seconds > 0")
    return Machine(name=name, host=host, user=user, env_loader=env_loader, ssh_port=port,
                   timeout=float(timeout) if timeout is not None else None)


def _valid_host(host: str) -> bool:
    try:
        ipaddress.ip_address(host)
        return True
    except ValueError:
        return bool(HOST_RE.match(host)) and len(host) <= 253


def _kind(value: Any) -> str:
    if isinstance(value, list):
        return "a list"
    if isinstance(value, str):
        return f"the text {value!r}"
    return f"{type(value).__name__} {value!r}"
