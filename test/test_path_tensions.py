"""
The path check's tensions: a motion through a pose the wires cannot hold is not valid.

A motion free of interference that passes such a pose is reported where it begins. The
oracle is HiGHS (scipy's linprog) on the structure matrix built here from its definition
(``test_tensions.wrenches``), at poses sampled along the straight motions at a fixed
orientation: the check's proof is never contradicted by a sample, and where it says
``not_held`` begins, the samples there are not held and those well before it are.
"""

from hypothesis import assume, event, given, strategies as st
import numpy as np
import pytest
from robots import CONFIG
from test_tensions import available, boxed_robots, wrenches

from wire_interference.analysis.parameter_file import load_robot
from wire_interference.analysis.path_check import check_path, describe, ViolationKind
from wire_interference.analysis.robot import WireRobot

COGIRO = load_robot(CONFIG / 'cogiro.yaml')
IDENTITY = np.array([0.0, 0.0, 0.0, 1.0])


def held(robot, position):
    """Return whether the wires hold the platform against gravity at C, R = I (HiGHS)."""
    statics = robot.statics
    matrix = wrenches(robot.anchors, robot.attachments, np.asarray(position), np.eye(3),
                      statics.moment_length)
    weight = statics.mass * np.asarray(statics.gravity)
    nominal = -np.concatenate([weight, np.cross(statics.centre_of_mass, weight)
                               / statics.moment_length])
    return available(matrix, nominal, statics.min_tensions, statics.max_tensions) is not None


def not_held(report):
    """Return the report's not_held violations."""
    return [v for v in report.violations if v.kind == ViolationKind.NOT_HELD]


def test_a_path_free_of_interference_into_a_corner_is_not_valid_where_it_stops_holding():
    positions = np.array([[0.0, 0.0, 2.0], [3.0, 2.0, 1.5], [6.0, 4.0, 0.5]])
    report = check_path(COGIRO, positions, np.tile(IDENTITY, (3, 1)))
    assert report.certified and not report.valid
    (violation,) = report.violations
    assert violation.kind == ViolationKind.NOT_HELD and violation.subject == 'tensions'
    assert violation.segment == 1 and violation.value < 0.0
    assert describe(COGIRO, violation).startswith('not_held of the tensions, segment 1 at')
    start, end = positions[1], positions[2]
    resolution = 1e-3
    assert (violation.fraction - violation.clear_until) * np.linalg.norm(end - start) <= (
        resolution + 1e-12)
    for fraction in np.linspace(0.0, violation.clear_until - 0.01, 40):
        assert held(COGIRO, start + fraction * (end - start)), fraction
    for fraction in np.linspace(violation.fraction + 0.01, 1.0, 20):
        assert not held(COGIRO, start + fraction * (end - start)), fraction
    # The first segment alone is proved held all along.
    first = check_path(COGIRO, positions[:2], np.tile(IDENTITY, (2, 1)))
    assert first.valid and first.certified


@given(boxed_robots(), st.tuples(*[st.floats(-0.5, 0.5)] * 3))
def test_a_motion_proved_held_is_held_at_every_sample(case, move):
    anchors, attachments, position, _, statics = case
    robot = WireRobot(anchors, attachments, 0.1, 20.0, statics=statics)
    start = position
    end = position + np.asarray(move)
    report = check_path(robot, np.array([start, end]), np.tile(IDENTITY, (2, 1)))
    assume(report.certified)
    violations = not_held(report)
    event(f'not held somewhere: {bool(violations)}')
    samples = np.linspace(0.0, 1.0, 25)
    if not violations:
        assert all(held(robot, start + s * (end - start)) for s in samples)
        return
    first = violations[0]
    # Where it begins is not held (beyond the linear program's tolerance); well before it
    # (the resolution is 1 mm of motion) the platform is held.
    length = np.linalg.norm(end - start)
    if first.value < -1e-6 * statics.max_tensions.max():
        assert not held(robot, start + first.fraction * (end - start))
    if first.clear_until is not None:
        for s in samples[samples < first.clear_until - 0.01 / max(length, 1e-9)]:
            assert held(robot, start + s * (end - start)), s


def test_the_tensions_do_not_enter_the_geometric_smallest_margin():
    positions = np.array([[0.0, 0.0, 2.0], [3.0, 2.0, 1.5]])
    with_tensions = check_path(COGIRO, positions, np.tile(IDENTITY, (2, 1)))
    robot = WireRobot(COGIRO.anchors, COGIRO.attachments, COGIRO.min_lengths,
                      COGIRO.max_lengths, COGIRO.wire_names)
    without = check_path(robot, positions, np.tile(IDENTITY, (2, 1)))
    assert with_tensions.valid and without.valid
    assert with_tensions.min_margin == pytest.approx(without.min_margin, abs=1e-9)
    assert with_tensions.pieces >= without.pieces
