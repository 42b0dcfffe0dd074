"""
The node's path checks, run in a process of their own (``offload.Offload``).

The node hands over a ``nav_msgs/Path`` as it arrived (serialised: converting ten thousand
poses in the node would hold up live poses) with the robot; the child reads it as arrays
(``ros.path_cdr``: 2 ms for 10 000 poses, where ``deserialize_message`` takes 150), refuses it
whole when it is bad, checks it (``analysis.path_check``), and answers with the serialised
DiagnosticArray for ``~/path_report`` (``live.path_statuses``; its stamp echoes the path's)
and MarkerArray for ``~/path_markers``: ``path`` 0, the waypoints as a LINE_STRIP coloured by
their smallest margin (green clear, orange within ``warning_distance``, red in violation; at
most MAX_STRIP_POINTS points, each the worst of a run of waypoints);
``path_violations`` 0, a sphere where each violation starts (red), ``path_unresolved`` 0 the
unresolved intervals' starts (grey).

Refused, with the pose's index and why: a frame other than ``frame_id`` (the path's, or a
pose's own when it is set), more than MAX_PATH_POSES poses, fewer than two, a non-finite
value, a quaternion whose norm is 0 or not within 0.01 of 1.
"""

from builtin_interfaces.msg import Time
import numpy as np
from rclpy.serialization import serialize_message

from wire_interference.analysis.path_check import check_path, ViolationKind
from wire_interference.analysis.states import interference_states, State
from wire_interference.errors import InputError
from wire_interference.live.path_statuses import path_statuses, refused_statuses
from wire_interference.ros import messages as ros_messages
from wire_interference.ros.path_cdr import read_path

#: The most poses a path may have.
MAX_PATH_POSES = 100_000
#: The most points of the path's line strip (a longer path is drawn by runs of waypoints).
MAX_STRIP_POINTS = 2000


class PathChecker:
    """Checks serialised paths; keeps the marker builder of ``~/path_markers``."""

    def __init__(self):
        self._builder = None

    def warm_up(self, robot):
        """Compile, or load from the cache, the kernels of a path check (on a short path)."""
        centre = robot.anchors.mean(axis=0)
        check_path(robot, [centre, centre + [0.0, 0.0, 1e-3 * robot.scale]],
                   [[0.0, 0.0, 0.0, 1.0]] * 2)

    def check(self, robot, raw, prefix, hardware_id, resolution, warning_distance):
        """
        Return (report bytes, marker bytes, refusal): refusal is None for a checked path.

        ``valid`` of the report is in its summary status; the node counts refusals.
        """
        path = read_path(raw)
        if self._builder is None:
            self._builder = ros_messages.MarkerBuilder(robot)
        self._builder.configure(robot)
        stamp = Time(sec=path.stamp[0], nanosec=path.stamp[1])
        try:
            positions, quaternions = _poses(robot, path)
            report = check_path(robot, positions, quaternions, resolution,
                                labels=[f'poses[{k}]' for k in range(len(positions))])
        except InputError as error:
            reason = error.problem
            statuses = refused_statuses(reason, prefix)
            markers = []
        else:
            reason = None
            statuses = path_statuses(robot, report, prefix)
            markers = self._markers(positions, report, warning_distance)
        return (ros_messages.diagnostic_bytes(statuses, path.stamp[0] * 10**9 + path.stamp[1],
                                              hardware_id),
                serialize_message(self._builder.array(markers, stamp)), reason)

    def _markers(self, positions, report, warning_distance):
        # The line strip has at most MAX_STRIP_POINTS: each point stands for a run of
        # waypoints and takes the worst state among them.
        stride = -(-len(positions) // MAX_STRIP_POINTS)
        starts = np.arange(0, len(positions), stride)
        smallest = np.minimum.reduceat(report.waypoint_margins, starts)
        violated = np.logical_or.reduceat(report.waypoint_violated, starts)
        states = np.where(violated, State.INTERFERING,
                          interference_states(False, smallest, warning_distance))
        if starts[-1] != len(positions) - 1:  # the strip ends where the path does
            starts = np.append(starts, len(positions) - 1)
            states = np.append(states, states[-1])
        points = positions[starts]
        colours = [ros_messages.STATE_COLOURS[State(s)] for s in states]
        width = self._builder.width
        found = [v.position for v in report.violations if v.kind != ViolationKind.UNRESOLVED]
        unresolved = [v.position for v in report.violations
                      if v.kind == ViolationKind.UNRESOLVED]
        return [self._builder.strip('path', 0, points, colours),
                self._builder.spheres('path_violations', 0, np.reshape(found, (-1, 3)),
                                      ros_messages.STATE_COLOURS[State.INTERFERING],
                                      ros_messages.POINT_SIZE * width),
                self._builder.spheres('path_unresolved', 0, np.reshape(unresolved, (-1, 3)),
                                      ros_messages.COLOURS['unresolved'],
                                      ros_messages.POINT_SIZE * width)]


def _poses(robot, path):
    """Return the positions and quaternions of PathPoses, or raise InputError naming a pose."""
    if path.frame_id != robot.frame_id:
        raise InputError('path', f'frame {path.frame_id!r}, expected {robot.frame_id!r}')
    if len(path.positions) > MAX_PATH_POSES:
        raise InputError('path', f'{len(path.positions)} poses, more than the '
                                 f'{MAX_PATH_POSES} a path may have')
    allowed = ('', robot.frame_id)
    wrong = min(((k, frame) for frame, k in path.pose_frames.items() if frame not in allowed),
                default=None)
    if wrong is not None:
        raise InputError('path', f'poses[{wrong[0]}]: frame {wrong[1]!r}, '
                                 f'expected {robot.frame_id!r}')
    return path.positions, path.quaternions
