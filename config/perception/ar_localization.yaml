# ar_localization params (load into <team>/ar_localization). Unit in brackets; the default
# (what the node uses without the key) follows. camera_pose comes from the team's camera YAML,
# tags_file, robot_tags and scenario_yaml from the launch file.
# --- detection (libapriltag 3.3)
family:                  tag36h11  # tag36h11 | tag25h9 | tag16h5 | tagStandard41h12; default tag36h11
quad_decimate:           2.0       # quads found at 1/D resolution, edges refined at full; default 2.0
quad_sigma:              0.0       # [px] blur before quad detection (noisy images: 0.8); default 0.0
refine_edges:            true      # snap decimated edges to full-resolution gradients; default true
nthreads:                1         # libapriltag worker threads; default 1
decode_sharpening:       0.25      # default 0.25
# --- decoding, per family (the one of `family` is used; a family left out gets these defaults)
# max_hamming: bits the decoder may correct, 0..2; min_decision_margin: weaker detections are
# dropped. Few bits between codes (tag16h5: 5) turn texture into tags: correct none there.
decoding:
  tag36h11:         {max_hamming: 1, min_decision_margin: 20.0}  # default 1, 20
  tagStandard41h12: {max_hamming: 1, min_decision_margin: 20.0}  # default 1, 20
  tag25h9:          {max_hamming: 1, min_decision_margin: 30.0}  # default 1, 30
  tag16h5:          {max_hamming: 0, min_decision_margin: 40.0}  # default 0, 40
# --- pose
known_height:            true      # position from the corner rays on the tag's plane (offset z); default true
max_tilt:                0.35      # [rad] tag normal vs. up beyond this: rejected; default 0.35
max_height_error:        0.25      # [m] PnP height vs. mounting height beyond this: rejected; default 0.25
max_reprojection_error:  2.0       # [px] beyond this: rejected; default 2.0
workspace_margin:        0.25      # [m] a robot this far outside the grid is still this camera's; default half a cell
# --- outputs
publish_tf:              true      # tf map -> <robot>/base_link; default true
map_frame:               map       # default map
ar_view_rate:            5.0       # [Hz] ar_view, drawn only while subscribed; default 5
ar_view_throttled_rate:  1.0       # [Hz] ar_view_throttled (the recorded one); default 1
ar_view_throttled_scale: 0.5       # its size relative to the camera image; default 0.5
stale_warning:           2.0       # [s] warn when a robot of the team is not localised this long; default 2
camera_info_timeout:     3.0       # [s] warn when no image arrives this long after the start; default 3
