"""
Wires that share their attachment point: a point mass, and two wires tied at one point.

Such wires always meet at B; the margin model measures them by the smaller distance from one
wire's anchor to the other wire (``analysis.margins``), 0 exactly where B is in line with the
two anchors beyond one of them. The per-pose figures of such pairs are checked against the
references with the other pairs' (``test_kernels``, ``test_evaluation``, ``test_margins``,
``test_path_check`` draw robots with shared attachments); here are the robot, the point-mass
parameter file, and the analyses on it against oracles written here.
"""

import dataclasses
import itertools

from brute_force import wire_distance
import numpy as np
import pytest
from robots import CONFIG, paper_robot

from wire_interference.analysis.evaluation import PoseEvaluator
from wire_interference.analysis.margins import PAIR_CONTACT
from wire_interference.analysis.parameter_file import load_robot
from wire_interference.analysis.path_check import check_path
from wire_interference.analysis.robot import WireRobot
from wire_interference.analysis.states import TensionState
from wire_interference.analysis.workspace import analyse_workspace
from wire_interference.cli.main import main
from wire_interference.errors import InputError
from wire_interference.live.monitor import Monitor
from wire_interference.tensions.statics import make_statics

POINT_MASS_FILE = CONFIG / 'point_mass_8wire.yaml'
POINT_MASS = load_robot(POINT_MASS_FILE)
#: The same wires, long enough (8 m) to reach the rays beyond the frame's corners.
REACHING = WireRobot(POINT_MASS.anchors, POINT_MASS.attachments, 0.1, 8.0,
                     statics=POINT_MASS.statics)
IDENTITY = np.array([0.0, 0.0, 0.0, 1.0])


def rays(robot):
    """Yield (pair index, A_i, A_j): B in line with the anchors beyond A_j touches them."""
    for k, (i, j) in enumerate(robot.pairs):
        yield k, robot.anchors[i], robot.anchors[j]
        yield k, robot.anchors[j], robot.anchors[i]


def proved_free(analysis, point):
    """Return whether a known piece of a WorkspaceAnalysis (one proved free) holds ``point``."""
    leaf = analysis.leaf_at(point)
    if leaf is None:
        return False
    pieces = analysis.pieces
    first = pieces['first'][leaf]
    return any(pieces['known'][row] and (pieces['side'][row] == 0 or pieces['plane'][row][:3]
                                         @ point + pieces['plane'][row][3] > 0.0)
               for row in range(first, first + pieces['count'][leaf]))


def test_coincident_attachments_are_one_point_and_make_a_shared_pair():
    robot = paper_robot(bodies=False)
    attachments = robot.attachments.copy()
    attachments[5] = attachments[0] + 1e-12  # within the tolerance: taken as B_1
    tied = WireRobot(robot.anchors, attachments, robot.min_lengths, robot.max_lengths)
    assert np.array_equal(tied.attachments[5], tied.attachments[0])
    shared = PoseEvaluator(tied).items.shared
    assert np.flatnonzero(shared).tolist() == [tied.pairs.index((0, 5))]
    assert not PoseEvaluator(robot).items.shared.any()


def test_the_point_mass_file_has_every_pair_shared_and_three_degrees_of_freedom():
    evaluator = PoseEvaluator(POINT_MASS)
    assert POINT_MASS.wire_count == 8 and evaluator.items.shared.all()
    assert evaluator.tensions.dof == 3
    report = evaluator.evaluate(np.array([0.0, 0.0, 1.5]), np.eye(3))
    assert not report.interfering and report.length_margins.min() > 0.0


@pytest.mark.parametrize('changes, parameter', [
    ({'centre_of_mass': [0.0, 0.0, 0.1]}, 'centre_of_mass'),
    ({'box': [10.0, 10.0, 10.0, 0.0, 1.0, 0.0]}, 'external_wrench_box'),
    ({'vertices': [0.0, 0.0, -5.0, 2.0, 0.0, 0.0]}, 'external_wrench_vertices'),
])
def test_a_point_mass_refuses_moments_by_name(changes, parameter):
    """Its wires take no moment: a moment it would be asked to hold is refused, not dropped."""
    statics = make_statics(8, 5.0, (10.0, 500.0), **changes)
    with pytest.raises(InputError) as raised:
        WireRobot(POINT_MASS.anchors, POINT_MASS.attachments, 0.1, 6.0, statics=statics)
    assert raised.value.parameter == parameter and 'point mass' in str(raised.value)
    box = {'box': [10.0, 10.0, 10.0, 0.0, 0.0, 0.0]}  # forces alone it takes
    WireRobot(POINT_MASS.anchors, POINT_MASS.attachments, 0.1, 6.0,
              statics=make_statics(8, 5.0, (10.0, 500.0), **box))


@pytest.mark.parametrize('fraction', [0.0, 0.3, 1.0])
def test_a_shared_pair_touches_beyond_an_anchor_and_only_there(fraction):
    """Beyond A_j its wire lies along the other; between the anchors they point apart."""
    evaluator = PoseEvaluator(REACHING)
    contact = PAIR_CONTACT * REACHING.scale
    for k, near, far in rays(REACHING):
        beyond = far + (0.05 + fraction) * (far - near) / np.linalg.norm(far - near)
        report = evaluator.evaluate(beyond, np.eye(3))
        assert report.pair_interfering[k] and report.pair_distances[k] <= contact
        between = near + (0.1 + 0.8 * fraction) * (far - near)
        report = evaluator.evaluate(between, np.eye(3))
        assert not report.pair_interfering[k]
        assert report.pair_distances[k] == pytest.approx(
            min(np.linalg.norm(between - near), np.linalg.norm(between - far)))


def test_the_check_command_holds_the_point_mass_and_names_the_pair_beyond_a_corner(capsys):
    arguments = ['check', '--params-file', str(POINT_MASS_FILE), '--euler', '0', '0', '0']
    assert main(arguments + ['--pose', '0', '0', '1.5']) == 0
    text = capsys.readouterr().out
    assert 'no interference' in text and 'tensions: held' in text
    assert main(arguments + ['--pose', '3', '3', '3']) == 1  # beyond A_7 from A_5
    lines = [line.split() for line in capsys.readouterr().out.splitlines()]
    assert [line[0] for line in lines if line[-1:] == ['interfering']] == ['5-7']


def test_the_monitor_holds_the_point_mass_and_reports_the_pair_beyond_a_corner():
    monitor = Monitor(REACHING)
    update = monitor.pose('world', 1.0, 1.0, np.array([0.0, 0.0, 1.5]), IDENTITY)
    assert not update.interference and update.tension_state == TensionState.HELD
    update = monitor.pose('world', 1.1, 1.1, np.array([3.0, 3.0, 3.0]), IDENTITY)
    pair = REACHING.pairs.index((4, 6))
    assert update.interference and update.report.pair_interfering.tolist() == [
        k == pair for k in range(len(REACHING.pairs))]


def test_a_path_through_a_ray_is_not_valid_and_one_inside_the_frame_is():
    start, end = np.array([2.5, 1.5, 3.0]), np.array([2.5, 2.3, 3.0])  # across 7-8's ray
    report = check_path(REACHING, np.array([start, end]), np.array([IDENTITY, IDENTITY]))
    assert not report.valid
    assert {v.wires for v in report.violations if v.subject == 'pair'} == {(6, 7)}
    inside = np.array([[-1.5, -1.0, 0.5], [1.0, 1.5, 2.5], [1.5, -1.5, 1.0]])
    report = check_path(REACHING, inside, np.array([IDENTITY] * 3))
    assert report.valid and report.certified


def test_the_workspace_proves_free_what_the_lengths_allow_and_no_point_on_a_ray():
    """
    The free volume and the free pieces against two oracles of their own.

    Sampled positions within every length limit (the rays have no volume) bound the free
    volume; the rays themselves, where the shared pairs touch, must lie in no free piece.
    """
    geometry = dataclasses.replace(REACHING, statics=None)  # the wires alone, no tensions
    analysis = analyse_workspace(geometry, np.eye(3), resolution=REACHING.scale / 48)
    lower, upper = np.array(analysis.box[:3]), np.array(analysis.box[3:])
    rng = np.random.default_rng(7)
    samples = rng.uniform(lower, upper, size=(20000, 3))
    lengths = np.linalg.norm(samples[:, None, :] - REACHING.anchors[None], axis=2)
    within = ((lengths >= REACHING.min_lengths) & (lengths <= REACHING.max_lengths)).all(axis=1)
    share, spread = within.mean(), 3.0 * within.std() / np.sqrt(len(within))
    box = float(np.prod(upper - lower))
    volumes = analysis.volumes
    assert volumes['free'] >= 0.97 * (share - spread) * box
    assert volumes['free_upper'] >= (share - spread) * box
    touched = 0
    for k, near, far in rays(REACHING):
        direction = (far - near) / np.linalg.norm(far - near)
        for step in np.linspace(0.01, 3.0, 40):
            point = far + step * direction
            if not np.all(np.abs(point - (lower + upper) / 2) < (upper - lower) / 2):
                continue
            i, j = REACHING.pairs[k]
            assert wire_distance(REACHING, np.eye(3), point, i, j) <= 1e-9
            reach = np.linalg.norm(point - REACHING.anchors, axis=1)
            touched += bool(np.all((reach >= 0.1) & (reach <= 8.0)))
            assert not proved_free(analysis, point), (point, k)
    assert touched > 100  # the rays do cross the workspace
    free = [p for p in samples[:2000] if proved_free(analysis, p)]
    assert len(free) > 500
    for point in free:
        assert all(wire_distance(REACHING, np.eye(3), point, i, j) > 0.0
                   for i, j in itertools.combinations(range(8), 2))
