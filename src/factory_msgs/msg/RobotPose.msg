# Localised pose of one robot.
Header header         # frame_id: map
string robot          # robot name
int32 tag_id          # AprilTag id the pose comes from; -1 if from odometry
geometry_msgs/Pose pose   # [m] position and orientation of <robot>/base_link in header.frame_id
Cell cell             # cell of the robot's team workspace the pose falls in; 0,0 if outside
float64 confidence    # 0..1: detection quality (decision margin, reprojection error)
