"""A real rclpy context for integration tests: the monitor node and a probe in one executor."""

import os
import time

from conftest import ROS_DOMAIN_ID
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
from pose_messages import pose_message
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter_client import AsyncParameterClient
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import Bool, Float64
from std_srvs.srv import Trigger
from visualization_msgs.msg import MarkerArray

from wire_interference.analysis.parameter_file import DEFAULT_NODE_NAME as NODE_NAME
from wire_interference.ros.node import InterferenceMonitor

LEVELS = {b'\x00': 'OK', b'\x01': 'WARN', b'\x02': 'ERROR', b'\x03': 'STALE'}


class Harness:
    """The monitor node under test, a probe node and helpers to drive them."""

    def __init__(self, params_file, overrides=(), reliable_publisher=False):
        assert os.environ.get('ROS_AUTOMATIC_DISCOVERY_RANGE') == 'LOCALHOST'
        self.context = rclpy.Context()
        args = ['--ros-args', '--params-file', str(params_file)]
        for name, value in overrides:
            args += ['-p', f'{name}:={value}']
        rclpy.init(args=args, context=self.context, domain_id=ROS_DOMAIN_ID)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.monitor = InterferenceMonitor(context=self.context)
        self.probe = Node('probe', context=self.context)
        self.executor.add_node(self.monitor)
        self.executor.add_node(self.probe)
        self.diagnostics, self.interference, self.margins = [], [], []
        self.markers, self.section_markers = [], []
        self.probe.create_subscription(DiagnosticArray, '/diagnostics',
                                       self.diagnostics.append, 50)
        self.probe.create_subscription(Bool, f'/{NODE_NAME}/interference',
                                       self.interference.append, 50)
        self.probe.create_subscription(Float64, f'/{NODE_NAME}/min_margin',
                                       self.margins.append, 50)
        self.probe.create_subscription(MarkerArray, f'/{NODE_NAME}/markers',
                                       self.markers.append, 10)
        self.section_subscription = self.subscribe_section_markers()
        reliability = (ReliabilityPolicy.RELIABLE if reliable_publisher
                       else ReliabilityPolicy.BEST_EFFORT)
        self.poses = self.probe.create_publisher(PoseStamped, '/pose', QoSProfile(
            depth=10, reliability=reliability))
        self.reset = self.probe.create_client(Trigger, f'/{NODE_NAME}/reset')
        self.parameters = AsyncParameterClient(self.probe, NODE_NAME)
        #: Callback errors a test provokes on purpose; any other fails it at close().
        self.expected_errors = 0
        assert self.spin_until(lambda: self.poses.get_subscription_count() > 0)

    def subscribe_section_markers(self, received=None):
        """Subscribe to the latched section markers (into ``received``, default the harness')."""
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL,
                             reliability=ReliabilityPolicy.RELIABLE)
        target = self.section_markers if received is None else received
        return self.probe.create_subscription(MarkerArray, f'/{NODE_NAME}/section_markers',
                                              target.append, latched)

    def close(self):
        """Destroy the nodes and shut the context down; no callback may have failed."""
        errors = self.monitor.monitor.counters
        # Torn down first: a failed test must not leave its node to answer the next test's.
        self.executor.shutdown()
        self.monitor.destroy_node()
        self.probe.destroy_node()
        rclpy.try_shutdown(context=self.context)
        assert errors.errors == self.expected_errors, f'a callback failed: {errors.last_error}'

    def spin_until(self, condition, timeout=10.0):
        """Spin both nodes until ``condition()`` or the timeout; return whether it held."""
        return spin_until(self.executor, condition, timeout)

    def spin_for(self, seconds):
        """Spin both nodes for a while."""
        self.spin_until(lambda: False, seconds)

    def send(self, position, quaternion, frame='world', stamp=None):
        """Publish one PoseStamped (stamped now unless ``stamp`` (sec, nanosec) is given)."""
        header_stamp = self.probe.get_clock().now().to_msg()
        if stamp is not None:
            header_stamp.sec, header_stamp.nanosec = stamp
        self.poses.publish(pose_message(header_stamp, frame, position, quaternion))

    def send_until_accepted(self, position, quaternion, count=1):
        """Publish a pose until the monitor has accepted ``count`` more poses."""
        target = self.monitor.monitor.counters.accepted + count
        return self.spin_until(lambda: self._send_and_check(position, quaternion, target))

    def _send_and_check(self, position, quaternion, target):
        if self.monitor.monitor.counters.accepted >= target:
            return True
        self.send(position, quaternion)
        self.spin_for(0.02)
        return self.monitor.monitor.counters.accepted >= target

    def latest_levels(self):
        """
        Return {status name: level name}: each status as last received, as an aggregator has it.

        A publication on a level change carries the statuses that changed and the summary;
        every ``diagnostic_period`` one carries all of them.
        """
        return {s.name: LEVELS[s.level] for array in self.diagnostics for s in array.status}

    def status(self, suffix):
        """Return the last received status whose name ends with ``suffix``."""
        for array in reversed(self.diagnostics):
            for status in array.status:
                if status.name.endswith(suffix):
                    return status
        raise KeyError(suffix)

    def values(self, suffix):
        """Return the key-values of the last received status whose name ends with ``suffix``."""
        return {kv.key: kv.value for kv in self.status(suffix).values}

    def every(self, level):
        """Return a predicate on levels: every status of the monitor received, all at ``level``."""
        def every_status_at(levels):
            count = len(self.monitor.monitor.statuses(self.monitor._now()))
            return len(levels) == count and set(levels.values()) == {level}
        return every_status_at

    def wait_levels(self, predicate, timeout=10.0):
        """Spin until the latest diagnostics satisfy ``predicate(levels)``."""
        return self.spin_until(lambda: predicate(self.latest_levels()), timeout)

    def stream_until(self, position, quaternion, condition, timeout=10.0):
        """
        Keep publishing a pose while spinning, until ``condition()`` or the timeout.

        A stream that stops goes STALE after ``pose_timeout`` (0.5 s): a test that waits for
        what a pose's statuses publish, on a machine that may be slow to publish them, keeps
        the stream alive meanwhile, as a controller does.
        """
        def sent_and_held():
            self.send(position, quaternion)
            return condition()
        return self.spin_until(sent_and_held, timeout)

    def call(self, future, timeout=10.0):
        """Spin until a future completes and return its result."""
        assert self.spin_until(future.done, timeout), 'no answer'
        return future.result()


def spin_until(executor, condition, timeout=10.0):
    """Spin ``executor`` until ``condition()`` or the timeout; return whether it held."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return True
        executor.spin_once(timeout_sec=0.01)
    return bool(condition())
