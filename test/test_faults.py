"""Faults around the live node: bad stamps, publishers that stop or restart, failing callbacks."""

import re
import time

import pytest
from rclpy.parameter import Parameter
from robots import CLEAR_POSE as CLEAR, PAPER_FILE
from ros_harness import Harness

pytestmark = pytest.mark.ros

SUMMARY = 'wire_interference: summary'


@pytest.mark.parametrize('stamp, quaternion, reason', [
    (lambda now: (now + 99, 0), CLEAR[1], r'stamp: -9\d(\.\d+)? s from the clock \(more'),
    (lambda now: (now - 100, 0), CLEAR[1], r'stamp: \+10\d(\.\d+)? s from the clock \(more'),
    (lambda now: (1, 0), CLEAR[1], r'stamp: \+1\.\d+e\+09 s from the clock'),
    (lambda now: (0, 0), CLEAR[1], 'stamp: zero stamp'),
    (lambda now: (now, 0), [0.0, 0.0, 0.0, 1.5], 'orientation: norm 1.5 differs from 1'),
    (lambda now: (now, 0), [0.0, float('inf'), 0.0, 1.0], 'orientation: non-finite'),
])
def test_a_bad_pose_is_counted_reported_and_never_used(ros, stamp, quaternion, reason):
    assert ros.send_until_accepted(*CLEAR)
    last, rejected = ros.monitor.monitor.last, ros.monitor.monitor.counters.rejected
    now = int(time.time())
    for _ in range(3):
        ros.send([0.1, 0.0, 0.0], quaternion, stamp=stamp(now))
        ros.spin_for(0.05)
    assert ros.spin_until(lambda: ros.monitor.monitor.counters.rejected >= rejected + 1)
    assert ros.monitor.monitor.last is last, 'a rejected pose was used'
    assert ros.spin_until(lambda: ros.diagnostics and re.match(
        reason, ros.values('summary')['last_rejection']), timeout=3.0)
    assert int(ros.values('summary')['poses_rejected']) >= 1


def test_a_restarted_publisher_brings_the_statuses_back_from_stale(ros):
    assert ros.send_until_accepted(*CLEAR)
    assert ros.wait_levels(ros.every('OK'))
    ros.probe.destroy_publisher(ros.poses)
    assert ros.wait_levels(ros.every('STALE'), timeout=3.0), 'stale within pose_timeout'
    ros.poses = ros.probe.create_publisher(ros.poses.msg_type, '/pose', 10)
    assert ros.spin_until(lambda: ros.poses.get_subscription_count() > 0)
    assert ros.send_until_accepted(*CLEAR)
    assert ros.wait_levels(ros.every('OK'), timeout=3.0)


class RecordingLogger:
    """Stands in for the node's logger and keeps what it was asked to log."""

    def __init__(self):
        self.errors, self.warnings = [], []

    def error(self, message):
        self.errors.append(message)

    def warning(self, message):
        self.warnings.append(message)

    def info(self, message):
        pass


def test_an_exception_in_a_callback_is_caught_logged_once_and_an_error(ros, monkeypatch):
    assert ros.send_until_accepted(*CLEAR)
    logger = RecordingLogger()
    monkeypatch.setattr(ros.monitor, 'get_logger', lambda: logger)

    def failing_pose(*args):
        failing_pose.calls += 1
        raise RuntimeError(f'injected fault {failing_pose.calls}')

    failing_pose.calls = 0
    monkeypatch.setattr(ros.monitor.monitor, 'pose', failing_pose)
    for _ in range(5):
        ros.send(*CLEAR)
        ros.spin_for(0.05)
    assert ros.spin_until(lambda: failing_pose.calls >= 3)
    assert ros.wait_levels(lambda levels: levels.get(SUMMARY) in ('ERROR', 'STALE'))
    assert logger.errors == ['pose callback failed: RuntimeError: injected fault 1']
    values = ros.values('summary')
    assert values['last_error'].startswith('pose: RuntimeError: injected fault')
    ros.expected_errors = failing_pose.calls
    monkeypatch.undo()
    assert ros.send_until_accepted(*CLEAR), 'the node keeps running'
    assert ros.wait_levels(lambda levels: levels.get(SUMMARY) == 'ERROR'), 'until ~/reset'
    assert ros.spin_until(ros.reset.service_is_ready)
    ros.call(ros.reset.call_async(ros.reset.srv_type.Request()))
    assert ros.wait_levels(ros.every('OK'))
    ros.expected_errors = ros.monitor.monitor.counters.errors


def test_refused_remote_updates_are_counted_in_the_diagnostics():
    harness = Harness(PAPER_FILE, overrides=[('lock_geometry', 'true')])
    try:
        assert harness.parameters.wait_for_services(timeout_sec=10.0)
        for parameter in (Parameter('anchors', value=[0.0] * 18),
                          Parameter('pose_timeout', value=-1.0),
                          Parameter('warning_distance', value=1)):
            result = harness.call(harness.parameters.set_parameters_atomically([parameter]))
            assert not result.result.successful
        assert harness.send_until_accepted(*CLEAR)
        assert harness.spin_until(lambda: harness.diagnostics and harness.values('summary')[
            'updates_rejected'] == '3', timeout=3.0)
        assert harness.values('summary')['last_update_rejection'] == (
            'warning_distance: expected a double, got the integer 1 (write 1.0)')
        assert harness.monitor.monitor.robot.anchors[0].tolist() == [0.0, 2.0, 1.5]
    finally:
        harness.close()
