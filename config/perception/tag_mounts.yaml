# Where a robot's AprilTag sits, by the robot's `hardware:` in the scenario. factory.launch
# (generate_launch) writes each run's tag list, tags.yaml in its launch directory, from the
# scenario: one entry per robot with its `tag:` id, its name and the mount of its hardware kind
# below. ar_localization and the mock overhead cameras read that list, so a scenario may use any
# tag36h11 id without an edit here or in tags.yaml (which stays the list for tools run by hand).
#
#   tag_mounts:
#     KIND: {size: EDGE, offset: [X, Y, Z, YAW]}
#
#   KIND    youbot | nxt | mock (every kind needs an entry)
#   size    [m] edge of the black square, the part libapriltag detects; 0 < size < 2
#   offset  [m, m, m, rad] the tag's centre in <robot>/base_link, lying face up, and the yaw of
#           its x axis (towards the printed tag's right edge) from base_link's x axis
#
# Below: the shipped robots' 12 cm tags on their top plates, 12 cm above the floor, centred, the
# printed tag's right edge towards the robot's front (as in tags.yaml).
tag_mounts:
  youbot: {size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  nxt:    {size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  mock:   {size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
