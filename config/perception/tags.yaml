# AprilTags on the factory's robots, in the style of apriltag_ros's tags.yaml. Which robot
# carries which tag is the scenario's `tag:` of that robot; this list says how big each tag is
# and where it sits on the robot. Used by ar_localization and mock_overhead_camera.
#
#   standalone_tags:
#     - {id: ID, size: EDGE, name: NAME, offset: [X, Y, Z, YAW]}
#
#   id      tag id in the family (tag36h11: 0..586)
#   size    [m] edge of the black square, the part libapriltag detects (not the white margin)
#   name    optional: the robot carrying it; if given it must match the scenario
#   offset  [m, m, m, rad] the tag's centre in <robot>/base_link, lying face up, and the yaw of
#           its x axis (towards the printed tag's right edge) from base_link's x axis
#
# Below: 12 cm tags on the robots' top plates, 12 cm above the floor, centred, the printed
# tag's right edge towards the robot's front.
standalone_tags:
  - {id: 0,  size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 1,  size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 2,  size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 3,  size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 4,  size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 5,  size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 6,  size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 7,  size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 8,  size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 9,  size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 10, size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 11, size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 12, size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 13, size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 14, size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 15, size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 16, size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 17, size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 18, size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 19, size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 20, size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 21, size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 22, size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 23, size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 24, size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 25, size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 26, size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 27, size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 28, size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 29, size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 30, size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
  - {id: 31, size: 0.12, offset: [0.0, 0.0, 0.12, 0.0]}
