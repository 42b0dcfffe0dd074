"""The DiagnosticArray bytes the node publishes, against rclpy's own serialisation."""

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from hypothesis import given, strategies as st
import pytest
from rclpy.serialization import deserialize_message, serialize_message

from wire_interference.analysis.states import Level
from wire_interference.live.statuses import Status
from wire_interference.ros.messages import diagnostic_bytes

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
