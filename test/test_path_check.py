"""
The certified path check against the interpolated motion sampled finely.

The oracle shares nothing with the check: its own slerp and rotation matrices, thousands of
poses per segment, the numpy segment distances of ``reference_evaluation``, a slab test of
each wire against each box obstacle, and for crossings the sign of each pair's coplanarity
determinant between consecutive samples. Between two samples a margin moves by at most its
points' displacement, which the oracle bounds itself, so it knows which margins it has
proved clear, which violated, and which it cannot tell.

- the check says valid only where the oracle finds no violation;
- every item the oracle finds violated is reported (as a violation or unresolved);
- an item the oracle proves clear by more than the resolution is never reported.
"""

import math

from hypothesis import assume, given, settings, strategies as st
import numpy as np
import pytest
from reference_evaluation import segment_distances, shared_pairs, wire_distances
from robots import CLEAR_POSE, paper_robot, random_robots

from wire_interference.analysis.path_check import (check_path, DEFAULT_RESOLUTION,
                                                   path_margins, pose_along, turn_bound,
                                                   ViolationKind)
from wire_interference.analysis.robot import Obstacle, WireRobot
from wire_interference.analysis.section import analyse_section
from wire_interference.bodies.polyhedron import box_polyhedron
from wire_interference.errors import InputError
from wire_interference.geometry.rotation import euler_zxz_to_matrix, matrix_to_quaternion

#: Samples per segment of the oracle.
SAMPLES = 3000
#: The paper's robot is cut at its Fig. 1 orientation.
FIG1 = matrix_to_quaternion(euler_zxz_to_matrix(70.0, 30.0, 0.0))


def slerp(q0, q1, s):
    """Return unit quaternions (len(s), 4) between q0 and q1 along the shorter rotation."""
    q0, q1 = q0 / np.linalg.norm(q0), q1 / np.linalg.norm(q1)
    if q0 @ q1 < 0.0:
        q1 = -q1
    angle = np.arccos(min(1.0, q0 @ q1))
    s = np.asarray(s)[:, None]
    if angle < 1e-9:
        out = (1.0 - s) * q0 + s * q1
    else:
        out = (np.sin((1.0 - s) * angle) * q0 + np.sin(s * angle) * q1) / np.sin(angle)
    return out / np.linalg.norm(out, axis=1)[:, None]


def matrices(q):
    """Return, as (m, 3, 3), the rotation of each unit quaternion of ``q`` (m, 4: x, y, z, w)."""
    x, y, z, w = q.T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1)],
        axis=1)


#: A box met only within this fraction of a wire from its anchor is met at the anchor alone.
APEX_ONLY = 1e-9


def slab_hits(starts, ends, low, high):
    """
    Return whether each segment [start, end] meets the box [low, high] (slab test).

    A segment that meets the box at its start alone does not count: the start is the wire's
    anchor, and an anchor on an obstacle's surface is where the wire is fixed (the rule of
    ``bodies/interference.py``); running along the surface or into the box from it counts.
    """
    direction = ends - starts
    with np.errstate(divide='ignore', invalid='ignore'):
        a = (low - starts) / direction
        b = (high - starts) / direction
    flat = direction == 0.0
    inside = (starts >= low) & (starts <= high)
    near = np.where(flat, np.where(inside, -np.inf, np.inf), np.minimum(a, b))
    far = np.where(flat, np.where(inside, np.inf, -np.inf), np.maximum(a, b))
    t0 = np.maximum(near.max(axis=1), 0.0)
    t1 = np.minimum(far.min(axis=1), 1.0)
    return (t0 <= t1) & (t1 > APEX_ONLY)


class Oracle:
    """What fine sampling proves about each item of one segment (see the module docstring)."""

    def __init__(self, robot, boxes, start, end, q0, q1):
        n = robot.wire_count
        s = np.linspace(0.0, 1.0, SAMPLES + 1)
        points = self._points(robot, s, start, end, q0, q1)
        angle = 2.0 * np.arccos(min(1.0, abs(q0 @ q1) / np.linalg.norm(q0)
                                    / np.linalg.norm(q1)))
        step = (np.linalg.norm(end - start) + np.linalg.norm(robot.attachments, axis=1)
                * angle) / SAMPLES  # each attachment point's motion between two samples
        self.lengths = np.linalg.norm(points - robot.anchors, axis=2)
        self.length_margins = np.minimum(self.lengths - robot.min_lengths,
                                         robot.max_lengths - self.lengths)
        self.length_gap = step
        pairs = np.array(robot.pairs)
        i, j = pairs[:, 0], pairs[:, 1]
        m, p = len(s), len(pairs)
        starts_i = np.broadcast_to(robot.anchors[i], (m, p, 3)).reshape(-1, 3)
        starts_j = np.broadcast_to(robot.anchors[j], (m, p, 3)).reshape(-1, 3)
        shared = np.broadcast_to(shared_pairs(robot, i, j), (m, p)).reshape(-1)
        self.distances = wire_distances(
            starts_i, (points[:, i] - robot.anchors[i]).reshape(-1, 3), starts_j,
            (points[:, j] - robot.anchors[j]).reshape(-1, 3), shared).reshape(m, p)
        self.pair_gap = step[i] + step[j]
        self.crossed = np.zeros(p, dtype=bool)
        determinants = self._determinants(robot, s, start, end, q0, q1)
        flips = np.sign(determinants[1:]) != np.sign(determinants[:-1])
        close = np.minimum(self.distances[1:], self.distances[:-1]) <= self.pair_gap
        for m, k in zip(*np.nonzero(flips & close)):
            self.crossed[k] |= self._met(robot, k, s[m], s[m + 1], start, end, q0, q1)
        self.box_hits = [np.array([slab_hits(robot.anchors[w] + 0 * points[:, w],
                                             points[:, w], low, high) for w in range(n)])
                         for low, high in boxes]

    @staticmethod
    def _points(robot, s, start, end, q0, q1):
        """Return the attachment points (len(s), n, 3) at fractions s."""
        centres = start + np.asarray(s)[:, None] * (end - start)
        return centres[:, None, :] + np.einsum('mij,nj->mni', matrices(slerp(q0, q1, s)),
                                               robot.attachments)

    @classmethod
    def _determinants(cls, robot, s, start, end, q0, q1):
        """Return every pair's coplanarity determinant (len(s), p) at fractions s."""
        pairs = np.array(robot.pairs)
        i, j = pairs[:, 0], pairs[:, 1]
        points = cls._points(robot, s, start, end, q0, q1)
        d = robot.anchors[j] - robot.anchors[i]
        return np.einsum('pk,mpk->mp', d, np.cross(points[:, i] - robot.anchors[i],
                                                   points[:, j] - robot.anchors[i]))

    @classmethod
    def _met(cls, robot, k, low, high, start, end, q0, q1):
        """Whether pair k's wires meet where its determinant changes sign in [low, high]."""
        sign = np.sign(cls._determinants(robot, [low], start, end, q0, q1)[0, k])
        for _ in range(60):  # bisection to the coplanar instant
            middle = 0.5 * (low + high)
            if np.sign(cls._determinants(robot, [middle], start, end, q0, q1)[0, k]) == sign:
                low = middle
            else:
                high = middle
        i, j = robot.pairs[k]
        points = cls._points(robot, [low], start, end, q0, q1)[0]
        distance = segment_distances(robot.anchors[[i]], (points[i] - robot.anchors[i])[None],
                                     robot.anchors[[j]], (points[j] - robot.anchors[j])[None])
        return distance[0] <= 1e-7

    def violated(self, robot):
        """Return the items (as the report names them) that the samples show violated."""
        items = {('pair', tuple(robot.pairs[k])) for k in np.flatnonzero(
            (self.distances <= 0.0).any(axis=0) | self.crossed)}
        items |= {('length', w) for w in np.flatnonzero((self.length_margins < 0.0).any(axis=0))}
        for hits in self.box_hits:
            items |= {('body', w) for w in np.flatnonzero(hits.any(axis=1))}
        return items

    def clear_by(self, robot, margin):
        """Return the pair and length items proved clear by more than ``margin``."""
        pairs = {('pair', tuple(robot.pairs[k])) for k in np.flatnonzero(
            self.distances.min(axis=0) - self.pair_gap > margin)}
        lengths = {('length', w) for w in np.flatnonzero(
            self.length_margins.min(axis=0) - self.length_gap > margin)}
        return pairs | lengths


@st.composite
def paths(draw):
    """Draw a robot, up to one box obstacle and a path of 2 to 4 poses turning up to 20°."""
    robot = draw(random_robots(max_wires=7, shared=True))
    boxes = []
    if draw(st.booleans()):
        centre = np.array(draw(st.tuples(*[st.floats(-2.0, 2.0)] * 3)))
        half = np.array(draw(st.tuples(*[st.floats(0.02, 0.5)] * 3)))
        boxes.append((centre - half, centre + half))
    try:
        robot = WireRobot(robot.anchors, robot.attachments, 0.2, 8.0, obstacles=tuple(
            Obstacle(f'box{k}', box_polyhedron(low, high, 'obstacles.box'))
            for k, (low, high) in enumerate(boxes)))
    except InputError:  # an anchor inside the box
        assume(False)
    count = draw(st.integers(2, 4))
    positions = [np.array(draw(st.tuples(*[st.floats(-0.5, 0.5)] * 3)))]
    euler = [np.array(draw(st.tuples(*[st.floats(-30.0, 30.0)] * 3)))]
    for _ in range(count - 1):
        positions.append(positions[-1] + draw(st.tuples(*[st.floats(-0.5, 0.5)] * 3)))
        euler.append(euler[-1] + draw(st.tuples(*[st.floats(-20.0, 20.0)] * 3)))
    quaternions = [matrix_to_quaternion(euler_zxz_to_matrix(*e)) for e in euler]
    return robot, boxes, np.array(positions), np.array(quaternions)


@settings(max_examples=40)
@given(paths())
def test_the_check_agrees_with_the_motion_sampled_finely(case):
    robot, boxes, positions, quaternions = case
    report = check_path(robot, positions, quaternions)
    violated, clear = set(), None
    for k in range(len(positions) - 1):
        oracle = Oracle(robot, boxes, positions[k], positions[k + 1], quaternions[k],
                        quaternions[k + 1])
        violated |= oracle.violated(robot)
        segment_clear = oracle.clear_by(robot, 1.5 * DEFAULT_RESOLUTION)
        clear = segment_clear if clear is None else clear & segment_clear
    named = _items(robot, report)
    if report.valid:
        assert not violated, violated
    assert violated <= named, (violated, named)
    assert not (clear & named), (clear & named, report.violations)


def _items(robot, report):
    """Return the items a report names, as Oracle.violated names them."""
    return {('pair', v.wires) if v.subject == 'pair' else
            ('length' if v.subject == 'length' else 'body', v.wire)
            for v in report.violations}


def _oracle_items(robot, boxes, positions, quaternions):
    """Return the items the oracle finds violated along a whole path."""
    items = set()
    for k in range(len(positions) - 1):
        items |= Oracle(robot, boxes, positions[k], positions[k + 1], quaternions[k],
                        quaternions[k + 1]).violated(robot)
    return items


def _line_crossings(robot, rotation):
    """Yield (pair, point, normal (2,)) at the middle of each finite-or-ray line piece at z=0."""
    for section in analyse_section(robot, rotation, 0.0).pair_sections:
        for piece in section.pieces:
            low = piece.t_min if np.isfinite(piece.t_min) else piece.t_max - 1.0
            high = piece.t_max if np.isfinite(piece.t_max) else low + 1.0
            direction = piece.direction / np.linalg.norm(piece.direction)
            yield ((section.i, section.j), piece.point + 0.5 * (low + high) * piece.direction,
                   np.array([-direction[1], direction[0]]), piece, direction)


def test_a_jump_across_an_interference_line_between_far_waypoints_is_invalid_there():
    """Three waypoints 0.4 m apart; the second segment crosses a line between them."""
    robot, rotation = paper_robot(bodies=False), euler_zxz_to_matrix(70.0, 30.0, 0.0)
    for pair, point, normal, _, along in _line_crossings(robot, rotation):
        start = np.array([*(point - 0.17 * normal - 0.4 * along), 0.0])
        middle = np.array([*(point - 0.17 * normal), 0.0])
        end = np.array([*(point + 0.23 * normal), 0.0])
        positions = np.array([start, middle, end])
        quaternions = np.array([FIG1] * 3)
        report = check_path(robot, positions, quaternions)
        if [v.wires for v in report.violations] == [pair]:
            break
    else:
        pytest.fail('no line of the paper robot crossed without other violations')
    (violation,) = report.violations
    assert not report.valid and report.certified
    assert violation.segment == 1 and violation.kind == ViolationKind.PAIR_CROSSING
    assert 0.4 < violation.fraction < 0.45  # the line is 0.17 of 0.4 along the segment
    # Neither waypoint is near the line: a check of the poses alone would pass.
    assert check_path(robot, positions[[0, 1]], quaternions[:2]).valid
    assert _oracle_items(robot, [], positions, quaternions) == {('pair', pair)}


def test_end_poses_on_both_sides_of_p_but_beside_the_region_are_valid():
    """C crosses a pair's plane P outside its interference region: no contact, valid."""
    robot, rotation = paper_robot(bodies=False), euler_zxz_to_matrix(70.0, 30.0, 0.0)
    i, j = 0, 2
    a_i, a_j = robot.anchors[i], robot.anchors[j]
    u, v = rotation @ robot.attachments[i] - a_i, rotation @ robot.attachments[j] - a_i
    d = a_j - a_i

    def side(c):  # the pair's coplanarity determinant: zero on P, linear in C
        return d @ np.cross(c + u, c + v)
    gradient = np.cross(v - u, d)  # side(c) = gradient . c + side(0)
    normal = gradient / np.linalg.norm(gradient)
    found = []
    for x in np.linspace(-1.0, 1.0, 41):
        for y in np.linspace(-1.0, 1.0, 41):
            c = np.array([x, y, 0.0])
            c = c - gradient * side(c) / (gradient @ gradient)  # onto P
            path = np.array([c - 0.1 * normal, c + 0.1 * normal])
            report = check_path(robot, path, np.array([FIG1, FIG1]))
            if report.valid:
                found.append((path, report))
        if found:
            break
    assert found, 'no point of P beside the region found'
    path, report = found[0]
    assert np.sign(side(path[0])) != np.sign(side(path[1]))
    assert report.certified and not report.violations
    assert not _oracle_items(robot, [], path, np.array([FIG1, FIG1]))


def test_a_wire_swept_across_a_thin_obstacle_between_waypoints_is_invalid():
    """A 1 cm fin where wire 0's middle passes halfway; at both waypoints the wire is clear."""
    robot, rotation = paper_robot(bodies=False), euler_zxz_to_matrix(70.0, 30.0, 0.0)
    start, end = np.array([-0.2, 0.05, 0.0]), np.array([0.2, 0.05, 0.0])
    wire = int(np.argmin(np.abs(robot.attachment_points(np.zeros(3), rotation)[:, 0]
                                - robot.anchors[:, 0])))  # the most nearly upright in x
    middle = 0.5 * (robot.anchors[wire] + robot.attachment_points(
        0.5 * (start + end), rotation)[wire])
    half = np.array([0.005, 0.05, 0.05])
    fin = Obstacle('fin', box_polyhedron(middle - half, middle + half, 'obstacles.fin'))
    robot = WireRobot(robot.anchors, robot.attachments, robot.min_lengths, robot.max_lengths,
                      obstacles=(fin,))
    quaternions = np.array([FIG1, FIG1])
    for c in (start, end):
        assert check_path(robot, np.array([c, c]), quaternions).valid
    report = check_path(robot, np.array([start, end]), quaternions)
    assert not report.valid
    assert any(v.kind == ViolationKind.OBSTACLE and v.wire == wire and v.obstacle == 'fin'
               for v in report.violations), report.violations
    oracle = _oracle_items(robot, [(middle - half, middle + half)], np.array([start, end]),
                           quaternions)
    assert ('body', wire) in oracle


def test_a_length_limit_crossed_mid_segment_and_back_is_invalid():
    """Wire 0's attachment point passes its anchor closest halfway: shortest there."""
    robot, rotation = paper_robot(bodies=False), euler_zxz_to_matrix(70.0, 30.0, 0.0)
    wire = 0
    towards = robot.anchors[wire] - rotation @ robot.attachments[wire]  # C at the origin
    across = np.cross(towards, [0.0, 0.0, 1.0])
    across /= np.linalg.norm(across)
    start, end = -0.4 * across, 0.4 * across
    ends = np.linalg.norm(towards + 0.4 * across)
    middle = np.linalg.norm(towards)
    minimum = robot.min_lengths.copy()
    minimum[wire] = 0.5 * (ends + middle)
    robot = WireRobot(robot.anchors, robot.attachments, minimum, robot.max_lengths)
    report = check_path(robot, np.array([start, end]), np.array([FIG1, FIG1]))
    mine = [v for v in report.violations if v.wire == wire and v.subject == 'length']
    assert not report.valid
    assert [v.kind for v in mine] == [ViolationKind.LENGTH_BELOW]
    assert 0.0 < mine[0].fraction < 0.5 and mine[0].value < 0.0
    assert ('length', wire) in _oracle_items(robot, [], np.array([start, end]),
                                             np.array([FIG1, FIG1]))


def test_a_grazing_near_miss_closer_than_the_resolution_is_unresolved_never_valid():
    """The path passes 0.2 mm beyond the end of an interference line: no contact, no proof."""
    robot, rotation = paper_robot(bodies=False), euler_zxz_to_matrix(70.0, 30.0, 0.0)
    for pair, _, normal, piece, along in _line_crossings(robot, rotation):
        if not np.isfinite(piece.t_min):
            continue
        tip = piece.point + piece.t_min * piece.direction - 2e-4 * along
        path = np.array([[*(tip - 0.1 * normal), 0.0], [*(tip + 0.1 * normal), 0.0]])
        report = check_path(robot, path, np.array([FIG1, FIG1]))
        if {v.wires for v in report.violations} == {pair}:
            break
    else:
        pytest.fail('no line end of the paper robot to pass beside')
    assert not report.valid and not report.certified
    assert all(v.kind == ViolationKind.UNRESOLVED for v in report.violations)
    oracle = Oracle(robot, [], path[0], path[1], FIG1, FIG1)
    k = robot.pairs.index(pair)
    assert 0.0 < oracle.distances[:, k].min() < DEFAULT_RESOLUTION
    assert not oracle.violated(robot)


@pytest.mark.parametrize('positions, quaternions, message', [
    ([[0, 0, 0]], [[0, 0, 0, 1]], 'at least 2'),
    ([[0, 0, 0], [np.nan, 0, 0]], [[0, 0, 0, 1]] * 2, 'pose 1: non-finite'),
    ([[0, 0, 0], [0, 0, 0]], [[0, 0, 0, 1], [0, 0, 0, 0]], 'pose 1: zero quaternion'),
    ([[0, 0, 0], [0, 0, 0]], [[0, 0, 0, 2], [0, 0, 0, 1]], 'pose 0: quaternion'),
])
def test_a_bad_path_is_refused_naming_the_pose(positions, quaternions, message):
    with pytest.raises(InputError, match=message):
        check_path(paper_robot(), positions, quaternions)


def test_the_margins_along_a_path_are_those_of_its_poses():
    robot = paper_robot(bodies=False)
    positions = np.array([[0.0, 0.0, 0.0], [0.2, 0.1, 0.0]])
    rows = path_margins(robot, positions, np.array([FIG1, FIG1]), samples_per_segment=4)
    assert rows.shape == (5, 5) and rows[0, 1] == 0.0 and rows[-1, 1] == 1.0
    report = check_path(robot, positions, np.array([FIG1, FIG1]))
    assert report.min_margin <= np.nanmin(rows[:, 2:]) + 1e-12


def test_an_anchor_on_an_obstacle_touches_it_only_where_the_wire_leaves_it():
    """The case hypothesis found: anchors on a box's edge, wires leaving it or running along."""
    box = Obstacle('box', box_polyhedron(np.array([-0.5, 0.0, -0.5]), np.array([0.5, 1.0, 0.5]),
                                         'obstacles.box'))
    # Wire 1 is anchored on the top edge of the face y = 0 and leaves the box upwards; wire
    # 2 is anchored on the same edge and runs down along that face.
    robot = WireRobot(np.array([[0.0, 0.0, 0.5], [0.2, 0.0, 0.5], [3.0, 3.0, 3.0]]),
                      np.array([[0.0, 0.0, 0.6], [0.2, 0.0, -0.4], [0.0, 0.0, 0.55]]), 0.05,
                      8.0, obstacles=(box,))
    report = check_path(robot, np.zeros((2, 3)), [[0.0, 0.0, 0.0, 1.0]] * 2)
    assert {v.wire for v in report.violations if v.subject == 'obstacle'} == {1}
    assert slab_hits(robot.anchors, robot.attachments, box.body.vertices.min(axis=0),
                     box.body.vertices.max(axis=0)).tolist() == [False, True, False]


def rotation_quaternion(axis, angle):
    """Return the unit quaternion (x, y, z, w) of a turn by ``angle`` about ``axis``."""
    axis = np.asarray(axis) / np.linalg.norm(axis)
    return np.append(np.sin(angle / 2.0) * axis, np.cos(angle / 2.0))


def quaternion_product(a, b):
    """Return a b (x, y, z, w)."""
    (ax, ay, az, aw), (bx, by, bz, bw) = a, b
    return np.array([aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw,
                     aw * bw - ax * bx - ay * by - az * bz])


UNIT_VECTORS = st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3).filter(
    lambda v: np.linalg.norm(v) > 0.1)
#: Turns from 1e-9 rad to pi; a third of them with the quaternions' cosine in [0.999, 1).
TURNS = (st.floats(-9.0, math.log10(math.pi)).map(lambda e: 10.0 ** e)
         | st.floats(0.0, 2.0 * math.acos(0.999)).filter(lambda a: a > 0.0))


@given(UNIT_VECTORS, st.floats(0.0, 2.0 * math.pi), UNIT_VECTORS, TURNS,
       st.sampled_from([1.0, -1.0]))
def test_no_point_of_the_platform_moves_faster_than_the_checks_rate_bound(
        start_axis, start_angle, axis, turn, sign):
    """
    The orientations the check evaluates, sampled densely: each attachment point's rate.

    Pure turns (C fixed), so that the bound is the turn's alone: |b_j| times the check's
    ``turn_bound``. Each sampled chord over its step is at most the bound, within the
    sampling's own rounding. The second quaternion of either sign (the shorter rotation).
    """
    robot = paper_robot()
    q0 = rotation_quaternion(start_axis, start_angle)
    q1 = sign * quaternion_product(q0, rotation_quaternion(axis, turn))
    positions = np.zeros((2, 3))
    s = np.linspace(0.0, 1.0, 401)
    orientations = np.array([pose_along(positions, [q0, q1], 0, t)[1] for t in s])
    points = np.einsum('mij,nj->mni', matrices(orientations), robot.attachments)
    sampled = np.linalg.norm(np.diff(points, axis=0), axis=2) / np.diff(s)[:, None]
    bound = np.linalg.norm(robot.attachments, axis=1) * turn_bound(*q0, *q1)
    rounding = 8 * np.finfo(float).eps * np.abs(points).max() / np.diff(s).min()
    assert (sampled <= bound + rounding).all(), (sampled.max(axis=0), bound)
    # The bound is not loose either: the turn it states is the one drawn.
    assert turn_bound(*q0, *q1) == pytest.approx(turn, rel=1e-6, abs=1e-11)


def test_a_length_limit_is_reported_where_it_is_first_crossed():
    """
    Wire 0 passes 0.6 m below its anchor in the middle of a 2 m segment, its minimum 1 m.

    Its length is sqrt(0.36 + (2 s - 1)^2): below 1 m from s = 0.1 exactly. The violation's
    fraction and clear_until lie either side of 0.1, within the resolution of motion.
    """
    robot, rotation = paper_robot(bodies=False), euler_zxz_to_matrix(70.0, 30.0, 0.0)
    wire = 0
    middle = robot.anchors[wire] - [0.0, 0.0, 0.6] - rotation @ robot.attachments[wire]
    start, end = middle - [1.0, 0.0, 0.0], middle + [1.0, 0.0, 0.0]
    minimum = robot.min_lengths.copy()
    minimum[wire] = 1.0
    robot = WireRobot(robot.anchors, robot.attachments, minimum, robot.max_lengths)
    report = check_path(robot, np.array([start, end]), np.array([FIG1, FIG1]))
    mine = [v for v in report.violations if v.subject == 'length' and v.wire == wire]
    assert mine and mine[0].kind == ViolationKind.LENGTH_BELOW, report.violations
    first = mine[0]
    assert first.clear_until <= 0.1 <= first.fraction
    assert (first.fraction - first.clear_until) * 2.0 <= DEFAULT_RESOLUTION


def test_a_wire_entering_a_thin_obstacle_is_reported_where_it_enters():
    """The fin of the sweep test: where wire 0 first meets it, by a dense slab test."""
    robot, rotation = paper_robot(bodies=False), euler_zxz_to_matrix(70.0, 30.0, 0.0)
    start, end = np.array([-0.2, 0.05, 0.0]), np.array([0.2, 0.05, 0.0])
    wire = int(np.argmin(np.abs(robot.attachment_points(np.zeros(3), rotation)[:, 0]
                                - robot.anchors[:, 0])))
    middle = 0.5 * (robot.anchors[wire] + robot.attachment_points(
        0.5 * (start + end), rotation)[wire])
    low, high = middle - [0.005, 0.05, 0.05], middle + [0.005, 0.05, 0.05]
    fin = Obstacle('fin', box_polyhedron(low, high, 'obstacles.fin'))
    robot = WireRobot(robot.anchors, robot.attachments, robot.min_lengths, robot.max_lengths,
                      obstacles=(fin,))
    report = check_path(robot, np.array([start, end]), np.array([FIG1, FIG1]))
    first = next(v for v in report.violations if v.kind == ViolationKind.OBSTACLE
                 and v.wire == wire)
    s = np.linspace(0.0, 1.0, 200_001)
    ends = (start + s[:, None] * (end - start)) + matrices(FIG1[None])[0] @ robot.attachments[wire]
    hits = slab_hits(np.broadcast_to(robot.anchors[wire], ends.shape), ends, low, high)
    entry = int(np.argmax(hits))
    assert hits[entry] and not hits[entry - 1]
    motion = np.linalg.norm(end - start)  # per unit s: no turn
    assert first.clear_until <= s[entry] and first.fraction >= s[entry - 1]
    assert (first.fraction - first.clear_until) * motion <= DEFAULT_RESOLUTION


#: The paper's plate (config/merlet2004_6wire.yaml): a hexagon, counter-clockwise, 2 cm thick.
HEXAGON = np.array([[0.25980762, 0.15], [0.0, 0.30], [-0.25980762, 0.15],
                    [-0.25980762, -0.15], [0.0, -0.30], [0.25980762, -0.15]])


def touches_plate(start, end):
    """
    Return whether each segment [start, end] (m, 3; platform frame) runs into the plate.

    Cyrus–Beck against the prism's eight half-spaces; meeting it at the start alone (the
    attachment point, on the plate) does not count, as in ``slab_hits``.
    """
    edges = np.roll(HEXAGON, -1, axis=0) - HEXAGON
    normals = np.column_stack([edges[:, 1], -edges[:, 0], np.zeros(6)])
    normals = np.vstack([normals, [[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]]])
    offsets = np.append(np.einsum('ij,ij->i', normals[:6, :2], HEXAGON), [0.01, 0.01])
    direction = end - start
    rate = direction @ normals.T  # (m, 8)
    room = offsets - start @ normals.T
    with np.errstate(divide='ignore', invalid='ignore'):
        t = room / rate
    t0 = np.where(rate < 0.0, t, -np.inf).max(axis=1).clip(0.0)
    t1 = np.where(rate > 0.0, t, np.inf).min(axis=1).clip(None, 1.0)
    outside = ((rate == 0.0) & (room < 0.0)).any(axis=1)
    return ~outside & (t0 <= t1) & (t1 > APEX_ONLY)


def test_a_wire_touching_the_end_effector_after_a_turn_is_reported_where_it_touches():
    """
    C still, the plate turning by 60 degrees about Z from CLEAR_POSE: wires run into it.

    Where by a dense sampling of the turn (this module's slerp and matrices): the first
    sample at which some wire's segment, seen from the plate, enters the hexagonal prism.
    """
    robot, (centre, q0) = paper_robot(), CLEAR_POSE
    q1 = quaternion_product(rotation_quaternion([0.0, 0.0, 1.0], math.radians(60.0)), q0)
    s = np.linspace(0.0, 1.0, 100_001)
    rotations = matrices(slerp(q0, q1, s))
    first = {}
    for wire in range(robot.wire_count):
        free = np.einsum('mji,j->mi', rotations, robot.anchors[wire] - centre)
        hits = touches_plate(np.broadcast_to(robot.attachments[wire], free.shape), free)
        if hits.any():
            first[wire] = int(np.argmax(hits))
    assert first and min(first.values()) > 0, first  # clear at the start, touching later
    report = check_path(robot, np.array([centre, centre]), np.array([q0, q1]))
    touching = [v for v in report.violations if v.kind == ViolationKind.END_EFFECTOR]
    assert touching, report.violations
    wire, entry = min(first.items(), key=lambda item: item[1])
    found = min(touching, key=lambda v: v.fraction)
    motion = np.linalg.norm(robot.anchors - centre, axis=1).max() * math.radians(60.0)
    assert found.clear_until <= s[entry] and found.fraction >= s[entry - 1]
    assert (found.fraction - found.clear_until) * motion <= DEFAULT_RESOLUTION
