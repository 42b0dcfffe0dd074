"""
The live monitor without ROS.

Pose checks, states, latching, staleness, the status texts, the monitor's settings, what it
draws, and the rate limits of its log lines.
"""
