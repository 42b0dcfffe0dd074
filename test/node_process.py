"""The node as a subprocess of the venv's python, and a client beside it in this process."""

import os
import subprocess
import sys
import threading
import time

from conftest import ROS_DOMAIN_ID
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
from pose_messages import pose_message
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter_client import AsyncParameterClient
from std_msgs.msg import Float64

from wire_interference.node import NODE_NAME


def start_node(params_file, overrides=()):
    """Start ``python -m wire_interference.node`` on a params file; return the Popen."""
    args = [sys.executable, '-m', 'wire_interference.node', '--ros-args',
            '--params-file', str(params_file)]
    for name, value in overrides:
        args += ['-p', f'{name}:={value}']
    return subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


def stop_node(process):
    """Stop the node with SIGTERM, as ros2 launch would; kill it if it ignores that for 10 s."""
    process.terminate()
    try:
        process.wait(timeout=10)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()
        raise AssertionError('the node ignored SIGTERM for 10 s') from None


def resident_memory(pid):
    """Return the resident set size of a process in bytes (VmRSS of /proc)."""
    with open(f'/proc/{pid}/status') as stream:
        for line in stream:
            if line.startswith('VmRSS:'):
                return int(line.split()[1]) * 1024
    raise RuntimeError(f'no VmRSS for {pid}')


class Client:
    """Publishes poses, records /diagnostics and ~/min_margin; spins in a thread."""

    def __init__(self):
        sys.setswitchinterval(5e-5)  # let the spinning thread run while the main one publishes
        assert os.environ.get('ROS_AUTOMATIC_DISCOVERY_RANGE') == 'LOCALHOST'
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=ROS_DOMAIN_ID)
        self.node = Node('client', context=self.context)
        self.publisher = self.node.create_publisher(PoseStamped, '/pose', 10)
        self.diagnostics, self.margins, self.last_diagnostics = [], [], None
        self.node.create_subscription(DiagnosticArray, '/diagnostics', self._on_diagnostics,
                                      100)
        self.node.create_subscription(Float64, f'/{NODE_NAME}/min_margin',
                                      lambda m: self.margins.append(m.data), 100)
        self.parameters = AsyncParameterClient(self.node, NODE_NAME)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self.executor.spin, daemon=True)
        self.thread.start()

    def _on_diagnostics(self, array):
        self.diagnostics.append(array)
        self.last_diagnostics = time.monotonic()

    def wait_for(self, condition, timeout=30.0):
        """Return whether ``condition()`` became true within the timeout."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if condition():
                return True
            time.sleep(0.01)
        return bool(condition())

    def connected(self):
        """Whether the node subscribes to the poses and publishes its margins."""
        return (self.publisher.get_subscription_count() > 0
                and self.node.count_publishers(f'/{NODE_NAME}/min_margin') > 0)

    def send(self, frame, position, quaternion):
        """Publish a pose stamped now."""
        self.publisher.publish(pose_message(self.node.get_clock().now().to_msg(), frame,
                                            position, quaternion))

    def summary(self):
        """Return the key-values of the last summary status received (empty before one)."""
        for array in reversed(self.diagnostics):
            for status in array.status:
                if status.name.endswith('summary'):
                    return {kv.key: kv.value for kv in status.values}
        return {}

    def call(self, future, timeout=10.0):
        """Wait for a future of the spinning executor and return its result."""
        assert self.wait_for(future.done, timeout), 'no answer'
        return future.result()

    def close(self):
        """Stop spinning and shut the context down."""
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)
