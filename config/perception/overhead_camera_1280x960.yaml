# ROS camera calibration (camera_calibration's format, read by camera_info_manager) of the
# mock overhead camera over larger floors: 1280x960, f = 1000 px (the 640x480 one at twice
# the resolution: the same 77 deg field of view), no distortion. generate_launch places it where
# the 640x480 one would show the tags smaller than MIN_TAG_PX.
# A real camera gets its own file from `rosrun camera_calibration cameracalibrator.py`.
image_width: 1280
image_height: 960
camera_name: overhead_camera
camera_matrix:
  rows: 3
  cols: 3
  data: [1000.0, 0.0, 639.5, 0.0, 1000.0, 479.5, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.0, 0.0, 0.0, 0.0, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [1000.0, 0.0, 639.5, 0.0, 0.0, 1000.0, 479.5, 0.0, 0.0, 0.0, 1.0, 0.0]
