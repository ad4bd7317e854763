"""A chosen design as a plan rovers can follow: poses per step, ROS yaw, waypoints."""
