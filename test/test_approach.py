"""
The look-ahead (``analysis.approach``, ``Monitor``'s part of it) against independent oracles.

The times are checked against closed forms (the coplanarity determinant's root, a length's
root) or a dense sampling of the motion with this directory's own oracles (slab and prism
tests, Rodrigues' rotations), never against the path check that computes them.
"""

import math

from hypothesis import given, settings, strategies as st
import numpy as np
import pytest
from robots import CLEAR_POSE, paper_robot
from test_path_check import (FIG1, matrices, quaternion_product, rotation_quaternion,
                             slab_hits, slerp, touches_plate, UNIT_VECTORS)

from wire_interference.analysis.approach import (extrapolated_path, MAX_STEP_TURN, MAX_STEPS,
                                                 time_to_interference, twist_between)
from wire_interference.analysis.crossing_path import crossing_path
from wire_interference.analysis.path_check import DEFAULT_RESOLUTION, ViolationKind
from wire_interference.analysis.robot import Obstacle, WireRobot
from wire_interference.bodies.polyhedron import box_polyhedron
from wire_interference.geometry.rotation import euler_zxz_to_matrix, matrix_to_quaternion
from wire_interference.live.monitor import Monitor
from wire_interference.live.settings import MonitorSettings

TILTED = euler_zxz_to_matrix(0, 45, 0)


def rodrigues(w, t):
    """Return exp([w]x t) (3, 3) by Rodrigues' formula."""
    angle = np.linalg.norm(w) * t
    if angle == 0.0:
        return np.eye(3)
    k = np.asarray(w) / np.linalg.norm(w)
    cross = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + math.sin(angle) * cross + (1.0 - math.cos(angle)) * cross @ cross


@settings(max_examples=60, deadline=None)
@given(UNIT_VECTORS, st.floats(0.0, 2.0 * math.pi), UNIT_VECTORS, st.floats(0.0, 12.0),
       st.floats(0.05, 2.0), st.floats(0.0, 1.0))
def test_the_extrapolated_path_is_the_constant_twist_and_slerp_between_its_poses(
        start_axis, start_angle, axis, rate, horizon, s):
    """Every pose, and slerp at any s between two of them, is exp([w] t) R0 at its time."""
    q0 = rotation_quaternion(start_axis, start_angle)
    w = rate * np.asarray(axis) / np.linalg.norm(axis)
    v = np.array([0.3, -0.2, 0.1])
    positions, quaternions = extrapolated_path(np.zeros(3), q0, v, w, horizon)
    steps = len(positions) - 1
    assert steps == max(1, math.ceil(rate * horizon / MAX_STEP_TURN))
    times = np.linspace(0.0, horizon, steps + 1)
    rotations = matrices(quaternions)
    start = matrices(q0[None])[0]
    for k, t in enumerate(times):
        assert np.allclose(rotations[k], rodrigues(w, t) @ start, atol=1e-12)
        assert np.allclose(positions[k], v * t, atol=1e-15)
    for k in range(steps):
        between = matrices(slerp(quaternions[k], quaternions[k + 1], [s]))[0]
        at = times[k] + s * (times[k + 1] - times[k])
        assert np.allclose(between, rodrigues(w, at) @ start, atol=1e-9)


@given(UNIT_VECTORS, st.floats(0.0, 2.0 * math.pi), UNIT_VECTORS, st.floats(0.0, 3.0),
       st.floats(1e-3, 1.0))
def test_the_twist_between_two_poses_takes_the_first_to_the_second(
        start_axis, start_angle, axis, angle, dt):
    """The estimate is exact for a constant twist: C and R of the second pose again."""
    q1 = rotation_quaternion(start_axis, start_angle)
    q2 = quaternion_product(rotation_quaternion(axis, angle), q1)
    c1, c2 = np.array([0.1, 0.2, 0.3]), np.array([-0.4, 0.5, 0.0])
    v, w = twist_between((5.0, c1, q1), (5.0 + dt, c2, q2))
    assert np.allclose(c1 + v * dt, c2)
    assert np.allclose(rodrigues(w, dt) @ matrices(q1[None])[0], matrices(q2[None])[0],
                       atol=1e-9)
    assert np.linalg.norm(w) * dt <= math.pi + 1e-12, 'the shorter rotation'


def coplanarity(robot, rotation, position, i, j):
    """Return the determinant of wires i and j at C: zero when their lines are coplanar."""
    b = position + robot.attachments @ rotation.T
    a = robot.anchors
    return np.linalg.det(np.array([b[i] - a[i], b[j] - a[j], a[j] - a[i]]))


@settings(max_examples=25, deadline=None)
@given(st.floats(0.1, 2.0), st.floats(0.05, 0.45))
def test_moving_towards_an_interference_line_gives_the_time_of_the_crossing(speed, start):
    """
    Translation across line 3-4 of the 45-degree section: the determinant's root, bisected.

    No violation before the reported time; the crossing within resolution / speed after it.
    """
    robot = paper_robot()
    _, low, high = crossing_path(robot, TILTED, 1.0)
    position = low + start * (high - low)
    direction = (high - low) / np.linalg.norm(high - low)
    horizon = 2.0
    approach = time_to_interference(robot, 7.0, position, matrix_to_quaternion(TILTED),
                                    speed * direction, np.zeros(3), horizon)
    f = lambda t: coplanarity(robot, TILTED, position + speed * t * direction, 2, 3)  # noqa
    a, b = 0.0, np.linalg.norm(high - position) / speed
    assert f(a) * f(b) < 0.0
    for _ in range(200):
        middle = 0.5 * (a + b)
        a, b = (middle, b) if f(a) * f(middle) > 0.0 else (a, middle)
    root = 0.5 * (a + b)
    assert approach.violation.wires == (2, 3), approach.violation
    assert approach.violation.kind in (ViolationKind.PAIR_CROSSING, ViolationKind.PAIR_TOUCHING)
    assert approach.time <= root + 1e-12
    assert root - approach.time <= DEFAULT_RESOLUTION / speed + 1e-12
    assert approach.what == 'pair_crossing of wires 3-4' or 'touching' in approach.what


def test_moving_towards_a_length_limit_gives_the_time_it_is_crossed():
    """Wire 1 (minimum 1 m) passes 0.6 m below its anchor at 1 m/s: too short from t = 0.2."""
    robot, rotation = paper_robot(bodies=False), euler_zxz_to_matrix(70.0, 30.0, 0.0)
    middle = robot.anchors[0] - [0.0, 0.0, 0.6] - rotation @ robot.attachments[0]
    minimum = robot.min_lengths.copy()
    minimum[0] = 1.0
    robot = WireRobot(robot.anchors, robot.attachments, minimum, robot.max_lengths)
    # The length is sqrt(0.36 + (t - 1)^2): 1 m at t = 0.2 exactly.
    approach = time_to_interference(robot, 7.0, middle - [1.0, 0.0, 0.0], FIG1,
                                    [1.0, 0.0, 0.0], np.zeros(3), 2.0)
    assert approach.violation.kind == ViolationKind.LENGTH_BELOW
    assert approach.violation.wire == 0 and approach.what == 'length_below of wire 1 length'
    assert approach.time <= 0.2 <= approach.time + DEFAULT_RESOLUTION / 1.0


def test_moving_towards_an_obstacle_gives_the_time_the_wire_enters_it():
    """A 1 cm fin in wire 1's way at 0.4 m/s: where a dense slab test first finds it."""
    robot = paper_robot(bodies=False)
    rotation = euler_zxz_to_matrix(70.0, 30.0, 0.0)
    start, velocity, horizon = np.array([-0.2, 0.05, 0.0]), np.array([0.4, 0.0, 0.0]), 1.0
    wire = int(np.argmin(np.abs(robot.attachment_points(np.zeros(3), rotation)[:, 0]
                                - robot.anchors[:, 0])))
    middle = 0.5 * (robot.anchors[wire] + robot.attachment_points(
        start + 0.5 * velocity, rotation)[wire])
    low, high = middle - [0.005, 0.05, 0.05], middle + [0.005, 0.05, 0.05]
    robot = WireRobot(robot.anchors, robot.attachments, robot.min_lengths, robot.max_lengths,
                      obstacles=(Obstacle('fin', box_polyhedron(low, high, 'fin')),))
    approach = time_to_interference(robot, 7.0, start, FIG1, velocity, np.zeros(3), horizon)
    t = np.linspace(0.0, horizon, 400_001)
    ends = start + t[:, None] * velocity + rotation @ robot.attachments[wire]
    hits = slab_hits(np.broadcast_to(robot.anchors[wire], ends.shape), ends, low, high)
    entry = int(np.argmax(hits))
    assert hits[entry] and not hits[:entry].any()
    assert approach.violation.kind == ViolationKind.OBSTACLE and approach.violation.wire == wire
    assert approach.time <= t[entry]
    assert t[entry - 1] - approach.time <= DEFAULT_RESOLUTION / 0.4


def test_a_turning_platform_touches_its_plate_no_sooner_than_reported():
    """
    C still, the plate turning about Z at 120 degrees/s from CLEAR_POSE: wires run into it.

    No sampled touch before the reported time, and one within resolution of motion after it.
    """
    robot, (centre, q0) = paper_robot(), CLEAR_POSE
    rate, horizon = math.radians(120.0), 0.5
    approach = time_to_interference(robot, 7.0, centre, q0, np.zeros(3), [0.0, 0.0, rate],
                                    horizon)
    t = np.linspace(0.0, horizon, 100_001)
    rotations = matrices(np.array([quaternion_product(rotation_quaternion(
        [0.0, 0.0, 1.0], rate * time), q0) for time in t]))
    first = len(t)
    for wire in range(robot.wire_count):
        free = np.einsum('mji,j->mi', rotations, robot.anchors[wire] - centre)
        hits = touches_plate(np.broadcast_to(robot.attachments[wire], free.shape), free)
        if hits.any():
            first = min(first, int(np.argmax(hits)))
    assert 0 < first < len(t), 'clear at the start, touching later'
    assert approach.violation.kind == ViolationKind.END_EFFECTOR
    assert approach.time <= t[first]
    speed = np.linalg.norm(robot.anchors - centre, axis=1).max() * rate  # motion per second
    assert (t[first - 1] - approach.time) * speed <= DEFAULT_RESOLUTION


def test_a_platform_at_rest_in_a_clear_pose_has_no_interference_ahead():
    approach = time_to_interference(paper_robot(), 7.0, *CLEAR_POSE, np.zeros(3), np.zeros(3),
                                    0.5)
    assert approach.time == math.inf and approach.violation is None and approach.what == ''
    assert approach.time_at(100.0) == math.inf


def test_a_turn_no_robot_makes_is_looked_ahead_over_a_shorter_horizon_only():
    """1000 rad/s for 0.5 s: MAX_STEPS quarter turns, about 0.1 s; never inf beyond it."""
    approach = time_to_interference(paper_robot(bodies=False), 7.0, *CLEAR_POSE, np.zeros(3),
                                    [0.0, 0.0, 1000.0], 0.5)
    assert len(approach.positions) == MAX_STEPS + 1
    assert approach.horizon == pytest.approx(MAX_STEPS * MAX_STEP_TURN / 1000.0)
    assert approach.time <= approach.horizon


def test_a_pose_in_violation_has_no_time_left():
    robot = paper_robot()
    _, low, high = crossing_path(robot, TILTED, 1.0)
    approach = time_to_interference(robot, 7.0, 0.5 * (low + high), matrix_to_quaternion(TILTED),
                                    np.zeros(3), np.zeros(3), 0.5)
    assert approach.time == 0.0 and approach.violation.wires == (2, 3)


def poses(monitor, velocity, times, start=np.zeros(3), quaternion=CLEAR_POSE[1]):
    """Feed poses moving at ``velocity`` at the given stamps (also the clock); return jobs."""
    jobs = []
    for t in times:
        assert monitor.pose('world', t, t, start + velocity * (t - times[0]), quaternion)
        jobs.append(monitor.approach_job(t))
    return jobs


def test_the_monitor_estimates_the_twist_from_the_previous_look_ahead_pose():
    monitor = Monitor(paper_robot())
    velocity = np.array([0.2, -0.1, 0.05])
    first, second, third = poses(monitor, velocity, [10.0, 10.02, 10.05])
    assert first is None, 'one pose only starts the estimate'
    for job in (second, third):
        assert np.allclose(job[3], velocity) and np.allclose(job[4], 0.0, atol=1e-9)
    assert monitor.approach_job(10.05) is None, 'nothing new since the last look-ahead'
    monitor.look_ahead(third)
    assert monitor.time_to_interference(10.06) is not None
    assert monitor.time_to_interference(10.04) is None, 'counted from an earlier stamp'
    # A gap longer than pose_timeout starts the estimate again, and so do stamps that went back.
    assert poses(monitor, velocity, [11.0]) == [None]
    assert poses(monitor, velocity, [10.5]) == [None]
    assert poses(monitor, velocity, [10.52])[0] is not None


def test_a_fresh_twist_topic_wins_and_a_silent_one_falls_back_to_the_estimate():
    monitor = Monitor(paper_robot())
    assert monitor.twist('world', 10.0, (0.0, 0.0, 0.5), (0.0, 0.0, 0.1)) is not None
    velocity = np.array([0.1, 0.0, 0.0])
    _, job = poses(monitor, velocity, [10.0, 10.02])
    assert np.allclose(job[3], [0.0, 0.0, 0.5]) and np.allclose(job[4], [0.0, 0.0, 0.1])
    # pose_timeout (0.5 s) after the twist came, the estimate again.
    _, job = poses(monitor, velocity, [10.49, 10.51], start=velocity * 0.49)
    assert np.allclose(job[3], velocity) and np.allclose(job[4], 0.0, atol=1e-9)


@pytest.mark.parametrize('frame, linear, reason', [
    ('base', (0.0, 0.0, 0.0), "frame: twist in 'base', expected 'world'"),
    ('world', (math.nan, 0.0, 0.0), 'non-finite value'),
])
def test_a_bad_twist_is_refused_and_counted(frame, linear, reason):
    monitor = Monitor(paper_robot())
    assert monitor.twist(frame, 1.0, linear, (0.0, 0.0, 0.0)) is None
    assert monitor.counters.twists_rejected == 1
    assert monitor.counters.last_twist_rejection.startswith(reason)
    summary = dict(monitor.statuses(1.0)[-1].values)
    assert summary['twists_rejected'] == '1'


def test_the_time_counts_from_each_pose_and_lapses_with_the_stream():
    monitor = Monitor(paper_robot(), MonitorSettings(min_time_to_interference=0.3))
    robot = monitor.robot
    _, low, high = crossing_path(robot, TILTED, 1.0)
    direction = (high - low) / np.linalg.norm(high - low)
    quaternion = matrix_to_quaternion(TILTED)
    _, job = poses(monitor, 0.2 * direction, [10.0, 10.02], low, quaternion)
    approach = monitor.look_ahead(job)
    assert 0.0 < approach.time < 0.5
    assert monitor.time_to_interference(10.02) == approach.time
    assert monitor.time_to_interference(10.12) == pytest.approx(approach.time - 0.1)
    assert monitor.time_to_interference(10.02 + 0.6) is None, 'older than pose_timeout'
    summary = dict(monitor.statuses(10.02)[-1].values)
    assert float(summary['time_to_interference']) == pytest.approx(approach.time)
    assert summary['first_interference'] == approach.what
    assert monitor.safe(10.02) == (approach.time >= 0.3)


def test_safe_needs_a_look_ahead_long_enough_when_asked_for():
    monitor = Monitor(paper_robot(), MonitorSettings(min_time_to_interference=0.2))
    poses(monitor, np.zeros(3), [10.0])
    assert not monitor.safe(10.0), 'no look-ahead yet'
    _, job = poses(monitor, np.zeros(3), [10.0, 10.02])
    monitor.look_ahead(job)
    assert monitor.safe(10.02)
    assert Monitor(paper_robot()).approach_job(10.0) is None
    off = Monitor(paper_robot(), MonitorSettings(approach_horizon=0.0))
    assert poses(off, np.zeros(3), [10.0, 10.02]) == [None, None]
    assert dict(off.statuses(10.02)[-1].values)['time_to_interference'] == 'off'
    assert off.safe(10.02)
