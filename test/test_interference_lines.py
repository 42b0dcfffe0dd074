"""Interference lines: the regions cut by Z = z, checked against brute force."""

import math

from brute_force import wedge_distance, wire_distance
from hypothesis import assume, given, strategies as st
import numpy as np
from robots import box_frame_robot, conditioning, paper_robot, random_robots, rotations

from wire_interference.analysis.robot import WireRobot
from wire_interference.geometry.tolerances import LEVEL_SLOPE, RELATIVE_TOLERANCE
from wire_interference.wires.interference_lines import pair_section, pair_sections
from wire_interference.wires.pair import PairKind, wire_pairs


def sample_parameters(piece, count=5):
    """Return parameters spread over a piece (6 long on a ray, around 0 on a whole line)."""
    if math.isinf(piece.t_min) and math.isinf(piece.t_max):
        return np.linspace(-3.0, 3.0, count)
    low = piece.t_min if math.isfinite(piece.t_min) else piece.t_max - 6.0
    high = piece.t_max if math.isfinite(piece.t_max) else low + 6.0
    return np.linspace(low, high, count)


def tolerance(robot, pair, scale):
    """
    Return the accuracy to expect of the interference lines of a pair.

    The lines include the region's border within RELATIVE_TOLERANCE x the robot's scale (a
    section running along a border keeps it); the pair's construction loses accuracy by its
    conditioning (``robots.conditioning``: near-parallel d and e, nearly coincident points);
    and the crossing of Z = z with a nearly level wedge edge is ill-conditioned by the inverse
    of the edge's slope.
    """
    slopes = [abs(w[2]) / np.linalg.norm(w) for wedge in pair.region.wedges
              for w in (wedge.first, wedge.second)]
    slope = min([s for s in slopes if s > LEVEL_SLOPE] or [1.0])
    return (RELATIVE_TOLERANCE * robot.scale + 1e-9 * scale
            + 1e-14 * scale * conditioning(pair.d, pair.e, robot.scale) + 1e-15 * scale / slope)


@given(random_robots(max_wires=10), rotations(), st.floats(-2.0, 2.0))
def test_every_point_of_an_interference_line_is_a_crossing(robot, rotation, z):
    for pair in wire_pairs(robot, rotation):
        if pair.kind is not PairKind.GENERAL:
            continue
        section = pair_section(pair, z, robot.scale)
        for piece in section.pieces:
            for t in sample_parameters(piece):
                position = np.array([*piece.at(t), z])
                scale = max(1.0, float(np.linalg.norm(position)))
                distance = wire_distance(robot, rotation, position, pair.i, pair.j)
                assert distance <= tolerance(robot, pair, scale)


def distance_to_section(section, point):
    """Return the 2-D distance from a point to the pieces and points of a PairSection."""
    distances = [float(np.linalg.norm(point - p)) for p in section.points]
    for piece in section.pieces:
        t = float((point - piece.point) @ piece.direction)
        distances.append(float(np.linalg.norm(point - piece.at(min(max(
            t, piece.t_min), piece.t_max)))))
    for wedge in section.regions:
        distances.append(wedge_distance(np.array([*point, 0.0]), np.array([*wedge.apex, 0.0]),
                                        np.array([*wedge.first, 0.0]),
                                        np.array([*wedge.second, 0.0])))
    return min(distances, default=math.inf)


@given(random_robots(max_wires=10), rotations(), st.floats(0.0, 1.0), st.floats(0.0, 1.0))
def test_positions_where_the_wires_meet_lie_on_the_lines_of_their_height(robot, rotation, s,
                                                                         t):
    """C built from eq. (1) with l_j = s, l_i = t in [0, 1] is on the section at its height."""
    assume(abs(t - s) > 0.05)
    rotated = robot.attachments @ rotation.T
    for pair in wire_pairs(robot, rotation):
        if pair.kind is not PairKind.GENERAL:
            continue
        position = (robot.anchors[pair.i] - rotated[pair.i]
                    + ((1 - s) * pair.d + s * pair.e) / (t - s))
        scale = max(1.0, float(np.linalg.norm(position)))
        height = position[2]
        if pair.plane.height is not None:
            # P within RELATIVE_TOLERANCE of horizontal is taken as horizontal: the region
            # then lies at P's height, within that tolerance times the distance.
            assert abs(height - pair.plane.height) <= 2 * RELATIVE_TOLERANCE * (
                robot.scale + scale)
            height = pair.plane.height
        section = pair_section(pair, height, robot.scale)
        allowed = 1e3 * tolerance(robot, pair, scale)
        assert distance_to_section(section, position[:2]) <= allowed


def test_the_papers_eq2_case_gives_a_two_dimensional_section():
    robot = paper_robot()
    pairs = {(p.i, p.j): p for p in wire_pairs(robot, np.eye(3))}
    in_plane = pair_section(pairs[(0, 1)], 1.5, robot.scale)
    assert len(in_plane.regions) == 2 and not in_plane.pieces
    for wedge, expected in zip(in_plane.regions, pairs[(0, 1)].region.wedges):
        np.testing.assert_allclose(wedge.apex, expected.apex[:2])
    rng = np.random.default_rng(3)
    for wedge in in_plane.regions:
        for a, b in rng.uniform(0.0, 2.0, (10, 2)):
            point = wedge.apex + a * wedge.first + b * wedge.second
            position = np.array([*point, 1.5])
            assert wire_distance(robot, np.eye(3), position, 0, 1) <= 1e-12
    assert pair_section(pairs[(0, 1)], 1.4, robot.scale).empty


def test_a_section_along_a_border_of_the_region_keeps_that_border():
    """At identity and Z = 1.5, the section runs along an edge of a wedge of pair 1-4."""
    robot = paper_robot()
    pair = next(p for p in wire_pairs(robot, np.eye(3)) if (p.i, p.j) == (0, 3))
    section = pair_section(pair, 1.5, robot.scale)
    assert len(section.pieces) == 1
    piece = section.pieces[0]
    assert math.isinf(piece.t_min) != math.isinf(piece.t_max)
    for t in sample_parameters(piece):
        position = np.array([*piece.at(t), 1.5])
        assert wire_distance(robot, np.eye(3), position, 0, 3) <= 1e-12


def test_a_section_through_the_apex_only_gives_an_isolated_point():
    anchors = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 1.0], [3.0, 3.0, 3.0]])
    attachments = np.array([[0.0, 0.0, 0.0], [0.0, 1.0, 0.5], [0.2, 0.2, 0.2]])
    robot = WireRobot(anchors, attachments, 0.0, 9.0)
    pair = wire_pairs(robot, np.eye(3))[0]
    section = pair_section(pair, 1.0, robot.scale)
    assert not section.pieces
    assert len(section.points) == 1
    np.testing.assert_allclose(section.points[0], [1.0, 0.0], atol=1e-12)
    assert wire_distance(robot, np.eye(3), np.array([1.0, 0.0, 1.0]), 0, 1) <= 1e-12
    for wedge in pair.region.wedges:
        assert wedge_distance(np.array([1.0, 0.0, 1.0]), wedge.apex, wedge.first,
                              wedge.second) <= 1e-12 or wedge.apex[2] < 0.0


def test_parallel_pairs_cross_a_section_at_points_and_antiparallel_ones_everywhere():
    """The rays of vertical parallel pairs start beyond the frame, at |Z| = 1.35."""
    robot = box_frame_robot()
    sections = [pair_section(p, 1.5, robot.scale) for p in wire_pairs(robot, np.eye(3))
                if p.kind is PairKind.PARALLEL]
    vertical = [s for s in sections if s.points]
    assert len(vertical) == 4 and all(not s.pieces for s in vertical)
    for section in vertical:
        for point in section.points:
            position = np.array([*point, 1.5])
            assert wire_distance(robot, np.eye(3), position, section.i, section.j) <= 1e-12
    crossed = box_frame_robot(crossed=True)
    everywhere = [pair_section(p, 0.3, crossed.scale) for p in wire_pairs(crossed, np.eye(3))
                  if p.kind is PairKind.ANTIPARALLEL]
    assert len(everywhere) == 4 and all(s.everywhere for s in everywhere)


@given(random_robots(max_wires=10), rotations(), st.floats(-2.0, 2.0))
def test_the_compiled_sections_of_all_pairs_are_those_of_the_pair_objects(robot, rotation, z):
    """The kernels (``regions_into``, ``sections_into``) against the pair objects."""
    compiled = pair_sections(robot, rotation, z)
    for pair, fast in zip(wire_pairs(robot, rotation), compiled):
        slow = pair_section(pair, z, robot.scale)
        assert (fast.i, fast.j, fast.kind, fast.everywhere) == (
            slow.i, slow.j, slow.kind, slow.everywhere)
        assert (len(fast.pieces), len(fast.points), len(fast.regions)) == (
            len(slow.pieces), len(slow.points), len(slow.regions))
        accuracy = tolerance(robot, pair, robot.scale) if pair.kind is PairKind.GENERAL else (
            1e-12 * robot.scale)
        for one, other in zip(fast.pieces, slow.pieces):
            assert np.allclose(one.point, other.point, rtol=0, atol=accuracy)
            assert np.allclose(one.direction, other.direction, rtol=0, atol=1e-9)
            assert one.t_min == other.t_min
            assert one.t_max == other.t_max or abs(one.t_max - other.t_max) <= accuracy
        for one, other in zip(fast.points, slow.points):
            assert np.allclose(one, other, rtol=0, atol=accuracy)
        for one, other in zip(fast.regions, slow.regions):
            for a, b in ((one.apex, other.apex), (one.first, other.first),
                         (one.second, other.second)):
                assert np.allclose(a, b, rtol=1e-9, atol=accuracy)
