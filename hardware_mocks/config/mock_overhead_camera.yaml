# mock_overhead_camera params (private namespace of the node). The calibration
# (camera_info_url) and the pose (camera_pose) come from the team's camera YAML, the tag sizes
# and mounts from tags_file, the robots it may see from robot_tags.
rate:                10.0      # [Hz] image_raw + camera_info; default 10
family:              tag36h11  # tag family drawn (match ar_localization's); default tag36h11
blur_sigma:          0.7       # [px] optics; default 0.7
noise_sigma:         2.0       # [grey levels] sensor noise; default 2.0
lighting_amplitude:  0.15      # relative swing of the light level and its gradient; default 0.15
lighting_period:     30.0      # [s] default 30
occluder:            false     # an arm sweeping across the view; default false
occluder_period:     20.0      # [s] per sweep; default 20
body_size:           0.3       # [m] robot footprint drawn under the tag; default 0.3
truth_timeout:       1.0       # [s] a robot without fresher ground truth is not drawn; default 1.0
seed:                1         # floor texture and noise; default 1
camera_name:         overhead_camera   # must match the calibration's camera_name; default overhead_camera
# Fault injection
publish_camera_info: true      # false: images without camera_info; default true
corrupt_every:       0         # every Nth image has a broken step; 0 = never; default 0
