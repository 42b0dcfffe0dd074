"""The per-pose figures: segment distances, translational margins, lengths."""

from brute_force import (ray_distance, segment_distance as brute_segment_distance, wedge_distance,
                         wire_distance)
from hypothesis import example, given, strategies as st
import numpy as np
import pytest
from robots import box_frame_robot, random_robots, rotations

from wire_interference.analysis.evaluation import PoseEvaluator
from wire_interference.analysis.robot import WireRobot
from wire_interference.geometry.segments import offset_segment_distance
from wire_interference.wires.pair import PairKind, wire_pairs

points = st.tuples(*[st.floats(-3.0, 3.0)] * 3).map(np.array)


@given(st.lists(st.tuples(points, points, points, points), min_size=1, max_size=8),
       st.sampled_from(['free', 'parallel', 'degenerate']))
def test_segment_distances_agree_with_brute_force(segments, shape):
    rows = []
    for p0, p1, q0, q1 in segments:
        if shape == 'parallel':
            q1 = q0 + 0.7 * (p1 - p0)
        elif shape == 'degenerate':
            p1 = p0.copy()
        rows.append((p0, p1, q0, q1))
    computed = [offset_segment_distance(*(p0 - q0), *(p1 - p0), *(q1 - q0))
                for p0, p1, q0, q1 in rows]
    expected = [brute_segment_distance(*row) for row in rows]
    np.testing.assert_allclose(computed, expected, atol=1e-9)


#: Two wires that cross at C, their region a wedge of nearly opposite edges (found by
#: hypothesis): there the reference once lost 2e-9 of its distance to cancellation.
FLAT_WEDGE = (WireRobot(np.array([[1.0, 1.192092896e-07, 0.0], [2.0, 0.0, 0.0]]),
                        np.array([[0.5, 0.0, 0.0], [0.0, 0.0, 0.0]]), 0.2, 8.0),
              np.eye(3), np.array([0.0, 2.0, 0.0]))


#: Two wires, one attached 1e-3 from C with a component of 6e-11, C 2 from the origin (found by
#: hypothesis): R b recovered as B - C lost that component's digits to C's, and the margin 2e-6.
SMALL_ATTACHMENT = (WireRobot(np.array([[0.0, 1e-3, 0.0], [0.0, 0.0, 0.0]]),
                              np.array([[0.0, 9.999999999999983e-04, 5.960464477539052e-11],
                                        [0.0, 0.0, 0.0]]), 0.2, 8.0),
                    np.array([[-0.6, 0.0, 0.8], [0.0, -1.0, 0.0], [0.8, 0.0, 0.6]]),
                    np.array([0.0, 0.0, 2.0]))


@given(random_robots(shared=True, max_wires=10), rotations(), points,
       st.randoms(use_true_random=False))
@example(*FLAT_WEDGE, None)
@example(*SMALL_ATTACHMENT, None)
def test_translational_margins_are_the_distances_to_the_regions(
        robot, rotation, position, random):
    report = PoseEvaluator(robot).evaluate(position, rotation)
    if random is not None:  # some pairs' first, as a status publication asks: then the rest
        pairs = range(len(robot.pairs))
        wanted = random.sample(pairs, random.randint(0, len(pairs)))
        report.translational_margins(np.array(wanted, dtype=np.int64))
    for k, pair in enumerate(wire_pairs(robot, rotation)):
        if pair.kind is PairKind.ANTIPARALLEL:
            assert report.pair_margins[k] == 0.0
            continue
        expected = min(wedge_distance(position, w.apex, w.first, w.second)
                       for w in pair.region.wedges)
        assert report.pair_margins[k] == pytest.approx(expected, rel=1e-6, abs=1e-9)
        assert report.pair_margins[k] >= report.pair_distances[k] - 1e-9
        distance = wire_distance(robot, rotation, position, pair.i, pair.j)
        assert report.pair_distances[k] == pytest.approx(distance, abs=1e-9)
        assert report.pair_kinds[k] == pair.kind.code


def test_margins_of_parallel_and_antiparallel_pairs():
    for crossed in (False, True):
        robot = box_frame_robot(crossed=crossed)
        position = np.array([0.1, -0.2, 0.3])
        report = PoseEvaluator(robot).evaluate(position, np.eye(3))
        for k, pair in enumerate(wire_pairs(robot, np.eye(3))):
            if pair.kind is PairKind.PARALLEL:
                expected = min(ray_distance(position, w.apex, w.first) for w in pair.region.wedges)
                assert report.pair_margins[k] == pytest.approx(expected)
            if pair.kind is PairKind.ANTIPARALLEL:
                assert report.pair_margins[k] == 0.0 and report.pair_interfering[k]


#: A wire of zero length, b on the axis of R (found by hypothesis on numba 0.58): the kernel gave
#: 0, numpy 1.4e-17, which no relative tolerance accepts.
ZERO_LENGTH = (WireRobot(np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.5], [0.5, 0.375, 0.0]]),
                         np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.5625], [0.5, 0.375, 0.0]]),
                         0.2, 8.0),
               np.array([[0.797752808988764, 0.26966292134831465, 0.5393258426966293],
                         [0.26966292134831465, 0.6404494382022472, -0.7191011235955057],
                         [-0.5393258426966293, 0.7191011235955057, 0.4382022471910112]]),
               np.zeros(3))


@given(random_robots(shared=True, max_wires=8), rotations(), points)
@example(*ZERO_LENGTH)
def test_lengths_and_their_margins(robot, rotation, position):
    report = PoseEvaluator(robot).evaluate(position, rotation)
    lengths = np.linalg.norm(robot.attachment_points(position, rotation) - robot.anchors, axis=1)
    rounding = 1e-12 * robot.scale  # of differences of points that far apart
    np.testing.assert_allclose(report.lengths, lengths, atol=rounding)
    np.testing.assert_allclose(report.length_margins, np.minimum(
        lengths - robot.min_lengths, robot.max_lengths - lengths), atol=rounding)
    assert report.within_limits.tolist() == ((lengths >= robot.min_lengths)
                                             & (lengths <= robot.max_lengths)).tolist()
