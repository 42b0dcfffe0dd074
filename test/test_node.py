"""The node with the real rclpy: topics, service, parameters, QoS, markers, start-up errors."""

import json
import pathlib
import subprocess
import sys

from conftest import PROCESS_TIMEOUT
import numpy as np
import pytest
from rclpy.parameter import Parameter
from rclpy.serialization import deserialize_message
from robots import CLEAR_POSE as CLEAR, PAPER_FILE, paper_robot
from ros_harness import Harness
from std_msgs.msg import Bool
from visualization_msgs.msg import Marker

from wire_interference.analysis.crossing_path import crossing_path
from wire_interference.geometry.rotation import euler_zxz_to_matrix, matrix_to_quaternion
from wire_interference.live.statuses import monitor_statuses
from wire_interference.ros.node import safe_qos

pytestmark = pytest.mark.ros

ROBOT = paper_robot()
TILTED = matrix_to_quaternion(euler_zxz_to_matrix(0, 45, 0))
_, START, END = crossing_path(ROBOT, euler_zxz_to_matrix(0, 45, 0), 1.0)
ON_LINE = 0.5 * (START + END)
PAIR = 'wires 3-4'


def test_a_clear_pose_gives_ok_everywhere(ros):
    assert ros.send_until_accepted(*CLEAR)
    assert ros.wait_levels(ros.every('OK'))
    assert len(ros.latest_levels()) == 15 + 6 + 2
    assert ros.spin_until(lambda: ros.interference and not ros.interference[-1].data)
    assert ros.spin_until(lambda: ros.margins), 'margins and interference are separate topics'
    assert ros.margins[-1].data > 0.05
    assert ros.diagnostics[-1].status[0].hardware_id == 'wire_robot'


def test_a_pose_on_a_line_is_an_error_for_exactly_that_pair(ros):
    assert ros.send_until_accepted(ON_LINE, TILTED)
    assert ros.wait_levels(lambda levels: levels.get(f'wire_interference: {PAIR}') == 'ERROR')
    errors = {name for name, level in ros.latest_levels().items() if level == 'ERROR'}
    assert errors == {f'wire_interference: {PAIR}', 'wire_interference: summary'}
    assert ros.spin_until(lambda: ros.interference and ros.interference[-1].data)


def test_a_jump_across_a_line_latches_crossed_until_reset(ros):
    assert ros.send_until_accepted(START + 0.45 * (END - START), TILTED)
    assert ros.send_until_accepted(START + 0.55 * (END - START), TILTED)
    assert ros.wait_levels(lambda levels: levels.get(f'wire_interference: {PAIR}') == 'ERROR')
    assert ros.status(PAIR).message.startswith('crossed')
    assert ros.send_until_accepted(END + 0.5 * (END - START), TILTED, count=3)
    ros.spin_for(0.2)
    assert ros.latest_levels()[f'wire_interference: {PAIR}'] == 'ERROR', 'still latched'
    assert ros.spin_until(ros.reset.service_is_ready)
    response = ros.call(ros.reset.call_async(ros.reset.srv_type.Request()))
    assert response.success and response.message.startswith('cleared 1 latched crossing')
    assert ros.wait_levels(lambda levels: levels.get(f'wire_interference: {PAIR}') != 'ERROR')


def test_a_pose_near_a_line_warns_with_the_right_margin(ros):
    near = START + 0.3 * (END - START)
    assert ros.send_until_accepted(near, TILTED)
    assert ros.wait_levels(lambda levels: levels.get(f'wire_interference: {PAIR}') == 'WARN')
    expected = ros.monitor.monitor.last.report.pair_distances[ROBOT.pairs.index((2, 3))]
    values = ros.values(PAIR)
    assert float(values['distance']) == pytest.approx(expected, rel=1e-6)
    assert 0.0 < expected < 0.05


def test_a_reliable_publisher_is_received():
    harness = Harness(PAPER_FILE, reliable_publisher=True)
    try:
        assert harness.send_until_accepted(*CLEAR)
    finally:
        harness.close()


def test_stale_input_gives_stale_and_resumed_input_comes_back(ros):
    assert ros.send_until_accepted(*CLEAR)
    assert ros.wait_levels(ros.every('OK'))
    assert ros.wait_levels(ros.every('STALE'), timeout=3.0)
    assert ros.send_until_accepted(*CLEAR)
    assert ros.wait_levels(ros.every('OK'), timeout=3.0)


@pytest.mark.parametrize('position, quaternion, frame, reason', [
    (np.zeros(3), CLEAR[1], 'map', "frame: pose in 'map', expected 'world'"),
    ([float('nan'), 0.0, 0.0], CLEAR[1], 'world', 'position: non-finite coordinate'),
    (np.zeros(3), [0.0, 0.0, 0.0, 0.0], 'world', 'orientation: zero quaternion'),
])
def test_bad_poses_are_rejected_counted_and_reported(ros, position, quaternion, frame, reason):
    assert ros.send_until_accepted(*CLEAR)
    for _ in range(3):
        ros.send(position, quaternion, frame=frame)
        ros.spin_for(0.05)
    assert ros.spin_until(lambda: ros.monitor.monitor.counters.rejected >= 1)
    assert ros.spin_until(lambda: ros.diagnostics and ros.values('summary')[
        'last_rejection'].startswith(reason), timeout=3.0)
    assert ros.send_until_accepted(*CLEAR), 'the node still works'


def set_parameters(ros, parameters, atomically=False):
    assert ros.parameters.wait_for_services(timeout_sec=10.0)
    if atomically:
        return [ros.call(ros.parameters.set_parameters_atomically(parameters)).result]
    return ros.call(ros.parameters.set_parameters(parameters)).results


def test_a_valid_remote_update_is_applied(ros):
    [result] = set_parameters(ros, [Parameter('warning_distance', value=0.2)])
    assert result.successful
    assert ros.monitor.monitor.settings.warning_distance == 0.2


@pytest.mark.parametrize('parameter, reason', [
    (Parameter('anchors', value=[0.0] * 15), 'attachments: 6 attachment points for 5 anchors'),
    (Parameter('warning_distance', value=1), 'warning_distance: expected a double, got the '
                                             'integer 1 (write 1.0)'),
    (Parameter('warning_distance', value=-1.0), 'warning_distance'),
    (Parameter('max_wire_length', value=0.5), "min_wire_length: 1 for wire '1' exceeds"),
    (Parameter('platform_facets', value=[0, 1, 2, -1]), 'platform_facets: 1 facets cannot'),
    (Parameter('lock_geometry', value=True), 'read-only parameter: lock_geometry'),
    (Parameter('no_such_parameter', value=1.0), 'no_such_parameter: not a parameter'),
    (Parameter('anchors', Parameter.Type.NOT_SET), 'anchors: parameters of this node cannot'),
])
def test_an_invalid_update_is_refused_with_its_reason_and_changes_nothing(ros, parameter,
                                                                          reason):
    robot, settings = ros.monitor.monitor.robot, ros.monitor.monitor.settings
    [result] = set_parameters(ros, [parameter])
    assert not result.successful and reason in result.reason
    assert ros.monitor.monitor.robot is robot and ros.monitor.monitor.settings is settings
    assert ros.send_until_accepted(*CLEAR)


def test_diagnostics_describe_the_newest_pose_as_check_does(ros):
    """Three poses, then the first full array after them: the last pose's, as ``check`` says."""
    rotation = euler_zxz_to_matrix(70.0, 30.0, 0.0)
    quaternion = matrix_to_quaternion(rotation)
    for position in ([0.0, 0.0, 0.0], [0.3, 0.2, 0.1], [0.6, -0.4, 0.5]):
        assert ros.send_until_accepted(position, quaternion)
    accepted = str(ros.monitor.monitor.counters.accepted)
    full = len(ros.monitor.monitor.statuses(ros.monitor._now()))

    def newest():
        for array in reversed(ros.diagnostics):
            values = {s.name: {kv.key: kv.value for kv in s.values} for s in array.status}
            summary = values.get('wire_interference: summary', {})
            if len(array.status) == full and summary.get('poses_accepted') == accepted:
                return values
        return None

    assert ros.spin_until(lambda: newest() is not None, 30.0)
    statuses = newest()
    settings = ros.monitor.monitor.settings
    result = subprocess.run(
        [str(pathlib.Path(sys.executable).with_name('wire-interference')), 'check',
         '--params-file', str(PAPER_FILE), '--pose', '0.6', '-0.4', '0.5', '--euler', '70',
         '30', '0', '--warning-distance', repr(settings.warning_distance), '--json'],
        capture_output=True, text=True, timeout=PROCESS_TIMEOUT)
    assert result.returncode in (0, 1), result.stderr
    document = json.loads(result.stdout)
    for pair in document['pairs']:
        values = statuses[f'wire_interference: wires {pair["name"]}']
        assert values['state'] == pair['state'] and values['kind'] == pair['kind']
        assert float(values['distance']) == pytest.approx(pair['distance'], rel=1e-8, abs=1e-12)
        margin = float(values['translational_margin'])
        assert margin == pytest.approx(pair['margin'], rel=1e-8, abs=1e-12)
    lengths = statuses['wire_interference: wire lengths']
    for wire in document['wires']:
        name = wire['name']
        assert float(lengths[f'{name}.length']) == pytest.approx(wire['length'], rel=1e-8)
        assert lengths[f'{name}.state'] == wire['length_state']
        bodies = statuses[f'wire_interference: wire {name} bodies']
        assert bodies['end_effector.state'] == wire['platform']['state']
        assert float(bodies['end_effector.margin']) == pytest.approx(
            wire['platform']['margin'], rel=1e-8, abs=1e-12)
    summary = statuses['wire_interference: summary']
    assert float(summary['min_margin']) == pytest.approx(document['min_margin'], rel=1e-8)


def test_an_update_keeps_the_sight_of_a_slow_stream():
    """
    A stream of a pose every half second: updates between poses never make ~/safe false.

    The newest pose is judged again at each accepted update; one that makes it violate a
    limit turns ~/safe false and publishes its ~/min_margin at once, before any new pose.
    """
    harness = Harness(PAPER_FILE, overrides=[('pose_timeout', '2.0')])
    beats = []
    harness.probe.create_subscription(Bool, '/wire_interference/safe',
                                      lambda message: beats.append(message.data),
                                      safe_qos(harness.monitor.monitor.settings.safe_period))
    try:
        assert harness.send_until_accepted(*CLEAR)
        assert harness.spin_until(lambda: beats and beats[-1])
        first = len(beats)
        for distance in (0.1, 0.2, 0.07):
            harness.spin_for(0.25)
            [result] = set_parameters(harness, [Parameter('warning_distance', value=distance)])
            assert result.successful
            harness.spin_for(0.25)
            harness.send(*CLEAR)
        harness.spin_for(0.25)
        assert harness.monitor.monitor.counters.updates_accepted == 3
        assert len(beats) > first + 10 and all(beats[first:]), 'no false beat'
        longest = float(harness.monitor.monitor.last.report.lengths.max())
        margins, accepted = len(harness.margins), harness.monitor.monitor.counters.accepted
        [result] = set_parameters(harness, [Parameter('max_wire_length',
                                                      value=longest - 0.01)])
        assert result.successful
        assert harness.spin_until(lambda: len(harness.margins) > margins and not beats[-1])
        assert harness.margins[-1].data == pytest.approx(-0.01, abs=1e-9)
        assert harness.monitor.monitor.counters.accepted == accepted, 'judged before a new pose'
    finally:
        harness.close()


def test_anchors_and_attachments_change_together_atomically(ros):
    anchors = list(np.ravel(ROBOT.anchors)) + [0.0, 0.0, 2.5]
    attachments = list(np.ravel(ROBOT.attachments)) + [0.0, 0.0, 0.0]
    [alone] = set_parameters(ros, [Parameter('anchors', value=anchors)])
    assert not alone.successful and ros.monitor.monitor.robot.wire_count == 6
    names = Parameter('wire_names', value=[*ROBOT.wire_names, '7'])
    [together] = set_parameters(ros, [Parameter('anchors', value=anchors),
                                      Parameter('attachments', value=attachments), names],
                                atomically=True)
    assert not together.successful, 'B_7 at C lies inside the plate'
    assert 'attachments: B_7 lies inside the end-effector' in together.reason
    attachments[-1] = 0.01
    names = Parameter('wire_names', value=[*ROBOT.wire_names, '7'])
    [together] = set_parameters(ros, [Parameter('anchors', value=anchors),
                                      Parameter('attachments', value=attachments), names],
                                atomically=True)
    assert together.successful and ros.monitor.monitor.robot.wire_count == 7
    assert ros.send_until_accepted(*CLEAR)
    assert ros.wait_levels(lambda levels: len(levels) == 21 + 7 + 2)


def test_an_obstacle_can_be_added_at_runtime(ros):
    [result] = set_parameters(ros, [
        Parameter('obstacle_names', value=['screen']),
        Parameter('obstacles.screen.box', value=[-1.0, 1.2, -0.5, 1.0, 1.3, 1.4])],
        atomically=True)
    assert result.successful and ros.monitor.monitor.robot.obstacles[0].name == 'screen'
    [result] = set_parameters(ros, [Parameter('obstacles.screen.box', value=[1.0] * 6)])
    assert not result.successful and 'obstacles.screen.box: minimum' in result.reason


def test_lock_geometry_makes_the_geometry_read_only():
    harness = Harness(PAPER_FILE, overrides=[('lock_geometry', 'true')])
    try:
        for parameter in (Parameter('wire_diameter', value=0.01),
                          Parameter('obstacles.new.box', value=[0.0, 0.0, 0.0, 1.0, 1.0, 1.0])):
            [result] = set_parameters(harness, [parameter])
            assert not result.successful
            assert 'read-only' in result.reason
        [result] = set_parameters(harness, [Parameter('warning_distance', value=0.1)])
        assert result.successful
    finally:
        harness.close()


def test_markers_have_the_documented_namespaces_and_ids(ros):
    assert ros.send_until_accepted(ON_LINE, TILTED)
    assert ros.spin_until(lambda: ros.markers and ros.section_markers)
    pose = {(m.ns, m.id): m for m in ros.markers[-1].markers}
    # The look-ahead's strip comes once a second pose gave it a twist (test_node_lookahead).
    assert set(pose) - {('lookahead', 0)} == {('wires', 0), ('end_effector', 0),
                                              ('end_effector', 1)}
    assert all(m.header.frame_id == 'world' and m.color.a > 0 for m in pose.values())
    assert len(pose['wires', 0].points) == 12 and len(pose['wires', 0].colors) == 12
    section = {(m.ns, m.id) for m in ros.section_markers[-1].markers}
    assert section == {('workspace', 0), ('interference_lines', 0), ('interference_points', 0),
                       ('anchors', 0)}
    lines = next(m for m in ros.section_markers[-1].markers if m.ns == 'interference_lines')
    assert lines.points and all(abs(p.z - 1.0) < 1e-12 for p in lines.points)


def test_a_late_subscriber_gets_the_latched_section_markers(ros):
    assert ros.send_until_accepted(*CLEAR)
    assert ros.spin_until(lambda: ros.section_markers)
    published = ros.section_markers[-1].markers[0].header.stamp
    ros.probe.destroy_subscription(ros.section_subscription)
    late = []
    ros.subscribe_section_markers(late)
    assert ros.spin_until(lambda: late)
    assert late[0].markers[0].header.stamp == published, 'the message kept, not a new one'


def test_section_heights_add_markers_and_a_deleteall(ros):
    assert ros.send_until_accepted(*CLEAR)
    assert ros.spin_until(lambda: ros.section_markers)
    [result] = set_parameters(ros, [Parameter('section_heights', value=[0.5, -0.5])])
    assert result.successful
    assert ros.send_until_accepted(*CLEAR)
    assert ros.spin_until(lambda: any(m.ns == 'workspace' and m.id == 2
                                      for m in ros.section_markers[-1].markers))
    assert ros.section_markers[-1].markers[0].action == Marker.DELETEALL, 'DELETEALL first'


def test_an_invalid_robot_file_stops_the_node_with_the_reason(tmp_path):
    path = tmp_path / 'bad.yaml'
    path.write_text(PAPER_FILE.read_text().replace('wire_diameter: 0.0', 'wire_diameter: 1'))
    result = subprocess.run(
        [sys.executable, '-m', 'wire_interference.ros.process', '--ros-args', '--params-file',
         str(path)], capture_output=True, text=True, timeout=PROCESS_TIMEOUT)
    assert result.returncode == 2
    assert 'wire_diameter: expected a double, got the integer 1 (write 1.0)' in result.stderr
    assert 'Traceback' not in result.stderr


def test_a_flipping_stream_leaves_diagnostics_bounded_and_prompt(ros, monkeypatch):
    """
    Poses flipping at the contact of wire 3 and the plate: escalations at once, few changes.

    1000 poses straight into the node's callback, WARN and ERROR in turn: every escalation is
    published within its pose, changes at most once per window, and once the stream settles
    what was published is the monitor's.
    """
    from pose_messages import pose_message
    from robots import plate_thresholds
    from wire_interference.live.step import ESCALATION
    node = ros.monitor
    at_warning, at_contact = plate_thresholds(node.monitor.settings.warning_distance)
    interval = node.monitor.settings.status_min_interval
    published, current, kind = [], [None], ['at once']
    original, original_arrived = node._diagnostics.publish, node._publication.arrived

    def arrived(snapshot):
        going = original_arrived(snapshot)
        if going:  # a snapshot dropped is not published: the next publication is another's
            kind[0] = 'every status' if snapshot.only is None else 'changes'
        return going

    def record(message):
        published.append((current[0], kind[0]))
        kind[0] = 'at once'
        original(message)

    monkeypatch.setattr(node._diagnostics, 'publish', record)
    monkeypatch.setattr(node._publication, 'arrived', arrived)
    escalations = []
    start = node.get_clock().now().nanoseconds * 1e-9
    for k in range(1000):
        current[0] = k
        y = at_contact + (5e-4 if k % 2 else -5e-4)
        node.on_pose(pose_message(node.get_clock().now().to_msg(), 'world', [0.0, y, 0.0],
                                  CLEAR[1]))
        if node.monitor.last.code & ESCALATION:
            escalations.append(k)
            assert published and published[-1] == (k, 'at once'), 'the escalation went out'
        if k % 10 == 0:
            ros.executor.spin_once(timeout_sec=0.0)  # the timers: watchdog, full arrays
    seconds = node.get_clock().now().nanoseconds * 1e-9 - start
    changes = [pose for pose, how in published if how == 'changes']
    assert len(changes) <= seconds / interval + 2, (len(changes), seconds)
    # At once besides escalations: the full arrays, and changes when the process is behind.
    periods = seconds / node.monitor.settings.diagnostic_period + 2
    assert len(published) - len(changes) <= len(escalations) + periods + seconds / interval
    # Settled clear of the plate: the published statuses become the monitor's.
    settled = [0.0, at_warning + 0.01, 0.0]
    assert ros.send_until_accepted(settled, CLEAR[1])
    ros.spin_for(3 * interval)
    assert ros.send_until_accepted(settled, CLEAR[1])

    def published_as_judged():
        expected = {s.name: LEVEL_NAMES[s.level] for s in node.monitor.statuses(node._now())}
        return ros.latest_levels() == expected

    # The stream goes on (settled): on a slow machine its statuses may take longer to go out
    # than the pose_timeout after which a stopped stream is STALE.
    assert ros.stream_until(settled, CLEAR[1], published_as_judged), ros.latest_levels()


def test_a_pose_that_escalates_beats_the_heartbeat_at_once(ros, monkeypatch):
    """Into ERROR at the plate: ``~/safe`` says false within the pose, not at its next beat."""
    from pose_messages import pose_message
    from robots import plate_thresholds
    from wire_interference.live.step import ESCALATION
    node = ros.monitor
    assert ros.send_until_accepted(*CLEAR)
    node._publication.now(node._now())  # what was published is the clear pose's
    beats = []
    monkeypatch.setattr(node._safe, 'publish', lambda message: beats.append(
        deserialize_message(message, Bool).data))
    contact = plate_thresholds(node.monitor.settings.warning_distance)[1]
    node.on_pose(pose_message(node.get_clock().now().to_msg(), 'world',
                              [0.0, contact - 1e-3, 0.0], CLEAR[1]))
    assert node.monitor.last.code & ESCALATION
    assert beats == [False]


def test_changes_handed_off_are_built_in_the_status_process(ros, monkeypatch):
    """A window's changes go out as the status process built them: those named, the summary."""
    node = ros.monitor
    assert ros.send_until_accepted(*CLEAR)
    # The stream ends and its stale statuses go out: no other change is handed off after.
    assert ros.wait_levels(ros.every('STALE'))
    only = np.zeros(len(node.monitor.statuses(node._now())), dtype=bool)
    only[[1, -1]] = True
    snapshot = node.monitor.snapshot(node._now(), only)
    back = []
    monkeypatch.setattr(node._publication, 'arrived', lambda s: back.append(s) or s is snapshot)
    count = len(ros.diagnostics)
    node._hand_off(snapshot)
    expected = [s.name for s in monitor_statuses(snapshot, node.monitor.evaluator)]
    assert len(expected) == 2
    assert ros.spin_until(lambda: expected in [[s.name for s in array.status]
                                               for array in ros.diagnostics[count:]], 30.0)
    assert snapshot in back


LEVEL_NAMES = {0: 'OK', 1: 'WARN', 2: 'ERROR', 3: 'STALE'}


def test_only_the_inputs_and_safe_carry_qos_event_handlers(ros):
    node = ros.monitor
    # Each handler is in every wait of the executor (ros/node.py, InterferenceMonitor._output).
    handled = {entity.topic_name for entity in [*node.publishers, *node.subscriptions]
               if entity.event_handlers}
    prefix = f'/{node.get_name()}'
    assert handled == {'/pose', '/twist', f'{prefix}/check_path', f'{prefix}/safe',
                       '/parameter_events'}
