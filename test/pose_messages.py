"""The PoseStamped messages the tests send to the node."""

from geometry_msgs.msg import PoseStamped


def pose_message(stamp, frame, position, quaternion=(0.0, 0.0, 0.0, 1.0)):
    """Return a PoseStamped; ``stamp`` a builtin_interfaces Time, quaternion (x, y, z, w)."""
    message = PoseStamped()
    message.header.stamp, message.header.frame_id = stamp, frame
    message.pose.position.x, message.pose.position.y, message.pose.position.z = (
        float(v) for v in position)
    (message.pose.orientation.x, message.pose.orientation.y, message.pose.orientation.z,
     message.pose.orientation.w) = (float(v) for v in quaternion)
    return message
