"""
Distances between segments, row by row (the wires of pairs, a wire and its motion).

Segments are ``start + t vector`` for t in [0, 1]; arrays of shape (k, 3) give k distances.
"""

import numpy as np

from wire_interference.geometry.tolerances import TINY
from wire_interference.geometry.vectors import clip, cross, dot


def segment_distances(starts_a, vectors_a, starts_b, vectors_b):
    """
    Return the distances between segments ``s + t v`` (t in [0, 1]) of two arrays, row-wise.

    Closest points after Ericson (Real-Time Collision Detection, 5.1.9): the lines' closest
    point, then the clamping that handles the segments' ends, parallel segments and segments
    of zero length.
    """
    r = starts_a - starts_b
    a = dot(vectors_a, vectors_a)
    e = dot(vectors_b, vectors_b)
    b = dot(vectors_a, vectors_b)
    c = dot(vectors_a, r)
    f = dot(vectors_b, r)
    point_a, point_b = a <= TINY, e <= TINY
    a_safe, e_safe = np.where(point_a, 1.0, a), np.where(point_b, 1.0, e)
    # The closest point of the two lines, from cross products: accurate to eps / angle even
    # for nearly parallel segments, where a e - b^2 would lose everything to cancellation.
    normal = cross(vectors_a, vectors_b)
    area = dot(normal, normal)
    general = area > 0.0
    s = np.where(general, clip(dot(cross(vectors_b, r), normal) / np.where(general, area, 1.0),
                               0.0, 1.0), 0.0)
    t = (b * s + f) / e_safe
    s = np.where(t < 0.0, clip(-c / a_safe, 0.0, 1.0),
                 np.where(t > 1.0, clip((b - c) / a_safe, 0.0, 1.0), s))
    t = clip(t, 0.0, 1.0)
    # Zero-length segments: a point against a segment, or two points.
    s = np.where(point_a, 0.0, np.where(point_b, clip(-c / a_safe, 0.0, 1.0), s))
    t = np.where(point_b, 0.0, np.where(point_a, clip(f / e_safe, 0.0, 1.0), t))
    gap = r + s[:, None] * vectors_a - t[:, None] * vectors_b
    return np.sqrt(dot(gap, gap))
