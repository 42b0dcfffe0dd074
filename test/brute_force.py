"""
Independent reference computations for the tests.

Nothing here is used by the package: these are slow, obvious implementations that the exact
code is checked against.
"""

import numpy as np


def point_segment_distance(point, start, end):
    """Return the distance of a point to a segment (projection clamped to the segment)."""
    direction = end - start
    length_squared = float(direction @ direction)
    if length_squared == 0.0:
        return float(np.linalg.norm(point - start))
    t = min(max(float((point - start) @ direction) / length_squared, 0.0), 1.0)
    return float(np.linalg.norm(point - (start + t * direction)))


def segment_distance(p0, p1, q0, q1):
    """
    Return the distance between segments [p0, p1] and [q0, q1] by direct minimisation.

    ``g(s) = distance(P(s), [q0, q1])`` is convex in s (the distance of a point moving on a
    line to a convex set), so a golden-section search over [0, 1] finds its minimum whatever
    the angle between the segments; the four endpoint distances are added as candidates.
    """
    p0, p1, q0, q1 = (np.asarray(x, dtype=float) for x in (p0, p1, q0, q1))
    candidates = [point_segment_distance(p0, q0, q1), point_segment_distance(p1, q0, q1),
                  point_segment_distance(q0, p0, p1), point_segment_distance(q1, p0, p1)]

    def g(s):
        return point_segment_distance(p0 + s * (p1 - p0), q0, q1)

    ratio = (np.sqrt(5.0) - 1.0) / 2.0
    low, high = 0.0, 1.0
    a, b = high - ratio * (high - low), low + ratio * (high - low)
    ga, gb = g(a), g(b)
    for _ in range(80):
        if ga <= gb:
            high, b, gb = b, a, ga
            a = high - ratio * (high - low)
            ga = g(a)
        else:
            low, a, ga = a, b, gb
            b = low + ratio * (high - low)
            gb = g(b)
    candidates += [ga, gb]
    return min(candidates)


def wire_distance(robot, rotation, position, i, j):
    """
    Return the distance between wires i and j with C at ``position``.

    Wires that share their attachment (b_i = b_j) meet at B by design: the distance that
    matters is then the smaller one from one wire's anchor to the other wire.
    """
    attachments = robot.attachment_points(position, rotation)
    a_i, a_j, b_i, b_j = robot.anchors[i], robot.anchors[j], attachments[i], attachments[j]
    if np.array_equal(robot.attachments[i], robot.attachments[j]):
        return min(point_segment_distance(a_i, a_j, b_j), point_segment_distance(a_j, a_i, b_i))
    return segment_distance(a_i, b_i, a_j, b_j)


def ray_distance(point, origin, direction):
    """Return the distance of a point to the ray origin + t direction, t >= 0."""
    t = max(float((point - origin) @ direction) / float(direction @ direction), 0.0)
    return float(np.linalg.norm(point - origin - t * direction))


def wedge_distance(point, apex, first, second):
    """
    Return the distance of a point to the closed planar cone apex + a first + b second.

    The coefficients of the projection come from Cramer's rule with cross products, which
    stays accurate for thin wedges (nearly parallel edges). A point that projects inside
    is as far as the cone's plane: for a wedge of nearly opposite edges the coefficients are
    huge, and ``offset - a first - b second`` would lose the distance to cancellation.
    """
    offset = point - apex
    candidates = [ray_distance(point, apex, first), ray_distance(point, apex, second)]
    normal = np.cross(first, second)
    area = float(normal @ normal)
    if area > 0.0:
        a = float(np.cross(offset, second) @ normal) / area
        b = float(np.cross(first, offset) @ normal) / area
        if a >= 0.0 and b >= 0.0:
            candidates.append(abs(float(offset @ normal)) / np.sqrt(area))
    return min(candidates)
