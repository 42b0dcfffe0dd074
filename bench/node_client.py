"""The benchmark's side of the node runs: publish poses at a rate, time ~/min_margin."""

import os
import pathlib
import sys
import time

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
import numpy as np
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile
from spinning import SpinningThread  # of test/, on the path that bench_robots sets
from std_msgs.msg import Float64


class NodeClient:
    """A publisher of poses and a subscriber of ~/min_margin, spinning in a thread."""

    def __init__(self, domain_id, name='bench_client'):
        # Hand the interpreter over between threads every 50 us (not 5 ms), so that the
        # receiving thread times answers while the main thread publishes.
        sys.setswitchinterval(5e-5)
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = Node(name, context=self.context)
        self.publisher = self.node.create_publisher(PoseStamped, '/pose', 10)
        self.received = []
        self.node.create_subscription(Float64, '/wire_interference/min_margin',
                                      self._on_margin, QoSProfile(depth=1000))
        self.accepted, self.summary, self.diagnostics = 0, {}, []
        self.node.create_subscription(DiagnosticArray, '/diagnostics', self._on_diagnostics,
                                      10)
        executor = SingleThreadedExecutor(context=self.context)
        executor.add_node(self.node)
        self.spinning = SpinningThread(executor)
        deadline = time.monotonic() + 30.0
        while time.monotonic() < deadline and (
                self.publisher.get_subscription_count() == 0
                or self.node.count_publishers('/wire_interference/min_margin') == 0):
            time.sleep(0.05)

    def _on_margin(self, message):
        self.received.append((message.data, time.perf_counter()))

    def _on_diagnostics(self, array):
        self.diagnostics.append(time.perf_counter())
        for status in array.status:
            if status.name.endswith('summary'):
                self.summary = {kv.key: kv.value for kv in status.values}
                self.accepted = int(self.summary['poses_accepted'])

    def close(self):
        """Stop spinning and shut the context down."""
        self.spinning.stop()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)

    def run(self, frame, positions, quaternions, answers, rate, pid):
        """
        Publish the poses at ``rate`` (after a warm-up at the first); return the run's figures.

        ``answers`` maps the value the node publishes on ``~/min_margin`` to the index of the
        pose it answers (None: ambiguous, not timed), so that each answer is timed from its
        own pose's publication, and so that the poses it dropped are known: ``sent_late``
        counts the poses sent within a quarter period of the one before (the client ran late),
        ``spaced_dropped_percent`` is the share of those the node had a period to take that it
        dropped.
        """
        count = len(positions)
        # Warm-up at the first pose for longer than section_period: the node draws its
        # section markers for this height before the timed run, not during it.
        for _ in range(120):
            self._publish(frame, positions[0], quaternions[0])
            time.sleep(0.01)
        self.received.clear()
        accepted_before = self._accepted_now()
        sent = np.zeros(count)
        cpu_before, start = _cpu_seconds(pid), time.perf_counter()
        for k in range(count):
            # Sleep, never spin: the receiving thread needs the interpreter meanwhile.
            remaining = start + k / rate - time.perf_counter()
            if remaining > 0.0:
                time.sleep(remaining)
            sent[k] = time.perf_counter()
            self._publish(frame, positions[k], quaternions[k])
        elapsed = time.perf_counter() - start
        cpu = (_cpu_seconds(pid) - cpu_before) / (time.perf_counter() - start)
        time.sleep(0.5)  # the last poses reach the node, its counters its diagnostics
        processed = self._accepted_now() - accepted_before
        diagnostics = sum(1 for t in self.diagnostics if start <= t <= start + elapsed)
        self.diagnostics.clear()
        answered = [(answers[value], received) for value, received in self.received
                    if answers.get(value) is not None]
        latencies = np.array([received - sent[k] for k, received in answered]) * 1e3
        # The poses the node had a period to take (the next one came 3/4 of a period later or
        # more, or none came): one of them unanswered was dropped by the node, not by the client
        # running late and sending two at once.
        taken, known = np.zeros(count, bool), np.zeros(count, bool)
        known[[k for k in answers.values() if k is not None]] = True
        taken[[k for k, _ in answered]] = True
        identifiable = int(np.count_nonzero(known))
        spaced = known & np.append(np.diff(sent) >= 0.75 / rate, True)
        return {
            'sent': count, 'processed_by_node': processed, 'dropped': count - processed,
            'sent_late': int(np.count_nonzero(np.diff(sent) < 0.25 / rate)),
            'spaced_dropped_percent': (100.0 * np.count_nonzero(spaced & ~taken)
                                       / max(np.count_nonzero(spaced), 1)),
            'answers_timed': len(latencies), 'answers_lost': identifiable - len(latencies),
            'achieved_rate_hz': count / elapsed, 'answered': len(self.received) / count,
            'diagnostics_per_s': diagnostics / elapsed,
            'latency_p50_ms': float(np.median(latencies)) if len(latencies) else float('nan'),
            'latency_p99_ms': (float(np.percentile(latencies, 99)) if len(latencies)
                               else float('nan')),
            'latency_max_ms': float(latencies.max()) if len(latencies) else float('nan'),
            'node_cpu': cpu,
        }

    def _publish(self, frame, position, quaternion):
        message = PoseStamped()
        message.header.stamp = self.node.get_clock().now().to_msg()
        message.header.frame_id = frame
        message.pose.position.x, message.pose.position.y, message.pose.position.z = (
            float(v) for v in position)
        (message.pose.orientation.x, message.pose.orientation.y,
         message.pose.orientation.z, message.pose.orientation.w) = quaternion
        self.publisher.publish(message)

    def _accepted_now(self):
        """Return the node's count of accepted poses, from its next diagnostics."""
        self.accepted = -1
        deadline = time.monotonic() + 5.0
        while self.accepted < 0 and time.monotonic() < deadline:
            time.sleep(0.02)
        return self.accepted


def _cpu_seconds(pid):
    """Return the CPU time (user + system, s) of a process and its children, from /proc."""
    total = 0.0
    for stat in pathlib.Path('/proc').glob('[0-9]*/stat'):
        try:
            fields = stat.read_text().rsplit(')', 1)[1].split()
        except OSError:  # it ended meanwhile
            continue
        if int(stat.parent.name) == pid or int(fields[1]) == pid:
            total += (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')
    return total
