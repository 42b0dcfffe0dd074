"""
Deferred tensions: from 10 wires on, poses are judged on an earlier pose's tensions and bounds.

The claims checked: a robot's tensions are deferred exactly beyond PER_POSE_FACET_SETS; the
first pose, a pose after a pause and a pose judged again compute their own; a pose judged on
earlier tensions is never said held (or not held) when it is not, against its own margin
computed afresh; a computation for the newest pose is what the next poses are judged on.
"""

import dataclasses
import math

from conftest import CONFIG
from hypothesis import given, settings, strategies as st
import numpy as np
import pytest
from robots import cogiro_with_floor_wires

from wire_interference.analysis.parameter_file import load_robot
from wire_interference.analysis.states import Level, TensionState
from wire_interference.geometry.rotation import quaternion_to_matrix
from wire_interference.live.monitor import Monitor
from wire_interference.live.settings import MonitorSettings
from wire_interference.tensions.capacity import CapacityEvaluator, PER_POSE_FACET_SETS

ROBOT = cogiro_with_floor_wires()
IDENTITY = (0.0, 0.0, 0.0, 1.0)
CENTRE = (0.0, 0.0, 2.0)


def own(position, quaternion=IDENTITY):
    """Return the Capacity of a pose of ROBOT, computed afresh."""
    evaluator = CapacityEvaluator.of_robot(ROBOT)
    return evaluator.evaluate(position, quaternion_to_matrix(quaternion))


def status(monitor, now):
    """Return the tensions status of a monitor at ``now``."""
    return next(s for s in monitor.statuses(now) if s.name.endswith(': tensions'))


def test_tensions_are_deferred_beyond_the_facet_sets_a_pose_affords():
    cogiro = load_robot(CONFIG / 'cogiro.yaml')
    assert math.comb(9, 5) == PER_POSE_FACET_SETS
    assert not Monitor(cogiro).tensions_deferred  # 8 wires, 56 sets
    nine = dataclasses.replace(ROBOT, anchors=ROBOT.anchors[:9],
                               attachments=ROBOT.attachments[:9],
                               min_lengths=ROBOT.min_lengths[:9],
                               max_lengths=ROBOT.max_lengths[:9], wire_names=None,
                               statics=dataclasses.replace(
                                   ROBOT.statics, min_tensions=ROBOT.statics.min_tensions[:9],
                                   max_tensions=ROBOT.statics.max_tensions[:9]))
    assert not Monitor(nine).tensions_deferred
    assert Monitor(ROBOT).tensions_deferred  # 10 wires, 252 sets


def test_the_first_pose_computes_its_own_and_the_next_are_judged_on_them():
    monitor = Monitor(ROBOT)
    first = monitor.pose('world', 1.0, 1.0, CENTRE, IDENTITY)
    assert first.tension_stamp == 1.0
    assert first.capacity_margin == own(CENTRE).margin
    assert monitor.tension_job(1.0) is None  # its tensions are its own
    moved = (0.01, 0.0, 2.0)
    update = monitor.pose('world', 1.002, 1.002, moved, IDENTITY)
    assert update.tension_stamp == 1.0
    assert update.tension_state == TensionState.HELD
    assert 0.0 < update.capacity_margin < own(CENTRE).margin
    assert update.capacity_margin <= own(moved).margin
    values = dict(status(monitor, 1.002).values)
    assert float(values['age']) == pytest.approx(0.002)
    assert status(monitor, 1.002).message.startswith('held, capacity margin at least')
    # The worker computes the newest pose's; the poses after it are judged on those.
    job = monitor.tension_job(1.002)
    assert monitor.tension_job(1.002) is None  # handed out once
    stamp, capacity, lengths = monitor.compute_tensions(job)
    assert stamp == 1.002 and capacity.margin == own(moved).margin
    assert np.allclose(lengths, monitor.last.report.lengths, rtol=0, atol=0)
    after = monitor.pose('world', 1.004, 1.004, moved, IDENTITY)
    assert after.tension_stamp == 1.002
    assert after.capacity_margin <= own(moved).margin


def test_a_job_overtaken_by_a_pose_that_computed_its_own_is_not_installed():
    monitor = Monitor(ROBOT, MonitorSettings(pose_timeout=0.5))
    monitor.pose('world', 1.0, 1.0, CENTRE, IDENTITY)
    monitor.pose('world', 1.1, 1.1, CENTRE, IDENTITY)
    job = monitor.tension_job(1.1)
    # A pose more than pose_timeout after the newest computed computes its own.
    late = monitor.pose('world', 1.7, 1.7, CENTRE, IDENTITY)
    assert late.tension_stamp == 1.7
    assert monitor.compute_tensions(job) is None
    assert monitor.pose('world', 1.71, 1.71, CENTRE, IDENTITY).tension_stamp == 1.7


def test_a_pose_stamped_before_the_newest_tensions_computes_its_own():
    monitor = Monitor(ROBOT)
    monitor.pose('world', 2.0, 2.0, CENTRE, IDENTITY)
    back = monitor.pose('world', 1.5, 2.01, CENTRE, IDENTITY)
    assert back.tension_stamp == 1.5


def test_new_parameters_judge_the_newest_pose_on_its_own_tensions():
    monitor = Monitor(ROBOT)
    monitor.pose('world', 1.0, 1.0, CENTRE, IDENTITY)
    monitor.pose('world', 1.01, 1.01, (0.01, 0.0, 2.0), IDENTITY)
    assert monitor.last.tension_stamp == 1.0
    successor = monitor.replace(ROBOT, MonitorSettings(warning_capacity=1.0))
    assert successor.last.tension_stamp == 1.01
    assert successor.last.capacity_margin == own((0.01, 0.0, 2.0)).margin


def test_a_fast_motion_is_unproved_and_not_safe():
    monitor = Monitor(ROBOT)
    monitor.pose('world', 1.0, 1.0, CENTRE, IDENTITY)
    far = (1.0, 0.0, 2.0)  # 1 m in 10 ms: held there, but not proved from the centre
    assert own(far).state == TensionState.HELD
    update = monitor.pose('world', 1.01, 1.01, far, IDENTITY)
    assert update.tension_state == TensionState.UNPROVED
    assert update.tension_level == Level.ERROR
    assert not monitor.safe(1.01)
    summary = next(s for s in monitor.statuses(1.01) if s.name.endswith(': summary'))
    assert summary.message == 'TENSIONS: not proved held'
    assert status(monitor, 1.01).message.startswith('not proved held, 0.01 s after')


def unit_quaternions():
    """Return a strategy of unit quaternions within about 20 degrees of the identity."""
    small = st.floats(-0.17, 0.17)
    return st.tuples(small, small, small).map(lambda v: np.append(v, 1.0))


def positions():
    """Return a strategy of positions in CoGiRo's box, held or not."""
    return st.tuples(st.floats(-6.0, 6.0), st.floats(-4.0, 4.0), st.floats(0.3, 4.5))


@settings(max_examples=80, deadline=None)
@given(start=positions(), q0=unit_quaternions(),
       offset=st.tuples(*[st.floats(-0.02, 0.02)] * 3),
       turn=st.tuples(*[st.floats(-0.005, 0.005)] * 3))
def test_a_bound_from_an_earlier_pose_never_claims_what_the_pose_does_not_have(
        start, q0, offset, turn):
    monitor = Monitor(ROBOT)
    q1 = q0 + np.append(turn, 0.0)  # within about a degree: some poses proved, some not
    q0, q1 = (tuple(q / np.linalg.norm(q)) for q in (q0, q1))
    before = monitor.pose('world', 1.0, 1.0, start, q0)
    end = tuple(np.add(start, offset))
    update = monitor.pose('world', 1.01, 1.01, end, q1)
    assert before.tension_stamp == update.tension_stamp == 1.0
    truth = own(end, q1)
    state = TensionState(update.tension_state)
    if state == TensionState.HELD:
        assert truth.state == TensionState.HELD
        assert update.capacity_margin <= truth.margin
    elif state == TensionState.NOT_HELD:
        assert truth.state in (TensionState.NOT_HELD, TensionState.SINGULAR)
    else:
        assert state == TensionState.UNPROVED


def test_a_pose_that_did_not_move_keeps_its_state():
    monitor = Monitor(ROBOT)
    corner = (6.0, 4.0, 0.5)
    assert own(corner).state == TensionState.NOT_HELD
    for stamp in (1.0, 1.01):
        update = monitor.pose('world', stamp, stamp, corner, IDENTITY)
    assert update.tension_stamp == 1.0 and update.tension_state == TensionState.NOT_HELD
    assert own(corner).margin < update.capacity_margin < 0.0  # m_0 + the proof allowance
    assert status(monitor, 1.01).message.startswith('cannot be held, proved 0.01 s after')
