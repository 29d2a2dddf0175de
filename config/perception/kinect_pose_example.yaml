# Where one team's Kinect is mounted: the pose of <team>/kinect_link (x forward, y left, z up)
# in <team>/workspace, measured on the floor (docs/perception.md, "Calibrating the Kinect").
#   kinect_pose: [x, y, z, roll, pitch, yaw]   metres and radians, R = Rz(yaw) Ry(pitch) Rx(roll)
# mock_kinect / kinect_node publish it as the static tf <team>/workspace -> <team>/kinect_link.
# This one suits a 5 x 3 grid of 0.5 m (team1 of the toy factory): 0.4 m south of the grid,
# centred, 2.2 m up, looking north (yaw 90 deg) and 62.4 deg down. It is also where mock_kinect
# mounts itself over such a grid when it is given no pose.
kinect_pose: [1.25, -0.4, 2.2, 0.0, 1.089, 1.5708]
