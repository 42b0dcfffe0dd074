"""
The numerical tolerances of the core, in one place.

Every geometric decision that floating point cannot make exactly uses one of these, scaled by
the size of the robot (``WireRobot.scale``) where it is a length.
"""

#: Relative tolerance of degeneracy tests: two directions whose angle is below this (radians)
#: are parallel; an interference plane whose normal is within this of vertical is horizontal
#: (the paper's eq. (2) case); two points closer than this times the robot scale coincide.
RELATIVE_TOLERANCE = 1e-9

#: Relative tolerance of mesh checks (facet planarity, attachment point on the surface), as a
#: fraction of the body's bounding-box diagonal. Looser than RELATIVE_TOLERANCE because mesh
#: coordinates are typed by hand with a few decimals.
MESH_TOLERANCE = 1e-6
