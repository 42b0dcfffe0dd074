"""
Wires carried through each other between two consecutive poses ("crossed").

At a fixed orientation a pair's interference region has no volume, so sampled poses can step
over it without ever showing a small distance. Between two poses each attachment point is
moved along the chord ``B_i(t) = B_i0 + t (B_i1 - B_i0)``, t in [0, 1]. The coplanarity
determinant ``d . ((B_i(t) - A_i) x (B_j(t) - A_i))`` is then a quadratic in t; the wires
crossed when, at one of its roots in [0, 1], the two segments actually meet (distance within
the threshold). This is "the motion meets the region", not "the poses lie on both sides of
P", which also counts motions that pass P beside the region.

- At constant orientation the chord is the exact motion (B_i = C + R b_i with C linear), so
  the test is exact: it finds exactly the motions whose segment C0 C1 meets the region.
- When the orientation changes, B_i really moves on an arc; the chord deviates from it by at
  most ``|b_i| (1 - cos(dtheta / 2))``, about ``|b_i| dtheta^2 / 8`` for a rotation of
  dtheta between the poses (1.25e-5 |b_i| at 0.01 rad).
- A pair coplanar during the whole motion (C moves within P, or a parallel pair) has no
  roots; its wires meet only on the region itself, so C's motion is tested against the region
  at the final orientation: against the two wedges within P, or the two rays. An antiparallel
  pair crosses at every pose and is reported as interfering, not as crossed.
"""

import numpy as np

from wire_interference.geometry.segments import segment_distances
from wire_interference.geometry.tolerances import FLAT_DETERMINANT
from wire_interference.geometry.vectors import cross, dot


def crossed_pairs(anchors, first, second, motion, rotated, threshold, scale):
    """
    Return, per pair (``first[k]``, ``second[k]``), whether the wires passed through each other.

    ``motion`` is ((C0, B0), (C1, B1)): the positions of C and the (n, 3) attachment points
    at the two poses; ``rotated`` is R b (n, 3) at the second pose; ``threshold`` the distance
    at which wires touch (contact tolerance plus diameter); ``scale`` the robot's size.
    """
    (start, previous_points), (end, points) = motion
    a_i, a_j = anchors[first], anchors[second]
    d = a_j - a_i
    u0, w0 = previous_points[first] - a_i, previous_points[second] - a_i
    moves = points - previous_points
    du, dw = moves[first], moves[second]
    c0 = dot(d, cross(u0, w0))
    c1 = dot(d, cross(u0, dw) + cross(du, w0))
    c2 = dot(d, cross(du, dw))
    size = np.linalg.norm(d, axis=1) * scale * scale
    flat = np.abs(c0) + np.abs(c1) + np.abs(c2) <= FLAT_DETERMINANT * size
    roots = _roots_in_unit_interval(c0, c1, c2, size)
    valid = np.isfinite(roots) & ~flat[:, None]
    crossed = np.zeros(len(first), dtype=bool)
    if valid.any():
        # Both candidate instants of every pair in one call: rows are (pair, root).
        t = np.where(valid, roots, 0.0).reshape(-1, 1)
        tip_i = np.repeat(u0, 2, axis=0) + t * np.repeat(du, 2, axis=0)
        tip_j = np.repeat(w0 - d, 2, axis=0) + t * np.repeat(dw, 2, axis=0)
        meet = segment_distances(np.repeat(a_i, 2, axis=0), tip_i, np.repeat(a_j, 2, axis=0),
                                 tip_j).reshape(-1, 2) <= threshold
        crossed = (valid & meet).any(axis=1)
    for k in np.flatnonzero(flat):
        i, j = first[k], second[k]
        crossed[k] = _motion_meets_region(start, end, anchors[i], anchors[j], rotated[i],
                                          rotated[j], threshold)
    return crossed


def _roots_in_unit_interval(c0, c1, c2, size):
    """Return the real roots in [0, 1] of c0 + c1 t + c2 t^2 as an (m, 2) array (nan: none)."""
    roots = np.full((len(c0), 2), np.nan)
    # A root that overflows lies far outside [0, 1] and is dropped below like any other.
    with np.errstate(divide='ignore', invalid='ignore', over='ignore'):
        linear = np.abs(c2) <= FLAT_DETERMINANT * size
        discriminant = c1 * c1 - 4.0 * c2 * c0
        root = np.sqrt(np.maximum(discriminant, 0.0))
        q = -0.5 * (c1 + np.where(c1 >= 0.0, root, -root))
        quadratic = ~linear & (discriminant >= 0.0)
        # A tangency lost to rounding: the vertex of the parabola.
        touching = ~linear & (discriminant < 0.0) & (
            discriminant >= -FLAT_DETERMINANT * c1 * c1)
        roots[:, 0] = np.where(linear, -c0 / c1,
                               np.where(quadratic, q / c2,
                                        np.where(touching, -c1 / (2.0 * c2), np.nan)))
        roots[:, 1] = np.where(quadratic & (q != 0.0), c0 / q, np.nan)
    roots[~((roots >= 0.0) & (roots <= 1.0))] = np.nan
    return roots


def _motion_meets_region(start, end, a_i, a_j, p_i, p_j, threshold):
    """Whether C's motion [start, end] meets the region of a pair that stays coplanar."""
    d, e = a_j - a_i, p_j - p_i
    normal = np.cross(d, e)
    area = float(normal @ normal)
    if area <= (FLAT_DETERMINANT * np.linalg.norm(d) * np.linalg.norm(e)) ** 2:
        if float(d @ e) < 0.0:
            return False
        return min(_segment_ray_distance(start, end, a_j - p_i, d),
                   _segment_ray_distance(start, end, a_i - p_j, -d)) <= threshold
    for apex, first, second in ((a_j - p_i, d, e), (a_i - p_j, -d, -e)):
        low, high = 0.0, 1.0
        for edge, other in ((first, second), (second, first)):
            # The coordinate of C along ``edge`` in the wedge's basis, at both ends.
            tolerance = threshold / np.linalg.norm(edge)
            side = np.cross(other, normal) * np.sign(float(np.cross(other, normal) @ edge))
            scale = float(side @ edge)
            c0, c1 = float(side @ (start - apex)) / scale, float(side @ (end - apex)) / scale
            if c0 < -tolerance and c1 < -tolerance:
                low, high = 1.0, 0.0
            elif c0 < -tolerance:
                low = max(low, (-tolerance - c0) / (c1 - c0))
            elif c1 < -tolerance:
                high = min(high, (-tolerance - c0) / (c1 - c0))
        if low <= high:
            return True
    return False


def _segment_ray_distance(start, end, origin, direction):
    """Return the distance between a segment and the ray origin + t direction (t >= 0)."""
    reach = max(0.0, float((start - origin) @ direction), float((end - origin) @ direction))
    reach /= float(direction @ direction)
    return float(segment_distances(start[None], (end - start)[None], origin[None],
                                   (reach * direction)[None])[0])
