"""Monitoring of the cognitive factory: bag reports (`factory_report`) and rviz markers."""
