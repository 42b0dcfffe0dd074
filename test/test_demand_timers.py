"""
Timers that tick only while they find work (``ros/demand_timer.py``), and the node's.

An idle monitor's look-ahead, tensions and markers timers stop; a pose starts them again, and
outdated section markers are drawn once due although no pose follows.
"""

import time

from conftest import ROS_DOMAIN_ID
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from robots import CLEAR_POSE as CLEAR
from ros_harness import spin_until

from wire_interference.geometry.rotation import euler_zxz_to_matrix, matrix_to_quaternion
from wire_interference.ros.demand_timer import DemandTimer

pytestmark = pytest.mark.ros

PERIOD = 0.02


@pytest.fixture
def executor():
    """Yield an executor with a bare node in a context of its own."""
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=ROS_DOMAIN_ID)
    executor = SingleThreadedExecutor(context=context)
    node = Node('demand_timer_test', context=context)
    executor.add_node(node)
    executor.node = node
    yield executor
    executor.shutdown()
    node.destroy_node()
    rclpy.try_shutdown(context=context)


def test_it_stops_when_it_finds_no_work_and_a_wake_starts_it(executor):
    work, ticks = [True, True, True], []

    def callback():
        ticks.append(time.monotonic())
        return bool(work) and work.pop()

    timer = DemandTimer(executor.node, PERIOD, callback)
    assert spin_until(executor, lambda: not timer.ticking)
    assert len(ticks) == 4  # three with work, the fourth found none
    # Stopped: however long it waits, no tick comes.
    start = time.monotonic()
    assert not spin_until(executor, lambda: len(ticks) > 4, timeout=20 * PERIOD)
    assert time.monotonic() - start >= 20 * PERIOD
    work.append(True)
    woken = time.monotonic()
    timer.wake()
    assert timer.ticking
    assert spin_until(executor, lambda: not timer.ticking)
    assert len(ticks) == 6
    # The first tick after a wake comes a period later, not in the waking callback.
    assert ticks[4] - woken >= PERIOD * 0.999


def test_woken_at_every_spin_it_ticks_no_faster_than_its_period(executor):
    ticks = []
    timer = DemandTimer(executor.node, PERIOD, lambda: ticks.append(time.monotonic()))
    # The callback returns None, no work: it would stop at every tick but for the wakes.
    start = time.monotonic()
    while time.monotonic() - start < 50 * PERIOD:
        timer.wake()
        executor.spin_once(timeout_sec=0.001)
    elapsed = time.monotonic() - start
    assert 1 <= len(ticks) <= elapsed / PERIOD + 1


def test_an_idle_monitor_stops_its_timers_and_a_pose_starts_them(ros):
    timers = ros.monitor.demand
    assert ros.send_until_accepted(*CLEAR)
    assert ros.spin_until(lambda: not any(timer.ticking for timer in timers.values()))
    ros.send(*CLEAR)
    assert ros.spin_until(lambda: timers['markers'].ticking and timers['lookahead'].ticking)
    # The paper's robot has no tension analysis: nothing wakes its tensions' timer.
    assert not timers['tensions'].ticking
    assert ros.spin_until(lambda: not any(timer.ticking for timer in timers.values()))


def test_a_turn_without_further_poses_is_drawn_once_the_section_is_due(ros):
    assert ros.send_until_accepted(*CLEAR)
    assert ros.spin_until(lambda: ros.section_markers)
    ros.section_markers.clear()
    # One pose turned, within section_period (1 s) of the first section: drawn when due.
    turned = matrix_to_quaternion(euler_zxz_to_matrix(10.0, 5.0, 0.0))
    assert ros.send_until_accepted(CLEAR[0], turned)
    assert ros.spin_until(lambda: ros.section_markers, timeout=20.0)
