"""
The numerical tolerances of the core, every one of them, each with its reason.

Every decision that floating point cannot make exactly uses one of these; a length is scaled
by the size of the robot (``WireRobot.scale``) or of the body (``Polyhedron.diagonal``) it is
about. Nothing else in the package writes a tolerance as a number.
"""

import sys

#: Degeneracy: two directions closer than this (radians) are parallel; a plane P whose
#: normal is within this of vertical is horizontal (the paper's eq. (2)); two points closer
#: than this times the robot's scale coincide; two wires that close touch.
RELATIVE_TOLERANCE = 1e-9

#: Meshes: facet planarity, a point on the surface and contact with a body, as a fraction of
#: the body's bounding-box diagonal; looser than RELATIVE_TOLERANCE because mesh coordinates
#: are typed by hand with a few decimals.
MESH_TOLERANCE = 1e-6

#: A wedge edge whose vertical component is below this fraction of its length is level:
#: such a component is rounding noise (from a rotation matrix, say), not a slope.
LEVEL_SLOPE = 1e-13

#: The coefficients of the coplanarity determinant in time, and its discriminant, count as
#: zero below this fraction of their size: a pair that stays coplanar, a root lost to rounding,
#: a root at a pose of the motion.
FLAT_DETERMINANT = 1e-12

#: Barycentric slack of the segment-triangle test, so that a wire through a mesh edge or
#: vertex hits at least one of the triangles that share it.
BARYCENTRIC_SLACK = 1e-12

#: A segment whose direction makes a determinant below this fraction of the lengths
#: involved with a triangle runs within its plane: its contact is a distance of 0, which the
#: margin reports, not a crossing.
IN_PLANE = 1e-12

#: What a proof of the package leaves for rounding, as a fraction of the robot's scale: a
#: margin is proved clear only when its lower bound exceeds its contact limit by this much
#: (``analysis.margins``). About 4500 units in the last place of the robot's size: the
#: evaluation of a pose and a proof's bound each take a few dozen roundings of such lengths.
PROOF_ALLOWANCE = 1e-12

#: The 3-D workspace: a point's coordinates in a pair's wedge (in units of its edges) within
#: this of the wedge's border are not decided either way.
WEDGE_SLACK = 1e-9
#: Two unit half-space rows that agree to this (relative) are one plane, for the volume
#: bounds of a box that one plane of the body regions cuts.
SAME_PLANE = 1e-12
#: Two pieces of the 3-D workspace are joined across a face only where their common part
#: of it has at least this share of the face's area: a part of zero area, met in rounding,
#: joins nothing.
FACE_AREA_SHARE = 1e-9

#: Tensions (``tensions.capacity``): a structure matrix whose every column lies within this
#: fraction of its norm of one normal's plane is singular (rank deficient), and a wire that
#: close to the limiting facet's plane is free on it, at neither of its limits.
RANK_TOLERANCE = 1e-9
#: A tension distribution holds the platform when W t misses the wrench by at most this
#: fraction of the wrenches involved, |r| + sum_k t_max,k |w_k|: some hundred roundings.
BALANCE_TOLERANCE = 1e-13

#: A length or squared length below this is zero: far below any robot, far above underflow.
TINY = 1e-300

#: The smallest normal double: a product of lengths below it has underflowed.
UNDERFLOW = sys.float_info.min

#: Shewchuk's error bound of the 2-D orientation determinant ``(3 + 16 eps) eps``, relative
#: to the sum of its two products: beyond it the floating-point sign is exact (ear clipping
#: decides the rest in rationals).
TURN_BOUND = (3.0 + 16.0 * sys.float_info.epsilon / 2.0) * sys.float_info.epsilon / 2.0

#: A pose quaternion whose norm differs from 1 by more than this is garbage, not rounding;
#: one within it is normalised.
QUATERNION_NORM_TOLERANCE = 0.01

#: A pose whose C lies farther than this many (longest wire + the robot's size) from the
#: anchors' centre is garbage: no wire reaches there (the monitor refuses it).
MAX_REACH = 100.0

#: The rounding of a rotation angle computed from two unit quaternions (relative to the
#: angle and to a full turn): the path check's rate bounds are grown by it. The arc's
#: atan2 and square roots are within a few units in the last place, and the quaternions are
#: unit within the same.
ANGLE_ROUNDING = 1e-13

#: The section markers are recomputed when the orientation turns by more than this (rad)...
SECTION_REFRESH_ANGLE = 1e-3
#: ... or the current Z moves by more than this (frame units): a display tolerance, margins
#: and states are exact at every pose.
SECTION_REFRESH_HEIGHT = 1e-3

#: A section's default window is at least this fraction of the robot's scale wide, so that
#: a workspace section of a single point still gets a window.
MIN_EXTENT_SPAN = 1e-3
