"""
When the statuses go out (``live.publication``): escalations at once, changes once per window.

A stream that flips between two poses, as sensor noise does when a margin sits at a
threshold, on a clock of the test's own: the publications stay bounded, every escalation
goes out within its pose, and once the stream settles the published levels are the
monitor's. What is handed off is built as the status process builds it (from the snapshot)
and comes back at the next watch, as at the node's watchdog; a snapshot overtaken by newer
statuses is never published.
"""

import math

import numpy as np
import pytest
from robots import CLEAR_POSE, paper_robot, plate_thresholds

from wire_interference.analysis.evaluation import PoseEvaluator
from wire_interference.analysis.states import Level
from wire_interference.live.monitor import Monitor
from wire_interference.live.publication import StatusPublication
from wire_interference.live.settings import MonitorSettings
from wire_interference.live.statuses import monitor_statuses
from wire_interference.live.step import ESCALATION

ROBOT = paper_robot()
QUATERNION = CLEAR_POSE[1]
WARNING = 0.05
INTERVAL = 0.1
#: The status of wire 3 against the plate, which moving C along -y brings to the plate.
BODIES = 'wire_interference: wire 3 bodies'
AT_WARNING, AT_CONTACT = plate_thresholds(WARNING)


class Recorder:
    """
    The publish and hand-off callbacks: every publication, with the pose it came in.

    A publication is (pose, {name: level}, at once); handed-off snapshots wait in ``away``
    until ``deliver``.
    """

    def __init__(self):
        self.publications, self.away = [], []
        self.pose = None
        self.evaluator = PoseEvaluator(ROBOT)

    def __call__(self, statuses):
        self._record(statuses, True)

    def hand_off(self, snapshot):
        self.away.append(snapshot)

    def deliver(self, publication):
        """Build what is away, as the status process does; publish what ``arrived`` says."""
        away, self.away = self.away, []
        for snapshot in away:
            statuses = monitor_statuses(snapshot, self.evaluator)
            if publication.arrived(snapshot):
                self._record(statuses, False)

    def _record(self, statuses, at_once):
        self.publications.append((self.pose, {s.name: s.level for s in statuses}, at_once))

    def published_levels(self):
        """Return {name: level} as an aggregator has it: each status as last published."""
        levels = {}
        for _, statuses, _ in self.publications:
            levels.update(statuses)
        return levels


def watch(publication, recorder, now):
    """Do as the node's watchdog: publish what came back, then what time calls for."""
    recorder.deliver(publication)
    publication.watch(now)


def publication_of(monitor, recorder):
    """Return the publication of a monitor whose statuses the recorder takes."""
    return StatusPublication(monitor, INTERVAL, recorder, recorder.hand_off)


def flip(around, delta, rate=1000.0, seconds=2.0):
    """Feed poses flipping by ``delta`` around y = ``around``; return the recorder and more."""
    monitor = Monitor(ROBOT, MonitorSettings(warning_distance=WARNING, max_stamp_skew=0.0))
    recorder = Recorder()
    publication = publication_of(monitor, recorder)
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
            watch(publication, recorder, now)
    return monitor, publication, recorder, escalations, count / rate


@pytest.mark.parametrize('around, delta', [(AT_WARNING, 5e-4), (AT_CONTACT, 5e-4)],
                         ids=['OK-WARN', 'WARN-ERROR'])
def test_a_stream_flipping_at_a_threshold_is_published_bounded_and_escalations_at_once(
        around, delta):
    monitor, publication, recorder, escalations, seconds = flip(around, delta)
    flips = {level for _, statuses, _ in recorder.publications
             for name, level in statuses.items() if name == BODIES}
    assert len(flips) >= 1, 'the flipping status was published'
    # Every escalation went out at once in the pose that brought it.
    published_at = {pose for pose, _, at_once in recorder.publications if at_once}
    assert set(escalations) <= published_at
    # At most one change publication per window, besides the escalations.
    windows = math.ceil(seconds / INTERVAL) + 1
    changes = [pose for pose, _, at_once in recorder.publications if not at_once]
    assert len(changes) <= windows
    assert len(recorder.publications) - len(changes) == len(escalations), 'none else at once'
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
            watch(publication, recorder, now)
    assert recorder.published_levels() == {s.name: s.level for s in monitor.statuses(now)}
    assert recorder.published_levels()[BODIES] == Level.OK


def test_an_escalation_carries_the_rises_and_leaves_the_falls_to_their_window():
    monitor = Monitor(ROBOT, MonitorSettings(warning_distance=WARNING, max_stamp_skew=0.0))
    recorder = Recorder()
    publication = publication_of(monitor, recorder)
    publication.watch(10.0)  # stale at start: the summary at once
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
    watch(publication, recorder, 10.001 + INTERVAL)  # the window it fell in: not settled
    watch(publication, recorder, 10.001 + 2.5 * INTERVAL)
    watch(publication, recorder, 10.001 + 2.6 * INTERVAL)  # it came back
    assert recorder.published_levels()[BODIES] == Level.OK


SUMMARY = 'wire_interference: summary'


def test_at_once_goes_the_summary_with_the_errors_alone_and_the_rest_with_the_window():
    """A stream's start or end changes every status: a few go at once, whatever the robot."""
    monitor = Monitor(ROBOT, MonitorSettings(warning_distance=WARNING, max_stamp_skew=0.0))
    recorder = Recorder()
    publication = publication_of(monitor, recorder)
    publication.watch(10.0)
    assert [(levels, at_once) for _, levels, at_once in recorder.publications] == [
        ({SUMMARY: Level.STALE}, True)]
    update = at(monitor, publication, 10.0, AT_CONTACT - 1e-3)
    assert update.code & ESCALATION
    assert recorder.publications[-1][1:] == ({BODIES: Level.ERROR, SUMMARY: Level.ERROR}, True)
    assert not recorder.away, 'the rises below ERROR wait for the window'
    at(monitor, publication, 10.001, AT_CONTACT - 1e-3)
    recorder.deliver(publication)
    assert recorder.published_levels() == {s.name: s.level for s in monitor.statuses(10.001)}
    # The stream ends: the summary goes stale at once, the others with the window.
    count, end = len(recorder.publications), 10.001 + 2 * monitor.settings.pose_timeout
    watch(publication, recorder, end)
    assert recorder.publications[count:] == [(None, {SUMMARY: Level.STALE}, True)]
    watch(publication, recorder, end + INTERVAL)
    watch(publication, recorder, end + INTERVAL)
    assert set(recorder.published_levels().values()) == {Level.STALE}
    assert all(not at_once for _, _, at_once in recorder.publications[count + 1:])


def test_the_statuses_of_a_snapshot_are_those_of_the_monitor_then():
    """The full array is built from a snapshot in another process: the same statuses."""
    from wire_interference.analysis.evaluation import PoseEvaluator
    monitor = Monitor(ROBOT, MonitorSettings(warning_distance=WARNING, max_stamp_skew=0.0))
    monitor.pose('world', 10.0, 10.0, [0.0, AT_WARNING - 1e-3, 0.0], QUATERNION)
    monitor.record_error('pose', ValueError('test'))
    snapshot, levels = monitor.snapshot(10.0), monitor.levels(10.0)
    monitor.pose('world', 10.1, 10.1, [0.0, 0.0, 0.0], QUATERNION)  # afterwards: not in it
    statuses = monitor_statuses(snapshot, PoseEvaluator(ROBOT))
    assert [s.level for s in statuses] == list(levels)
    assert dict(statuses[-1].values)['poses_accepted'] == '1'
    assert np.array_equal(snapshot.crossed, monitor.crossed)


def started(y):
    """
    Return a monitor published live (stale, then a pose at y) and its callbacks.

    Its stream starts a window before 10.0, and its statuses have all gone out by then.
    """
    monitor = Monitor(ROBOT, MonitorSettings(warning_distance=WARNING, max_stamp_skew=0.0))
    recorder = Recorder()
    publication = publication_of(monitor, recorder)
    start = 10.0 - INTERVAL
    publication.watch(start)  # stale: the summary at once
    publication.after_pose(monitor.pose('world', start, start, [0.0, y, 0.0], QUATERNION),
                           start)  # out of STALE: the summary at once
    publication.end_window(start)  # the rises from STALE
    recorder.deliver(publication)
    assert recorder.published_levels() == {s.name: s.level for s in monitor.statuses(start)}
    return monitor, recorder, publication


def at(monitor, publication, now, y):
    """Take a pose at y at ``now``; return its update."""
    update = monitor.pose('world', now, now, [0.0, y, 0.0], QUATERNION)
    publication.after_pose(update, now)
    return update


def test_changes_overtaken_by_an_escalation_never_go_out_and_go_with_the_next_window():
    monitor, recorder, publication = started(AT_WARNING - 1e-3)
    at(monitor, publication, 10.001, AT_WARNING + 0.01)  # a fall: settled a window later
    watch(publication, recorder, 10.001 + 1.5 * INTERVAL)
    assert [s.only is not None for s in recorder.away] == [True], 'the changes, handed off'
    away = recorder.away[0]
    publication.end_window(10.001 + 2 * INTERVAL)
    assert recorder.away == [away], 'one window of changes away at a time'
    recorder.pose = 'contact'
    now = 10.002 + 2 * INTERVAL
    update = at(monitor, publication, now, AT_CONTACT - 1e-3)
    assert update.code & ESCALATION, 'ERROR above the OK handed off: escalated'
    count = len(recorder.publications)
    recorder.deliver(publication)
    assert len(recorder.publications) == count, 'the older changes were dropped'
    assert recorder.published_levels()[BODIES] == Level.ERROR
    watch(publication, recorder, now + 1.5 * INTERVAL)
    assert [s.only is not None for s in recorder.away] == [True], 'what was dropped, anew'
    assert recorder.away[0].only[np.flatnonzero(away.only)].all()
    recorder.deliver(publication)
    assert recorder.published_levels() == {s.name: s.level for s in monitor.statuses(now)}


def test_changes_away_for_a_window_are_not_waited_for():
    monitor, recorder, publication = started(AT_WARNING - 1e-3)
    at(monitor, publication, 10.001, AT_WARNING + 0.01)
    watch(publication, recorder, 10.001 + 1.5 * INTERVAL)
    away, = recorder.away
    recorder.away = []
    count = len(recorder.publications)
    watch(publication, recorder, 10.001 + 2.6 * INTERVAL)
    assert len(recorder.publications) == count + 1 and recorder.publications[-1][2], 'at once'
    assert recorder.publications[-1][1][BODIES] == Level.OK, 'with the changes away'
    assert not publication.arrived(away), 'which come too late'


def test_a_full_array_overtaken_by_an_escalation_goes_out_with_the_next_window():
    monitor, recorder, publication = started(AT_WARNING + 0.01)
    publication.every(10.0)
    publication.every(10.0)
    assert [s.only for s in recorder.away] == [None], 'one full array away at a time'
    assert at(monitor, publication, 10.001, AT_CONTACT - 1e-3).code & ESCALATION
    count = len(recorder.publications)
    recorder.deliver(publication)
    assert len(recorder.publications) == count, 'the older full array was dropped'
    watch(publication, recorder, 10.001 + 1.5 * INTERVAL)
    recorder.deliver(publication)
    everything = monitor.statuses(10.001)
    assert len(recorder.publications[-1][1]) == len(everything), 'all of them, anew'
    assert recorder.published_levels() == {s.name: s.level for s in everything}


def test_a_snapshot_lost_or_of_a_replaced_monitor_frees_its_place():
    monitor, recorder, publication = started(AT_WARNING - 1e-3)
    at(monitor, publication, 10.001, AT_WARNING + 0.01)
    watch(publication, recorder, 10.001 + 1.5 * INTERVAL)
    publication.every(10.001 + 1.5 * INTERVAL)
    changes, full = recorder.away
    recorder.away = []
    publication.lost(changes)
    publication.end_window(10.001 + 3 * INTERVAL)
    assert [s.only is not None for s in recorder.away] == [True], 'lost: its place is free'
    publication.replace(Monitor(ROBOT, monitor.settings), INTERVAL)
    assert not publication.arrived(full), 'of the monitor replaced'
    publication.every(10.001 + 3 * INTERVAL)
    assert recorder.away[-1].only is None, 'its place is free'


def test_what_is_owed_across_an_update_to_other_statuses_is_every_new_status():
    """Changes away when an update changes the statuses (the node's 6 to 7 wires, say)."""
    monitor, recorder, publication = started(AT_WARNING - 1e-3)
    at(monitor, publication, 10.001, AT_WARNING + 0.01)
    watch(publication, recorder, 10.001 + 1.5 * INTERVAL)
    assert [s.only is not None for s in recorder.away] == [True], 'the changes, handed off'
    recorder.away = []  # still being built when the update lands
    successor = monitor.replace(paper_robot(bodies=False), monitor.settings)
    assert not successor.same_statuses(monitor)
    publication.replace(successor, INTERVAL)
    recorder.evaluator = PoseEvaluator(successor.robot)  # as the status process is told
    now = 10.001 + 3 * INTERVAL
    publication.end_window(now)
    recorder.deliver(publication)
    assert set(recorder.publications[-1][1]) == {s.name for s in successor.statuses(now)}
