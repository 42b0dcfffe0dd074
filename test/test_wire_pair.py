"""§3: interference plane, constraint and separating planes, interference region."""

from brute_force import segment_distance, wedge_distance, wire_distance
from hypothesis import assume, given, strategies as st
import numpy as np
import pytest
from robots import box_frame_robot, conditioning, paper_robot, random_robots, rotations

from wire_interference.analysis.robot import WireRobot
from wire_interference.geometry.arrangement import line_from_coefficients, region_border
from wire_interference.geometry.rotation import euler_zxz_to_matrix
from wire_interference.wires.pair import (AFFINE_CONSTRAINT_PLANES, PairKind, wire_pair,
                                          wire_pairs)


def general_pairs(robot, rotation):
    return [pair for pair in wire_pairs(robot, rotation) if pair.kind is PairKind.GENERAL]


def region_distance(pair, point):
    return min(wedge_distance(point, w.apex, w.first, w.second) for w in pair.region.wedges)


def unit(vector):
    return vector / np.linalg.norm(vector)


def accuracy(pair, scale):
    """
    Return the accuracy to expect of the §3 construction for a pair, as a length.

    Rounding grows with the pair's conditioning (``robots.conditioning``): near-parallel
    pairs (the construction is used down to 1e-9 rad) and pairs of nearly coincident
    anchors or attachments get a wider tolerance.
    """
    return 1e-9 * scale + 1e-14 * scale * conditioning(pair.d, pair.e, scale)


@given(random_robots(), rotations())
def test_constraint_planes_have_the_papers_parallelism(robot, rotation):
    for pair in general_pairs(robot, rotation):
        planes = pair.constraint_planes
        np.testing.assert_array_equal(planes.numerator_i.gradient, planes.numerator_j.gradient)
        np.testing.assert_allclose(planes.numerator_i_minus_denominator.gradient,
                                   planes.numerator_j_minus_denominator.gradient,
                                   atol=1e-12 * np.linalg.norm(pair.d) ** 2)
        # N(l_i) - N(l_j) = |d x e|^2 > 0: the two parallel planes never coincide.
        n_squared = float(np.cross(pair.d, pair.e) @ np.cross(pair.d, pair.e))
        assert planes.numerator_i.offset - planes.numerator_j.offset == pytest.approx(
            n_squared, rel=1e-9)


@given(random_robots(), rotations(), st.floats(0.0, 1.0), st.floats(0.0, 1.0))
def test_positions_where_the_wires_meet_by_definition_are_in_the_region(robot, rotation, s, t):
    """C built from eq. (1) with l_j = s, l_i = t in [0, 1] is on P and in the region."""
    assume(abs(t - s) > 0.05)
    rotated = robot.attachments @ rotation.T
    for pair in general_pairs(robot, rotation):
        a_i, p_i = robot.anchors[pair.i], rotated[pair.i]
        position = a_i - p_i + ((1 - s) * pair.d + s * pair.e) / (t - s)
        scale = max(1.0, float(np.linalg.norm(position)))
        tolerance = accuracy(pair, scale)
        assert wire_distance(robot, rotation, position, pair.i, pair.j) <= 1e-9 * scale
        assert abs(pair.plane.signed_distance(position)) <= tolerance
        assert region_distance(pair, position) <= tolerance
        # l_i, l_j are as ill-conditioned, and without a unit.
        l_i, l_j = pair.constraint_planes.wire_parameters(position)
        ratio = 1e-9 + 1e-14 * conditioning(pair.d, pair.e, scale)
        assert (l_i, l_j) == (pytest.approx(t, abs=ratio), pytest.approx(s, abs=ratio))


@given(random_robots(), rotations(), st.floats(-4.0, 4.0), st.floats(-4.0, 4.0))
def test_points_of_the_plane_interfere_exactly_where_the_region_says(robot, rotation, a, b):
    """Brute force on P: segment distance 0 exactly on the region, positive elsewhere."""
    rotated = robot.attachments @ rotation.T
    for pair in general_pairs(robot, rotation):
        position = robot.anchors[pair.i] - rotated[pair.i] + a * pair.d + b * pair.e
        scale = max(1.0, float(np.linalg.norm(position)))
        distance = wire_distance(robot, rotation, position, pair.i, pair.j)
        if distance <= 1e-10 * scale:
            assert region_distance(pair, position) <= accuracy(pair, scale)
        elif distance > 1e-6 * scale:
            assert region_distance(pair, position) > 0.0
            assert not pair.constraint_planes.inside(position)


@given(random_robots(), rotations(), st.floats(-4.0, 4.0), st.floats(-4.0, 4.0),
       st.floats(1e-3, 2.0), st.booleans())
def test_points_off_the_plane_never_interfere(robot, rotation, a, b, height, below):
    rotated = robot.attachments @ rotation.T
    for pair in general_pairs(robot, rotation):
        position = (robot.anchors[pair.i] - rotated[pair.i] + a * pair.d + b * pair.e
                    + (-height if below else height) * pair.plane.normal)
        assert wire_distance(robot, rotation, position, pair.i, pair.j) > 0.0
        assert region_distance(pair, position) > 0.0


@given(random_robots(), rotations())
def test_region_is_the_two_opposite_wedges_of_perreault(robot, rotation):
    """Cross-check of the §3.2 construction against the known closed form."""
    rotated = robot.attachments @ rotation.T
    for pair in general_pairs(robot, rotation):
        a_i, a_j = robot.anchors[pair.i], robot.anchors[pair.j]
        p_i, p_j = rotated[pair.i], rotated[pair.j]
        expected = [(a_j - p_i, {tuple(unit(pair.d)), tuple(unit(pair.e))}),
                    (a_i - p_j, {tuple(unit(-pair.d)), tuple(unit(-pair.e))})]
        assert len(pair.region.wedges) == 2
        for wedge in pair.region.wedges:
            apex, edges = min(expected, key=lambda ex: np.linalg.norm(ex[0] - wedge.apex))
            assert np.linalg.norm(apex - wedge.apex) <= accuracy(pair, robot.scale)
            got = [unit(wedge.first), unit(wedge.second)]
            for edge in edges:
                assert min(np.linalg.norm(np.array(edge) - g) for g in got) <= 1e-7


def test_separating_planes_bound_the_positive_denominator_wedge_and_mirrors_the_other():
    robot, rotation = paper_robot(), euler_zxz_to_matrix(70, 30, 0)
    for pair in general_pairs(robot, rotation):
        separating = pair.separating_planes
        planes = pair.constraint_planes
        # With n = d x e the paper's test always picks these planes.
        assert separating.s1 is planes.numerator_j
        assert separating.s2 is planes.numerator_i_minus_denominator
        assert separating.s3 is planes.denominator
        for wedge in pair.region.wedges:
            sign = np.sign(planes.denominator(wedge.apex + wedge.first + wedge.second))
            bounding = (separating.s1, separating.s2) if sign > 0 else (
                separating.s1_mirror, separating.s2_mirror)
            for plane in bounding:
                assert abs(plane(wedge.apex)) <= 1e-9 * np.linalg.norm(plane.gradient)


def test_s1_s2_s3_alone_find_only_one_of_the_two_wedges():
    """Why the mirrors exist: the three separating planes of §3.1 border one wedge only."""
    robot, rotation = paper_robot(), euler_zxz_to_matrix(70, 30, 0)
    pair = general_pairs(robot, rotation)[3]
    u = unit(pair.d)
    v = np.cross(pair.plane.normal, u)
    origin = pair.region.wedges[0].apex
    lines = [line_from_coefficients(f.gradient @ u, f.gradient @ v, f(origin))
             for f in pair.separating_planes.planes()[:3]]
    chains = region_border(
        lines,
        lambda xy: pair.constraint_planes.inside(origin + xy[:, :1] * u + xy[:, 1:] * v),
        1e-9)
    assert len(chains) == 1


def test_eq2_horizontal_interference_plane_of_the_paper_robot():
    """Eq. (2): equal anchor heights and equal attachment heights give P: Z = za - Bz."""
    robot = paper_robot()
    rotation = euler_zxz_to_matrix(70, 30, 0)
    pair = wire_pairs(robot, rotation)[0]
    assert (pair.i, pair.j) == (0, 1)
    bz = (rotation @ robot.attachments[0])[2]
    assert bz == pytest.approx((rotation @ robot.attachments[1])[2])
    assert pair.plane.height == pytest.approx(1.5 - bz)
    at_identity = {(p.i, p.j): p.plane.height for p in general_pairs(robot, np.eye(3))}
    assert at_identity[(0, 1)] == at_identity[(0, 2)] == at_identity[(1, 2)] == 1.5
    assert at_identity[(3, 4)] == at_identity[(3, 5)] == at_identity[(4, 5)] == -1.5
    assert at_identity[(0, 3)] is None


def test_box_frame_robot_has_12_parallel_pairs_that_never_cross_off_their_rays():
    robot = box_frame_robot()
    pairs = wire_pairs(robot, np.eye(3))
    parallel = [p for p in pairs if p.kind is PairKind.PARALLEL]
    assert len(pairs) == 28 and len(parallel) == 12
    rng = np.random.default_rng(1)
    for pair in parallel:
        assert len(pair.region.wedges) == 2
        for ray in pair.region.wedges:
            for t in (0.0, 0.3, 2.0):
                on_ray = ray.apex + t * ray.first
                assert wire_distance(robot, np.eye(3), on_ray, pair.i, pair.j) <= 1e-12
            near = ray.apex + ray.first + 1e-4 * unit(np.cross(ray.first, [0.3, 0.5, 0.7]))
            assert wire_distance(robot, np.eye(3), near, pair.i, pair.j) > 0.0
        for position in rng.uniform(-1.0, 1.0, (50, 3)):
            assert wire_distance(robot, np.eye(3), position, pair.i, pair.j) > 1e-6


def test_antiparallel_pairs_cross_at_every_position():
    robot = box_frame_robot(crossed=True)
    pairs = wire_pairs(robot, np.eye(3))
    antiparallel = [p for p in pairs if p.kind is PairKind.ANTIPARALLEL]
    assert len(antiparallel) == 4
    rng = np.random.default_rng(2)
    for pair in antiparallel:
        assert pair.region.everywhere and not pair.region.wedges
        for position in rng.uniform(-1.5, 1.5, (50, 3)):
            assert wire_distance(robot, np.eye(3), position, pair.i, pair.j) <= 1e-12


@pytest.mark.parametrize('angle', [0.0, 1e-15, 1e-12, 1e-10, 1e-9, 2e-9, 1e-8, 1e-6, 1e-3])
@pytest.mark.parametrize('sign', [1.0, -1.0])
def test_near_parallel_pairs_give_finite_results(angle, sign):
    anchors = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 3.0, 1.0]])
    direction = sign * np.array([np.cos(angle), np.sin(angle), 0.0])
    attachments = np.array([[0.0, 0.0, 0.0], 0.2 * direction, [0.1, 0.1, 0.1]])
    robot = WireRobot(anchors, attachments, 0.0, 5.0)
    pair = wire_pair(robot.anchors, robot.attachments, 0, 1)
    assert np.isfinite(pair.angle)
    if angle <= 1e-9:
        assert pair.kind is (PairKind.PARALLEL if sign > 0 else PairKind.ANTIPARALLEL)
        return
    assert pair.kind is PairKind.GENERAL
    for wedge in pair.region.wedges:
        assert np.all(np.isfinite(wedge.apex))
        assert np.all(np.isfinite(wedge.first)) and np.all(np.isfinite(wedge.second))
    # A point built from eq. (1) is still found in the region.
    position = robot.anchors[0] - attachments[0] + (0.5 * pair.d + 0.5 * pair.e) / 0.25
    assert region_distance(pair, position) <= 1e-7
    segments = robot.anchors[0], position + attachments[0], robot.anchors[1], position + \
        attachments[1]
    assert segment_distance(*segments) <= 1e-9


@given(random_robots(), rotations())
def test_in_the_affine_coordinates_of_p_every_pair_has_the_same_five_planes(robot, rotation):
    """Why §3.2 runs once: C = A_i - p_i + a d + b e maps each pair's planes onto the same."""
    for pair in general_pairs(robot, rotation):
        rotated = robot.attachments @ rotation.T
        origin = robot.anchors[pair.i] - rotated[pair.i]
        squared = float(np.cross(pair.d, pair.e) @ np.cross(pair.d, pair.e))
        for f, g in zip(pair.constraint_planes.functions(), AFFINE_CONSTRAINT_PLANES.functions()):
            got = np.array([f.gradient @ pair.d, f.gradient @ pair.e, f(origin)]) / squared
            np.testing.assert_allclose(got, [*g.gradient, g.offset], rtol=0, atol=1e-12 + 1e-14 * (
                conditioning(pair.d, pair.e, robot.scale)))
