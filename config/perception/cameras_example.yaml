# Overhead cameras of a real floor, one entry per team (factory.launch cameras:=FILE). Each
# entry is loaded into that team's camera driver (camera_node) and ar_localization.
#
#   <team>:
#     camera_pose:     [X, Y, Z, ROLL, PITCH, YAW]   # map -> <team>/overhead_camera
#     camera_info_url: URL                           # intrinsics (camera_calibration's YAML)
#     device:          "0"                           # camera_node: index, /dev/videoN, file or URL
#     width:           640                           # optional, camera_node: [px]
#     height:          480
#     fps:             15.0                          # optional, camera_node: [Hz]
#
# camera_pose is the REP 103 camera body frame (x along the optical axis, y left, z up) in map,
# [m, m, m, rad, rad, rad], R = Rz(yaw) Ry(pitch) Rx(roll): looking straight down with the
# image's top towards the workspace's +y is pitch pi/2, yaw = workspace yaw + pi/2. Measure it
# with `rosrun factory_perception calibrate_camera` (docs/perception.md) and paste its line.
team1:
  camera_pose:     [1.25, 0.75, 2.49, 0.0, 1.5708, 1.5708]
  camera_info_url: file:///etc/cogfactory/team1_camera.yaml
  device:          "/dev/video0"
team2:
  camera_pose:     [5.25, 0.75, 2.49, 0.0, 1.5708, 1.5708]
  camera_info_url: file:///etc/cogfactory/team2_camera.yaml
  device:          "/dev/video0"
