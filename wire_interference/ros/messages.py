"""
Results of the core as ROS messages: per-pose outputs, diagnostics, tensions (CDR), markers.

``diagnostic_bytes`` writes a DiagnosticArray straight to the bytes rclpy would serialise
it to, which the node publishes as they are: building tens of KeyValue messages and
serialising them took most of a status publication's time in the executor. Layout (plain
CDR, little-endian, offsets after the 4-byte encapsulation header): the header's stamp
(int32 sec, uint32 nanosec) and frame id, then the uint32 count of statuses; per status its
level (one byte), name, message and hardware id, the uint32 count of its values and each
value's key and value. A string is its uint32 length with the NUL (aligned to 4), its UTF-8
bytes and the NUL; every uint32 is aligned to 4. ``tension_bytes`` writes a JointState the same
way: the header, the uint32 count of names and each name, then position, velocity and effort,
each a uint32 count and its float64 values, aligned to 8.

Markers (namespaces and ids are stable, documented in the README):

- ``~/markers``, per pose: ``wires`` 0 (LINE_LIST, coloured by state), ``end_effector`` 0
  (edges) and 1 (faces) when the robot has an end-effector model, ``tensions`` k (TEXT,
  wire k's tension at its middle) with the tension analysis on;
- ``~/section_markers`` (TRANSIENT_LOCAL), per orientation and height: ``workspace`` k,
  ``interference_lines`` k and ``interference_points`` k for height k (0 is the current Z,
  then ``section_heights`` in order), ``anchors`` 0, ``obstacles`` m;
- ``~/path_markers`` (TRANSIENT_LOCAL), per checked path: ``path`` 0, ``path_violations`` 0,
  ``path_unresolved`` 0 (``ros.path_report``).

An array whose number of markers differs from the previous one on its topic starts with a
DELETEALL marker, so that RViz drops markers that no longer exist.
"""

import functools
import struct

from builtin_interfaces.msg import Duration, Time
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from wire_interference.analysis.states import Level, State

#: The DiagnosticStatus byte of each level: the only place where levels become bytes.
DIAGNOSTIC_LEVELS = {Level.OK: DiagnosticStatus.OK, Level.WARN: DiagnosticStatus.WARN,
                     Level.ERROR: DiagnosticStatus.ERROR, Level.STALE: DiagnosticStatus.STALE}
#: Colours (RGBA) of the markers: wires and end-effector edges by state, and the rest.
STATE_COLOURS = {State.CLEAR: (0.1, 0.75, 0.2, 1.0), State.WARNING: (1.0, 0.6, 0.0, 1.0),
                 State.INTERFERING: (0.9, 0.1, 0.1, 1.0), State.CROSSED: (0.8, 0.0, 0.8, 1.0)}
COLOURS = {'end_effector_faces': (0.6, 0.6, 0.65, 0.35), 'workspace': (0.2, 0.2, 0.2, 0.8),
           'interference_lines': (0.85, 0.1, 0.6, 0.9), 'anchors': (0.1, 0.3, 0.9, 1.0),
           'obstacles': (0.55, 0.35, 0.2, 0.5), 'unresolved': (0.5, 0.5, 0.5, 1.0)}
#: Line width of the markers as a fraction of the robot's scale; points and anchors are
#: drawn as spheres of these many line widths, and labels this many high.
LINE_WIDTH = 0.004
POINT_SIZE, ANCHOR_SIZE, LABEL_SIZE = 3.0, 5.0, 6.0


def line_width(robot):
    """Return the markers' line width for a robot (frame units)."""
    return LINE_WIDTH * robot.scale


#: The encapsulation header of little-endian plain CDR.
CDR_HEADER = b'\x00\x01\x00\x00'


def diagnostic_bytes(statuses, stamp, hardware_id):
    """
    Return the serialised DiagnosticArray of ``live.statuses.Status`` values (module doc).

    ``stamp`` in nanoseconds; the header's frame id is empty, as the node's always was.
    The strings are written a status's worth at a time (a change is a few hundred of them).
    """
    hardware = hardware_id.encode()
    out = bytearray(CDR_HEADER)
    out += struct.pack('<iI', stamp // 10**9, stamp % 10**9)
    _strings(out, (b'',))
    _count(out, len(statuses))
    for status in statuses:
        out.append(DIAGNOSTIC_LEVELS[status.level][0])
        _strings(out, (status.name.encode(), status.message.encode(), hardware))
        _count(out, len(status.values))
        _strings(out, [text.encode() for pair in status.values for text in pair])
    return bytes(out)


#: What aligns an offset to 4, by the offset mod 4 (the encapsulation header is 4 bytes, so
#: offsets and lengths agree mod 4); a uint32's bytes.
_PADS = (b'', b'\0\0\0', b'\0\0', b'\0')
_UINT32 = struct.Struct('<I').pack


def _count(out, count):
    """Append a uint32 aligned to 4."""
    out += _PADS[len(out) % 4]
    out += _UINT32(count)


def _strings(out, strings):
    """Append each of ``strings`` (bytes): its aligned uint32 length with the NUL, it, a NUL."""
    for data in strings:
        out += _PADS[len(out) % 4]
        out += _UINT32(len(data) + 1)
        out += data
        out.append(0)


def time_message(nanoseconds):
    """Return the builtin_interfaces/Time of a time in integer nanoseconds."""
    return Time(sec=nanoseconds // 10**9, nanosec=nanoseconds % 10**9)


_FLOAT64 = struct.Struct('<4sd').pack
_STAMP = struct.Struct('<iI').pack_into
#: The serialised std_msgs/Bool of False and True, padded to 4 bytes as rclpy writes it.
_BOOLS = (CDR_HEADER + bytes(4), CDR_HEADER + b'\x01' + bytes(3))


def float64_bytes(value):
    """Return the serialised std_msgs/Float64 of ``value`` (a third faster than the message)."""
    return _FLOAT64(CDR_HEADER, value)


def bool_bytes(value):
    """Return the serialised std_msgs/Bool of ``value``."""
    return _BOOLS[1 if value else 0]


def tension_bytes(robot, lengths, tensions, sec, nanosec):
    """
    Return the serialised sensor_msgs/JointState of a pose's wires: names, lengths, tensions.

    Each wire is the joint of its winch: ``position`` its length (m, ``lengths`` (n,)),
    ``effort`` its tension from the distribution (N, ``tensions`` (n,)), empty when no tension
    vector holds the platform (None); ``velocity`` empty. The stamp is the pose's, the frame
    the robot's. Written into a template of the robot's names (module documentation): a
    JointState message took ten times as long to build and publish.
    """
    template, positions, efforts = _joint_templates(robot.frame_id, robot.wire_names,
                                                    tensions is not None)
    out = bytearray(template)
    _STAMP(out, len(CDR_HEADER), sec, nanosec)
    out[positions:positions + 8 * len(lengths)] = lengths.astype('<f8', copy=False).tobytes()
    if tensions is not None:
        out[efforts:efforts + 8 * len(tensions)] = tensions.astype('<f8', copy=False).tobytes()
    return bytes(out)


@functools.lru_cache(maxsize=8)
def _joint_templates(frame_id, names, efforts):
    """Return a JointState's bytes with zero stamp and values, and its values' offsets."""
    out = bytearray(CDR_HEADER) + bytes(8)
    _strings(out, (frame_id.encode(),))
    _count(out, len(names))
    _strings(out, [name.encode() for name in names])
    _count(out, len(names))
    out += bytes(-(len(out) - len(CDR_HEADER)) % 8)
    positions = len(out)
    out += bytes(8 * len(names))
    _count(out, 0)
    _count(out, len(names) if efforts else 0)
    if not efforts:
        return bytes(out), positions, None
    out += bytes(-(len(out) - len(CDR_HEADER)) % 8)
    return bytes(out) + bytes(8 * len(names)), positions, len(out)


class MarkerBuilder:
    """Builds the marker arrays of one topic, remembering its marker count for DELETEALL."""

    def __init__(self, robot):
        self.frame_id = robot.frame_id
        self.width = line_width(robot)
        self._count = None

    def configure(self, robot):
        """Adopt a robot's frame and line width; a new frame deletes the old markers first."""
        if robot.frame_id != self.frame_id and self._count is not None:
            self._count = -1
        self.frame_id, self.width = robot.frame_id, line_width(robot)

    def array(self, markers, stamp):
        """Return a MarkerArray of ``markers`` (a DELETEALL first if the count changed)."""
        array = MarkerArray()
        if self._count is not None and self._count != len(markers):
            delete = Marker(action=Marker.DELETEALL, ns='')
            delete.header.frame_id = self.frame_id
            delete.header.stamp = stamp
            array.markers.append(delete)
        self._count = len(markers)
        for marker in markers:
            marker.header.frame_id = self.frame_id
            marker.header.stamp = stamp
            array.markers.append(marker)
        return array

    def segments(self, ns, marker_id, segments, colours):
        """Return a LINE_LIST of (k, 2, 3) segments, one RGBA tuple per segment."""
        marker = self._marker(ns, marker_id, Marker.LINE_LIST, self.width)
        for (start, end), colour in zip(segments, colours):
            marker.points += [_point(start), _point(end)]
            marker.colors += [_colour(colour), _colour(colour)]
        return marker

    def strip(self, ns, marker_id, points, colours):
        """Return a LINE_STRIP through (k, 3) points, one RGBA tuple per point."""
        marker = self._marker(ns, marker_id, Marker.LINE_STRIP, self.width)
        marker.points = [_point(p) for p in points]
        marker.colors = [_colour(c) for c in colours]
        return marker

    def triangles(self, ns, marker_id, triangles, colour):
        """Return a TRIANGLE_LIST of (t, 3, 3) triangles in one colour."""
        marker = self._marker(ns, marker_id, Marker.TRIANGLE_LIST, 1.0)
        marker.scale.y = marker.scale.z = 1.0
        marker.color = _colour(colour)
        marker.points = [_point(p) for triangle in triangles for p in triangle]
        return marker

    def spheres(self, ns, marker_id, points, colour, size):
        """Return a SPHERE_LIST of (p, 3) points."""
        marker = self._marker(ns, marker_id, Marker.SPHERE_LIST, size)
        marker.scale.y = marker.scale.z = size
        marker.color = _colour(colour)
        marker.points = [_point(p) for p in points]
        return marker

    def text(self, ns, marker_id, point, text):
        """Return a TEXT_VIEW_FACING marker at a point (3,), LABEL_SIZE line widths high."""
        marker = self._marker(ns, marker_id, Marker.TEXT_VIEW_FACING, 1.0)
        marker.scale.z = LABEL_SIZE * self.width
        marker.pose.position = _point(point)
        marker.text = text
        return marker

    def _marker(self, ns, marker_id, kind, width):
        marker = Marker(ns=ns, id=marker_id, type=kind, action=Marker.ADD,
                        lifetime=Duration(sec=0, nanosec=0), frame_locked=False)
        marker.pose.orientation.w = 1.0
        marker.scale.x = width
        marker.color = _colour((1.0, 1.0, 1.0, 1.0))
        return marker


def pose_markers(builder, scene):
    """Return the markers of a ``live.scene.PoseScene``."""
    markers = [builder.segments('wires', 0, scene.wires,
                                [STATE_COLOURS[s] for s in scene.wire_states])]
    if scene.platform_edges is not None:
        colour = STATE_COLOURS[scene.platform_state]
        markers.append(builder.segments('end_effector', 0, scene.platform_edges,
                                        [colour] * len(scene.platform_edges)))
        markers.append(builder.triangles('end_effector', 1, scene.platform_triangles,
                                         COLOURS['end_effector_faces']))
    if scene.lookahead is not None:
        markers.append(builder.strip('lookahead', 0, scene.lookahead,
                                     [STATE_COLOURS[s] for s in scene.lookahead_states]))
    for k, (point, text) in enumerate(scene.labels):
        markers.append(builder.text('tensions', k, point, text))
    return markers


def section_markers(builder, section, robot):
    """Return the markers of a ``live.scene.SectionScene`` plus the anchors and obstacles."""
    markers = []
    for k in range(len(section.heights)):
        markers.append(builder.segments('workspace', k, section.outlines[k],
                                        [COLOURS['workspace']] * len(section.outlines[k])))
        markers.append(builder.segments('interference_lines', k, section.lines[k],
                                        [COLOURS['interference_lines']] * len(section.lines[k])))
        markers.append(builder.spheres('interference_points', k, section.points[k],
                                       COLOURS['interference_lines'],
                                       POINT_SIZE * builder.width))
    markers.append(builder.spheres('anchors', 0, robot.anchors, COLOURS['anchors'],
                                   ANCHOR_SIZE * builder.width))
    for m, obstacle in enumerate(robot.obstacles):
        markers.append(builder.triangles('obstacles', m, obstacle.body.triangles,
                                         COLOURS['obstacles']))
    return markers


def _point(xyz):
    return Point(x=float(xyz[0]), y=float(xyz[1]), z=float(xyz[2]))


def _colour(rgba):
    return ColorRGBA(r=float(rgba[0]), g=float(rgba[1]), b=float(rgba[2]), a=float(rgba[3]))
