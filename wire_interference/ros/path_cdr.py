"""
A ``nav_msgs/Path`` read from its CDR bytes with numpy, without building ten thousand messages.

``read_path`` returns what the path check needs (``PathPoses``). The common path, every pose
with the same ``header.frame_id`` in little-endian CDR (what rmw_fastrtps and rmw_cyclonedds
write), is read as one array view: the poses after the first are records of one size. Any
other path (poses with different frames, big-endian, bytes that do not add up) is read by
rclpy's ``deserialize_message``, so that the result never depends on which way was taken.

Layout (XCDR1; offsets after the 4-byte encapsulation header, 8-byte values aligned to 8):
the path's stamp (int32 sec, uint32 nanosec), its frame id (uint32 length with the NUL, the
bytes), the uint32 count of poses aligned to 4, then per pose its stamp, its frame id, padding
to 8 and seven float64 (position x y z, orientation x y z w).
"""

import dataclasses

import numpy as np

from wire_interference.ros.messages import CDR_HEADER

#: Bytes of a pose's position and orientation: seven float64.
POSE_BYTES = 56


@dataclasses.dataclass(frozen=True)
class PathPoses:
    """
    What a path check reads of a ``nav_msgs/Path``.

    ``stamp`` (sec, nanosec) and ``frame_id`` of its header; ``pose_frames`` the distinct
    ``header.frame_id`` of the poses, each with the index of the first pose that has it (a
    dict, in the poses' order); ``positions`` (n, 3); ``quaternions`` (n, 4) as x, y, z, w.
    """

    stamp: tuple
    frame_id: str
    pose_frames: dict
    positions: np.ndarray
    quaternions: np.ndarray


def _align(offset, size):
    return -(-offset // size) * size


def _string(payload, offset):
    """Return (text, offset after it) of a CDR string at ``offset``, or None when malformed."""
    if offset + 4 > len(payload):
        return None
    length = int(payload[offset:offset + 4].view('<u4')[0])
    end = offset + 4 + length
    if length == 0 or end > len(payload) or payload[end - 1] != 0:
        return None
    try:
        return bytes(payload[offset + 4:end - 1]).decode(), end
    except UnicodeDecodeError:
        return None


def read_uniform(raw):
    """Return the PathPoses of a little-endian path whose poses share a frame, else None."""
    if raw[:2] != CDR_HEADER[:2]:  # its representation: little-endian plain CDR
        return None
    payload = np.frombuffer(raw, np.uint8, offset=4)
    if len(payload) < 8:
        return None
    sec, nanosec = int(payload[:4].view('<i4')[0]), int(payload[4:8].view('<u4')[0])
    frame = _string(payload, 8)
    if frame is None:
        return None
    frame_id, offset = frame
    offset = _align(offset, 4)
    if offset + 4 > len(payload):
        return None
    count = int(payload[offset:offset + 4].view('<u4')[0])
    offset += 4
    if count == 0:
        empty = PathPoses((sec, nanosec), frame_id, {}, np.empty((0, 3)), np.empty((0, 4)))
        return empty if offset == len(payload) else None
    first = _string(payload, offset + 8)
    if first is None:
        return None
    pose_frame, string_end = first
    values = _align(string_end, 8)
    rest = values + POSE_BYTES
    # The poses after the first start 8-aligned, so all have the first one's record size.
    size = _align(string_end - offset, 8) + POSE_BYTES
    if rest + (count - 1) * size != len(payload):
        return None
    records = payload[rest:].reshape(count - 1, size)
    # Each later pose: its own stamp, then the first pose's frame id, byte for byte.
    if not (records[:, 8:string_end - offset] == payload[offset + 8:string_end]).all():
        return None
    poses = np.empty((count, 7))
    poses[0] = payload[values:rest].view('<f8')
    poses[1:] = records[:, size - POSE_BYTES:].copy().view('<f8')
    return PathPoses((sec, nanosec), frame_id, {pose_frame: 0}, poses[:, :3].copy(),
                     poses[:, 3:].copy())


def read_path(raw):
    """Return the PathPoses of a serialised ``nav_msgs/Path`` (bytes)."""
    uniform = read_uniform(raw)
    if uniform is not None:
        return uniform
    from nav_msgs.msg import Path
    from rclpy.serialization import deserialize_message
    path = deserialize_message(raw, Path)
    poses = np.array([(p.pose.position.x, p.pose.position.y, p.pose.position.z,
                       p.pose.orientation.x, p.pose.orientation.y, p.pose.orientation.z,
                       p.pose.orientation.w) for p in path.poses]).reshape(-1, 7)
    frames = {}
    for k, stamped in enumerate(path.poses):
        frames.setdefault(stamped.header.frame_id, k)
    return PathPoses((path.header.stamp.sec, path.header.stamp.nanosec), path.header.frame_id,
                     frames, poses[:, :3].copy(), poses[:, 3:].copy())
