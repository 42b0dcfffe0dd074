"""
A subscriber of ``~/safe`` with the QoS the README gives consumers, and its helpers.

Run as a script, it watches a node that it then kills or freezes (``watch_a_freeze``).
"""

import json
import os
import sys
import threading
import time

from conftest import ROS_DOMAIN_ID
from node_process import Client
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

    def __init__(self, domain_id=ROS_DOMAIN_ID):
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id)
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


def delivery_slack(client, consumer, pose=CLEAR_POSE, quiet=0.5):
    """
    Return how late this machine delivers, now: the floor a heartbeat bound adds to periods.

    The longest of five round trips of a pose to the node's answer (a message each way, as a
    heartbeat's cause and its ``false``), plus how much later than ``PERIOD`` the heartbeats
    came over the last ``quiet`` seconds (the lateness of the node's timer and of the
    consumer's thread). Measured in the test that uses it, on whatever the machine is
    doing then.
    """
    round_trip = max(client.answer_time('world', *pose) for _ in range(5))
    since = time.monotonic()
    while time.monotonic() - since < quiet:  # the stream goes on: no STALE meanwhile
        client.send('world', *pose)
        time.sleep(0.02)
    return round_trip + lateness(consumer, since, time.monotonic())


def lateness(consumer, since, until):
    """Return how much later than ``PERIOD`` the heartbeats came between two times (s)."""
    with consumer.lock:
        times = [t for t, _ in consumer.values if since <= t <= until]
    gaps = [b - a for a, b in zip(times, times[1:])]
    return max([gap - PERIOD for gap in gaps] + [0.0])


def safe_now(client, consumer, pose=CLEAR_POSE, timeout=10.0):
    """Send ``pose`` until the consumer hears ``true``; return when it was last sent, or None."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        sent = time.monotonic()
        client.send('world', *pose)
        if consumer.first(True, sent, timeout=0.1) is not None:
            return sent
    return None


def watch_a_freeze(domain_id, pid, signal_number):
    """
    Make the node ``pid`` safe, kill or freeze it, and return what its consumer saw.

    Returns a dict: ``safe`` (it heard ``true``), ``quiet`` (no deadline event while it
    measured the machine's ``slack``, ``delivery_slack``, just before the signal; measured
    again, up to 20 times, until there was none) and ``fired_after`` (seconds from the
    signal to the first deadline event, or None).
    """
    client, consumer = Client(domain_id), Consumer(domain_id)
    seen = {'safe': False, 'quiet': False, 'fired_after': None, 'slack': None}
    if consumer.first(False, 0.0, timeout=120.0) is None or safe_now(client, consumer) is None:
        return seen
    seen['safe'] = True
    # A starved node misses its deadline while running (a loaded machine can starve it for
    # a moment): the signal comes after a measurement without a deadline event.
    for _ in range(20):
        since = time.monotonic()
        seen['slack'] = delivery_slack(client, consumer)
        with consumer.lock:
            seen['quiet'] = not consumer.deadlines or consumer.deadlines[-1] < since
        if seen['quiet']:
            break
    client.close()
    stopped = time.monotonic()
    os.kill(pid, signal_number)
    fired = consumer.first_deadline(stopped)
    seen['fired_after'] = None if fired is None else fired - stopped
    return seen


if __name__ == '__main__':
    # Prints the result, then leaves without tearing the participant down: after a peer
    # was killed or frozen in the middle of a write, Fast DDS 2.14's shared-memory
    # transport crashed the process that tore its participant down (SIGSEGV in
    # SharedMemChannelResource::release). The property under test is the deadline event.
    print(json.dumps(watch_a_freeze(*map(int, sys.argv[1:4]))), flush=True)
    os._exit(0)
