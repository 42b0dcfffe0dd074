"""
The floor of the node benchmark: a bare rclpy node with the monitor's topics and no work.

It subscribes PoseStamped on ``pose`` (BEST_EFFORT, depth 1) and publishes, per pose, a Bool on
``~/interference`` and a Float64 on ``~/min_margin`` (the pose's x, by which the benchmark's
client knows which pose an answer belongs to), under the monitor's node name; like the monitor
it publishes on ``/diagnostics`` every ``diagnostic_period`` how many poses it took. Same
executor (SingleThreadedExecutor through ``rclpy.spin``), same interpreter switch interval as
the monitor: whatever the monitor adds on top of this is its own cost.
"""

import sys

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PoseStamped
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import Bool, Float64

from wire_interference.analysis.parameter_file import DEFAULT_NODE_NAME
from wire_interference.ros.process import SWITCH_INTERVAL


class FloorNode(Node):
    """Answers every pose with the monitor's two messages, computing nothing."""

    def __init__(self):
        super().__init__(DEFAULT_NODE_NAME)
        self.declare_parameter('diagnostic_period', 1.0)
        self.accepted = 0
        self.create_subscription(PoseStamped, 'pose', self._on_pose, QoSProfile(
            depth=1, history=HistoryPolicy.KEEP_LAST, reliability=ReliabilityPolicy.BEST_EFFORT))
        self._interference = self.create_publisher(Bool, '~/interference', 10)
        self._min_margin = self.create_publisher(Float64, '~/min_margin', 10)
        self._diagnostics = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self.create_timer(self.get_parameter('diagnostic_period').value, self._on_timer)

    def _on_pose(self, message):
        self.accepted += 1
        self._interference.publish(Bool(data=False))
        self._min_margin.publish(Float64(data=message.pose.position.x))

    def _on_timer(self):
        array = DiagnosticArray()
        array.header.stamp = self.get_clock().now().to_msg()
        array.status = [DiagnosticStatus(name=f'{DEFAULT_NODE_NAME}: summary', values=[
            KeyValue(key='poses_accepted', value=str(self.accepted))])]
        self._diagnostics.publish(array)


def main():
    """Spin the floor node until interrupted."""
    sys.setswitchinterval(SWITCH_INTERVAL)
    rclpy.init()
    node = FloorNode()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
