"""The node's look-ahead: ``twist`` in, ``~/time_to_interference`` and its markers out."""

import math

from geometry_msgs.msg import TwistStamped
import numpy as np
import pytest
from robots import CLEAR_POSE as CLEAR, PAPER_FILE
from ros_harness import Harness
from std_msgs.msg import Float64

from wire_interference.analysis.crossing_path import crossing_path
from wire_interference.geometry.rotation import euler_zxz_to_matrix, matrix_to_quaternion

pytestmark = pytest.mark.ros

TILTED = euler_zxz_to_matrix(0, 45, 0)


@pytest.fixture
def ahead():
    """Yield the harness with ~/time_to_interference received and a twist publisher."""
    harness = Harness(PAPER_FILE, overrides=[('min_time_to_interference', 10.0)])
    harness.times = []
    harness.probe.create_subscription(Float64, '/wire_interference/time_to_interference',
                                      harness.times.append, 50)
    harness.twists = harness.probe.create_publisher(TwistStamped, '/twist', 10)
    yield harness
    harness.close()


def send_twist(harness, linear, frame='world'):
    message = TwistStamped()
    message.header.frame_id = frame
    message.header.stamp = harness.probe.get_clock().now().to_msg()
    message.twist.linear.x, message.twist.linear.y, message.twist.linear.z = map(float, linear)
    harness.twists.publish(message)


def keep_sending(harness, pose, until, before=lambda: None, timeout=10.0):
    """Send ``pose`` (and call ``before`` first) every 20 ms until ``until()``."""
    def step():
        before()
        harness.send(*pose)
        harness.spin_for(0.02)
        return until()
    return harness.spin_until(step, timeout)


def test_a_platform_at_rest_in_a_clear_pose_has_all_the_time_and_is_safe(ahead):
    assert keep_sending(ahead, CLEAR, lambda: ahead.times and ahead.times[-1].data == math.inf)
    monitor = ahead.monitor.monitor
    assert monitor.safe(ahead.monitor._now())
    assert dict(monitor.statuses(ahead.monitor._now())[-1].values)[
        'time_to_interference'] == 'inf'
    assert ahead.spin_until(lambda: any(
        m.ns == 'lookahead' for array in ahead.markers for m in array.markers))


def test_a_twist_towards_a_line_brings_the_crossing_ahead_and_a_silent_one_lapses(ahead):
    robot = ahead.monitor.monitor.robot
    _, low, high = crossing_path(robot, TILTED, 1.0)
    speed = 0.5
    velocity = speed * (high - low) / np.linalg.norm(high - low)
    pose = (low, matrix_to_quaternion(TILTED))
    distance = np.linalg.norm(0.5 * (high - low))  # the line is half way

    def towards():
        send_twist(ahead, velocity)
    assert keep_sending(ahead, pose, lambda: ahead.times and ahead.times[-1].data < 0.5,
                        towards)
    monitor = ahead.monitor.monitor
    approach = monitor.approach
    assert np.allclose(approach.positions[-1] - approach.positions[0], velocity * 0.5)
    assert approach.violation.wires == (2, 3)
    # The time counts from each pose: never more than the look-ahead's own.
    assert 0.0 <= ahead.times[-1].data <= approach.time <= distance / speed
    assert not monitor.safe(ahead.monitor._now()), 'below min_time_to_interference'
    summary = dict(monitor.statuses(ahead.monitor._now())[-1].values)
    assert summary['first_interference'] == approach.what
    # The twist falls silent: after pose_timeout the estimate (at rest) takes over.
    assert keep_sending(ahead, pose, lambda: ahead.times[-1].data == math.inf)
    assert monitor.safe(ahead.monitor._now())


def test_a_twist_in_another_frame_is_refused_and_counted(ahead):
    assert keep_sending(ahead, CLEAR,
                        lambda: ahead.monitor.monitor.counters.twists_rejected > 0,
                        lambda: send_twist(ahead, (1.0, 0.0, 0.0), frame='base'))
    counters = ahead.monitor.monitor.counters
    assert counters.last_twist_rejection == "frame: twist in 'base', expected 'world'"
