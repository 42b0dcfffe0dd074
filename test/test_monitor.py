"""The monitor's logic without ROS: pose checks, states, latching, staleness, statuses."""

import math

from hypothesis import given, settings, strategies as st
import numpy as np
import pytest
from robots import CLEAR_POSE, paper_robot

from wire_interference.analysis.crossing_path import crossing_path
from wire_interference.analysis.orientation_sets import orientation_margin
from wire_interference.analysis.robot import WireRobot
from wire_interference.analysis.states import Level
from wire_interference.geometry.rotation import euler_zxz_to_matrix, matrix_to_quaternion
from wire_interference.live.monitor import Monitor
from wire_interference.live.settings import MonitorSettings

ROBOT = paper_robot()
TILTED = euler_zxz_to_matrix(0, 45, 0)
PAIR = ROBOT.pairs.index((2, 3))
NAME, START, END = crossing_path(ROBOT, TILTED, 1.0)
ON_LINE = 0.5 * (START + END)


def feed(monitor, position, rotation=TILTED, now=10.0, frame='world', stamp=None):
    quaternion = matrix_to_quaternion(rotation) if np.shape(rotation) == (3, 3) else rotation
    return monitor.pose(frame, now if stamp is None else stamp, now, position, quaternion)


def levels_by_name(monitor, now):
    return {s.name: s.level for s in monitor.statuses(now)}


@pytest.fixture
def monitor():
    return Monitor(ROBOT, MonitorSettings(warning_distance=0.05, pose_timeout=0.5))


def test_the_demo_line_is_the_interference_line_of_wires_3_4():
    assert NAME == '3-4'


def test_a_clear_pose_is_ok_everywhere(monitor):
    update = feed(monitor, *CLEAR_POSE)
    assert not update.interference and update.min_margin > 0.05
    assert set(levels_by_name(monitor, 10.0).values()) == {Level.OK}


def test_the_summary_gives_the_orientation_margin_of_the_newest_pose(monitor):
    """Not a number before a pose, the pose's bound at a clear one, 0 at an interfering one."""
    assert dict(monitor.statuses(10.0)[-1].values)['orientation_margin'] == 'nan'
    update = feed(monitor, *CLEAR_POSE)
    margin = float(dict(monitor.statuses(10.0)[-1].values)['orientation_margin'])
    assert margin > 0.0
    assert margin == pytest.approx(orientation_margin(update.report), rel=1e-8)
    feed(monitor, ON_LINE, now=10.1)
    assert dict(monitor.statuses(10.1)[-1].values)['orientation_margin'] == '0'


def test_a_pose_on_an_interference_line_is_an_error_for_exactly_that_pair(monitor):
    update = feed(monitor, ON_LINE)
    assert update.interference
    levels = levels_by_name(monitor, 10.0)
    errors = {name for name, level in levels.items() if level == Level.ERROR}
    assert errors == {'wire_interference: wires 3-4', 'wire_interference: summary'}
    status = next(s for s in monitor.statuses(10.0) if s.name.endswith('wires 3-4'))
    assert status.message == 'interfering' and dict(status.values)['state'] == 'interfering'


def test_a_pose_near_a_line_warns_with_its_margin(monitor):
    near = START + 0.3 * (END - START)
    update = feed(monitor, near)
    distance = update.report.pair_distances[PAIR]
    assert 0.0 < distance < 0.05 and not update.interference
    status = next(s for s in monitor.statuses(10.0) if s.name.endswith('wires 3-4'))
    assert status.level == Level.WARN
    assert status.message == f'warning: {distance:.4g} from interference'
    assert float(dict(status.values)['distance']) == pytest.approx(distance)


def test_a_jump_across_a_line_latches_crossed_until_reset(monitor):
    feed(monitor, START + 0.45 * (END - START), now=10.0)
    update = feed(monitor, START + 0.55 * (END - START), now=10.01)
    assert update.newly_crossed == (PAIR,) and update.interference
    assert update.report.pair_distances[PAIR] > 0.0, 'no sample shows the contact'
    later = feed(monitor, END, now=10.02)
    assert later.interference and later.newly_crossed == ()
    status = next(s for s in monitor.statuses(10.02) if s.name.endswith('wires 3-4'))
    assert status.level == Level.ERROR and status.message.startswith('crossed')
    assert monitor.reset() == 1
    assert not monitor.last.interference
    assert levels_by_name(monitor, 10.02)['wire_interference: wires 3-4'] != Level.ERROR


def test_a_jump_after_a_gap_longer_than_the_timeout_is_not_a_crossing(monitor):
    feed(monitor, START + 0.45 * (END - START), now=10.0)
    update = feed(monitor, START + 0.55 * (END - START), now=11.0)
    assert update.newly_crossed == () and not monitor.crossed.any()


@pytest.mark.parametrize('kwargs, reason', [
    ({'frame': 'map'}, "frame: pose in 'map', expected 'world'"),
    ({'position': [math.nan, 0.0, 0.0]}, 'position: non-finite coordinate'),
    ({'position': [0.0, 0.0, 1e200]},
     "position: [0.0, 0.0, 1e+200] is 1e+200 from the anchors' centre: no wire reaches"),
    ({'stamp': math.nan}, 'stamp: nan is not finite'),
    ({'rotation': [0.0, 0.0, 0.0, 0.0]}, 'orientation: zero quaternion'),
    ({'rotation': [0.0, 0.0, 0.0, 2.0]}, 'orientation: norm 2 differs from 1'),
    ({'rotation': [0.0, math.inf, 0.0, 1.0]}, 'orientation: non-finite component'),
    ({'stamp': 0.0}, 'stamp: zero stamp'),
    ({'stamp': 5.0}, 'stamp: +5 s from the clock (more than max_stamp_skew 1 s)'),
    ({'stamp': 12.0}, 'stamp: -2 s from the clock'),
])
def test_bad_poses_are_counted_with_their_reason_and_never_used(monitor, kwargs, reason):
    feed(monitor, *CLEAR_POSE)
    before = monitor.last
    arguments = {'position': np.zeros(3), 'rotation': TILTED, **kwargs}
    assert feed(monitor, **arguments) is None
    assert monitor.last is before
    assert monitor.counters.rejected == 1 and monitor.counters.last_rejection.startswith(reason)
    summary = dict(monitor.statuses(10.0)[-1].values)
    assert summary['poses_rejected'] == '1' and summary['last_rejection'].startswith(reason)


GARBAGE = st.sampled_from([0.0, -0.0, 1e-300, 1e300, -1e300, math.nan, math.inf, -math.inf]) \
    | st.floats(allow_nan=True, allow_infinity=True)


@st.composite
def poses(draw):
    """Draw a valid pose, then spoil none, one or two of its fields."""
    pose = {'frame': 'world', 'stamp': draw(st.floats(9.5, 10.5)),
            'position': draw(st.lists(st.floats(-2.0, 2.0), min_size=3, max_size=3))}
    q = draw(st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4).filter(
        lambda q: sum(x * x for x in q) > 0.1))
    scale = draw(st.sampled_from([st.floats(0.995, 1.005)] * 3 + [st.floats(0.9, 1.1),
                                                                  st.just(0.0)]).flatmap(
        lambda strategy: strategy))
    pose['quaternion'] = [scale * v / math.sqrt(sum(x * x for x in q)) for v in q]
    for field in draw(st.lists(st.sampled_from(['frame', 'stamp', 'position', 'quaternion']),
                               max_size=2)):
        if field == 'frame':
            pose['frame'] = draw(st.sampled_from(['map', '', 'world ', 'World']))
        elif field == 'stamp':
            pose['stamp'] = draw(GARBAGE | st.floats(0.0, 20.0) | st.just(math.nan))
        else:
            values = list(pose[field])
            values[draw(st.integers(0, len(values) - 1))] = draw(GARBAGE)
            pose[field] = values
    return pose


@settings(max_examples=300)
@given(poses())
def test_any_pose_is_either_used_whole_or_counted_as_rejected(pose):
    frame, stamp, position, quaternion = (pose[k] for k in ('frame', 'stamp', 'position',
                                                            'quaternion'))
    monitor = Monitor(ROBOT, MonitorSettings(warning_distance=0.05, pose_timeout=0.5))
    feed(monitor, *CLEAR_POSE)
    before = monitor.last
    update = monitor.pose(frame, stamp, 10.0, position, quaternion)
    norm = math.sqrt(sum(v * v for v in quaternion)) if all(map(math.isfinite, quaternion)) \
        else math.nan
    reach = 100.0 * (ROBOT.max_lengths.max() + ROBOT.scale)
    valid = (frame == 'world' and all(map(math.isfinite, position + [stamp])) and stamp != 0.0
             and abs(stamp - 10.0) <= 1.0 and abs(norm - 1.0) <= 0.01
             and math.dist(position, ROBOT.anchors.mean(axis=0)) <= reach)
    if valid:
        assert update is monitor.last and monitor.counters.rejected == 0
        assert np.all(np.isfinite(update.report.pair_distances))
        assert math.isfinite(update.min_margin)
    else:
        assert update is None and monitor.last is before
        assert monitor.counters.rejected == 1
        assert monitor.counters.last_rejection.split(':')[0] in (
            'frame', 'position', 'orientation', 'stamp')


def test_a_nearly_unit_quaternion_is_normalised(monitor):
    quaternion = np.array(matrix_to_quaternion(TILTED)) * 1.005
    update = feed(monitor, np.zeros(3), quaternion)
    np.testing.assert_allclose(update.rotation @ update.rotation.T, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(update.rotation, TILTED, atol=1e-12)
    exact = feed(monitor, np.zeros(3), matrix_to_quaternion(TILTED), now=10.1)
    np.testing.assert_allclose(update.report.lengths, exact.report.lengths, rtol=1e-12)


def test_statuses_go_stale_without_poses_and_come_back(monitor):
    assert set(levels_by_name(monitor, 0.0).values()) == {Level.STALE}
    feed(monitor, *CLEAR_POSE, now=10.0)
    assert set(levels_by_name(monitor, 10.4).values()) == {Level.OK}
    stale = monitor.statuses(10.6)
    assert {s.level for s in stale} == {Level.STALE} and monitor.levels(10.6) == (Level.STALE,)
    assert stale[0].message.startswith('stale: no pose accepted for 0.6')
    feed(monitor, *CLEAR_POSE, now=11.0)
    assert set(levels_by_name(monitor, 11.0).values()) == {Level.OK}


@pytest.mark.parametrize('position', [CLEAR_POSE[0], ON_LINE, START + 0.3 * (END - START)])
def test_levels_are_the_levels_of_the_statuses(monitor, position):
    feed(monitor, position, CLEAR_POSE[1] if position is CLEAR_POSE[0] else TILTED)
    assert monitor.levels(10.0) == tuple(s.level for s in monitor.statuses(10.0))


def test_status_names_and_values():
    monitor = Monitor(ROBOT, MonitorSettings())
    feed(monitor, *CLEAR_POSE)
    statuses = monitor.statuses(10.0)
    names = [s.name for s in statuses]
    assert names[:15] == [f'wire_interference: wires {ROBOT.pair_name(i, j)}'
                          for i, j in ROBOT.pairs]
    assert names[15:21] == [f'wire_interference: wire {w} bodies' for w in ROBOT.wire_names]
    assert names[21:] == ['wire_interference: wire lengths', 'wire_interference: summary']
    assert [k for k, _ in statuses[0].values] == ['state', 'distance', 'translational_margin',
                                                  'kind', 'crossed']
    assert [k for k, _ in statuses[15].values] == ['end_effector.state', 'end_effector.margin']
    assert [k for k, _ in statuses[21].values][:3] == ['1.length', '1.margin', '1.state']
    assert dict(statuses[-1].values)['poses_accepted'] == '1'


def test_a_robot_without_bodies_has_no_body_statuses():
    bare = WireRobot(ROBOT.anchors, ROBOT.attachments, 1.0, 5.0)
    monitor = Monitor(bare, MonitorSettings())
    feed(monitor, *CLEAR_POSE)
    assert len(monitor.statuses(10.0)) == 15 + 2


def test_replace_keeps_latched_crossings_and_counters(monitor):
    feed(monitor, START + 0.45 * (END - START), now=10.0)
    feed(monitor, START + 0.55 * (END - START), now=10.01)
    monitor.reject('frame: test')
    successor = monitor.replace(ROBOT, MonitorSettings(warning_distance=0.01))
    assert successor.crossed[PAIR] and successor.counters.rejected == 1
    fewer = WireRobot(ROBOT.anchors[:5], ROBOT.attachments[:5], 1.0, 5.0)
    assert not monitor.replace(fewer, MonitorSettings()).crossed.any()


def test_callback_errors_keep_the_summary_at_error_until_reset(monitor):
    feed(monitor, *CLEAR_POSE)
    for where, error in (('pose', ValueError('boom 1')), ('pose', KeyError('k')),
                         ('markers', ValueError('boom')), ('pose', ValueError('boom 3'))):
        monitor.record_error(where, error)
    summary = monitor.statuses(10.0)[-1]
    assert summary.level == Level.ERROR
    assert summary.message == 'internal error: pose: ValueError: boom 3'
    assert dict(summary.values)['callback_errors'] == '4'
    monitor.reset()
    assert monitor.statuses(10.0)[-1].level == Level.OK


def test_safe_only_for_a_fresh_accepted_pose_with_nothing_latched(monitor):
    assert not monitor.safe(10.0), 'no pose yet'
    feed(monitor, *CLEAR_POSE, now=10.0)
    assert monitor.safe(10.0) and monitor.safe(10.5) and not monitor.safe(10.51), 'stale'
    feed(monitor, [math.nan, 0.0, 0.0], now=10.1)
    assert not monitor.safe(10.1), 'the newest pose was refused'
    feed(monitor, *CLEAR_POSE, now=10.2)
    assert monitor.safe(10.2)
    feed(monitor, ON_LINE, now=10.3)
    assert not monitor.safe(10.3), 'interfering'
    feed(monitor, *CLEAR_POSE, now=10.4)
    monitor.record_error('pose', RuntimeError('test'))
    assert not monitor.safe(10.4), 'a callback error is latched'
    monitor.reset()
    assert monitor.safe(10.4)
    feed(monitor, START + 0.05 * (END - START), now=11.0)
    feed(monitor, END + 0.05 * (END - START), now=11.01)
    assert monitor.crossed[PAIR] and not monitor.safe(11.01), 'a crossing is latched'
    feed(monitor, END + 0.05 * (END - START), now=11.02)
    assert not monitor.safe(11.02)
    monitor.reset()
    assert monitor.safe(11.02)


def test_statuses_are_named_for_the_monitor():
    named = Monitor(ROBOT, MonitorSettings(), 'left/wire_interference')
    feed(named, *CLEAR_POSE)
    assert {s.name.split(': ')[0] for s in named.statuses(10.0)} == {'left/wire_interference'}
    assert named.replace(ROBOT, MonitorSettings()).prefix == 'left/wire_interference: '
