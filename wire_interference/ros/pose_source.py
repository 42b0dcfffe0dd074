"""
``demo_pose_source``: drives the monitor through the demo of ``make demo``.

It reads the same parameter file as the monitor, picks (with the core) an interference line
inside the workspace whose neighbourhood is free of end-effector and obstacle contact, and
publishes PoseStamped on ``pose`` at ``--rate`` Hz: a rest (held until the monitor reports
the pose: then its helpers are up too), a slow approach of the line (WARN), a jump across it
between two samples (crossed, ERROR, latched), a rest, a call of the monitor's ``~/reset``,
and silence (STALE). It prints every level change the monitor reports
on ``/diagnostics`` and stops by itself.
"""

import argparse
import sys
import time

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
import numpy as np
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from std_srvs.srv import Trigger

from wire_interference.analysis.crossing_path import crossing_path
from wire_interference.analysis.parameter_file import DEFAULT_NODE_NAME, load_robot
from wire_interference.analysis.states import Level
from wire_interference.errors import InputError
from wire_interference.geometry.rotation import euler_zxz_to_matrix, matrix_to_quaternion

#: How long (s) the demo waits for the monitor's ~/reset service, then for its report of the
#: first pose: a hang guard, not a speed bound (a first start compiles the kernels: tens of
#: seconds idle, minutes on a busy machine).
MONITOR_WAIT = 600.0


def schedule(start, end, rate):
    """Return the positions of the demo up to the jump, one per sample at ``rate`` Hz."""
    rest = [start] * int(rate)
    approach = [start + t * 0.45 * (end - start) for t in np.linspace(0.0, 1.0, int(rate))]
    return rest + approach + [start + 0.55 * (end - start), end]


class DemoPoseSource(Node):
    """Publishes the demo poses and prints the monitor's level changes."""

    def __init__(self, robot, rotation, positions, rate):
        super().__init__('demo_pose_source')
        self.robot = robot
        self.positions = positions
        self.quaternion = matrix_to_quaternion(rotation)
        self.levels = {}
        self.crossed = False
        self.reported = False  # whether the monitor has reported a pose (a status not STALE)
        self.started = time.monotonic()
        self.publisher = self.create_publisher(PoseStamped, 'pose', QoSProfile(
            depth=1, reliability=ReliabilityPolicy.RELIABLE))
        self.create_subscription(DiagnosticArray, '/diagnostics', self._on_diagnostics, 50)
        self.reset = self.create_client(Trigger, f'/{DEFAULT_NODE_NAME}/reset')
        self.sent = 0
        self.publishing = True
        self.create_timer(1.0 / rate, self._on_timer)

    def _on_timer(self):
        """Publish the next pose (the first until the monitor reports it); hold the last."""
        # Not before the monitor listens: it subscribes once its kernels are loaded, and a
        # schedule sent before would leave it nothing to see.
        if not self.publishing or self.publisher.get_subscription_count() == 0:
            return
        message = PoseStamped()
        message.header.stamp = self.get_clock().now().to_msg()
        message.header.frame_id = self.robot.frame_id
        x, y, z = self.positions[min(self.sent, len(self.positions) - 1)]
        message.pose.position.x, message.pose.position.y, message.pose.position.z = x, y, z
        (message.pose.orientation.x, message.pose.orientation.y, message.pose.orientation.z,
         message.pose.orientation.w) = self.quaternion
        self.publisher.publish(message)
        if self.reported:
            self.sent += 1

    def _on_diagnostics(self, array):
        """Print the statuses whose level changed; many alike on one line."""
        changes = {}
        for status in array.status:
            level = Level(int.from_bytes(status.level, 'little'))
            self.crossed = self.crossed or status.message.startswith('crossed')
            self.reported = self.reported or level != Level.STALE
            if self.levels.get(status.name) != level:
                self.levels[status.name] = level
                key = (level.name, status.message.split(':')[0])
                changes.setdefault(key, []).append((status.name, status.message))
        clock = f'{time.monotonic() - self.started:6.2f} s'
        for (level, kind), entries in changes.items():
            if len(entries) > 3:
                print(f'{clock}  {len(entries)} statuses: {level} {kind}', flush=True)
                continue
            for name, message in entries:
                print(f'{clock}  {name}: {level} {message}', flush=True)

    @property
    def done(self):
        """Return True once every pose was sent."""
        return self.sent >= len(self.positions)


def spin_until(node, condition, timeout):
    """Spin until ``condition()`` or ``timeout`` seconds; return whether it held."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return True
        rclpy.spin_once(node, timeout_sec=0.05)
    return condition()


def main(argv=None):
    """Run the demo pose source; return 0, or 1 when the monitor does not answer or see it."""
    args = rclpy.utilities.remove_ros_args(sys.argv if argv is None else argv)[1:]
    parser = argparse.ArgumentParser(prog='demo_pose_source', description=__doc__.split(
        '\n\n')[0].strip('`'))
    parser.add_argument('--params-file', required=True, help="the monitor's parameter file")
    parser.add_argument('--node-name', default=DEFAULT_NODE_NAME)
    parser.add_argument('--euler', type=float, nargs=3, default=(0.0, 45.0, 0.0),
                        metavar=('PSI', 'THETA', 'PHI'))
    parser.add_argument('--z', type=float, default=1.0)
    parser.add_argument('--rate', type=float, default=100.0, help='poses per second')
    arguments = parser.parse_args(args)
    try:
        robot = load_robot(arguments.params_file, arguments.node_name)
        rotation = euler_zxz_to_matrix(*arguments.euler)
        name, start, end = crossing_path(robot, rotation, arguments.z)
    except InputError as error:
        parser.exit(2, f'demo_pose_source: error: {error}\n')
    print(f'demo: crossing the interference line of wires {name} from {start.round(3)} to '
          f'{end.round(3)} at {arguments.rate:g} Hz', flush=True)
    rclpy.init(args=argv)
    node = None
    try:
        node = DemoPoseSource(robot, rotation, schedule(start, end, arguments.rate),
                              arguments.rate)
        if not node.reset.service_is_ready():
            print('demo: waiting for the monitor (a first start compiles its kernels)',
                  flush=True)
        if not spin_until(node, lambda: node.reset.service_is_ready(), MONITOR_WAIT):
            print(f'demo: the monitor does not answer within {MONITOR_WAIT:g} s',
                  file=sys.stderr)
            return 1
        spin_until(node, lambda: node.done, MONITOR_WAIT)
        spin_until(node, lambda: False, 1.0)
        future = node.reset.call_async(Trigger.Request())
        spin_until(node, future.done, 5.0)
        print(f'demo: ~/reset: {future.result().message if future.done() else "no answer"}',
              flush=True)
        spin_until(node, lambda: False, 1.0)
        print('demo: the pose source stops publishing', flush=True)
        node.publishing = False
        spin_until(node, lambda: False, 1.5)
        if not node.crossed:
            print('demo: the monitor did not report the crossing', file=sys.stderr)
            return 1
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
