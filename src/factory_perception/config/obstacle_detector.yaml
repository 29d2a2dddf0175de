# obstacle_detector params (private namespace of <team>/obstacle_detector); docs/perception.md.
# The cloud
cloud_width:             640      # expected organised size (Kinect v1); 0 accepts any; default 640
cloud_height:            480      # default 480
min_valid_fraction:      0.02     # fewer finite points than this share: frame rejected; default 0.02
cloud_timeout:           2.0      # [s] no cloud for this long: diagnostics ERROR, warning; default 2.0
tf_timeout:              0.1      # [s] wait for tf workspace <- camera at the cloud's stamp; default 0.1
# Height band (workspace frame, floor z = 0)
min_height:              0.015    # [m] at or above: obstacle; catches 3 cm objects; default 0.015
depth_noise:             2.85e-3  # [1/m] depth sigma = depth_noise * z^2 (Kinect v1); default 2.85e-3
depth_quantisation:      2.87e-3  # [1/m] depth terraces depth_quantisation * z^2 apart (Kinect v1: 1/8 px disparity); 0 = none; default 2.87e-3
noise_sigmas:            3.0      # column threshold: this many sigma of its median height; default 3.0
max_height:              1.0      # [m] above: ignored (people, ceiling); default 1.0
floor_band:              0.05     # [m] points below -floor_band are dropped; default 0.05
# Evidence (see docs/perception.md)
column_size:             0.05     # [m] largest column edge; default 0.05
min_obstacle_area:       0.01     # [m^2] a solid part of min(this, cell^2/4) marks its cell; 0.0009 gives a false cell on the mock; default 0.0009
min_column_points:       3        # a column the floor would give fewer points is out of view; default 3
min_obstacle_height:     0.05     # [m] lowest object never reported free: where columns cannot see it, a cell without evidence stays unknown; 0 = off; default 0.05
min_column_fill:         0.3      # a column with less of its expected points is hidden; default 0.3
column_obstacle_ratio:   0.5      # band points / expected floor points of an obstacle column; default 0.5
min_visible_fraction:    0.25     # a cell seen less than this is unknown; default 0.25
edge_margin:             0.0      # [m] columns this near the grid's edge give no evidence; default 0.0
min_evidence:            0.02     # obstacle share of a cell's seen columns (0: area rule alone); default 0.02
min_obstacle_columns:    2        # and at least this many obstacle columns; default 2
# Hysteresis
frames_to_occupy:        3        # N frames with evidence before a cell is occupied; default 3
frames_to_free:          5        # M frames seen without evidence before it is free; default 5
# Robots
robot_pose_source:       tf       # tf | robot_poses | ground_truth | none; default tf
ground_truth_topic:      /{robot}/ground_truth   # for robot_pose_source ground_truth; default /{robot}/ground_truth
robot_margin:            0.05     # [m] added to each robot's footprint radius; default 0.05
robot_wait:              10.0     # [s] wait this long for every team robot's pose before mapping; default 10.0
robot_pose_timeout:      2.0      # [s] older poses are stale (still masked, warned); default 2.0
# Floor plane (PCL VoxelGrid + SACSegmentation RANSAC)
fit_floor:               true     # false: trust the calibrated pose; default true
floor_fit_band:          0.10     # [m] points within this of z = 0 take part; default 0.10
floor_fit_margin:        1.0      # [m] from the grid and this far around it; default 1.0
floor_voxel:             0.03     # [m] VoxelGrid leaf of the fit's input; default 0.03
floor_distance:          0.04     # [m] RANSAC inlier distance; default 0.04
floor_iterations:        200      # RANSAC iterations; default 200
min_floor_inliers:       300      # fewer: no floor; default 300
min_floor_fraction:      0.3      # inliers / points the floor in view gives, at least; default 0.3
max_floor_tilt:          0.17     # [rad] steeper planes are not the floor (10 deg); default 0.17
max_floor_offset:        0.10     # [m] planes farther from z = 0 are not the floor; default 0.10
refit_offset:            0.008    # [m] a cell's floor drifting this far triggers a refit; default 0.008
refit_frames:            3        # for this many frames in a row; default 3
refit_retry_frames:      30       # after a failed fit, retry this many frames later; default 30
pose_change_translation: 0.01     # [m] a calibration change this big refits; default 0.01
pose_change_rotation:    0.01     # [rad] default 0.01
