"""Helpers shared by the ROS nodes of factory_planning (the only modules that import rospy)."""
