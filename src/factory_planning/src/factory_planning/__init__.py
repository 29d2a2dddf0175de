"""Cognitive factory planning: scenario model, team planner, mediator, validator (ROS-free)."""
