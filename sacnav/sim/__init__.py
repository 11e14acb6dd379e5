"""Simulation: geometry, kinematics, physics, lidar, worlds and pedestrians."""
