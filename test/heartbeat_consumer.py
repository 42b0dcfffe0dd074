"""A subscriber of ``~/safe`` with the QoS the README gives consumers, and its helpers."""

import threading
import time

from conftest import ROS_DOMAIN_ID
import rclpy
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from robots import CLEAR_POSE
from spinning import SpinningThread
from std_msgs.msg import Bool
from std_srvs.srv import Trigger

from wire_interference.analysis.parameter_file import DEFAULT_NODE_NAME as NODE_NAME
from wire_interference.ros.node import safe_qos

#: The heartbeat's period in the tests' parameter files, seconds.
PERIOD = 0.05


class Consumer:
    """Subscribes ``~/safe`` as the README shows; records values and deadline events."""

    def __init__(self):
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=ROS_DOMAIN_ID)
        self.node = Node('safety_consumer', context=self.context)
        self.values, self.deadlines = [], []
        self.lock = threading.Lock()
        self.node.create_subscription(
            Bool, f'/{NODE_NAME}/safe', self._on_safe, safe_qos(PERIOD),
            event_callbacks=SubscriptionEventCallbacks(deadline=self._on_deadline))
        self.reset = self.node.create_client(Trigger, f'/{NODE_NAME}/reset')
        executor = SingleThreadedExecutor(context=self.context)
        executor.add_node(self.node)
        self.spinning = SpinningThread(executor)

    def _on_safe(self, message):
        with self.lock:
            self.values.append((time.monotonic(), message.data))

    def _on_deadline(self, event):
        with self.lock:
            self.deadlines.append(time.monotonic())

    def first(self, value, since, timeout=5.0):
        """Return the time of the first ``value`` received after ``since``, or None."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            with self.lock:
                found = [t for t, v in self.values if t >= since and v is value]
            if found:
                return found[0]
            time.sleep(0.005)
        return None

    def first_deadline(self, since, timeout=5.0):
        """Return the time of the first deadline-missed event after ``since``, or None."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            with self.lock:
                found = [t for t in self.deadlines if t >= since]
            if found:
                return found[0]
            time.sleep(0.005)
        return None

    def close(self):
        self.spinning.stop()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


def safe_now(client, consumer, pose=CLEAR_POSE, timeout=10.0):
    """Send ``pose`` until the consumer hears ``true``; return when it was last sent, or None."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        sent = time.monotonic()
        client.send('world', *pose)
        if consumer.first(True, sent, timeout=0.1) is not None:
            return sent
    return None
