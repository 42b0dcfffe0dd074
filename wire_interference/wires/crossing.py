"""
Wires carried through each other between two consecutive poses ("crossed").

At a fixed orientation a pair's interference region has no volume, so sampled poses can step
over it without ever showing a small distance. Between two poses each attachment point is
moved along the chord ``B_i(t) = B_i0 + t (B_i1 - B_i0)``, t in [0, 1]. The coplanarity
determinant ``d . ((B_i(t) - A_i) x (B_j(t) - A_i))`` is then a quadratic in t; the wires
crossed when, at one of its roots in [0, 1], the two segments actually meet (distance within
the threshold). This is "the motion meets the region", not "the poses lie on both sides of
P", which also counts motions that pass P beside the region.

- A pose of the motion at which the determinant is zero to rounding (``FLAT_DETERMINANT``)
  is tested as a root. Rounding would otherwise decide whether a crossing exactly at a pose
  falls inside either of the two motions that share it (it fell outside both in 16 % of
  such crossings), and whether a touch there is latched. Now both latch: the wires meet at
  that pose.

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

import math

from wire_interference.geometry.jit import kernel
from wire_interference.geometry.segments import offset_segment_distance, segment_ray_distance
from wire_interference.geometry.tolerances import FLAT_DETERMINANT
from wire_interference.geometry.vectors import cross, difference, dot, scaled, vector
from wire_interference.wires.pair import ANTIPARALLEL_CODE, GENERAL_CODE, pair_kind


@kernel
def pair_crossed(anchors, before, after, start, end, i, j, threshold, scale):
    """
    Return whether wires i and j passed through each other between two poses (see above).

    ``anchors`` A (n, 3), ``before`` and ``after`` the attachment points B (n, 3) at the two
    poses, ``start`` and ``end`` C at them (3,); ``threshold`` the distance at which wires
    touch (contact tolerance plus diameter), ``scale`` the robot's size. The live monitor and
    the path check both ask it.
    """
    return crossed(anchors[i], anchors[j], before[i], before[j], after[i], after[j], start, end,
                   threshold, scale)


@kernel
def crossed(a_i, a_j, previous_i, previous_j, point_i, point_j, start, end, threshold, scale):
    """
    Return whether wires i and j passed through each other between two poses (see above).

    ``a_*`` are the anchors, ``previous_*`` and ``point_*`` the attachment points at the two
    poses, ``start`` and ``end`` C at them (all (3,)); ``threshold`` and ``scale`` as for
    ``pair_crossed``.
    """
    dx, dy, dz = a_j[0] - a_i[0], a_j[1] - a_i[1], a_j[2] - a_i[2]
    ux, uy, uz = previous_i[0] - a_i[0], previous_i[1] - a_i[1], previous_i[2] - a_i[2]
    wx, wy, wz = previous_j[0] - a_i[0], previous_j[1] - a_i[1], previous_j[2] - a_i[2]
    mux, muy, muz = (point_i[0] - previous_i[0], point_i[1] - previous_i[1],
                     point_i[2] - previous_i[2])
    mwx, mwy, mwz = (point_j[0] - previous_j[0], point_j[1] - previous_j[1],
                     point_j[2] - previous_j[2])
    c0 = _triple(dx, dy, dz, ux, uy, uz, wx, wy, wz)
    c1 = (_triple(dx, dy, dz, ux, uy, uz, mwx, mwy, mwz)
          + _triple(dx, dy, dz, mux, muy, muz, wx, wy, wz))
    c2 = _triple(dx, dy, dz, mux, muy, muz, mwx, mwy, mwz)
    size = math.sqrt(dx * dx + dy * dy + dz * dz) * scale * scale
    zero = FLAT_DETERMINANT * size  # the determinant's rounding
    if abs(c0) + abs(c1) + abs(c2) <= zero:
        # At the second pose R b = B - C.
        return _motion_meets_region(start, end, a_i, a_j, difference(vector(point_i), vector(end)),
                                    difference(vector(point_j), vector(end)), threshold)
    first, second = _roots_in_unit_interval(c0, c1, c2, size)
    # An end of the motion where the determinant is zero to rounding is a root there.
    at_start = 0.0 if abs(c0) <= zero else math.nan
    at_end = 1.0 if abs(c0 + c1 + c2) <= zero else math.nan
    for t in (first, second, at_start, at_end):
        if math.isnan(t):
            continue
        # Wire i from A_i to its tip, wire j from A_j: the offset of the starts is -d.
        if offset_segment_distance(-dx, -dy, -dz, ux + t * mux, uy + t * muy, uz + t * muz,
                                   wx - dx + t * mwx, wy - dy + t * mwy,
                                   wz - dz + t * mwz) <= threshold:
            return True
    return False


@kernel(inline=True)
def _triple(dx, dy, dz, ax, ay, az, bx, by, bz):
    """Return d . (a x b)."""
    return dx * (ay * bz - az * by) + dy * (az * bx - ax * bz) + dz * (ax * by - ay * bx)


@kernel(inline=True)
def _roots_in_unit_interval(c0, c1, c2, size):
    """Return the real roots in [0, 1] of c0 + c1 t + c2 t^2 (nan: none), two of them."""
    first = second = math.nan
    if abs(c2) <= FLAT_DETERMINANT * size:
        first = -c0 / c1
    else:
        discriminant = c1 * c1 - 4.0 * c2 * c0
        if discriminant >= 0.0:
            root = math.sqrt(discriminant)
            q = -0.5 * (c1 + (root if c1 >= 0.0 else -root))
            first = q / c2
            if q != 0.0:
                second = c0 / q
        elif discriminant >= -FLAT_DETERMINANT * c1 * c1:
            first = -c1 / (2.0 * c2)  # a tangency lost to rounding: the parabola's vertex
    # A root that overflows lies far outside [0, 1] and is dropped like any other.
    if not (first >= 0.0 and first <= 1.0):
        first = math.nan
    if not (second >= 0.0 and second <= 1.0):
        second = math.nan
    return first, second


@kernel
def _motion_meets_region(start, end, a_i, a_j, p_i, p_j, threshold):
    """Whether C's motion [start, end] meets the region of a pair that stays coplanar."""
    start, end = vector(start), vector(end)
    d = difference(vector(a_j), vector(a_i))
    e = difference(vector(p_j), vector(p_i))
    normal = cross(d, e)
    area = dot(normal, normal)
    near_apex = difference(vector(a_j), vector(p_i))
    far_apex = difference(vector(a_i), vector(p_j))
    # Parallel by the rule that classifies the pair (``wires.pair.pair_kind``): closer to
    # parallel, d x e is rounding, and its plane P would take C far off it for C on it.
    kind = pair_kind(d, e)
    if kind != GENERAL_CODE:
        if kind == ANTIPARALLEL_CODE:
            return False
        motion = difference(end, start)
        return min(segment_ray_distance(start, motion, near_apex, d),
                   segment_ray_distance(start, motion, far_apex, scaled(d, -1.0))) <= threshold
    # A flat determinant is no proof that C stays on P when d x e is small: only the part
    # of the motion within the contact threshold of P (both apexes lie on it) can meet.
    unit = scaled(normal, 1.0 / math.sqrt(area))
    h0, h1 = dot(unit, difference(start, near_apex)), dot(unit, difference(end, near_apex))
    if h0 == h1:
        on_low, on_high = (0.0, 1.0) if abs(h0) <= threshold else (1.0, 0.0)
    else:
        a, b = (-threshold - h0) / (h1 - h0), (threshold - h0) / (h1 - h0)
        on_low, on_high = max(0.0, min(a, b)), min(1.0, max(a, b))
    for sign in (1.0, -1.0):
        apex = near_apex if sign > 0.0 else far_apex
        first, second = scaled(d, sign), scaled(e, sign)
        low, high = on_low, on_high
        for flip in range(2):
            edge, other = (first, second) if flip == 0 else (second, first)
            # The coordinate of C along ``edge`` in the wedge's basis, at both ends.
            tolerance = threshold / math.sqrt(dot(edge, edge))
            side = cross(other, normal)
            side = scaled(side, 1.0 if dot(side, edge) > 0.0 else -1.0)
            scale = dot(side, edge)
            c0 = dot(side, difference(start, apex)) / scale
            c1 = dot(side, difference(end, apex)) / scale
            if c0 < -tolerance and c1 < -tolerance:
                low, high = 1.0, 0.0
            elif c0 < -tolerance:
                low = max(low, (-tolerance - c0) / (c1 - c0))
            elif c1 < -tolerance:
                high = min(high, (-tolerance - c0) / (c1 - c0))
        if low <= high:
            return True
    return False
