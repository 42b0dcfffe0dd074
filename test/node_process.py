"""The node as a subprocess of the venv's python, and a client beside it in this process."""

import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import threading
import time

from conftest import PROCESS_TIMEOUT, ROS_DOMAIN_ID
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
from pose_messages import pose_message
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter_client import AsyncParameterClient
from spinning import SpinningThread
from std_msgs.msg import Float64

from wire_interference.analysis.parameter_file import DEFAULT_NODE_NAME as NODE_NAME
from wire_interference.ros.process import STACK_DUMP_SIGNAL


#: Seconds within which a node "stops at once" on SIGTERM or SIGINT: its worker's and its
#: console relay's waits (1 s each) and rclpy's teardown on a loaded machine. ``stop`` gives
#: up, and fails, after 10 s.
STOP_ALLOWANCE = 5.0
#: What the node logs once it has subscribed and serves its topics.
READY = b']: monitoring '
#: What faulthandler writes before the stack of each thread.
DUMP_HEADER = b'(most recent call first)'


def wait_until(condition, timeout):
    """Return whether ``condition()`` became true within ``timeout`` seconds (polled)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(0.01)
    return bool(condition())


class NodeProcess:
    """
    ``python -m wire_interference.ros.process`` on a params file, its output in a log file.

    Standard output and, unless ``stderr`` says otherwise, standard error go to
    ``<folder>/node.log``, and ROS's own log files to ``<folder>/ros_log``: nothing of the
    node is left in a pipe that nobody reads. ``report()`` gives the last lines for a failure.
    """

    def __init__(self, params_file, overrides=(), folder=None, stderr=subprocess.STDOUT,
                 start_new_session=False, environment=(), arguments=()):
        self.folder = pathlib.Path(folder or tempfile.mkdtemp(prefix='wire_interference_'))
        self.folder.mkdir(parents=True, exist_ok=True)
        self.log_path = self.folder / 'node.log'
        self.ros_log = self.folder / 'ros_log'
        args = [sys.executable, '-m', 'wire_interference.ros.process', '--ros-args',
                '--params-file', str(params_file)]
        for name, value in overrides:
            args += ['-p', f'{name}:={value}']
        args += list(arguments)
        with open(self.log_path, 'wb') as log:
            self.process = subprocess.Popen(
                args, stdin=subprocess.DEVNULL, stdout=log, stderr=stderr,
                env=dict(os.environ, ROS_LOG_DIR=str(self.ros_log), **dict(environment)),
                start_new_session=start_new_session)
        self.pid = self.process.pid

    def alive(self):
        """Return whether the node is still running."""
        return self.process.poll() is None

    def ready(self, timeout=PROCESS_TIMEOUT):
        """
        Return whether the node said it is monitoring (its kernels ready, its topics made).

        False when it ended first, or after ``timeout`` seconds (a first start compiles the
        kernels: seconds to minutes, by the machine's load).
        """
        return wait_until(lambda: READY in self.logged() or not self.alive(),
                          timeout) and self.alive()

    def logged(self):
        """Return what the node wrote so far: its output file, then its ROS log files."""
        files = [self.log_path] + sorted(p for p in self.ros_log.rglob('*') if p.is_file())
        return b''.join(path.read_bytes() for path in files if path.exists())

    def tail(self, lines=40):
        """Return the last lines the node wrote."""
        text = self.log_path.read_text(errors='replace').splitlines()
        return '\n'.join(text[-lines:])

    def dump_stacks(self, timeout=10.0):
        """
        Have a running node write the Python stack of each thread (SIGUSR1) to its log.

        Return whether the dump arrived within ``timeout`` seconds: faulthandler writes a
        ``(most recent call first)`` header per thread.
        """
        if not self.alive():
            return False
        before = self.log_path.read_bytes().count(DUMP_HEADER)
        os.kill(self.pid, STACK_DUMP_SIGNAL)
        return wait_until(lambda: self.log_path.read_bytes().count(DUMP_HEADER) > before,
                          timeout)

    def report(self, stacks=False):
        """Return the node's last log lines for an assertion message, stacks first if asked."""
        if stacks:
            self.dump_stacks()
        return f'\n--- the node ({self.log_path}), last lines:\n{self.tail(80)}'

    def stop(self, timeout=10.0, signal_number=signal.SIGTERM):
        """
        Stop the node with SIGTERM, as ros2 launch would; return the seconds it took.

        A node that ignores the signal for ``timeout`` seconds has its stacks dumped, is
        killed, and fails the caller with its last log lines.
        """
        start = time.monotonic()
        if self.alive():
            self.process.send_signal(signal_number)
        try:
            self.process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            report = self.report(stacks=True)
            self.process.kill()
            self.process.wait()
            raise AssertionError(f'the node ignored signal {signal_number} for {timeout:g} '
                                 f's{report}') from None
        return time.monotonic() - start


def resident_memory(pid):
    """Return the resident set size of a process in bytes (VmRSS of /proc)."""
    with open(f'/proc/{pid}/status') as stream:
        for line in stream:
            if line.startswith('VmRSS:'):
                return int(line.split()[1]) * 1024
    raise RuntimeError(f'no VmRSS for {pid}')


class Client:
    """Publishes poses, records /diagnostics and ~/min_margin; spins in a thread."""

    def __init__(self, domain_id=ROS_DOMAIN_ID):
        sys.setswitchinterval(5e-5)  # let the spinning thread run while the main one publishes
        assert os.environ.get('ROS_AUTOMATIC_DISCOVERY_RANGE') == 'LOCALHOST'
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = Node('client', context=self.context)
        self.publisher = self.node.create_publisher(PoseStamped, '/pose', 10)
        self.diagnostics, self.margins, self.last_diagnostics = [], [], None
        self.node.create_subscription(DiagnosticArray, '/diagnostics', self._on_diagnostics,
                                      100)
        self._answered = threading.Event()
        self._margin_subscription = self.node.create_subscription(
            Float64, f'/{NODE_NAME}/min_margin', self._on_margin, 100)
        self.parameters = AsyncParameterClient(self.node, NODE_NAME)
        executor = SingleThreadedExecutor(context=self.context)
        executor.add_node(self.node)
        self.spinning = SpinningThread(executor)

    def _on_margin(self, message):
        self.margins.append(message.data)
        self._answered.set()

    def _on_diagnostics(self, array):
        self.diagnostics.append(array)
        self.last_diagnostics = time.monotonic()

    def wait_for(self, condition, timeout=30.0):
        """Return whether ``condition()`` became true within the timeout."""
        return wait_until(condition, timeout)

    def connected(self):
        """Whether the node's pose subscription and margin publisher are matched with ours."""
        return (self.publisher.get_subscription_count() > 0
                and self._margin_subscription.get_publisher_count() > 0)

    def answering(self, frame, position, quaternion, timeout=60.0):
        """
        Return whether the node answered one of the poses sent every 0.1 s meanwhile.

        ``connected()`` sees our side of each match only. Until the node's side has matched
        ours too, a pose or its answer is dropped: after ``connected()``, a single pose may
        go unanswered.
        """
        self._answered.clear()
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            self.send(frame, position, quaternion)
            if self._answered.wait(0.1):
                return True
        return False

    def send(self, frame, position, quaternion):
        """Publish a pose stamped now."""
        self.publisher.publish(pose_message(self.node.get_clock().now().to_msg(), frame,
                                            position, quaternion))

    def answer_time(self, frame, position, quaternion, timeout=5.0):
        """Return the seconds from sending a pose to the node's ``~/min_margin`` answer."""
        self._answered.clear()
        start = time.perf_counter()
        self.send(frame, position, quaternion)
        assert self._answered.wait(timeout), f'no answer to a pose in {timeout:g} s'
        return time.perf_counter() - start

    def call_time(self, future_of, timeout=10.0):
        """Return (seconds, result) of a service call made by ``future_of()``."""
        start = time.perf_counter()
        result = self.call(future_of(), timeout)
        return time.perf_counter() - start, result

    def summary(self):
        """Return the key-values of the last summary status received (empty before one)."""
        for array in reversed(self.diagnostics):
            for status in array.status:
                if status.name.endswith('summary'):
                    return {kv.key: kv.value for kv in status.values}
        return {}

    def call(self, future, timeout=10.0):
        """Wait for a future of the spinning executor and return its result."""
        done = threading.Event()
        future.add_done_callback(lambda _: done.set())
        assert done.wait(timeout), f'no answer to a call in {timeout:g} s'
        return future.result()

    def close(self):
        """Stop spinning and shut the context down (again: nothing)."""
        if self.context.ok():
            self.spinning.stop()
            self.node.destroy_node()
            rclpy.try_shutdown(context=self.context)
