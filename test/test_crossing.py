"""Crossings between two poses: exact at constant orientation, chord model when it turns."""

import sys

from brute_force import segment_distance
from hypothesis import assume, example, given, strategies as st
import numpy as np
from reference_evaluation import segment_distances
from robots import box_frame_robot, random_robots, rotations

from wire_interference.analysis.robot import WireRobot
from wire_interference.geometry.rotation import quaternion_to_matrix
from wire_interference.geometry.tolerances import RELATIVE_TOLERANCE
from wire_interference.wires.crossing import pair_crossed
from wire_interference.wires.pair import PairKind, wire_pairs

positions = st.tuples(*[st.floats(-1.5, 1.5)] * 3).map(np.array)
EPSILON = sys.float_info.epsilon


def crossings(robot, start, end, rotation_start, rotation_end=None):
    """Return, per pair, the compiled crossing check of the chord motion between two poses."""
    rotation_end = rotation_start if rotation_end is None else rotation_end
    first = robot.attachment_points(start, rotation_start)
    second = robot.attachment_points(end, rotation_end)
    start, end = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    return np.array([pair_crossed(robot.anchors, first, second, start, end, i, j,
                                  RELATIVE_TOLERANCE * robot.scale, robot.scale)
                     for i, j in robot.pairs])


def wires_where_the_motion_crosses_p(robot, k, rotation, start, end):
    """
    Return how the motion start-end meets the plane P of pair k, at constant orientation.

    Returns (crosses P, the wires' distance where it does (brute force), how much that
    distance is uncertain by), or (None, None, None) when an end lies within rounding of P
    (the answer then depends on rounding, and a touch there is that pose's). The distance is
    uncertain because the instant is: the kernel's determinant and this plane's distance
    carry rounding of the robot's size squared over |d x e|, and the wires move by at most
    twice the motion per unit of time.
    """
    i, j = robot.pairs[k]
    rotated = robot.attachments @ rotation.T
    d, e = robot.anchors[j] - robot.anchors[i], rotated[j] - rotated[i]
    normal = np.cross(d, e)
    area = float(np.linalg.norm(normal))
    normal = normal / area
    offset = float(normal @ (robot.anchors[i] - rotated[i]))
    s0, s1 = float(normal @ start) - offset, float(normal @ end) - offset
    if min(abs(s0), abs(s1)) <= 1e-9:
        return None, None, None
    if s0 * s1 > 0.0:
        return False, np.inf, 0.0
    t = s0 / (s0 - s1)
    points = robot.attachment_points(start + t * (end - start), rotation)
    distance = segment_distance(robot.anchors[i], points[i], robot.anchors[j], points[j])
    scale = max(robot.scale, float(np.abs(start).max()), float(np.abs(end).max()))
    instant = 64.0 * EPSILON * scale * (scale * float(np.linalg.norm(d)) / area + 1.0) / abs(
        s0 - s1)
    return True, distance, 2.0 * float(np.linalg.norm(end - start)) * instant + 1e-12 * scale


#: Wires 1e-6 apart and 3e-6 rad from parallel, at rest (found by hypothesis): their
#: determinant is flat, yet C is off P; the motion was tested within P and found crossed.
BESIDE_A_FLAT_PLANE = (WireRobot(np.array([[0.0, 0.0, 0.0], [0.5, 1e-6, 0.0]]),
                                 np.array([[0.0, 0.0, 0.0], [0.5, 1e-6, 0.0]]), 0.2, 8.0),
                       np.array([[1.0, 0.0, 0.0],
                                 [0.0, 2.220446049250313e-16, -0.9999999999999998],
                                 [0.0, 0.9999999999999998, 2.220446049250313e-16]]),
                       np.array([1.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0]))


@given(random_robots(max_wires=10), rotations(), positions, positions)
@example(*BESIDE_A_FLAT_PLANE)
def test_at_constant_orientation_crossed_means_the_motion_meets_the_region(robot, rotation,
                                                                           start, end):
    found = crossings(robot, start, end, rotation)
    threshold = RELATIVE_TOLERANCE * robot.scale
    for k, pair in enumerate(wire_pairs(robot, rotation)):
        if pair.kind is not PairKind.GENERAL:
            continue
        side_change, distance, uncertain = wires_where_the_motion_crosses_p(
            robot, k, rotation, start, end)
        if side_change is None:
            continue
        # The wires cross where the motion passes P with the wires touching there: every
        # distance is decided, but within its uncertainty of the contact threshold.
        if side_change and distance <= threshold - uncertain:
            assert found[k]
        elif not side_change or distance > threshold + uncertain:
            # A pose where the wires touch is in the region, whatever the side of P a nearly
            # antiparallel pair's ill-conditioned plane puts it on: a contact is reported.
            assert not found[k] or touching_at_an_end(robot, k, (start, end), rotation)


def touching_at_an_end(robot, k, ends, rotation):
    """Whether the wires of pair k touch at one end of the motion (brute-force distance)."""
    i, j = robot.pairs[k]
    for c in ends:
        points = robot.attachment_points(c, rotation)
        distance = segment_distance(robot.anchors[i], points[i], robot.anchors[j], points[j])
        if distance <= RELATIVE_TOLERANCE * robot.scale:
            return True
    return False


def test_a_motion_in_the_plane_of_a_pair_is_tested_against_its_region():
    """Both poses on P: no sign change, yet the motion crosses a wedge."""
    robot = box_frame_robot()
    rotation = quaternion_to_matrix([0.1, 0.2, 0.3, 0.9])
    pair = next(p for p in wire_pairs(robot, rotation) if p.kind is PairKind.GENERAL)
    wedge = pair.region.wedges[0]
    inside = wedge.apex + 0.5 * wedge.first + 0.5 * wedge.second
    across = np.cross(pair.plane.normal, wedge.first)
    start, end = inside - 2.0 * across, inside + 2.0 * across
    k = robot.pairs.index((pair.i, pair.j))
    assert crossings(robot, start, end, rotation)[k]
    beside = wedge.apex - 0.5 * wedge.first - 0.5 * wedge.second - 5.0 * across
    assert not crossings(robot, beside, beside + 0.1 * across, rotation)[k]


#: A pair 1e-7 rad from parallel (found by hypothesis): its root at the pose is off by more
#: than 1e-9 of the motion, so a window in t around the pose missed it.
NEARLY_PARALLEL = (WireRobot(np.array([[0.5, 0.5, 0.5], [0.0, 0.0, 5.960464477539063e-08]]),
                             np.array([[0.5, 0.5, 0.5], [0.0, 0.0, 5.960464477539063e-08]]),
                             0.2, 8.0),
                   np.array([[-0.18647259033963381, 0.23173292780070975, 0.9547396625389241],
                             [0.9547396625389241, -0.18647259033963381, 0.23173292780070975],
                             [0.23173292780070975, 0.9547396625389241, -0.18647259033963381]]),
                   0.5, 0.5, 0.03125)


@given(random_robots(min_wires=2, max_wires=2), rotations(), st.floats(0.2, 0.8),
       st.floats(0.2, 0.8), st.floats(1e-3, 0.1))
@example(*NEARLY_PARALLEL)
def test_wires_that_meet_exactly_at_a_pose_are_found_there(robot, rotation, a, b, step):
    """
    C on the region at a pose: the crossing through it, and the touch there, are latched.

    A crossing exactly at a pose is in one of the two motions that share it, whichever side
    of the pose rounding puts the determinant's root; a touch from one side and back too.
    """
    pair = wire_pairs(robot, rotation)[0]
    assume(pair.kind is PairKind.GENERAL)
    wedge = pair.region.wedges[0]
    on = wedge.apex + a * wedge.first + b * wedge.second
    across = step * pair.plane.normal / np.linalg.norm(pair.plane.normal)
    before, after = on - across, on + across
    assume(segment_distance(robot.anchors[0], robot.attachment_points(before, rotation)[0],
                            robot.anchors[1], robot.attachment_points(before, rotation)[1])
           > 1e3 * RELATIVE_TOLERANCE * robot.scale)
    assert crossings(robot, before, on, rotation)[0] or crossings(robot, on, after, rotation)[0]
    assert crossings(robot, before, on, rotation)[0] or crossings(robot, on, before, rotation)[0]


def test_wires_2e_12_rad_from_parallel_apart_at_rest_have_not_crossed():
    """
    Pairs within the pair's parallel rule but beyond the flat determinant's (found by hypothesis).

    Their determinant is tiny everywhere, so the motion was tested within a plane P that
    rounding tilts, with C 1 m off it: the wires were latched as crossed 0.45 m apart.
    """
    robot = WireRobot(np.array([[0.0, 0.0, z] for z in (0.0, 1.0, 0.5, 0.75, 0.25, 0.375)]),
                      np.array([[0.0, 0.0, z] for z in (0.0, 0.5, 0.5625, 0.25, 0.375, 0.4375)]),
                      0.2, 8.0)
    rotation = np.array([[-1.0, 0.0, 2e-12], [0.0, -1.0, 0.0], [2e-12, 0.0, 1.0]])
    at_rest = np.array([0.0, 1.0, 1.0])
    found = crossings(robot, at_rest, at_rest, rotation)
    apart = [segment_distance(robot.anchors[i], points[i], robot.anchors[j], points[j])
             > RELATIVE_TOLERANCE * robot.scale for i, j in robot.pairs
             for points in [robot.attachment_points(at_rest, rotation)]]
    assert sum(apart) >= 10 and not np.any(found & np.array(apart))


def test_a_parallel_pair_crosses_only_through_its_collinear_rays():
    robot = box_frame_robot()
    pair = next(p for p in wire_pairs(robot, np.eye(3)) if p.kind is PairKind.PARALLEL)
    k = robot.pairs.index((pair.i, pair.j))
    ray = pair.region.wedges[0]
    on_ray = ray.apex + 0.5 * ray.first
    side = np.cross(ray.first, [0.3, 0.1, 0.7])
    side /= np.linalg.norm(side)
    assert crossings(robot, on_ray - 0.2 * side, on_ray + 0.2 * side, np.eye(3))[k]
    assert not crossings(robot, on_ray + 0.1 * side, on_ray + 0.3 * side, np.eye(3))[k]


def clear_true_crossing(determinants, times, wires_at, k):
    """
    Tell whether the true motion carries the wires of pair k clearly through each other.

    That is: between two samples (at ``times``) the coplanarity determinant changes sign,
    and where it is zero (bisected on ``wires_at(time)``, which gives (u, v, offset) per
    pair) the wires meet, well inside both segments (parameters in [0.1, 0.9]). Wires that
    pass each other beside the region, a wire that shrinks to zero length and turns over,
    and wires that stay coplanar never cross clearly.
    """
    def determinant(time):
        u, v, offset = (a[k] for a in wires_at(time))
        return offset @ np.cross(u, v + offset)

    previous, last = 0.0, None  # the last non-zero determinant and its sample: a zero is
    # no side (wires that stay coplanar, collinear ones, never change side)
    for step in range(len(determinants)):
        current = determinants[step][k]
        if current == 0.0:
            continue
        changed, previous, before = previous * current < 0.0, current, last
        last = step
        if not changed:
            continue
        low, high = times[before], times[step]
        for _ in range(60):
            middle = 0.5 * (low + high)
            if determinant(middle) * current > 0.0:
                high = middle
            else:
                low = middle
        u, v, offset = (a[k] for a in wires_at(0.5 * (low + high)))
        # Closest points of A_i + s u and A_j + t v: offset = A_j - A_i.
        gram = np.array([[u @ u, -(u @ v)], [u @ v, -(v @ v)]])
        if abs(np.linalg.det(gram)) <= 1e-6 * (u @ u) * (v @ v):
            continue
        s, t = np.linalg.solve(gram, [u @ offset, v @ offset])
        scale = max(np.linalg.norm(u), np.linalg.norm(v), np.linalg.norm(offset))
        if (0.1 <= s <= 0.9 and 0.1 <= t <= 0.9
                and segment_distance(np.zeros(3), u, offset, offset + v) <= 1e-7 * scale):
            return True
    return False


def true_pose(start, end, rotation_start, rotation_end, time):
    """Return C and R of the true motion at ``time``: C linear, R turning at constant rate."""
    relative = rotation_start.T @ rotation_end
    angle = np.arccos(np.clip((np.trace(relative) - 1.0) / 2.0, -1.0, 1.0))
    axis = np.array([relative[2, 1] - relative[1, 2], relative[0, 2] - relative[2, 0],
                     relative[1, 0] - relative[0, 1]])
    axis = axis / np.linalg.norm(axis) if np.linalg.norm(axis) > 0 else np.array([0, 0, 1.0])
    skew = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    turn = np.eye(3) + np.sin(time * angle) * skew + (1 - np.cos(time * angle)) * skew @ skew
    return start + time * (end - start), rotation_start @ turn


#: Wires that meet at the end pose (found by hypothesis): the rotation's 2e-38 entries put
#: that pose 3e-40 past their plane, so the root is within rounding of t = 1.
ENDING_IN_CONTACT = (WireRobot(np.array([[0.5, -0.10138300050275484, 0.0], [0.0, 0.0, 0.0]]),
                               np.array([[0.5, 0.0, 0.0], [0.375, 0.25, 0.0]]), 0.2, 8.0),
                     np.array([[-1.0, 0.0, 0.0], [0.0, -1.0, 2.350988701644575e-38],
                               [0.0, 2.350988701644575e-38, 1.0]]),
                     np.array([0.0, 0.0, 1.0]), np.zeros(3), (0.0, 0.0, 1.0), 0.0)


#: Wires that shrink to zero length on the way and turn over, or pass 1 mm beside each
#: other (found by hypothesis): the determinant changes sign, with no crossing.
TURNING_OVER = [(WireRobot(np.array([[0.5, 0.5, 0.0], [0.0, 0.0, 0.25]]),
                           np.array([[0.5, 0.5, 0.0], [0.0, 0.0, 0.25]]), 0.2, 8.0),
                 np.diag([-1.0, 1.0, -1.0]), np.zeros(3), np.array([0.0, 0.0, 1.0]),
                 (0.0, 0.0, 1.0), 0.0),
                (WireRobot(np.array([[0.0, 0.5, 0.0], [0.0, 0.0, 0.25]]),
                           np.array([[0.0078125, 0.5, 0.0], [0.0, 0.0, 0.25]]), 0.2, 8.0),
                 np.diag([1.0, -1.0, -1.0]), np.zeros(3), np.array([0.0, 0.0, 1.0]),
                 (0.0, 0.0, 1.0), 0.0),
                (WireRobot(np.array([[0.0, 0.25, 0.5], [0.0, 0.0, 0.25]]),
                           np.array([[0.001953125, 0.25, 0.5], [0.0, 0.0, 0.25]]), 0.2, 8.0),
                 np.diag([1.0, -1.0, -1.0]), np.zeros(3), np.array([0.0, -1.5, 0.0]),
                 (0.0, 0.0, 1.0), 0.0)]


@given(random_robots(max_wires=8), rotations(), positions, positions,
       st.tuples(*[st.floats(-1.0, 1.0)] * 3), st.floats(0.0, 0.05))
@example(*ENDING_IN_CONTACT)
@example(*TURNING_OVER[0])
@example(*TURNING_OVER[1])
@example(*TURNING_OVER[2])
def test_turning_motions_agree_with_the_true_motion_within_the_chord_error(
        robot, rotation, start, end, axis, angle):
    """The chord model finds the crossings of the true (turning) motion, bar borderline ones."""
    axis = np.array(axis)
    assume(np.linalg.norm(axis) > 0.1)
    axis /= np.linalg.norm(axis)
    quaternion = [*(np.sin(angle / 2) * axis), np.cos(angle / 2)]
    rotation_end = rotation @ quaternion_to_matrix(quaternion)
    found = crossings(robot, start, end, rotation, rotation_end)
    chord_error = float(np.linalg.norm(robot.attachments, axis=1).max()) * angle ** 2 / 8.0
    steps = 400
    step = float(np.linalg.norm(end - start)) / steps + 0.6 * angle / steps
    pairs = np.array(robot.pairs)
    offset = robot.anchors[pairs[:, 1]] - robot.anchors[pairs[:, 0]]

    def wires_at(time):
        wires = robot.attachment_points(
            *true_pose(start, end, rotation, rotation_end, time)) - robot.anchors
        return wires[pairs[:, 0]], wires[pairs[:, 1]], offset

    times = np.linspace(0.0, 1.0, steps)
    closest = np.full(len(pairs), np.inf)
    determinants = []
    for time in times:
        u, v, _ = wires_at(time)
        closest = np.minimum(closest, segment_distances(
            robot.anchors[pairs[:, 0]], u, robot.anchors[pairs[:, 1]], v))
        determinants.append(np.einsum('ij,ij->i', offset, np.cross(u, v + offset)))
    # Antiparallel pairs cross at every pose and are reported as interfering, not crossed.
    general = [all(pair.kind is PairKind.GENERAL for pair in pairs_at)
               for pairs_at in zip(wire_pairs(robot, rotation), wire_pairs(robot, rotation_end))]
    for k in range(len(pairs)):
        if closest[k] > 10.0 * (chord_error + step) + 1e-9:
            assert not found[k], 'the true motion keeps the wires apart'
        if general[k] and clear_true_crossing(determinants, times, wires_at, k):
            assert found[k], 'the true motion carries the wires through each other'
