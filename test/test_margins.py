"""
The margin model (analysis.margins): one order, one contact rule, one lever, read by all.

The levers are checked against the evaluation itself on random robots, poses, moves and
turns; the contact rules by changing one of the model's tolerances and seeing every analysis
follow: the evaluation, the monitor's states, the path check, the orientation margin, the
fixed and the total workspace.
"""

import math

from hypothesis import given, settings, strategies as st
import numpy as np
import pytest
from robots import paper_robot, robots_with_bodies, rotations

from wire_interference.analysis import margins
from wire_interference.analysis.evaluation import PoseEvaluator
from wire_interference.analysis.orientation_sets import euler_box, orientation_margin
from wire_interference.analysis.path_check import check_path
from wire_interference.analysis.states import State
from wire_interference.analysis.total_workspace import analyse_total_workspace, TotalLeaf
from wire_interference.analysis.workspace import analyse_workspace
from wire_interference.geometry.rotation import euler_zxz_to_matrix, matrix_to_quaternion
from wire_interference.live.monitor import Monitor


def item_values(report):
    """Return a report's margins in the model's order, by its fields (no kernel of the model)."""
    return np.concatenate([report.length_margins, report.pair_distances,
                           report.body_margins.ravel()])


def turn(axis, angle):
    """Return the rotation by ``angle`` about the unit ``axis`` (Rodrigues)."""
    x, y, z = axis
    cross = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    return np.eye(3) + math.sin(angle) * cross + (1.0 - math.cos(angle)) * cross @ cross


def test_the_items_are_lengths_then_pairs_then_bodies():
    robot = paper_robot(True)
    items = PoseEvaluator(robot).items
    n, p = robot.wire_count, len(robot.pairs)
    assert items.count == n + p + n
    assert [items.subject(k)[0] for k in (0, n - 1, n, n + p - 1, n + p, items.count - 1)] == [
        margins.Item.LENGTH, margins.Item.LENGTH, margins.Item.PAIR, margins.Item.PAIR,
        margins.Item.BODY, margins.Item.BODY]
    assert items.subject(n + p + 2) == (margins.Item.BODY, (0, 2))
    assert np.all(items.anchored[n + p:] == 1) and not items.anchored[:n + p].any()


@settings(deadline=None)
@given(robots_with_bodies(), rotations(), st.tuples(*[st.floats(-1.5, 1.5)] * 3),
       st.tuples(*[st.floats(-1.0, 1.0)] * 3), st.tuples(*[st.floats(-1.0, 1.0)] * 3),
       st.floats(0.0, 0.3), st.floats(0.0, 0.5))
def test_a_move_and_a_turn_move_each_margin_by_at_most_its_displacement(
        robot, rotation, position, move, axis, h, angle):
    """``margins.displacement`` bounds every item's change, its contact limit aside for bodies."""
    axis, move = np.array(axis), np.array(move)
    if np.linalg.norm(axis) < 0.1 or np.linalg.norm(move) < 0.1:
        return
    position = robot.anchors.mean(axis=0) + np.array(position)
    evaluator = PoseEvaluator(robot)
    items = evaluator.items
    before = evaluator.evaluate(position, rotation)
    after = evaluator.evaluate(position + h * move / np.linalg.norm(move),
                               turn(axis / np.linalg.norm(axis), angle) @ rotation)
    chord = margins.chord(angle)
    anchors = np.tile(np.linalg.norm(robot.anchors - position, axis=1), items.b)
    levers = np.where(items.anchored == 1, np.concatenate([np.zeros(items.n + items.p),
                                                           anchors]), items.levers)
    bound = h + chord * (levers + h * items.anchored)
    # A body margin is reported 0 within its contact tolerance: it may jump by that much.
    slack = np.where(np.arange(items.count) >= items.n + items.p, items.limits, 0.0)
    change = np.abs(item_values(after) - item_values(before))
    assert np.all(change <= bound + slack + 1e-9 * robot.scale), np.argmax(change - bound)


@pytest.fixture
def wider_pair_contact(monkeypatch):
    """Make the model's pair contact a thousand times wider: every analysis must follow it."""
    monkeypatch.setattr(margins, 'PAIR_CONTACT', 1000.0 * margins.PAIR_CONTACT)


def near_wall(robot, rotation):
    """Return (pair, C): C off the wall of a pair by 1e-7 of the robot's scale, else clear."""
    evaluator = PoseEvaluator(robot)
    points = robot.attachments @ rotation.T
    for k, (i, j) in enumerate(robot.pairs):
        d, e = robot.anchors[j] - robot.anchors[i], points[j] - points[i]
        normal = np.cross(d, e)
        for alpha, beta in ((0.16, 2.15), (0.02, 2.57), (0.02, 1.3)):
            wall = robot.anchors[j] - points[i] + alpha * d + beta * e
            point = wall + 1e-7 * robot.scale * normal / np.linalg.norm(normal)
            report = evaluator.evaluate(point, rotation)
            others = np.delete(report.pair_distances, k)
            if report.length_margins.min() > 0.05 and others.min() > 0.05:
                return k, point
    raise AssertionError('no point near a wall')


def test_a_wider_pair_contact_is_followed_by_every_analysis(wider_pair_contact):
    robot = paper_robot(False)
    rotation = euler_zxz_to_matrix(70.0, 30.0, 0.0)
    quaternion = matrix_to_quaternion(rotation)
    pair, point = near_wall(robot, rotation)
    evaluator = PoseEvaluator(robot)
    assert evaluator.items.limits[evaluator.items.n] == pytest.approx(1e-6 * robot.scale)
    report = evaluator.evaluate(point, rotation)
    assert 1e-9 * robot.scale < report.pair_distances[pair] < 1e-6 * robot.scale
    assert report.pair_interfering[pair], 'the evaluation'
    assert orientation_margin(report) == 0.0, 'the orientation margin'
    update = Monitor(robot).pose('world', 1.0, 1.0, point, quaternion)
    assert update.pair_states[pair] == State.INTERFERING, "the monitor's states"
    path = np.array([point, point + [0.01, 0.0, 0.0]])
    assert not check_path(robot, path, np.tile(quaternion, (2, 1))).valid, 'the path check'
    box = (*point, *(point + 0.02))
    fixed = analyse_workspace(robot, rotation, box, 0.02 / 8)
    assert fixed.locate(point) is None, 'the fixed workspace'
    total = analyse_total_workspace(robot, euler_box((70.0, 30.0, 0.0), (0.0, 0.0, 0.0)), box,
                                    0.02 / 8)
    assert total.leaves['class'][total.leaf_at(point)] != TotalLeaf.FREE, 'the total workspace'


def test_without_the_wider_contact_the_same_point_is_clear():
    """The test above can fail: at the model's own contact the point is free everywhere."""
    robot = paper_robot(False)
    rotation = euler_zxz_to_matrix(70.0, 30.0, 0.0)
    pair, point = near_wall(robot, rotation)
    report = PoseEvaluator(robot).evaluate(point, rotation)
    assert not report.pair_interfering[pair] and orientation_margin(report) > 0.0


def test_a_wider_body_contact_is_followed_by_the_evaluation_and_the_workspace(monkeypatch):
    robot = paper_robot(True)
    rotation = euler_zxz_to_matrix(20.0, 30.0, 0.0)
    position = np.zeros(3)
    margin = float(PoseEvaluator(robot).evaluate(position, rotation).body_margins.min())
    assert margin > 0.0
    monkeypatch.setattr(margins, 'BODY_CONTACT',
                        1.01 * margin / robot.platform.diagonal)
    report = PoseEvaluator(robot).evaluate(position, rotation)
    assert report.body_interfering.any(), 'the evaluation'
    fixed = analyse_workspace(robot, rotation, (*position, *(position + 0.01)), 0.01 / 4)
    assert fixed.locate(position) is None, 'the fixed workspace'
