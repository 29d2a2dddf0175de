# ROS camera calibration (camera_calibration's format, read by camera_info_manager) of the
# mock overhead camera: 640x480, f = 500 px (77 deg horizontal field of view), no distortion.
# A real camera gets its own file from `rosrun camera_calibration cameracalibrator.py`.
image_width: 640
image_height: 480
camera_name: overhead_camera
camera_matrix:
  rows: 3
  cols: 3
  data: [500.0, 0.0, 319.5, 0.0, 500.0, 239.5, 0.0, 0.0, 1.0]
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
  data: [500.0, 0.0, 319.5, 0.0, 0.0, 500.0, 239.5, 0.0, 0.0, 0.0, 1.0, 0.0]
