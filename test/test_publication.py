"""
When the statuses go out (``live.publication``): escalations at once, changes once per window.

A stream that flips between two poses, as sensor noise does when a margin sits at a
threshold, on a clock of the test's own: the publications stay bounded, every escalation
goes out within its pose, and once the stream settles the published levels are the
monitor's.
"""

import math

import numpy as np
import pytest
from robots import CLEAR_POSE, paper_robot, plate_thresholds

from wire_interference.analysis.states import Level
from wire_interference.live.monitor import ESCALATION, Monitor
from wire_interference.live.publication import StatusPublication
from wire_interference.live.settings import MonitorSettings

ROBOT = paper_robot()
QUATERNION = CLEAR_POSE[1]
WARNING = 0.05
INTERVAL = 0.1
#: The status of wire 3 against the plate, which moving C along -y brings to the plate.
BODIES = 'wire_interference: wire 3 bodies'
AT_WARNING, AT_CONTACT = plate_thresholds(WARNING)


class Recorder:
    """The publish callback: every publication, with the pose it came in."""

    def __init__(self):
        self.publications = []
        self.pose = None

    def __call__(self, statuses):
        self.publications.append((self.pose, {s.name: s.level for s in statuses}))

    def published_levels(self):
        """Return {name: level} as an aggregator has it: each status as last published."""
        levels = {}
        for _, statuses in self.publications:
            levels.update(statuses)
        return levels


def flip(around, delta, rate=1000.0, seconds=2.0):
    """Feed poses flipping by ``delta`` around y = ``around``; return the recorder and more."""
    monitor = Monitor(ROBOT, MonitorSettings(warning_distance=WARNING, max_stamp_skew=0.0))
    recorder = Recorder()
    publication = StatusPublication(monitor, INTERVAL, recorder)
    escalations = []
    count = int(rate * seconds)
    for k in range(count):
        now = 10.0 + k / rate
        recorder.pose = k
        y = around + (delta if k % 2 else -delta)
        update = monitor.pose('world', now, now, [0.0, y, 0.0], QUATERNION)
        if update.code & ESCALATION:
            escalations.append(k)
        publication.after_pose(update, now)
        if k % int(0.05 * rate) == 0:  # the node's watchdog, every 50 ms
            publication.watch(now)
    return monitor, publication, recorder, escalations, count / rate


@pytest.mark.parametrize('around, delta', [(AT_WARNING, 5e-4), (AT_CONTACT, 5e-4)],
                         ids=['OK-WARN', 'WARN-ERROR'])
def test_a_stream_flipping_at_a_threshold_is_published_bounded_and_escalations_at_once(
        around, delta):
    monitor, publication, recorder, escalations, seconds = flip(around, delta)
    flips = {level for _, statuses in recorder.publications
             for name, level in statuses.items() if name == BODIES}
    assert len(flips) >= 1, 'the flipping status was published'
    # Every escalation went out in the pose that brought it.
    published_at = {pose for pose, _ in recorder.publications}
    assert set(escalations) <= published_at
    # At most one publication per window, besides the escalations.
    windows = math.ceil(seconds / INTERVAL) + 1
    assert len(recorder.publications) <= windows + len(escalations)
    # Flickering keeps the worse level out: few escalations, not one every other pose.
    assert len(escalations) <= 2, escalations


def test_a_settled_stream_is_published_as_the_monitor_has_it():
    monitor, publication, recorder, _, seconds = flip(AT_CONTACT, 5e-4)
    # The stream settles clear of the plate: within two windows its levels go out.
    now = 10.0 + seconds
    for k in range(int(3 * INTERVAL / 0.001)):
        now += 0.001
        update = monitor.pose('world', now, now, [0.0, AT_WARNING + 0.01, 0.0], QUATERNION)
        publication.after_pose(update, now)
        if k % 50 == 0:
            publication.watch(now)
    assert recorder.published_levels() == {s.name: s.level for s in monitor.statuses(now)}
    assert recorder.published_levels()[BODIES] == Level.OK


def test_an_escalation_carries_the_rises_and_leaves_the_falls_to_their_window():
    monitor = Monitor(ROBOT, MonitorSettings(warning_distance=WARNING, max_stamp_skew=0.0))
    recorder = Recorder()
    publication = StatusPublication(monitor, INTERVAL, recorder)
    publication.watch(10.0)  # stale at start: everything goes out at once
    assert set(recorder.published_levels().values()) == {Level.STALE}
    update = monitor.pose('world', 10.0, 10.0, [0.0, AT_CONTACT - 1e-3, 0.0], QUATERNION)
    assert update.code & ESCALATION, 'from STALE to ERROR: escalated'
    publication.after_pose(update, 10.0)
    first = recorder.publications[-1][1]
    assert first[BODIES] == Level.ERROR and first['wire_interference: summary'] == Level.ERROR
    # Clear of the plate: a fall, which waits for the window.
    update = monitor.pose('world', 10.001, 10.001, [0.0, AT_WARNING + 0.01, 0.0], QUATERNION)
    count = len(recorder.publications)
    publication.after_pose(update, 10.001)
    assert len(recorder.publications) == count, 'no fall at once'
    publication.watch(10.001 + INTERVAL)  # the window in which it fell ends: not settled yet
    publication.watch(10.001 + 2.5 * INTERVAL)
    assert recorder.published_levels()[BODIES] == Level.OK


def test_the_statuses_of_a_snapshot_are_those_of_the_monitor_then():
    """The full array is built from a snapshot in another process: the same statuses."""
    from wire_interference.analysis.evaluation import PoseEvaluator
    monitor = Monitor(ROBOT, MonitorSettings(warning_distance=WARNING, max_stamp_skew=0.0))
    monitor.pose('world', 10.0, 10.0, [0.0, AT_WARNING - 1e-3, 0.0], QUATERNION)
    monitor.record_error('pose', ValueError('test'))
    snapshot = monitor.snapshot(10.0)
    monitor.pose('world', 10.1, 10.1, [0.0, 0.0, 0.0], QUATERNION)  # afterwards: not in it
    statuses = snapshot.statuses(PoseEvaluator(ROBOT))
    assert [s.level for s in statuses] == list(snapshot.levels)
    assert dict(statuses[-1].values)['poses_accepted'] == '1'
    assert np.array_equal(snapshot.crossed, monitor.crossed)
