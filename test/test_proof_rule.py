"""
What a proof calls free, the per-pose evaluation never calls touching: contact band included.

The monitor calls two wires touching within ``margins.PAIR_CONTACT`` of the robot's scale, a
wire against a body within ``margins.BODY_CONTACT`` of the body's size, and a length outside
its limits below 0, rounding included. Points are placed in (0, contact] of a pair's wall, of
a body's region and of a limit sphere, at the corner of a box of their own: the corner of the
box's leaves, where a proof by the centre's margin or by the side of a plane is weakest. No
analysis may prove such a point free: the fixed workspace, the total workspace at a spread of
0, the path check through it.
"""

from hypothesis import given, settings, strategies as st
import numpy as np
import pytest
from robots import paper_robot

from wire_interference.analysis.evaluation import PoseEvaluator
from wire_interference.analysis.orientation_sets import euler_box
from wire_interference.analysis.path_check import check_path
from wire_interference.analysis.total_workspace import analyse_total_workspace, TotalLeaf
from wire_interference.analysis.workspace import analyse_workspace
from wire_interference.bodies.sections import region_halfspaces
from wire_interference.geometry.rotation import euler_zxz_to_matrix, matrix_to_quaternion

EULER = (70.0, 30.0, 0.0)
ROTATION = euler_zxz_to_matrix(*EULER)
#: The side of the boxes put at the points, and the resolution of their analyses.
SIDE, RESOLUTION = 0.03, 0.03 / 8


def corner_box(point, direction, side=SIDE):
    """Return the box (x0, y0, z0, x1, y1, z1) whose corner ``point`` ``direction`` leaves."""
    far = point + side * np.where(np.asarray(direction) >= 0.0, 1.0, -1.0)
    return (*np.minimum(point, far), *np.maximum(point, far))


def wall_points(robot, rotation):
    """
    Yield (pair, a point of its wall, the wall's unit normal): inside the first wedge of P.

    For each pair, the point of a grid of the wedge farthest from every length limit and
    every other pair's wires, if that is more than two box sides.
    """
    evaluator = PoseEvaluator(robot)
    points = robot.attachments @ rotation.T
    for k, (i, j) in enumerate(robot.pairs):
        d, e = robot.anchors[j] - robot.anchors[i], points[j] - points[i]
        normal = np.cross(d, e)
        apex = robot.anchors[j] - points[i]
        best, where = 2.0 * SIDE, None
        for alpha in np.linspace(0.02, 1.0, 12):
            for beta in np.linspace(0.02, 3.0, 12):
                report = evaluator.evaluate(apex + alpha * d + beta * e, rotation)
                clear = min(report.length_margins.min(),
                            np.delete(report.pair_distances, k).min())
                if clear > best:
                    best, where = clear, apex + alpha * d + beta * e
        if where is not None:
            assert evaluator.evaluate(where, rotation).pair_distances[k] < 1e-12 * robot.scale
            yield k, where, normal / np.linalg.norm(normal)


def test_a_point_within_contact_of_a_wall_is_in_no_cell_of_the_workspace():
    robot = paper_robot(False)
    evaluator = PoseEvaluator(robot)
    contact = evaluator.items.limits[evaluator.items.n]
    tried = 0
    for pair, wall, normal in wall_points(robot, ROTATION):
        for fraction in (0.5, 0.9):
            point = wall + fraction * contact * normal
            assert evaluator.evaluate(point, ROTATION).pair_interfering[pair]
            analysis = analyse_workspace(robot, ROTATION, corner_box(point, normal), RESOLUTION)
            assert analysis.locate(point) is None, (pair, fraction, analysis.place(point))
            total = analyse_total_workspace(robot, euler_box(EULER, (0.0, 0.0, 0.0)),
                                            corner_box(point, normal), RESOLUTION)
            assert total.leaves['class'][total.leaf_at(point)] != TotalLeaf.FREE
            tried += 1
    assert tried >= 8


def test_a_path_through_a_point_within_contact_of_a_wall_is_not_valid():
    robot = paper_robot(False)
    evaluator = PoseEvaluator(robot)
    contact = evaluator.items.limits[evaluator.items.n]
    quaternion = matrix_to_quaternion(ROTATION)
    pair, wall, normal = next(wall_points(robot, ROTATION))
    along = np.cross(normal, [0.0, 0.0, 1.0])
    along /= np.linalg.norm(along)
    point = wall + 0.5 * contact * normal
    # The point a third of the way: no halving of the segment lands on it.
    path = np.array([point - SIDE * along, point + 2.0 * SIDE * along])
    report = check_path(robot, path, np.tile(quaternion, (2, 1)))
    assert not report.valid
    assert any(v.wires == robot.pairs[pair] for v in report.violations)


def body_points(robot, rotation):
    """
    Yield (wire, a point on a face of its end-effector region, the face's outward unit normal).

    The regions as half-spaces of C (``bodies.sections.region_halfspaces``, unit normals g):
    from the attachment's apex ``A - R b``, steps against the sum of the normals find points
    deep inside, which are projected on each face: the first that lies two box sides within
    the limits and inside the region's other faces.
    """
    evaluator = PoseEvaluator(robot)
    for wire in range(robot.wire_count):
        halfspaces = region_halfspaces(robot, rotation, wire)
        if halfspaces is None:
            continue
        gradients, constants = halfspaces
        toward = -gradients.sum(axis=0) / np.linalg.norm(gradients.sum(axis=0))
        apex = robot.anchors[wire] - rotation @ robot.attachments[wire]
        for row, gradient in enumerate(gradients):
            for reach in np.linspace(1.0, 4.0, 13):  # the wire as long as ``reach``, about
                inside = apex + reach * toward
                values = gradients @ inside + constants
                face = inside - values[row] * gradient
                others = gradients @ face + constants
                others[row] = -1.0
                report = evaluator.evaluate(face, rotation)
                if (values.max() < 0.0 and others.max() < -2.0 * SIDE
                        and report.length_margins.min() > 2.0 * SIDE):
                    yield wire, face, gradient
                    break


def test_a_point_within_contact_of_a_body_is_in_no_cell_of_the_workspace():
    robot = paper_robot(True)
    rotation = euler_zxz_to_matrix(20.0, 30.0, 0.0)
    evaluator = PoseEvaluator(robot)
    items = evaluator.items
    tried = 0
    for wire, face, gradient in body_points(robot, rotation):
        contact = items.limits[items.n + items.p + wire]
        for fraction in (0.5, 0.9):
            point = face + fraction * contact * gradient
            report = evaluator.evaluate(point, rotation)
            assert report.body_interfering[0, wire]
            # The box's diagonal along the face's normal, about: its centre is about as near
            # the region as its half diagonal and the point's distance allow.
            far = point + 2.0 * SIDE * np.where(gradient >= 0.0, 1.0, -1.0) * np.maximum(
                np.abs(gradient), 0.2)
            box = (*np.minimum(point, far), *np.maximum(point, far))
            analysis = analyse_workspace(robot, rotation, box, RESOLUTION)
            assert analysis.locate(point) is None, (wire, fraction, analysis.place(point))
            tried += 1
    assert tried >= 2


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 5), st.floats(-1.0, 1.0), st.floats(-1.0, 1.0),
       st.integers(-64, 64), st.sampled_from(['max', 'min']))
def test_a_point_at_a_length_limit_is_free_only_where_the_evaluation_agrees(
        wire, u, v, ulps, limit):
    """Points a few units in the last place either side of a limit sphere, at a box's corner."""
    robot = paper_robot(False)
    centre = robot.anchors[wire] - ROTATION @ robot.attachments[wire]
    direction = np.array([u, v, -1.0 if limit == 'max' else 1.0])
    direction /= np.linalg.norm(direction)
    radius = robot.max_lengths[wire] if limit == 'max' else robot.min_lengths[wire]
    point = centre + (radius + ulps * np.spacing(radius)) * direction
    inward = -direction if limit == 'max' else direction
    analysis = analyse_workspace(robot, ROTATION, corner_box(point, inward), RESOLUTION)
    if analysis.locate(point) is not None:
        report = PoseEvaluator(robot).evaluate(point, ROTATION)
        assert report.length_margins.min() >= 0.0 and not report.interfering


@pytest.mark.parametrize('fraction', [0.5, 0.999])
def test_a_path_along_a_limit_within_its_allowance_is_not_certified(fraction):
    """A waypoint closer to a limit than the proof allowance: no piece beside it is proved."""
    robot = paper_robot(False)
    evaluator = PoseEvaluator(robot)
    quaternion = matrix_to_quaternion(ROTATION)
    centre = robot.anchors[0] - ROTATION @ robot.attachments[0]
    direction = np.array([0.3, -0.2, -1.0]) / np.linalg.norm([0.3, -0.2, -1.0])
    radius = robot.max_lengths[0] - fraction * evaluator.items.allowance
    point = centre + radius * direction
    report = evaluator.evaluate(point, ROTATION)
    assert 0.0 <= report.length_margins[0] <= evaluator.items.allowance
    path = np.array([point, point - 0.1 * direction])
    assert not check_path(robot, path, np.tile(quaternion, (2, 1))).valid
