"""Hardware mocks of the cognitive factory (ROS-free cores; nodes in nodes/)."""
