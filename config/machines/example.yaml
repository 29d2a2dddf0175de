# Machines file for factory.launch machines:=FILE (docs/operator.md, section 3): the computer
# that runs each team's nodes (workspace publisher, planner, markers, executor, perception and
# the drivers and mocks of its robots) and the mediator's. Keys are team names of the scenario
# and `mediator`; a team not listed runs where roslaunch runs. Values are roslaunch <machine>
# attributes:
#   host        required: a name or an IP address this computer reaches by ssh (keys, no password)
#   env-loader  required unless host is this computer: the script on that computer that sets up
#               ROS and the workspace, then runs its arguments (config/machines/env_loader.sh)
#   user        optional: ssh user (default: the operator's)
#   ssh-port    optional: default 22
#   timeout     optional: [s] roslaunch's wait for the remote side (default: roslaunch's, 10)
# This example is for the toy factory (teams team1, team2).
team1:    {host: 192.168.10.11, user: lab, env-loader: /home/lab/cogfactory/env_loader.sh}
team2:    {host: 192.168.10.12, user: lab, env-loader: /home/lab/cogfactory/env_loader.sh}
mediator: {host: 192.168.10.10, user: lab, env-loader: /home/lab/cogfactory/env_loader.sh}
