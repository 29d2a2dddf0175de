"""factory_bringup.machines: machines files (team or mediator -> computer), each refusal one
line naming the file, the key and a fix (no roscore)."""
import os

import pytest
import rospkg

from factory_bringup.machines import Machine, MachinesError, is_local_host, load_machines, \
    parse_machines
from factory_planning.scenario import load_scenario

TEAMS = ["team1", "team2"]
GOOD = """
team1: {host: 192.168.1.11, user: lab, env-loader: /home/lab/cf/catkin_ws/devel/env.sh}
team2: {host: cell-2.lab, env-loader: /opt/cf/env.sh, ssh-port: 2222, timeout: 20}
mediator: {host: localhost}
"""


def test_a_good_file_gives_one_machine_per_entry():
    machines = parse_machines(GOOD, TEAMS, "m.yaml")
    assert machines == {
        "team1": Machine("team1", "192.168.1.11", "lab", "/home/lab/cf/catkin_ws/devel/env.sh"),
        "team2": Machine("team2", "cell-2.lab", "", "/opt/cf/env.sh", 2222, 20.0),
        "mediator": Machine("mediator", "localhost")}
    assert machines["mediator"].local and not machines["team1"].local


def test_an_empty_file_places_nothing():
    assert parse_machines("", TEAMS) == {}
    assert parse_machines("# all local\n", TEAMS) == {}


@pytest.mark.parametrize("text, message", [
    ("team9: {host: a}", "m.yaml: team9: unknown team; the scenario's teams are team1, team2 "
                         "(or mediator for the mediator)"),
    ("team1: {user: lab}", "m.yaml: team1: no host; give host: ADDRESS"),
    ("team1: {host: 10.0.0.2}", "m.yaml: team1: no env-loader for remote host 10.0.0.2; give "
                                "env-loader:"),
    ("team1: {host: 'bad host'}", "m.yaml: team1.host: 'bad host' is not a host name or IP"),
    ("team1: {host: h, env-loader: env.sh}", "m.yaml: team1.env-loader: 'env.sh' is not an "
                                             "absolute path"),
    ("team1: {host: h, env-loader: /e, ssh-port: 0}", "m.yaml: team1.ssh-port: 0 is not a port"),
    ("team1: {host: h, env-loader: /e, timeout: -1}", "m.yaml: team1.timeout: -1 is not a number"),
    ("team1: {host: h, env-loader: /e, password: x}", "m.yaml: team1: unknown key password; an "
                                                      "entry takes host, user, env-loader"),
    ("team1: {host: h, env-loader: /e, user: 'a b'}", "m.yaml: team1.user: 'a b' is not a user"),
    ("team1: h", "m.yaml: team1: expected {host: ADDRESS, user: NAME, env-loader: FILE}, found "
                 "the text 'h'"),
    ("[team1, team2]", "m.yaml: expected a mapping of team (or mediator)"),
    ("team1: {host: [", "m.yaml: not valid YAML at line 1"),
])
def test_a_bad_file_is_refused_with_one_line(text, message):
    with pytest.raises(MachinesError) as info:
        parse_machines(text, TEAMS, "m.yaml")
    assert str(info.value).startswith(message)
    assert "\n" not in str(info.value)


def test_a_missing_file_names_the_argument(tmp_path):
    with pytest.raises(MachinesError, match=r"cannot read the machines file \(No such file"
                                            r".*machines:="):
        load_machines(str(tmp_path / "none.yaml"), TEAMS)


@pytest.mark.parametrize("host, local", [("localhost", True), ("127.0.0.1", True),
                                         ("::1", True), ("192.168.1.2", False),
                                         ("cell-1", False)])
def test_local_hosts(host, local):
    assert is_local_host(host) is local


def test_the_shipped_example_fits_the_toy_factory():
    root = rospkg.RosPack().get_path("factory_config")
    teams = load_scenario(os.path.join(root, "scenarios", "toy_factory.yaml")).team_names
    machines = load_machines(os.path.join(root, "machines", "example.yaml"), teams)
    assert set(machines) == set(teams) | {"mediator"}
    assert all(m.env_loader.endswith("env_loader.sh") for m in machines.values())
