# All robots localised in one camera frame.
Header header         # frame_id: map
RobotPose[] poses
