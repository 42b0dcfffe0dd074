"""ros.path_cdr reads what rclpy's deserialize_message reads, on random paths."""

from geometry_msgs.msg import PoseStamped
from hypothesis import given, strategies as st
from nav_msgs.msg import Path
import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from wire_interference.ros import path_cdr

pytestmark = pytest.mark.ros

FRAMES = st.text(st.characters(codec='utf-8', exclude_characters='\x00'), max_size=9)
VALUES = st.floats(allow_nan=True, allow_infinity=True, width=64)


@st.composite
def paths(draw):
    """Draw a Path of 0-40 poses: one frame for all, or a frame each; any float64 values."""
    path = Path()
    path.header.frame_id = draw(FRAMES)
    path.header.stamp.sec = draw(st.integers(-2**31, 2**31 - 1))
    path.header.stamp.nanosec = draw(st.integers(0, 2**32 - 1))
    count = draw(st.integers(0, 40))
    shared = draw(st.none() | FRAMES)
    for k in range(count):
        stamped = PoseStamped()
        stamped.header.frame_id = draw(FRAMES) if shared is None else shared
        stamped.header.stamp.sec = k
        p, q = stamped.pose.position, stamped.pose.orientation
        p.x, p.y, p.z, q.x, q.y, q.z, q.w = draw(st.lists(VALUES, min_size=7, max_size=7))
        path.poses.append(stamped)
    return path


def fields(path):
    """Return what a path check reads of a Path message, as rclpy gives it."""
    values = [(s.pose.position.x, s.pose.position.y, s.pose.position.z, s.pose.orientation.x,
               s.pose.orientation.y, s.pose.orientation.z, s.pose.orientation.w)
              for s in path.poses]
    frames = [s.header.frame_id for s in path.poses]
    return ((path.header.stamp.sec, path.header.stamp.nanosec), path.header.frame_id,
            {frame: frames.index(frame) for frame in frames}, np.array(values).reshape(-1, 7))


@given(paths())
def test_the_read_arrays_are_what_deserialize_message_gives(path):
    raw = serialize_message(path)
    stamp, frame_id, pose_frames, values = fields(deserialize_message(raw, Path))
    read = path_cdr.read_path(raw)
    assert read.stamp == stamp and read.frame_id == frame_id
    assert read.pose_frames == pose_frames
    assert read.positions.shape == (len(values), 3) and read.quaternions.shape == (len(values), 4)
    # Bit for bit, NaN payloads and signed zeros included.
    assert read.positions.tobytes() == np.ascontiguousarray(values[:, :3]).tobytes()
    assert read.quaternions.tobytes() == np.ascontiguousarray(values[:, 3:]).tobytes()


@given(paths())
def test_a_path_whose_poses_share_a_frame_is_read_as_one_array(path):
    """The fast way is the one taken whenever the poses' frames agree (else rclpy's)."""
    uniform = len({s.header.frame_id for s in path.poses}) <= 1
    assert (path_cdr.read_uniform(serialize_message(path)) is not None) == uniform


@given(paths(), st.data())
def test_cut_or_lengthened_bytes_are_never_read_as_a_path(path, data):
    """Bytes that do not add up to a path are left to rclpy, which refuses them."""
    raw = serialize_message(path)
    cut = data.draw(st.integers(4, len(raw) + 8))
    changed = raw[:cut] if cut <= len(raw) else raw + bytes(cut - len(raw))
    if changed != raw:
        assert path_cdr.read_uniform(changed) is None
