"""
The node's markers, drawn and serialised in its offload process (``offload.Offload``).

The node's worker thread sends each pose's PoseScene, and each orientation and heights whose
section markers are outdated, with the robot; the child answers with the MarkerArray already
serialised, which the node publishes as it is. The section itself is computed here too.
"""

from builtin_interfaces.msg import Time
from rclpy.serialization import serialize_message

from wire_interference.live.scene import section_scene
from wire_interference.ros import messages as ros_messages


class Drawing:
    """The marker arrays of ``~/markers`` and ``~/section_markers``, one builder each."""

    def __init__(self):
        self._builders = {}

    def pose(self, robot, scene, stamp):
        """Return the serialised markers of a ``live.scene.PoseScene`` (stamp in ns)."""
        builder = self._builder('pose', robot)
        return serialize_message(builder.array(ros_messages.pose_markers(builder, scene),
                                               _time(stamp)))

    def section(self, robot, rotation, heights, stamp):
        """Return the serialised section markers of R (3, 3) at ``heights`` (stamp in ns)."""
        builder = self._builder('section', robot)
        scene = section_scene(robot, rotation, heights)
        return serialize_message(builder.array(
            ros_messages.section_markers(builder, scene, robot), _time(stamp)))

    def _builder(self, topic, robot):
        builder = self._builders.get(topic)
        if builder is None:
            builder = self._builders[topic] = ros_messages.MarkerBuilder(robot)
        builder.configure(robot)
        return builder


def _time(nanoseconds):
    return Time(sec=nanoseconds // 10**9, nanosec=nanoseconds % 10**9)
