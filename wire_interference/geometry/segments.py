"""
Distances between segments and from segments to rays (the wires of a pair, a motion).

A segment is ``start + t vector`` for t in [0, 1], its arrays of shape (3,). Compiled
kernels (``geometry.jit``), called from the per-pose kernels.
"""

import math

from wire_interference.geometry.jit import kernel
from wire_interference.geometry.tolerances import TINY


@kernel(inline=True)
def _clip(value, low, high):
    return min(max(value, low), high)


@kernel(inline=True)
def offset_segment_distance(rx, ry, rz, ux, uy, uz, vx, vy, vz):
    """
    Return the distance between segments ``start_a + s u`` and ``start_b + t v``.

    ``r = start_a - start_b``, u and v given by components (no array is made). Closest
    points after Ericson (Real-Time Collision Detection, 5.1.9): the lines' closest point,
    then the clamping that handles the segments' ends, parallel segments and segments of
    zero length. The lines' closest point comes from cross products, accurate to
    eps / angle even for nearly parallel segments, where ``a e - b^2`` would lose everything
    to cancellation.
    """
    a = ux * ux + uy * uy + uz * uz
    e = vx * vx + vy * vy + vz * vz
    b = ux * vx + uy * vy + uz * vz
    c = ux * rx + uy * ry + uz * rz
    f = vx * rx + vy * ry + vz * rz
    point_a, point_b = a <= TINY, e <= TINY
    a_safe = 1.0 if point_a else a
    e_safe = 1.0 if point_b else e
    nx, ny, nz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
    area = nx * nx + ny * ny + nz * nz
    s = 0.0
    if area > 0.0:
        wx, wy, wz = vy * rz - vz * ry, vz * rx - vx * rz, vx * ry - vy * rx
        s = _clip((wx * nx + wy * ny + wz * nz) / area, 0.0, 1.0)
    t = (b * s + f) / e_safe
    if t < 0.0:
        s = _clip(-c / a_safe, 0.0, 1.0)
    elif t > 1.0:
        s = _clip((b - c) / a_safe, 0.0, 1.0)
    t = _clip(t, 0.0, 1.0)
    # Zero-length segments: a point against a segment, or two points.
    if point_a:
        s = 0.0
    elif point_b:
        s = _clip(-c / a_safe, 0.0, 1.0)
    if point_b:
        t = 0.0
    elif point_a:
        t = _clip(f / e_safe, 0.0, 1.0)
    gx, gy, gz = rx + s * ux - t * vx, ry + s * uy - t * vy, rz + s * uz - t * vz
    return math.sqrt(gx * gx + gy * gy + gz * gz)


@kernel
def segment_ray_distance(start, vector, origin, direction):
    """Return the distance between a segment and the ray ``origin + t direction``, t >= 0."""
    squared = direction[0] ** 2 + direction[1] ** 2 + direction[2] ** 2
    near = far = 0.0
    for axis in range(3):
        near += (start[axis] - origin[axis]) * direction[axis]
        far += (start[axis] + vector[axis] - origin[axis]) * direction[axis]
    # The ray up to the farthest projection of the segment holds the closest points.
    reach = max(0.0, near, far) / squared
    return offset_segment_distance(
        start[0] - origin[0], start[1] - origin[1], start[2] - origin[2],
        vector[0], vector[1], vector[2],
        reach * direction[0], reach * direction[1], reach * direction[2])
