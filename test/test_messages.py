"""The bytes the node publishes (DiagnosticArray, JointState, Float64, Bool) read back."""

import types

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from hypothesis import given, strategies as st
from hypothesis.extra.numpy import arrays
import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool, Float64

from wire_interference.analysis.states import Level
from wire_interference.live.statuses import Status
from wire_interference.ros.messages import (bool_bytes, diagnostic_bytes, float64_bytes,
                                            tension_bytes)

pytestmark = pytest.mark.ros

#: The DiagnosticStatus byte of each level, as diagnostic_msgs defines them.
BYTES = {Level.OK: DiagnosticStatus.OK, Level.WARN: DiagnosticStatus.WARN,
         Level.ERROR: DiagnosticStatus.ERROR, Level.STALE: DiagnosticStatus.STALE}
#: Any text a status may hold (no NUL, which a ROS string cannot carry), lengths 0 to 7 so
#: that every padding occurs.
TEXT = st.text(st.characters(blacklist_characters='\x00', blacklist_categories=('Cs',)),
               max_size=7)
STATUSES = st.lists(st.builds(Status, st.sampled_from(list(Level)), TEXT, TEXT,
                              st.lists(st.tuples(TEXT, TEXT), max_size=4).map(tuple)),
                    max_size=4)


@given(STATUSES, st.integers(0, 2**31 - 1), st.integers(0, 10**9 - 1), TEXT)
def test_the_bytes_are_rclpys_serialisation_of_the_message(statuses, sec, nanosec, hardware):
    expected = DiagnosticArray()
    expected.header.stamp.sec, expected.header.stamp.nanosec = sec, nanosec
    for status in statuses:
        expected.status.append(DiagnosticStatus(
            level=BYTES[status.level], name=status.name, message=status.message,
            hardware_id=hardware,
            values=[KeyValue(key=k, value=v) for k, v in status.values]))
    written = diagnostic_bytes(statuses, sec * 10**9 + nanosec, hardware)
    # rclpy leaves its padding bytes as they were in memory (b'\x00msg' after an empty
    # frame id): the same length and the same message read back, not the same bytes.
    serialised = serialize_message(expected)
    assert len(written) == len(serialised)
    assert deserialize_message(written, DiagnosticArray) == expected
    assert deserialize_message(serialised, DiagnosticArray) == expected


VALUES = st.integers(1, 12).flatmap(lambda n: st.tuples(*(
    arrays(np.float64, n, elements=st.floats(-1e4, 1e4)) for _ in range(2))))


@given(TEXT, st.lists(TEXT, min_size=12, max_size=12, unique=True), VALUES, st.booleans(),
       st.integers(0, 2**31 - 1), st.integers(0, 10**9 - 1))
def test_the_tension_bytes_read_back_as_the_joint_state(frame, names, values, held, sec,
                                                        nanosec):
    lengths, tensions = values
    names = tuple(names[:len(lengths)])
    expected = JointState(name=list(names), position=lengths.tolist(),
                          effort=tensions.tolist() if held else [])
    expected.header.frame_id = frame
    expected.header.stamp.sec, expected.header.stamp.nanosec = sec, nanosec
    robot = types.SimpleNamespace(frame_id=frame, wire_names=names)
    written = tension_bytes(robot, lengths, tensions if held else None, sec, nanosec)
    assert deserialize_message(written, JointState) == expected


@given(st.floats(allow_nan=False) | st.sampled_from([np.float64(-0.0), np.float64(1e-300)]))
def test_the_float64_bytes_read_back_as_the_value(value):
    assert deserialize_message(float64_bytes(value), Float64) == Float64(data=float(value))


def test_the_bool_bytes_read_back_as_the_value():
    for value in (False, True, np.False_, np.True_):
        assert deserialize_message(bool_bytes(value), Bool) == Bool(data=bool(value))
