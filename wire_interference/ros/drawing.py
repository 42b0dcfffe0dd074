"""
The node's markers, drawn and serialised in its offload process (``offload.Offload``).

The node's worker thread sends the robot when it changes (or the process is new), then each
pose's PoseScene and each orientation and heights whose section markers are outdated; the
child answers with the MarkerArray already serialised, which the node publishes as it is.
The section itself is computed here too.
"""

import numpy as np
from rclpy.serialization import serialize_message

from wire_interference.live.scene import section_scene
from wire_interference.ros import messages as ros_messages


class Drawing:
    """The marker arrays of ``~/markers`` and ``~/section_markers``, one builder each."""

    def __init__(self):
        self._robot = None
        self._builders = {}

    def configure(self, robot):
        """Draw ``robot`` from now on (sent once per geometry, not with every call)."""
        self._robot = robot
        for builder in self._builders.values():
            builder.configure(robot)

    def warm_up(self):
        """Compile, or load from the cache, the kernels of a section (nothing is drawn)."""
        section_scene(self._robot, np.eye(3), (float(self._robot.anchors[:, 2].mean()),))

    def pose(self, scene, stamp):
        """Return the serialised markers of a ``live.scene.PoseScene`` (stamp in ns)."""
        builder = self._builder('pose')
        return serialize_message(builder.array(ros_messages.pose_markers(builder, scene),
                                               ros_messages.time_message(stamp)))

    def section(self, rotation, heights, stamp):
        """Return the serialised section markers of R (3, 3) at ``heights`` (stamp in ns)."""
        builder = self._builder('section')
        scene = section_scene(self._robot, rotation, heights)
        return serialize_message(builder.array(
            ros_messages.section_markers(builder, scene, self._robot),
            ros_messages.time_message(stamp)))

    def _builder(self, topic):
        builder = self._builders.get(topic)
        if builder is None:
            builder = self._builders[topic] = ros_messages.MarkerBuilder(self._robot)
        return builder
