# mock_kinect params (private namespace of the node). The mounting (~kinect_pose) and the
# intrinsics (~camera_info) come from the calibration files the launch file loads.
rate:                   10.0     # [Hz] frames per second, 1..30; default 10
seed:                   1        # noise and dropout seed (tests are deterministic); default 1
depth_noise:            2.85e-3  # sigma = depth_noise * z^2 [m] (Kinect v1); default 2.85e-3
dropout:                0.005    # share of pixels without depth at random; default 0.005
fields:                 xyz      # xyz | xyzrgb (a registered cloud's layout); default xyz
static_obstacle_height: 0.25     # [m] the scenario's obstacles as blocks of this height; default 0.25
obstacle_height:        0.20     # [m] add_obstacle by cell without a height; default 0.20
obstacle_inset:         0.05     # [m] cell blocks keep this far from the cell's edges; default 0.05
robot_height:           0.35     # [m] robots are vertical cylinders of their type's radius; default 0.35
discover_robots:        true     # also render robots of other teams that publish ground_truth; default true
pose_error:             [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]   # true mounting minus calibration; default zeros
