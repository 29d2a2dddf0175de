%YAML 1.1
# An empty rosdistro index for the offline rosdep database of `make lint`: the ROS packages
# are found installed under /usr/share (Debian's ROS), so no distribution file is needed.
---
distributions: {}
type: index
version: 4
