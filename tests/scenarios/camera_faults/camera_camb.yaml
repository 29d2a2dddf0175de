# camb's mock overhead camera: 1.5 m above the centre of its 3x2 workspace, looking down.
camera_pose:     [3.75, 0.5, 1.5, 0.0, 1.5708, 1.5708]
camera_info_url: package://factory_config/perception/overhead_camera_640x480.yaml
