"""
The planner of the path benchmark: publishes one path to ~/check_path again and again.

``path_publisher.py DOMAIN PATH.npy PERIOD``: the poses (m, 7: x, y, z, qx, qy, qz, qw) in
``world``, every PERIOD seconds until terminated. A process of its own, so that building a
path of ten thousand poses takes nothing from the client that times the answers; the path is
serialised once and sent as bytes, so that the planner's own work (converting ten thousand
poses, milliseconds of a core on this 2-core machine) does not weigh on the node's times.
"""

import signal
import sys

from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path
import numpy as np
import rclpy
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.serialization import serialize_message

from wire_interference.analysis.parameter_file import DEFAULT_NODE_NAME


def main():
    """Publish the path until SIGTERM."""
    domain, poses, period = int(sys.argv[1]), np.load(sys.argv[2]), float(sys.argv[3])
    signal.signal(signal.SIGTERM, lambda *_: rclpy.try_shutdown())
    rclpy.init(domain_id=domain)
    node = Node('bench_planner')
    publisher = node.create_publisher(Path, f'/{DEFAULT_NODE_NAME}/check_path', QoSProfile(
        depth=10, reliability=ReliabilityPolicy.RELIABLE))
    path = Path()
    path.header.frame_id = 'world'
    for x, y, z, qx, qy, qz, qw in poses.tolist():
        stamped = PoseStamped()
        stamped.pose.position.x, stamped.pose.position.y, stamped.pose.position.z = x, y, z
        (stamped.pose.orientation.x, stamped.pose.orientation.y, stamped.pose.orientation.z,
         stamped.pose.orientation.w) = qx, qy, qz, qw
        path.poses.append(stamped)

    path.header.stamp = node.get_clock().now().to_msg()
    serialised = serialize_message(path)
    node.create_timer(period, lambda: publisher.publish(serialised))
    try:
        rclpy.spin(node)
    except Exception:  # noqa: B902 (the context shut down by SIGTERM)
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
