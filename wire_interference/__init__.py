"""
Exact wire interference for wire robots (cable-driven parallel robots).

The geometry follows J-P. Merlet, "Analysis of the influence of wires interference on the
workspace of wire robots" (ARK 2004). The core modules (everything but ``node`` and
``pose_source``) use numpy and shapely only and never import rclpy.
"""
