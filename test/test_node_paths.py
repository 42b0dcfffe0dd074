"""
The node's path check: ``~/check_path`` in, ``~/path_report`` and ``~/path_markers`` out.

The same paths as the core's tests (``test_path_check``), sent as nav_msgs/Path to the node
in one executor with a probe (``ros_harness``); bad paths are refused whole, counted, and
the node goes on monitoring.
"""

from conftest import PROCESS_TIMEOUT
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path
import numpy as np
from parameter_files import write_parameter_file
import pytest
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from robots import CLEAR_POSE, paper_robot
from ros_harness import Harness, LEVELS
from visualization_msgs.msg import MarkerArray

from wire_interference.analysis.parameter_file import DEFAULT_NODE_NAME as NODE_NAME
from wire_interference.geometry.rotation import euler_zxz_to_matrix, matrix_to_quaternion
from wire_interference.ros.path_report import MAX_PATH_POSES

pytestmark = pytest.mark.ros

FIG1 = matrix_to_quaternion(euler_zxz_to_matrix(70.0, 30.0, 0.0))
#: The README's example: the second segment crosses the interference line of wires 1-3.
CROSSING = [(0.0, 0.0, 0.0), (0.6, -0.2, 0.0), (1.3, -0.75, 0.0), (1.0, -1.3, 0.0)]


@pytest.fixture
def paths(tmp_path):
    """Yield a harness on the paper's robot without its plate, subscribed to the reports."""
    harness = Harness(write_parameter_file(tmp_path / 'paper.yaml', paper_robot(bodies=False)))
    # Depth 10: reports that come close together are each kept until the probe takes them.
    latched = QoSProfile(depth=10, durability=DurabilityPolicy.TRANSIENT_LOCAL,
                         reliability=ReliabilityPolicy.RELIABLE)
    harness.reports, harness.path_markers = [], []
    harness.probe.create_subscription(DiagnosticArray, f'/{NODE_NAME}/path_report',
                                      harness.reports.append, latched)
    harness.probe.create_subscription(MarkerArray, f'/{NODE_NAME}/path_markers',
                                      harness.path_markers.append, latched)
    harness.path_publisher = harness.probe.create_publisher(
        Path, f'/{NODE_NAME}/check_path', QoSProfile(depth=10,
                                                     reliability=ReliabilityPolicy.RELIABLE))
    assert harness.spin_until(lambda: harness.path_publisher.get_subscription_count() > 0)
    yield harness
    harness.close()


def path_message(positions, quaternions, frame='world', stamp=(7, 42)):
    """Return a nav_msgs/Path of poses."""
    path = Path()
    path.header.frame_id = frame
    path.header.stamp.sec, path.header.stamp.nanosec = stamp
    for position_values, quaternion in zip(positions, quaternions):
        pose = PoseStamped()
        position = pose.pose.position
        position.x, position.y, position.z = map(float, position_values)
        (pose.pose.orientation.x, pose.pose.orientation.y, pose.pose.orientation.z,
         pose.pose.orientation.w) = map(float, quaternion)
        path.poses.append(pose)
    return path


def send(harness, path, timeout=PROCESS_TIMEOUT):
    """
    Publish a path; return the report that answers it (statuses by name) and its array.

    The path process checks it at idle priority, in whatever time a loaded machine leaves
    it: the timeout is a hang guard.
    """
    count = len(harness.reports)
    harness.path_publisher.publish(path)
    assert harness.spin_until(lambda: len(harness.reports) > count, timeout), 'no report'
    array = harness.reports[-1]
    return {s.name: s for s in array.status}, array


def values(status):
    return {kv.key: kv.value for kv in status.values}


def test_a_path_across_an_interference_line_is_reported_invalid_at_its_segment(paths):
    statuses, array = send(paths, path_message(CROSSING, [FIG1] * 4))
    summary = statuses[f'{NODE_NAME}: path']
    assert LEVELS[summary.level] == 'ERROR'
    assert values(summary)['valid'] == 'false' and values(summary)['certified'] == 'true'
    assert (array.header.stamp.sec, array.header.stamp.nanosec) == (7, 42)
    violation = values(statuses[f'{NODE_NAME}: path violation 0'])
    assert violation['kind'] == 'pair_crossing' and violation['wires'] == '1-3'
    assert violation['segment'] == '1'
    assert paths.spin_until(lambda: paths.path_markers)
    namespaces = {m.ns: m for m in paths.path_markers[-1].markers}
    assert len(namespaces['path'].points) == 4 and len(namespaces['path_violations'].points) == 1


def test_a_clear_path_is_valid_and_counted(paths):
    statuses, _ = send(paths, path_message([(0.0, 0.0, 0.0), (0.3, 0.1, 0.0)], [FIG1] * 2))
    summary = statuses[f'{NODE_NAME}: path']
    assert LEVELS[summary.level] == 'OK' and values(summary)['valid'] == 'true'
    assert len(statuses) == 1
    assert paths.monitor.monitor.counters.paths_checked == 1


@pytest.mark.parametrize('change, reason', [
    (lambda p: setattr(p.header, 'frame_id', 'map'), "frame 'map', expected 'world'"),
    (lambda p: setattr(p.poses[1].header, 'frame_id', 'map'), "poses[1]: frame 'map'"),
    (lambda p: setattr(p.poses[2].pose.position, 'x', float('nan')), 'poses[2]: non-finite'),
    (lambda p: setattr(p.poses[0].pose.orientation, 'w', 0.0), 'poses[0]: zero quaternion'),
    (lambda p: p.poses.__delitem__(slice(1, None)), 'at least 2'),
])
def test_a_bad_path_is_refused_whole_with_the_pose_and_reason(paths, change, reason):
    path = path_message(CROSSING, [(0.0, 0.0, 0.0, 1.0)] * 4)
    change(path)
    statuses, _ = send(paths, path)
    summary = values(statuses[f'{NODE_NAME}: path'])
    assert reason in summary['refused'] and summary['valid'] == 'false'
    assert paths.monitor.monitor.counters.paths_refused == 1
    assert reason in paths.monitor.monitor.counters.last_path_refusal
    # The node goes on monitoring.
    assert paths.send_until_accepted(*CLEAR_POSE)


def test_a_path_of_too_many_poses_is_refused(paths):
    count = MAX_PATH_POSES + 1
    path = path_message(np.zeros((count, 3)), np.tile([0.0, 0.0, 0.0, 1.0], (count, 1)))
    statuses, _ = send(paths, path)
    assert f'more than the {MAX_PATH_POSES}' in values(statuses[f'{NODE_NAME}: path'])['refused']


def test_paths_sent_together_are_each_answered_in_order(paths):
    clear = [(0.0, 0.0, 0.0), (0.3, 0.1, 0.0)]
    for k in range(3):
        paths.path_publisher.publish(path_message(clear, [FIG1] * 2, stamp=(100 + k, 0)))
    counters = paths.monitor.monitor.counters
    assert paths.spin_until(lambda: counters.paths_checked == 3, 30.0), 'not every path checked'
    # The report publisher keeps the newest only (depth 1, latched): answers that follow
    # within a delivery may replace one another, but never come out of order.
    assert paths.spin_until(lambda: paths.reports and paths.reports[-1].header.stamp.sec == 102)
    stamps = [a.header.stamp.sec for a in paths.reports]
    assert stamps == sorted(stamps) and set(stamps) <= {100, 101, 102}
