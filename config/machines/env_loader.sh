#!/bin/sh
# env-loader of a factory computer (roslaunch <machine env-loader=...>, docs/operator.md
# section 3). roslaunch on the operator's computer runs `env_loader.sh roslaunch -c ...` here
# over ssh; this sets up ROS and the workspace of this computer, names it on the factory
# network and runs its arguments. Copy it to the path the machines file gives, set the two
# values below, chmod +x it.
COGFACTORY=${COGFACTORY:-$HOME/cogfactory}            # this computer's checkout (make build done)
OPERATOR=${OPERATOR:-192.168.10.10}                   # the operator's computer (the ROS master)

export ROS_MASTER_URI=${ROS_MASTER_URI:-http://$OPERATOR:11311}
# this computer's own address on the factory network (the first one; set it if there are several)
export ROS_IP=${ROS_IP:-$(hostname -I | awk '{print $1}')}
. "$COGFACTORY/catkin_ws/devel/setup.sh"
exec "$@"
