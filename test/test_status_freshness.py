"""
Every status the monitor would publish describes its own pose, whatever came before it.

After every event of a random stream (poses, refused poses, gaps, resets, callback errors,
updates of the settings and of the geometry), each status the monitor would publish (every
status, an escalation's few, those after a reset or an update) must be, key by key and value
by value, that of a fresh ``Monitor`` given only the newest accepted pose, with the same
inputs. What depends on history is given to the fresh monitor, and listed here: the latched
crossings and the counters (the error latch among them). Ages need no exception: the fresh
monitor's pose came at the same moment.
"""

import dataclasses

from hypothesis import given, settings, strategies as st
import numpy as np
import pytest
from robots import robots_with_bodies, rotations

from wire_interference.geometry.rotation import matrix_to_quaternion
from wire_interference.live.monitor import Monitor
from wire_interference.live.published import ESCALATIONS
from wire_interference.live.settings import MonitorSettings

#: The summary's key-values that count events: history, given to the fresh monitor, whose
#: own pose adds one to ``poses_accepted``.
COUNTED = ('poses_accepted',)
#: Sequences and events per sequence (issue 35: at least 200 of 20).
SEQUENCES, EVENTS = 200, 20


def fresh_statuses(monitor, newest, now, only=None):
    """Return the statuses at ``now`` of a fresh monitor given only the pose ``newest``."""
    fresh = Monitor(monitor.robot, monitor.settings, monitor.name)
    fresh.crossed[:] = monitor.crossed
    fresh.counters = dataclasses.replace(monitor.counters)
    if newest is not None:
        frame, stamp, arrival, position, quaternion = newest
        fresh.pose(frame, stamp, arrival, position, quaternion)
    return {status.name: status for status in fresh.statuses(now)}


def comparable(status):
    """Return a status as compared: its level, name, message and values but the counted."""
    return (status.level, status.name, status.message,
            tuple((key, value) for key, value in status.values if key not in COUNTED))


def assert_own_pose(monitor, newest, now, what):
    """Every status of ``monitor`` at ``now``, and an escalation's, equal the fresh ones."""
    expected = fresh_statuses(monitor, newest, now)
    statuses = monitor.statuses(now)
    assert [s.name for s in statuses] == list(expected), what
    for status in statuses:
        assert comparable(status) == comparable(expected[status.name]), (what, status.name)
    for status in monitor.statuses(now, monitor.changes(now, ESCALATIONS)):
        assert comparable(status) == comparable(expected[status.name]), (what, status.name)


events = st.sampled_from(['pose'] * 10 + ['near', 'refused', 'gap', 'reset', 'error',
                                          'settings', 'geometry'])


@pytest.mark.slow
@settings(max_examples=SEQUENCES, deadline=None)
@given(robots_with_bodies(), st.data())
def test_every_status_describes_its_own_pose(robot, data):
    monitor = Monitor(robot, MonitorSettings(warning_distance=0.1, pose_timeout=0.5,
                                             approach_horizon=0.0))
    centre = robot.anchors.mean(axis=0)
    now, newest = 10.0, None
    for _ in range(EVENTS):
        event = data.draw(events)
        now += data.draw(st.floats(0.001, 0.2))
        if event in ('pose', 'near', 'refused'):
            if event == 'near' and newest is not None:  # a small motion: crossings happen
                position = np.add(newest[3], data.draw(st.tuples(*[st.floats(-0.05, 0.05)] * 3)))
            else:
                position = centre + np.array(data.draw(st.tuples(*[st.floats(-1.5, 1.5)] * 3)))
            quaternion = tuple(matrix_to_quaternion(data.draw(rotations())))
            frame = 'elsewhere' if event == 'refused' else robot.frame_id
            pose = (frame, now, now, tuple(position), quaternion)
            if monitor.pose(*pose) is not None:
                newest = pose
        elif event == 'gap':
            now += data.draw(st.floats(0.0, 1.0))
        elif event == 'reset':
            monitor.reset()
        elif event == 'error':
            monitor.record_error('test', RuntimeError('provoked'))
        elif event == 'settings':
            monitor = monitor.replace(monitor.robot, dataclasses.replace(
                monitor.settings, warning_distance=data.draw(st.floats(0.0, 0.5))))
        else:  # the geometry: the wires' limits, or no bodies
            changed = data.draw(st.sampled_from(['limits', 'bodies']))
            if changed == 'limits':
                scale = data.draw(st.floats(0.5, 1.5))
                other = dataclasses.replace(monitor.robot,
                                            max_lengths=monitor.robot.max_lengths * scale)
            else:
                other = dataclasses.replace(monitor.robot, platform=None, obstacles=())
            monitor = monitor.replace(other, monitor.settings)
            if monitor.last is None:  # refused by the new geometry
                newest = None
        assert_own_pose(monitor, newest, now, event)
