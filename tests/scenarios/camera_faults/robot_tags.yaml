# Every robot of tests/scenarios/camera_faults.yaml and its tag (what team_launcher writes).
robot_tags: {fa1: 7, fb1: 8}
