"""
Wire tensions in static equilibrium: the second limit of a wire robot's workspace.

Merlet's abstract (2004) names it: the wires can only pull. ``statics`` holds what the robot
description says of masses, tension limits and required wrenches; ``capacity`` computes, per
pose, the structure matrix, the capacity margin by hyperplane shifting and a tension
distribution, in compiled kernels.
"""
