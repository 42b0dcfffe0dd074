"""The total orientation workspace (analysis.total_workspace) against per-pose evaluation."""

import math

from hypothesis import given, settings, strategies as st
import numpy as np
import pytest
from robots import paper_robot

from wire_interference.analysis.evaluation import PoseEvaluator
from wire_interference.analysis.octree import leaves_of
from wire_interference.analysis.orientation_sets import (EULER_BOX, euler_box,
                                                         orientation_margin,
                                                         representative_into, tilt_cone,
                                                         turn_axes_into)
from wire_interference.analysis.total_workspace import (_covered, _facet_bound, _joined,
                                                        _spans_volume, analyse_total_workspace,
                                                        TotalLeaf)
from wire_interference.analysis.workspace import analyse_workspace
from wire_interference.analysis.workspace import WorkspaceLeaf
from wire_interference.errors import InputError
from wire_interference.geometry.rotation import euler_zxz_to_matrix
import workspace_oracle

#: Coarse enough for the tests to be quick; the proofs do not depend on it.
RESOLUTION = 5.0 / 32.0
#: The demo's orientation (with the plate), and the sets around it.
EULER = (20.0, 30.0, 0.0)
SETS = {'Euler box': lambda: euler_box(EULER, (2.0, 2.0, 2.0)),
        'tilt cone': lambda: tilt_cone(euler_zxz_to_matrix(*EULER), 3.0, 3.0)}


@pytest.fixture(scope='module')
def robot():
    return paper_robot(True)


@pytest.fixture(scope='module', params=sorted(SETS))
def case(request, robot):
    orientations = SETS[request.param]()
    return orientations, analyse_total_workspace(robot, orientations, resolution=RESOLUTION)


def angle_between(first, second):
    """Return the angle of the rotation taking ``first`` to ``second`` (3, 3 each)."""
    cosine = (np.trace(first.T @ second) - 1.0) / 2.0
    return math.acos(min(1.0, max(-1.0, cosine)))


def draws_in(analysis, code, count, seed):
    """Return ``count`` points drawn uniformly from the leaves of class ``code``."""
    generator = np.random.default_rng(seed)
    leaves = analysis.leaves
    rows = np.flatnonzero(leaves['class'] == code)
    volume = np.prod(leaves['upper'][rows] - leaves['lower'][rows], axis=1)
    chosen = rows[generator.choice(len(rows), size=count, p=volume / volume.sum())]
    return leaves['lower'][chosen] + generator.random((count, 3)) * (
        leaves['upper'][chosen] - leaves['lower'][chosen])


def box_and_normal(generator, length):
    """Return a random box (low, size, its middle (3,) each) and a normal (``length``,)."""
    low, size = generator.uniform(-1.0, 1.0, 3), generator.uniform(0.1, 1.0, 3)
    return low, size, low + 0.5 * size, generator.normal(size=length)


def free_pose(report):
    return bool(np.all(report.length_margins >= 0.0)) and not report.interfering


@settings(max_examples=300, deadline=None)
@given(st.lists(st.floats(-180.0, 180.0), min_size=3, max_size=3))
def test_an_euler_box_turns_as_the_paper_s_angles(angles):
    orientations = euler_box(angles, (0.0, 0.0, 0.0))
    assert np.allclose(orientations.rotation(np.radians(angles)), euler_zxz_to_matrix(*angles),
                       atol=1e-12)


@settings(max_examples=300, deadline=None)
@given(st.sampled_from(sorted(SETS)), st.integers(0, 2**32 - 1))
def test_the_angle_between_two_orientations_of_a_set_is_bounded(name, seed):
    """The module's bound: the 1-norm of the Euler steps, |dt| + |dgamma| in a cone."""
    orientations = SETS[name]()
    first, second = orientations.sample(np.random.default_rng(seed), 2)
    steps = np.abs(first - second)
    bound = steps.sum() if name == 'Euler box' else math.hypot(*steps[:2]) + steps[2]
    angle = angle_between(orientations.rotation(first), orientations.rotation(second))
    assert angle <= bound + 1e-12
    assert angle_between(orientations.rotation(0.5 * (orientations.lower + orientations.upper)),
                         orientations.rotation(first)) <= orientations.spread + 1e-12


def oracle_rotation(kind, base, q):
    """Return R(q) of a set of ``kind`` by the oracle's rotations (no code shared)."""
    if kind == EULER_BOX:
        return workspace_oracle.rotation_zxz(*q)
    angle = math.hypot(q[0], q[1])
    tilt = np.eye(3) if angle == 0.0 else workspace_oracle.axis_angle(
        (q[0] / angle, q[1] / angle, 0.0), angle)
    return base @ tilt @ workspace_oracle.rotation_zxz(q[2], 0.0, 0.0)


@settings(max_examples=300, deadline=None)
@given(st.sampled_from((0, 1)), st.integers(0, 2**32 - 1))
def test_a_box_of_parameters_turns_as_its_first_order_axes_say(kind, seed):
    """
    Taylor's form of ``turn_axes_into``: g . v(D) is its axes' linear part within the remainder.

    D = R(q') R(q)^T, v(D) the axial vector of its skew part; a wrong axis is off to first
    order in the box's size, far beyond the remainder, which is second order.
    """
    generator = np.random.default_rng(seed)
    base = workspace_oracle.rotation_zxz(*generator.uniform(-math.pi, math.pi, 3))
    centre = generator.uniform(-1.0, 1.0, 3) * (1.0 if kind == EULER_BOX else 0.3)
    half = generator.uniform(0.0, 0.1, 3)
    lower, upper = centre - half, centre + half
    q, axes = np.empty(3), np.empty((3, 3))
    if representative_into(kind, 1.0, lower, upper, q) < 0.0:
        return
    rotation = oracle_rotation(kind, base, q)
    remainder = turn_axes_into(kind, base.ravel(), lower, upper, q, rotation.ravel(), axes)
    reach = np.maximum(q - lower, upper - q)
    for other in lower + generator.random((20, 3)) * (upper - lower):
        turn = oracle_rotation(kind, base, other) @ rotation.T
        v = 0.5 * np.array([turn[2, 1] - turn[1, 2], turn[0, 2] - turn[2, 0],
                            turn[1, 0] - turn[0, 1]])
        g = generator.normal(size=3)
        linear = sum((g @ axes[k]) * (other[k] - q[k]) / reach[k]
                     for k in range(3) if reach[k] > 0.0)
        assert abs(g @ v - linear) <= remainder * np.linalg.norm(g) + 1e-12
        assert abs(g @ v) <= np.abs(axes @ g).sum() + remainder * np.linalg.norm(g) + 1e-12


def test_a_cone_tilts_the_platform_s_axis_within_its_tilt():
    cone = tilt_cone(euler_zxz_to_matrix(*EULER), 3.0, 10.0)
    axis = euler_zxz_to_matrix(*EULER)[:, 2]
    tilts = [math.degrees(math.acos(min(1.0, axis @ cone.rotation(q)[:, 2])))
             for q in cone.sample(np.random.default_rng(3), 2000)]
    assert max(tilts) <= 3.0 + 1e-9
    assert max(tilts) > 2.9


@pytest.mark.slow
def test_free_leaves_are_free_for_every_orientation_of_the_set(case, robot):
    """10^5 draws of C in the free leaves and R in the set: no exception."""
    orientations, analysis = case
    assert analysis.volumes['free'] > 0.0
    points = draws_in(analysis, TotalLeaf.FREE, 100_000, 1)
    parameters = orientations.sample(np.random.default_rng(2), len(points))
    evaluator = PoseEvaluator(robot)
    wrong = [(point, q) for point, q in zip(points, parameters)
             if not free_pose(evaluator.evaluate(point, orientations.rotation(q)))]
    assert wrong == []


@pytest.mark.slow
def test_witnesses_really_violate(case, robot):
    """Each out or witnessed leaf's pose is not free, with R in the set and C in the leaf."""
    orientations, analysis = case
    leaves = analysis.leaves
    evaluator = PoseEvaluator(robot)
    proved = np.flatnonzero(np.isin(leaves['class'], (TotalLeaf.OUT, TotalLeaf.WITNESSED)))
    assert len(proved) > 0
    for leaf in proved:
        position, rotation = analysis.witness_pose(leaf)
        assert np.all(leaves['lower'][leaf] <= position)
        assert np.all(position <= leaves['upper'][leaf])
        q = leaves['witness'][leaf, 3:]
        assert np.all(orientations.lower <= q) and np.all(q <= orientations.upper)
        assert math.hypot(*q[:2]) <= orientations.tilt + 1e-12 or orientations.tilt == 0.0
        assert not free_pose(evaluator.evaluate(position, rotation))


def test_out_leaves_are_out_everywhere_at_their_orientation(case, robot):
    orientations, analysis = case
    evaluator = PoseEvaluator(robot)
    points = draws_in(analysis, TotalLeaf.OUT, 20_000, 4)
    rows = leaves_of(analysis.leaves, points)
    assert not any(free_pose(evaluator.evaluate(point, analysis.witness_pose(row)[1]))
                   for point, row in zip(points, rows))


@pytest.mark.slow
def test_a_set_of_spread_zero_agrees_with_the_fixed_orientation_analysis(robot):
    rotation = euler_zxz_to_matrix(*EULER)
    fixed = analyse_workspace(robot, rotation, resolution=RESOLUTION)
    total = analyse_total_workspace(robot, euler_box(EULER, (0.0, 0.0, 0.0)),
                                    resolution=RESOLUTION)
    assert total.box == fixed.box
    # Both certify the same set: each one's proved part lies within the other's bounds.
    assert total.volumes['free'] <= fixed.volumes['free_upper']
    assert fixed.volumes['free'] <= total.volumes['free_upper']
    assert total.volumes['out'] <= fixed.volumes['out'] + fixed.volumes['body'] + (
        fixed.volumes['undecided'])
    free_points = draws_in(total, TotalLeaf.FREE, 20_000, 5)
    fixed_classes = fixed.leaves['class'][leaves_of(fixed.leaves, free_points)]
    assert not np.isin(fixed_classes, (WorkspaceLeaf.OUT, WorkspaceLeaf.BODY)).any()
    out_points = draws_in(total, TotalLeaf.OUT, 20_000, 6)
    fixed_classes = fixed.leaves['class'][leaves_of(fixed.leaves, out_points)]
    assert not np.isin(fixed_classes, (WorkspaceLeaf.FREE, WorkspaceLeaf.SPLIT)).any()
    not_free = (WorkspaceLeaf.OUT, WorkspaceLeaf.BODY, WorkspaceLeaf.BODY_BORDER)
    assert np.mean(np.isin(fixed_classes, not_free)) > 0.95
    assert np.mean(fixed_classes == WorkspaceLeaf.BODY) > 0.1
    # Useful, not only sound: the plate's regions are proved out as the fixed analysis proves
    # them in a body, so the upper bound is near the fixed one, not the length workspace.
    assert total.volumes['out'] >= 0.98 * (fixed.volumes['out'] + fixed.volumes['body'])
    assert total.volumes['free_upper'] <= 1.5 * fixed.volumes['free_upper']


@pytest.mark.slow
def test_the_total_workspace_shrinks_as_the_spread_grows(robot):
    """A wider set proves no point free that a narrower one proves out, nor more volume."""
    analyses = [analyse_total_workspace(robot, euler_box(EULER, (spread,) * 3),
                                        resolution=RESOLUTION) for spread in (0.0, 1.0, 2.0)]
    for narrow, wide in zip(analyses, analyses[1:]):
        assert wide.volumes['free'] <= narrow.volumes['free_upper']
        assert wide.volumes['free'] < narrow.volumes['free']
        assert wide.volumes['out'] >= narrow.volumes['out']
        out_points = draws_in(narrow, TotalLeaf.OUT, 20_000, 7)
        classes = wide.leaves['class'][leaves_of(wide.leaves, out_points)]
        assert not np.any(classes == TotalLeaf.FREE)
        witnessed = narrow.leaves['witness'][narrow.leaves['class'] == TotalLeaf.WITNESSED, :3]
        classes = wide.leaves['class'][leaves_of(wide.leaves, witnessed)]
        assert not np.any(classes == TotalLeaf.FREE)


def test_cells_and_fragments_partition_the_free_leaves(case):
    orientations, analysis = case
    leaves = analysis.leaves
    parts = analysis.cells + analysis.fragments
    members = np.concatenate([part.pieces for part in parts])
    assert sorted(members) == sorted(np.flatnonzero(leaves['class'] == TotalLeaf.FREE))
    free = leaves['credit'][leaves['class'] == TotalLeaf.FREE].sum()
    assert math.isclose(sum(part.volume for part in parts), free)
    assert analysis.volumes['free'] >= free
    for listed in (analysis.cells, analysis.fragments):
        assert [part.volume for part in listed] == sorted((part.volume for part in listed),
                                                          reverse=True)
    assert all(part.volume <= part.volume_upper for part in parts)


@settings(max_examples=100, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_a_pair_s_slabs_are_joined_into_the_volume_they_cover(seed):
    """The union of a pair's slabs on a box (``_joined``, ``_spans_volume``) against draws."""
    generator = np.random.default_rng(seed)
    low, size, middle, normal = box_and_normal(generator, 3)
    reach = 0.5 * np.abs(normal) @ size
    spans, count, drawn = np.empty((16, 2)), 0, []
    for _ in range(generator.integers(1, 12)):
        centre, half = generator.uniform(-reach, reach), generator.uniform(0.0, reach / 3.0)
        drawn.append((centre - half, centre + half))
        count = _joined(spans, count, centre - half, centre + half)
    assert (spans[:count, 0] <= spans[:count, 1]).all()
    assert (spans[1:count, 0] > spans[:count - 1, 1]).all()  # disjoint, in order
    assert all(_covered(spans, count, start, end) for start, end in drawn)
    volume = _spans_volume(low, size, middle, np.concatenate([normal, [0.0, 0.0]]), spans,
                           count)
    points = low + generator.random((200_000, 3)) * size
    along = (points - middle) @ normal
    inside = np.zeros(len(points), dtype=bool)
    for start, end in drawn:
        inside |= (start <= along) & (along <= end)
    share = volume / np.prod(size)
    assert abs(inside.mean() - share) <= 5.0 * math.sqrt(share * (1.0 - share) / len(points)
                                                         ) + 1e-9


@settings(max_examples=100, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_a_facet_s_unproved_side_is_bounded_along_the_whole_box_s_normal(seed):
    """Where a half's plane is <= 0 on a box, u = n_0 . (C - C0) is at most ``_facet_bound``."""
    generator = np.random.default_rng(seed)
    low, size, middle, normal = box_and_normal(generator, 4)
    plane = normal + generator.normal(0.0, 0.3, 4)
    bound = _facet_bound(plane, normal, size, middle)
    points = low + generator.random((20_000, 3)) * size
    unproved = points @ plane[:3] + plane[3] <= 0.0
    assert ((points[unproved] - middle) @ normal[:3] <= bound + 1e-12).all()


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_the_orientation_margin_is_a_certified_bound(seed):
    """Every turn about an axis through C by less than the margin leaves the pose free."""
    robot = paper_robot(True)
    generator = np.random.default_rng(seed)
    evaluator = PoseEvaluator(robot)
    rotation = euler_zxz_to_matrix(*EULER)
    position = np.array([0.0, 0.0, 1.0]) + generator.normal(0.0, 0.5, 3)
    margin = orientation_margin(evaluator.evaluate(position, rotation))
    if margin == 0.0:
        assert not free_pose(evaluator.evaluate(position, rotation))
        return
    for _ in range(50):
        axis = generator.normal(size=3)
        axis /= np.linalg.norm(axis)
        angle = margin * generator.uniform(0.0, 1.0)
        k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]],
                      [-axis[1], axis[0], 0.0]])
        turn = np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * k @ k
        assert free_pose(evaluator.evaluate(position, turn @ rotation))


def test_the_orientation_margin_is_not_vacuous():
    """At the base's centre the platform may turn, though not by a right angle."""
    robot = paper_robot(True)
    report = PoseEvaluator(robot).evaluate([0.0, 0.0, 0.0], euler_zxz_to_matrix(*EULER))
    assert free_pose(report)
    assert 0.0 < orientation_margin(report) < math.pi / 2


@pytest.mark.parametrize('make, parameter', [
    (lambda: euler_box(EULER, (1.0, -1.0, 0.0)), 'spread'),
    (lambda: euler_box(EULER, (1.0, math.nan, 0.0)), 'spread'),
    (lambda: tilt_cone(np.eye(3), 180.0, 0.0), 'tilt'),
    (lambda: tilt_cone(np.eye(3), 10.0, -1.0), 'yaw_spread'),
])
def test_a_bad_set_is_refused_naming_its_parameter(make, parameter):
    with pytest.raises(InputError) as raised:
        make()
    assert raised.value.parameter == parameter


@pytest.mark.parametrize('keywords, parameter', [
    ({'resolution': 0.0}, 'resolution'), ({'angle_resolution': -1.0}, 'angle_resolution'),
    ({'box': (0, 0, 0, 1, 1)}, 'box'), ({'resolution': 1e-9}, 'resolution')])
def test_a_bad_analysis_is_refused_naming_its_parameter(robot, keywords, parameter):
    with pytest.raises(InputError) as raised:
        analyse_total_workspace(robot, euler_box(EULER, (1.0, 1.0, 1.0)), **keywords)
    assert raised.value.parameter == parameter
