"""
The node's tensions: ~/capacity_margin, ~/tensions, the tensions status, ~/safe, updates.

CoGiRo (config/cogiro.yaml) holds its own mass at the centre of its box but not low in a
corner, where three wires would have to pull less than their 100 N; an update of its limits
is judged at once, a bad one refused by name. With two more wires (10) its tensions are
deferred: computed for the newest pose in a thread, and published for that pose.
"""

from conftest import CONFIG
import numpy as np
from parameter_files import write_parameter_file
import pytest
from rclpy.parameter import Parameter
from robots import cogiro_with_floor_wires
from ros_harness import Harness
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool, Float64

from wire_interference.analysis.parameter_file import DEFAULT_NODE_NAME as NODE_NAME
from wire_interference.analysis.parameter_file import load_robot
from wire_interference.tensions.capacity import CapacityEvaluator

pytestmark = pytest.mark.ros

COGIRO = CONFIG / 'cogiro.yaml'
ROBOT = load_robot(COGIRO)
IDENTITY = (0.0, 0.0, 0.0, 1.0)
CENTRE, CORNER = (0.0, 0.0, 2.0), (6.0, 4.0, 0.5)
TENSIONS = 'wire_interference: tensions'


def probed(params_file):
    """Return the monitor node on a robot, with probes of the tension topics and ~/safe."""
    harness = Harness(params_file)
    harness.margins_n, harness.tensions, harness.safe = [], [], []
    harness.probe.create_subscription(Float64, f'/{NODE_NAME}/capacity_margin',
                                      harness.margins_n.append, 50)
    harness.probe.create_subscription(JointState, f'/{NODE_NAME}/tensions',
                                      harness.tensions.append, 50)
    harness.probe.create_subscription(Bool, f'/{NODE_NAME}/safe', harness.safe.append, 50)
    return harness


@pytest.fixture
def cogiro():
    """Yield the monitor node on CoGiRo, probed."""
    harness = probed(COGIRO)
    yield harness
    harness.close()


def expected(position):
    """Return the core's Capacity of a pose of CoGiRo at the identity orientation."""
    evaluator = CapacityEvaluator(ROBOT.anchors, ROBOT.attachments, ROBOT.statics, ROBOT.scale)
    return evaluator.evaluate(position, np.eye(3))


def test_a_held_pose_publishes_its_margin_and_tensions(cogiro):
    assert cogiro.send_until_accepted(CENTRE, IDENTITY)
    assert cogiro.spin_until(lambda: cogiro.margins_n and cogiro.tensions)
    capacity = expected(CENTRE)
    assert cogiro.margins_n[-1].data == pytest.approx(capacity.margin, rel=1e-12)
    state = cogiro.tensions[-1]
    assert list(state.name) == list(ROBOT.wire_names)
    assert np.allclose(state.effort, capacity.tensions, rtol=1e-12)
    assert np.allclose(state.position, np.linalg.norm(
        ROBOT.anchors - (np.array(CENTRE) + ROBOT.attachments), axis=1), rtol=1e-12)
    assert cogiro.stream_until(CENTRE, IDENTITY, lambda: level(cogiro) == 'OK')
    values = cogiro.values('tensions')
    assert values['state'] == 'held'
    assert float(values['capacity_margin']) == pytest.approx(capacity.margin, rel=1e-8)
    assert cogiro.spin_until(lambda: cogiro.safe and cogiro.safe[-1].data)
    # RViz: a label per wire at its middle, with its tension.
    assert cogiro.spin_until(lambda: labels(cogiro))
    texts = [marker.text for marker in labels(cogiro)]
    assert texts == [f'{name}: {tension:.0f} N'
                     for name, tension in zip(ROBOT.wire_names, capacity.tensions)]


def level(harness):
    """Return the level of the tensions status as last received (None: not yet)."""
    return harness.latest_levels().get(TENSIONS)


def labels(harness):
    """Return the tension labels of the newest pose markers received (empty: none yet)."""
    for array in reversed(harness.markers):
        found = [marker for marker in array.markers if marker.ns == 'tensions']
        if found:
            return found
    return []


def test_a_pose_that_cannot_be_held_is_an_error_and_not_safe(cogiro):
    assert cogiro.send_until_accepted(CORNER, IDENTITY)
    assert cogiro.spin_until(lambda: cogiro.margins_n and cogiro.margins_n[-1].data < 0.0)
    assert cogiro.spin_until(lambda: cogiro.tensions and not cogiro.tensions[-1].effort)
    assert cogiro.stream_until(CORNER, IDENTITY, lambda: level(cogiro) == 'ERROR')
    assert cogiro.status('tensions').message.startswith('cannot be held')
    assert cogiro.status('summary').message == 'TENSIONS: the platform cannot be held'
    assert cogiro.monitor.monitor.last.length_level == 0  # the lengths are within limits
    assert cogiro.spin_until(lambda: cogiro.safe and not cogiro.safe[-1].data)


def test_limits_update_at_run_time_and_a_bad_one_is_refused(cogiro):
    assert cogiro.send_until_accepted(CORNER, IDENTITY)
    assert cogiro.stream_until(CORNER, IDENTITY, lambda: level(cogiro) == 'ERROR')
    parameters = cogiro.parameters
    assert parameters.wait_for_services(timeout_sec=10.0)
    [refused] = cogiro.call(parameters.set_parameters(
        [Parameter('min_tension', value=6000.0)])).results
    assert not refused.successful and refused.reason.startswith('max_tension: 5000 N')
    warned = cogiro.call(parameters.set_parameters_atomically(
        [Parameter('min_tension', value=0.0),
         Parameter('warning_capacity', value=1e6)])).result
    assert warned.successful
    # The corner's limiting facet has three wires at 100 N: without that floor it is held,
    # and the newest pose is judged again under the new limits at once, below the warning.
    assert cogiro.stream_until(CORNER, IDENTITY, lambda: level(cogiro) == 'WARN')
    assert cogiro.spin_until(lambda: cogiro.margins_n and cogiro.margins_n[-1].data > 0.0)


@pytest.fixture
def ten_wires(tmp_path):
    """Yield the monitor node on CoGiRo with two floor wires (deferred tensions), probed."""
    robot, statics = cogiro_with_floor_wires(), ROBOT.statics
    harness = probed(write_parameter_file(
        tmp_path / 'ten_wires.yaml', robot, platform_mass=statics.mass,
        centre_of_mass=statics.centre_of_mass.tolist(), min_tension=100.0,
        max_tension=5000.0))
    yield harness
    harness.close()


def test_deferred_tensions_are_published_for_the_pose_they_were_computed_for(ten_wires):
    robot = ten_wires.monitor.monitor.robot
    assert ten_wires.monitor.monitor.tensions_deferred
    assert ten_wires.send_until_accepted(CENTRE, IDENTITY)
    # The first pose computes its own; then the worker computes the newest pose's.
    assert ten_wires.stream_until(CENTRE, IDENTITY, lambda: len(ten_wires.tensions) >= 3)
    evaluator = CapacityEvaluator.of_robot(robot)
    capacity = evaluator.evaluate(CENTRE, np.eye(3))
    stamps = [state.header.stamp.sec + 1e-9 * state.header.stamp.nanosec
              for state in ten_wires.tensions]
    assert all(a < b for a, b in zip(stamps, stamps[1:]))
    for state in ten_wires.tensions:
        assert list(state.name) == list(robot.wire_names)
        assert np.allclose(state.effort, capacity.tensions, rtol=1e-12)
    assert ten_wires.spin_until(lambda: len(ten_wires.margins_n) >= len(stamps))
    assert all(margin.data == pytest.approx(capacity.margin, rel=1e-12)
               for margin in ten_wires.margins_n)
    # A pose judged on an earlier pose's tensions, unmoved: held, its margin a bound.
    assert ten_wires.stream_until(CENTRE, IDENTITY, lambda: level(ten_wires) == 'OK' and float(
        ten_wires.values('tensions')['age']) > 0.0)
    values = ten_wires.values('tensions')
    assert values['state'] == 'held'
    assert float(values['age']) <= ten_wires.monitor.monitor.settings.pose_timeout
    # The margin of a pose judged on earlier tensions is a bound: the proof allowance below.
    assert 0.0 < ten_wires.monitor.monitor.last.capacity_margin <= capacity.margin
    assert ten_wires.spin_until(lambda: ten_wires.safe and ten_wires.safe[-1].data)
