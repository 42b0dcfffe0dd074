"""
The 3-D workspace's tensions: each box proved held, proved not held, or neither.

The oracle is HiGHS (``test_tensions.available``) on W built from its definition, for every
vertex of the required set (``test_tensions.required_wrenches``): a box proved held is held
at every point sampled in it, one proved not held at none. On CoGiRo the certified volumes
are compared with an estimate of the truth from positions sampled at random, each decided
by the same oracle: the proved free volume is most of the held one, and the bounds hold it.
"""

import json

from hypothesis import event, given, settings, strategies as st
import numpy as np
import pytest
from robots import CONFIG
from test_tensions import available, boxed_robots, loaded_robots, required_wrenches, wrenches

from wire_interference.analysis.parameter_file import load_robot
from wire_interference.analysis.workspace import (analyse_workspace, TENSIONS_UNPROVED,
                                                  WorkspaceLeaf)
from wire_interference.cli.main import main
from wire_interference.tensions.capacity import (CapacityEvaluator, HELD, NOT_HELD,
                                                 output_size, tensions_on_box)

COGIRO_FILE = CONFIG / 'cogiro.yaml'
COGIRO = load_robot(COGIRO_FILE)
#: CoGiRo's box of positions (its file's comment): x in [-7, 7], y in [-5, 5], z in [0, 5].
FRAME = (-7.0, -5.0, 0.0, 7.0, 5.0, 5.0)


def held(anchors, attachments, statics, position, rotation):
    """Return whether every required wrench is available at C = ``position`` (HiGHS)."""
    d = 6
    matrix = wrenches(anchors, attachments, np.asarray(position, dtype=float), rotation,
                      statics.moment_length)
    return all(available(matrix, wrench, statics.min_tensions, statics.max_tensions)
               is not None for wrench in required_wrenches(statics, rotation, d))


def robot_held(robot, position):
    """Return whether the wires hold the platform of ``robot`` at C, R = I (HiGHS)."""
    return held(robot.anchors, robot.attachments, robot.statics, position, np.eye(3))


@settings(deadline=None)
@given(st.one_of(loaded_robots(), boxed_robots()), st.floats(0.002, 0.4),
       st.tuples(*[st.floats(0.2, 1.0)] * 3), st.integers(0, 2 ** 32 - 1))
def test_a_box_proof_is_never_contradicted_by_a_point_of_the_box(case, size, shape, seed):
    anchors, attachments, position, rotation, statics = case
    evaluator = CapacityEvaluator(anchors, attachments, statics, 6.0)
    half = size * np.array(shape)
    verdict = tensions_on_box(evaluator.floats, evaluator.ints, 0, position, half, rotation,
                              np.zeros(output_size(len(anchors))))
    event(f'verdict {verdict}')
    if verdict not in (HELD, NOT_HELD):
        return
    rng = np.random.default_rng(seed)
    corners = np.array([[(c >> axis) & 1 for axis in range(3)] for c in range(8)]) * 2.0 - 1.0
    for offset in np.vstack([corners, rng.uniform(-1.0, 1.0, size=(4, 3))]):
        assert held(anchors, attachments, statics, position + offset * half, rotation) == (
            verdict == HELD), offset


@settings(deadline=None)
@given(st.tuples(*[st.floats(-2.5, 2.5)] * 2), st.floats(0.2, 2.8), st.floats(0.01, 0.5))
def test_a_point_mass_box_proof_is_never_contradicted(xy, z, size):
    """The 8-wire point mass (3 degrees of freedom): forces only, HiGHS at the corners."""
    robot = load_robot(CONFIG / 'point_mass_8wire.yaml')
    evaluator = CapacityEvaluator.of_robot(robot)
    centre, half = np.array([*xy, z]), np.full(3, size)
    verdict = tensions_on_box(evaluator.floats, evaluator.ints, 0, centre, half, np.eye(3),
                              np.zeros(output_size(8)))
    event(f'verdict {verdict}')
    if verdict not in (HELD, NOT_HELD):
        return
    statics = robot.statics
    weight = -statics.mass * np.asarray(statics.gravity)
    for c in range(8):
        corner = centre + half * (2.0 * np.array([(c >> a) & 1 for a in range(3)]) - 1.0)
        matrix = wrenches(robot.anchors, robot.attachments, corner, np.eye(3), 1.0, True)
        found = available(matrix, weight, statics.min_tensions, statics.max_tensions)
        assert (found is not None) == (verdict == HELD), corner


def test_a_box_well_inside_or_well_outside_cogiro_is_proved():
    """Usefulness: where the truth is far from the limit, a box of 0.2 m is decided."""
    evaluator = CapacityEvaluator.of_robot(COGIRO)
    out = np.zeros(output_size(8))
    half = np.full(3, 0.1)
    assert tensions_on_box(evaluator.floats, evaluator.ints, 0, np.array([0.0, 0.0, 2.5]),
                           half, np.eye(3), out) == HELD
    assert tensions_on_box(evaluator.floats, evaluator.ints, 0, np.array([0.0, 0.0, 5.3]),
                           half, np.eye(3), out) == NOT_HELD  # at the anchors' height


@pytest.fixture(scope='module')
def cogiro_workspace():
    return analyse_workspace(COGIRO, np.eye(3), box=FRAME, resolution=0.3)


@pytest.fixture(scope='module')
def cogiro_samples():
    """Positions of CoGiRo's box at random and whether its wires hold it at each (HiGHS)."""
    rng = np.random.default_rng(11)
    points = rng.uniform(FRAME[:3], FRAME[3:], size=(1500, 3))
    return points, np.array([robot_held(COGIRO, point) for point in points])


def assert_bounds_the_estimate(analysis, samples, share_proved):
    """
    Assert the certified volumes of ``analysis`` against the sampled estimate.

    The free volume is at least ``share_proved`` of the estimate: CoGiRo's wires cross, but
    its box holds almost no wall, so that nearly every held position is free. The upper
    bound is at least the estimate's lower confidence limit (3 sigma), and what is proved
    not held at most the not-held estimate's upper one.
    """
    points, truth = samples
    volumes = analysis.volumes
    box = float(np.prod(np.subtract(FRAME[3:], FRAME[:3])))
    share = truth.mean()
    sigma = 3.0 * np.sqrt(share * (1.0 - share) / len(truth))
    assert volumes['free'] >= share_proved * share * box, (volumes, share)
    assert volumes['free_upper'] >= (share - sigma) * box
    assert volumes['tensions'] <= (1.0 - share + sigma) * box
    assert volumes['free'] + volumes['tensions'] + volumes['undecided'] == pytest.approx(box)


def test_cogiros_certified_volumes_at_a_coarse_resolution(cogiro_workspace, cogiro_samples):
    """At 0.3 m (boxes of 0.22 m, 2.5 s) 79 % of the estimate is proved free, here."""
    assert_bounds_the_estimate(cogiro_workspace, cogiro_samples, 0.75)


@pytest.mark.slow
def test_cogiros_certified_volumes_at_the_default_resolution(cogiro_samples):
    """At the default resolution (boxes of 0.055 m, a minute here) it is 94 %."""
    analysis = analyse_workspace(COGIRO, np.eye(3), box=FRAME)
    assert_bounds_the_estimate(analysis, cogiro_samples, 0.9)


def test_cogiros_proved_leaves_agree_with_the_oracle_at_sampled_points(
        cogiro_workspace, cogiro_samples):
    points, truth = cogiro_samples
    leaves = cogiro_workspace.leaves
    places = set()
    for point, is_held in zip(points, truth):
        leaf = cogiro_workspace.leaf_at(point)
        places.add(cogiro_workspace.place(point))
        if leaves['class'][leaf] == WorkspaceLeaf.TENSIONS:
            assert not is_held, point
            assert cogiro_workspace.proved_not_free(point)
            assert cogiro_workspace.place(point) == 'where the wires cannot hold the platform'
        elif cogiro_workspace.locate(point) is not None:
            assert is_held, point
        elif not leaves['held'][leaf]:
            assert cogiro_workspace.place(point) == TENSIONS_UNPROVED
    assert {'cell 0', TENSIONS_UNPROVED, 'where the wires cannot hold the platform'} <= places
    free = [cogiro_workspace.locate(point) is not None for point in points]
    assert sum(free) > 0.5 * len(points)


def test_a_payload_changes_what_is_held_and_the_check_and_workspace_name_it(tmp_path, capsys):
    """With 300 kg more, CoGiRo's box is held in other places; the summary says how much."""
    arguments = ['workspace', '--params-file', str(COGIRO_FILE), '--euler', '0', '0', '0',
                 '--box', *map(str, FRAME), '--resolution', '0.6']
    documents = []
    for extra in ([], ['--payload', '300']):
        path = tmp_path / f'workspace{len(documents)}.json'
        assert main(arguments + extra + ['--json', str(path)]) == 0
        assert 'tensions: the wires cannot hold the platform on ' in capsys.readouterr().out
        documents.append(json.loads(path.read_text()))
    empty, loaded = (document['volumes'] for document in documents)
    assert empty['tensions'] > 0.0 and loaded['free'] > 0.0 and empty != loaded
    assert documents[0]['leaf_counts']['tensions'] > 0
    assert main(['check', '--params-file', str(COGIRO_FILE), '--pose', '0', '0', '2',
                 '--euler', '0', '0', '0', '--payload', '300']) == 0
    assert 'tensions: held' in capsys.readouterr().out


@pytest.mark.parametrize('extra, message', [
    (['--payload', '-1'], '--payload: -1 kg is not a finite mass >= 0'),
])
def test_a_bad_payload_exits_2_with_the_reason(capsys, extra, message):
    with pytest.raises(SystemExit) as stop:
        main(['check', '--params-file', str(COGIRO_FILE), '--pose', '0', '0', '2',
              '--euler', '0', '0', '0', *extra])
    assert stop.value.code == 2 and message in capsys.readouterr().err


def test_a_payload_needs_the_tension_analysis(capsys):
    with pytest.raises(SystemExit) as stop:
        main(['check', '--params-file', str(CONFIG / 'merlet2004_6wire.yaml'), '--pose', '0',
              '0', '0', '--euler', '0', '0', '0', '--payload', '10'])
    assert stop.value.code == 2
    assert '--payload: the robot has no tension analysis' in capsys.readouterr().err
