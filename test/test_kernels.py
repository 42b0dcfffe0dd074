"""
The compiled per-pose kernels against the numpy reference (``reference_evaluation.py``).

On random robots with random end-effectors and obstacles, degenerate pairs (parallel,
antiparallel, zero-length, touching) and random motions, every figure the kernels give must
be the reference's: to rounding for lengths and distances, exactly for verdicts except
within the contact tolerance of a border, where either answer is right.
"""

import json
import subprocess
import sys

from brute_force import wire_distance
from conftest import PROCESS_TIMEOUT
from hypothesis import assume, example, given, strategies as st
import numpy as np
import pytest
from reference_evaluation import body_contact, crossed_pairs, ReferencePose
from robots import box_frame_robot, paper_robot, random_robots, robots_with_bodies, rotations

from wire_interference.analysis.evaluation import PoseEvaluator
from wire_interference.analysis.robot import WireRobot
from wire_interference.analysis.states import (contact_state, interference_states, length_level,
                                               length_state, length_states, LengthState, Level,
                                               State, state_level)
from wire_interference.bodies.interference import body_interference, CONES
from wire_interference.bodies.polyhedron import box_polyhedron
from wire_interference.geometry.jit import COMPILED, rows
from wire_interference.geometry.rotation import matrix_to_quaternion
from wire_interference.geometry.tolerances import RELATIVE_TOLERANCE
from wire_interference.live.monitor import Monitor
from wire_interference.live.settings import MonitorSettings
from wire_interference.live.step import monitor_step
from wire_interference.wires.pair import PairKind

positions = st.tuples(*[st.floats(-1.5, 1.5)] * 3).map(np.array)


def assert_matches_reference(robot, position, rotation):
    """Compare every figure of the kernels with the reference's at one pose."""
    report = PoseEvaluator(robot).evaluate(position, rotation)
    reference = ReferencePose(robot, position, rotation)
    scale = max(robot.scale, float(np.abs(position).max()))
    np.testing.assert_allclose(report.attachment_points, reference.attachment_points,
                               rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(report.lengths, reference.lengths, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(report.length_margins, reference.length_margins, rtol=1e-12,
                               atol=1e-12 * scale)
    np.testing.assert_allclose(report.pair_distances, reference.pair_distances, rtol=1e-9,
                               atol=1e-12 * scale)
    assert np.array_equal(report.pair_kinds, reference.pair_kinds)
    # The distance to a region loses accuracy as 1 / sin(angle(d, e)) and as the robot's
    # size over the shorter of d and e, differences of points (docs/analysis.md).
    pairs = np.array(robot.pairs)
    d = robot.anchors[pairs[:, 1]] - robot.anchors[pairs[:, 0]]
    rotated = robot.attachments @ rotation.T
    e = rotated[pairs[:, 1]] - rotated[pairs[:, 0]]
    lengths = np.linalg.norm(d, axis=1), np.linalg.norm(e, axis=1)
    sine = np.linalg.norm(np.cross(d, e), axis=1) / np.maximum(lengths[0] * lengths[1], 1e-300)
    shortest = np.maximum(np.minimum(*lengths), 1e-300)
    general = reference.pair_kinds == PairKind.GENERAL.code
    conditioning = 1e-12 * scale + np.where(
        general, 1e-14 * scale * (scale / np.where(general, shortest, 1.0))
        / np.maximum(np.where(general, sine, 1.0), 1e-300), 0.0)
    assert np.all(np.abs(report.pair_margins - reference.pair_margins)
                  <= 1e-9 * np.abs(reference.pair_margins) + conditioning)
    border = np.minimum(report.body_margins, reference.body_margins)
    body_tolerances = np.array([2.0 * body.tolerance for body in robot_bodies(robot)])
    for row, tolerance in enumerate(body_tolerances):
        differ = report.body_interfering[row] != reference.body_interfering[row]
        assert np.all(border[row][differ] <= tolerance), 'a verdict away from the border'
        np.testing.assert_allclose(report.body_margins[row], reference.body_margins[row],
                                   rtol=1e-9, atol=tolerance)
    # The smallest margin is the minimum of the figures above: it may differ from the
    # reference's by no more than the allowance of the figure that is the minimum in either.
    ours = np.concatenate([report.length_margins, report.pair_distances,
                           report.body_margins.ravel()])
    theirs = np.concatenate([reference.length_margins, reference.pair_distances,
                             reference.body_margins.ravel()])
    allowance = np.concatenate([
        1e-12 * np.abs(theirs[:robot.wire_count]) + 1e-12 * scale,
        1e-9 * np.abs(reference.pair_distances) + 1e-12 * scale,
        (1e-9 * np.abs(reference.body_margins) + body_tolerances[:, None]).ravel()])
    assert report.min_margin == ours.min()
    assert abs(ours.min() - theirs.min()) <= max(allowance[ours.argmin()],
                                                 allowance[theirs.argmin()])


def robot_bodies(robot):
    """Return the bodies of a robot in the order of the report's rows."""
    return ([robot.platform] if robot.platform is not None else []) + [
        o.body for o in robot.obstacles]


#: Two attachment points 33 nm apart (found by hypothesis): e is that short, and the
#: margin of its pair differs by 3e-10 between the kernel and the reference.
CLOSE_ATTACHMENTS = (
    WireRobot(np.array([[0.0, -1.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 2.0],
                        [0.0, 0.0, 1.5], [0.0, 0.0, 0.5]]),
              np.array([[0.0, 3.311369154188368e-08, 0.3125], [0.0, 0.0, 0.3125],
                        [0.0, 0.0, -0.3125], [0.0, 0.25, 0.0], [0.0, 0.25, 0.25],
                        [0.25, 0.0, 0.0]]), 0.2, 8.0),
    np.array([[-1.0, -4.0, 8.0], [4.0, 7.0, 4.0], [-8.0, 4.0, 1.0]]) / 9.0, np.zeros(3))


@given(robots_with_bodies(), rotations(), positions)
@example(*CLOSE_ATTACHMENTS)
def test_every_figure_of_a_pose_is_the_references(robot, rotation, position):
    assert_matches_reference(robot, position, rotation)


def test_parallel_antiparallel_and_touching_pairs_are_the_references():
    for robot in (box_frame_robot(), box_frame_robot(crossed=True)):
        for position in (np.zeros(3), np.array([0.1, -0.2, 0.3])):
            assert_matches_reference(robot, position, np.eye(3))
    robot = paper_robot()
    # On the line of the paper's Fig. 1 orientation: a pair touches.
    from wire_interference.analysis.crossing_path import crossing_path
    from wire_interference.geometry.rotation import euler_zxz_to_matrix
    tilted = euler_zxz_to_matrix(0, 45, 0)
    _, start, end = crossing_path(robot, tilted, 1.0)
    report = PoseEvaluator(robot).evaluate(0.5 * (start + end), tilted)
    assert report.pair_interfering.sum() == 1
    assert_matches_reference(robot, 0.5 * (start + end), tilted)


def test_a_zero_length_wire_is_the_references():
    robot = paper_robot(bodies=False)
    rotation = np.eye(3)
    position = robot.anchors[2] - robot.attachments[2]  # B_3 on A_3
    report = PoseEvaluator(robot).evaluate(position, rotation)
    assert report.lengths[2] == 0.0
    assert_matches_reference(robot, position, rotation)


#: A motion that ends with a wire's attachment point on the other wire (found by
#: hypothesis): the coplanarity determinant's root is t = 1 exactly, which rounding put
#: inside [0, 1] for the reference and outside for the kernel, before ends were tested.
ENDING_IN_CONTACT = (WireRobot(np.array([[0.0, 0.0, 0.5], [0.625, 0.0, 0.0]]),
                               np.array([[0.0, 0.0, 0.5625], [0.0, 0.0, 0.46875]]), 0.2, 8.0),
                     np.eye(3), np.array([0.0, 0.05736367246417462, 0.0]),
                     np.array([0.0, 0.0, 1.0]), 0.0, (0.0, 0.0, 1.0))


@given(random_robots(shared=True, max_wires=8), rotations(), positions, positions,
       st.floats(0.0, 0.05), st.tuples(*[st.floats(-1.0, 1.0)] * 3))
@example(*ENDING_IN_CONTACT)
def test_the_monitors_crossings_are_the_references(robot, rotation, start, end, angle, axis):
    """
    The candidate filter and the compiled check latch what the reference finds.

    Where the wires touch at an end of the motion, rounding decides (the monitor turns by the
    quaternion, the reference by the matrix): either answer is right, and that pose's own
    check must report the contact.
    """
    axis = np.array(axis)
    assume(np.linalg.norm(axis) > 0.1)
    from wire_interference.geometry.rotation import quaternion_to_matrix
    axis = axis / np.linalg.norm(axis)
    turn = quaternion_to_matrix([*(np.sin(angle / 2) * axis), np.cos(angle / 2)])
    rotation_end = rotation @ turn
    monitor = Monitor(robot, MonitorSettings(max_stamp_skew=0.0))
    first = monitor.pose('world', 1.0, 1.0, start, matrix_to_quaternion(rotation))
    second = monitor.pose('world', 1.01, 1.01, end, matrix_to_quaternion(rotation_end))
    assume(first is not None and second is not None)
    expected = crossed_pairs(robot, start, end, rotation, rotation_end)
    # The reference tests every pair; the monitor skips pairs whose distance rules it out.
    ends = ((first, start, rotation), (second, end, rotation_end))
    for k in np.flatnonzero(monitor.crossed != expected):
        assert any(wire_distance(robot, r, c, *robot.pairs[k]) <= RELATIVE_TOLERANCE * robot.scale
                   and update.report.pair_interfering[k] for update, c, r in ends), k
    assert set(second.newly_crossed) == set(np.flatnonzero(monitor.crossed))


WITHOUT_NUMBA = """
import sys
class NoNumba:
    def find_spec(self, name, path=None, target=None):
        if name.split('.')[0] in ('numba', 'llvmlite'):
            raise ImportError('numba is not importable in this test')
sys.meta_path.insert(0, NoNumba())
import json
sys.path.insert(0, 'test')
from robots import paper_robot, CLEAR_POSE
from wire_interference.geometry.jit import COMPILED
from wire_interference.live.monitor import Monitor
update = Monitor(paper_robot()).pose('world', 1.0, 1.0, *CLEAR_POSE)
print(json.dumps([COMPILED, update.report.values.tolist(), update.report.pair_margins.tolist()]))
"""


def test_without_numba_the_kernels_run_as_python_with_the_same_results():
    from robots import CLEAR_POSE
    result = subprocess.run([sys.executable, '-c', WITHOUT_NUMBA], capture_output=True,
                            text=True, timeout=PROCESS_TIMEOUT)
    assert result.returncode == 0, result.stderr
    compiled, values, margins = json.loads(result.stdout)
    assert COMPILED and not compiled
    update = Monitor(paper_robot()).pose('world', 1.0, 1.0, *CLEAR_POSE)
    np.testing.assert_allclose(values, update.report.values, rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(margins, update.report.pair_margins, rtol=1e-13, atol=1e-15)


@st.composite
def apexes_on_a_box(draw):
    """Draw a box and points on its facets, edges and corners."""
    half = np.array(draw(st.tuples(*[st.floats(0.05, 0.5)] * 3)))
    body = box_polyhedron(-half, half, 'platform_vertices')
    points = []
    for _ in range(draw(st.integers(2, 6))):
        point = np.array(draw(st.tuples(*[st.floats(-1.0, 1.0)] * 3))) * half
        for axis in draw(st.lists(st.integers(0, 2), min_size=1, max_size=3, unique=True)):
            point[axis] = half[axis] * draw(st.sampled_from([-1.0, 1.0]))
        points.append(point)
    return body, np.array(points)


@given(apexes_on_a_box(), st.lists(st.tuples(*[st.floats(-2.0, 2.0)] * 3), min_size=1,
                                   max_size=20), st.floats(0.0, 0.02))
def test_tangent_cone_bodies_agree_with_the_general_test(case, queries, lift):
    """Apexes on a convex body: the cone shortcut against the segment and winding test."""
    body, apexes = case
    region = body_interference(body, apexes)
    assert (region.ranges[:, CONES + 1] > region.ranges[:, CONES]).all(), 'cones'
    for query in queries:
        # Near each facet's plane too, where a cone and a wrong cone differ.
        for q in (np.array(query), np.array(query) * [1.0, 1.0, 0.0] + [0, 0, lift]):
            grid = np.broadcast_to(q, apexes.shape)
            interfering, margins = region.evaluate(grid)
            expected, expected_margins = body_contact(body, apexes, grid)
            near = np.minimum(margins, expected_margins) <= 2.0 * body.tolerance
            assert np.all((interfering == expected) | near)
            np.testing.assert_allclose(margins, expected_margins, rtol=1e-9,
                                       atol=2.0 * body.tolerance)


#: The level of a status of each state (the diagnostics' rule): warning WARN, worse ERROR.
STATE_LEVEL = {State.CLEAR: Level.OK, State.WARNING: Level.WARN, State.INTERFERING: Level.ERROR,
               State.CROSSED: Level.ERROR}
LENGTH_LEVEL = {LengthState.WITHIN: Level.OK, LengthState.NEAR_LIMIT: Level.WARN,
                LengthState.OUTSIDE: Level.ERROR}


@given(robots_with_bodies(), rotations(), positions, st.data())
def test_the_compiled_states_and_levels_are_the_state_rules_of_analysis_states(
        robot, rotation, position, data):
    """The monitor kernel's states and levels against ``analysis.states`` on random figures."""
    report = PoseEvaluator(robot).evaluate(position, rotation)
    n, p, b = robot.wire_count, len(robot.pairs), len(robot_bodies(robot))
    figures = np.concatenate([report.length_margins, report.pair_distances,
                              report.body_margins.ravel()])
    # A warning distance anywhere, or exactly at a figure (a state changes at it).
    warning = data.draw(st.one_of(st.floats(0.0, 1.0), st.sampled_from(figures.tolist())))
    latched = np.array(data.draw(st.lists(st.booleans(), min_size=p, max_size=p)))
    monitor = Monitor(robot, MonitorSettings(warning_distance=warning, max_stamp_skew=0.0))
    monitor.crossed[:] = latched
    errors = data.draw(st.booleans())
    if errors:
        monitor.record_error('pose', RuntimeError('drawn'))
    update = monitor.pose('world', 1.0, 1.0, position, matrix_to_quaternion(rotation))
    pair_states = np.where(latched, State.CROSSED, interference_states(
        update.report.pair_interfering, update.report.pair_distances, warning))
    assert update.pair_states.tolist() == pair_states.tolist()
    expected = [STATE_LEVEL[State(s)] for s in pair_states]
    if b:
        bodies = interference_states(update.report.body_interfering,
                                     update.report.body_margins, warning)
        expected += [max(STATE_LEVEL[State(s)] for s in bodies[:, k]) for k in range(n)]
    expected.append(max(LENGTH_LEVEL[LengthState(s)]
                        for s in length_states(update.report.length_margins, warning)))
    expected.append(Level.ERROR if errors else max(expected))
    assert update.levels.tolist() == [int(level) for level in expected]


@given(st.booleans(), st.floats(allow_nan=False), st.floats(allow_nan=False))
def test_the_compiled_state_rules_are_the_numpy_ones(interfering, margin, warning):
    """``analysis.states``: each compiled rule and the array function beside it agree."""
    assert contact_state(interfering, margin, warning) == int(
        interference_states(interfering, margin, warning))
    assert length_state(margin, warning) == int(length_states(margin, warning))
    for state in State:
        assert state_level(int(state)) == STATE_LEVEL[state]
    for state in LengthState:
        assert length_level(int(state)) == LENGTH_LEVEL[state]


@given(st.integers(1, 40), st.integers(0, 12), st.sampled_from([np.float64, np.int64, np.int8]))
def test_rows_are_the_reshaped_table_and_share_its_memory(width, count, dtype):
    """``geometry.jit.rows``, the per-pose kernels' 2-D views, against numpy's reshape."""
    flat = np.arange(width * count).astype(dtype)
    table = rows(flat, width)
    np.testing.assert_array_equal(table, flat.reshape(count, width))
    if count:
        table[count - 1, width - 1] = 7
        assert flat[-1] == 7


@given(random_robots(shared=True))
def test_a_monitor_calls_its_kernel_with_arrays_of_its_signature(robot):
    """
    The arrays a monitor passes to ``monitor_step`` are of the kernel's signature.

    The monitor calls it past numba's dispatcher (``geometry.jit.entry``), which would have
    refused arrays of other types: there, a misread would be silent.
    """
    numba = pytest.importorskip('numba')
    monitor = Monitor(robot)
    for successor in (monitor, monitor.replace(robot, MonitorSettings(warning_distance=0.1))):
        step = successor._arrays
        arrays = (step._floats, step._ints, step._bytes)
        assert tuple(numba.typeof(a) for a in arrays) == monitor_step.signatures[0][:3]
