"""The certified 3-D workspace (analysis.workspace) against per-pose brute force."""

import numpy as np
import pytest
from robots import paper_robot

from wire_interference.analysis.evaluation import PoseEvaluator
from wire_interference.analysis.octree import leaves_of
from wire_interference.analysis.path_check import check_path
from wire_interference.analysis.section import analyse_section
from wire_interference.analysis.workspace import analyse_workspace, WorkspaceLeaf as Leaf
from wire_interference.bodies.interference import body_interference
from wire_interference.errors import InputError
from wire_interference.geometry.rotation import euler_zxz_to_matrix, matrix_to_quaternion

#: Coarse enough for the tests to be quick; the proofs do not depend on it.
RESOLUTION = 0.2
#: Fig. 1's orientation, wires only, and the demo's with the plate.
CASES = {'wires at Fig. 1': (False, (70.0, 30.0, 0.0)), 'plate': (True, (20.0, 30.0, 0.0))}


@pytest.fixture(scope='module', params=sorted(CASES))
def case(request):
    bodies, angles = CASES[request.param]
    robot = paper_robot(bodies)
    rotation = euler_zxz_to_matrix(*angles)
    return robot, rotation, analyse_workspace(robot, rotation, resolution=RESOLUTION)


def random_points(analysis, count, seed):
    lower, upper = np.array(analysis.box[:3]), np.array(analysis.box[3:])
    return lower + np.random.default_rng(seed).random((count, 3)) * (upper - lower)


def test_every_proved_class_holds_at_random_points(case):
    """
    Points in free, out and body boxes are so under the per-pose evaluation (10^5).

    A length border, and a limit-split leaf, is proved free of every body region (its
    lengths are left open); a limit- or region-split leaf is free on its plane's known side.
    """
    robot, rotation, analysis = case
    points = random_points(analysis, 100_000, 1)
    leaves = leaves_of(analysis.leaves, points)
    classes = analysis.leaves['class'][leaves]
    planes = analysis.leaves['plane'][leaves]
    known_side = np.einsum('ij,ij->i', planes[:, :3], points) + planes[:, 3] > 0.0
    free_where_known = (Leaf.LIMIT_SPLIT, Leaf.REGION_SPLIT)
    evaluator = PoseEvaluator(robot)
    wrong = []
    for point, code, known in zip(points, classes, known_side):
        if code not in (Leaf.FREE, Leaf.SPLIT, Leaf.OUT, Leaf.BODY, Leaf.LENGTH_BORDER,
                        *free_where_known):
            continue
        report = evaluator.evaluate(point, rotation)
        within = bool(np.all(report.length_margins >= 0.0))
        in_body = bool(np.any(report.body_interfering))
        if (code in (Leaf.FREE, Leaf.SPLIT) and not (within and not in_body)) or (
                code == Leaf.OUT and within) or (
                code == Leaf.BODY and not (within and in_body)) or (
                code in (Leaf.LENGTH_BORDER, Leaf.LIMIT_SPLIT) and in_body) or (
                code in free_where_known and known and not (within and not in_body)):
            wrong.append((point, code))
    assert not wrong, wrong[:5]
    on_known_side = np.isin(classes, free_where_known) & known_side
    assert np.count_nonzero(np.isin(classes, (Leaf.FREE, Leaf.SPLIT)) | on_known_side) > 1000
    assert np.count_nonzero(on_known_side) > 10, 'no point on the known side of a plane'


def test_the_volume_bounds_bracket_a_monte_carlo_estimate(case):
    """10^6 points: the free share of the box lies within the bounds (4 sigma)."""
    robot, rotation, analysis = case
    points = random_points(analysis, 1_000_000, 2)
    centres = robot.anchors - robot.attachments @ rotation.T
    lengths = np.linalg.norm(points[:, None, :] - centres[None], axis=2)
    within = np.all((lengths >= robot.min_lengths) & (lengths <= robot.max_lengths), axis=1)
    volumes, box = analysis.volumes, analysis.volumes['box']
    share, sigma = within.mean(), np.sqrt(within.mean() * (1 - within.mean()) / len(points))
    assert volumes['length_feasible'] / box - 4 * sigma <= share
    assert share <= volumes['length_feasible_upper'] / box + 4 * sigma
    if robot.platform is None:
        assert volumes['body'] == 0.0 and volumes['free'] == volumes['length_feasible']
        return
    # The plate's regions (§4, the per-pose test): the body and free volumes too.
    queries = (robot.anchors[None] - points[:, None, :]) @ rotation
    in_body = body_interference(robot.platform, robot.attachments).evaluate(queries)[0].any(
        axis=1)
    for name, share, low, high in (
            ('body', within & in_body, volumes['body'], volumes['body'] + volumes['undecided']),
            ('free', within & ~in_body, volumes['free'], volumes['free_upper'])):
        sigma = np.sqrt(share.mean() * (1 - share.mean()) / len(points))
        assert low / box - 4 * sigma <= share.mean() <= high / box + 4 * sigma, (
            name, share.mean() * box, volumes)


def test_two_points_of_one_cell_are_joined_by_a_certified_path(case):
    robot, rotation, analysis = case
    quaternion = matrix_to_quaternion(rotation)
    rng = np.random.default_rng(3)
    cell = analysis.cells[0]
    for _ in range(8):
        start, end = (analysis.pieces['vias'][rng.integers(len(analysis.pieces['vias']))]
                      for _ in range(2))
        start, end = np.asarray(cell.point), np.asarray(end)
        if analysis.locate(end) != 0:
            continue
        path = analysis.witness_path(start, end)
        report = check_path(robot, path, np.tile(quaternion, (len(path), 1)), resolution=1e-6)
        assert report.valid, report.violations[:2]


def test_a_z_section_s_cells_each_lie_in_one_3d_cell(case):
    robot, rotation, analysis = case
    for z in (-0.9, 0.0, 0.6):
        section = analyse_section(robot, rotation, z)
        for cell in section.cells:
            ring = np.array(cell.polygon.exterior.coords)
            inside = [cell.polygon.representative_point().coords[0]]
            inside += [0.5 * (np.array(inside[0]) + corner) for corner in ring[:-1:7]]
            found = {analysis.locate([x, y, z]) for x, y in inside
                     if cell.polygon.contains(_point(x, y))} - {None}
            assert len(found) <= 1, (z, found)


def _point(x, y):
    from shapely.geometry import Point
    return Point(x, y)


def test_a_wall_across_a_small_box_makes_two_cells_no_straight_motion_joins():
    """Around a point of a pair's region, the wall crosses the box: two cells, proved apart."""
    robot = paper_robot(False)
    rotation = euler_zxz_to_matrix(70.0, 30.0, 0.0)
    whole = analyse_workspace(robot, rotation, resolution=RESOLUTION)
    split = np.flatnonzero(whole.leaves['class'] == Leaf.SPLIT)
    sizes = (whole.leaves['upper'] - whole.leaves['lower'])[split, 0]
    planes = whole.pieces['plane'][whole.pieces['first'][split]]
    middles = 0.5 * (whole.leaves['lower'][split] + whole.leaves['upper'][split])
    # The point of each wall's plane nearest its box's centre; the wall covers the whole
    # section of its box, so a box around that point, inside the leaf, is crossed: the
    # leaf where that point lies deepest.
    heights = np.einsum('ij,ij->i', planes[:, :3], middles) + planes[:, 3]
    centres = middles - (heights / np.einsum('ij,ij->i', planes[:, :3], planes[:, :3]))[
        :, None] * planes[:, :3]
    depths = 0.5 * sizes - np.abs(centres - middles).max(axis=1)
    best = np.argmax(depths)
    centre, half = centres[best], min(0.1 * sizes[best], 0.5 * depths[best])
    assert half > 0.02 * sizes.max()
    analysis = analyse_workspace(robot, rotation, (*(centre - half), *(centre + half)),
                                 resolution=half / 4)
    assert len(analysis.cells) == 2 and not analysis.fragments
    assert all(cell.volume == cell.volume_upper for cell in analysis.cells)
    quaternion = matrix_to_quaternion(rotation)
    rng = np.random.default_rng(4)
    points = centre - half + rng.random((400, 3)) * 2 * half
    cells = np.array([-1 if analysis.locate(p) is None else analysis.locate(p) for p in points])
    firsts, seconds = points[cells == 0][:10], points[cells == 1][:10]
    assert len(firsts) and len(seconds)
    for start, end in zip(firsts, seconds):
        report = check_path(robot, np.array([start, end]), np.tile(quaternion, (2, 1)))
        assert not report.valid
    walk = [firsts[0]]
    while analysis.locate(walk[-1]) != 1 and len(walk) < 2000:
        walk.append(np.clip(walk[-1] + rng.normal(0.0, half / 8, 3), centre - half,
                            centre + half))
    if analysis.locate(walk[-1]) == 1:
        report = check_path(robot, np.array(walk), np.tile(quaternion, (len(walk), 1)))
        assert not report.valid


def test_points_of_two_cells_are_separated_and_no_random_path_between_them_is_valid():
    """
    With the plate at psi 300, theta 60: two cells. Paths through free points never pass.

    The paths go from a point of one cell to a point of the other through up to four points
    drawn in the pieces of either (their boxes' centres, moved to their sides), so that they
    stay mostly where the platform is free; the certified path check must find each blocked.
    In a box smaller than the default one the same two groups reach its border, where a
    motion may leave it: not proved separate there.
    """
    from wire_interference.analysis.connection import connect, SEPARATED, UNDECIDED
    robot = paper_robot(True)
    rotation = euler_zxz_to_matrix(300.0, 60.0, 0.0)
    analysis = analyse_workspace(robot, rotation, resolution=0.1)
    assert len(analysis.cells) == 2
    first, second = (np.asarray(cell.point) for cell in analysis.cells)
    assert connect(robot, analysis, first, second).answer == SEPARATED
    pieces, leaves = analysis.pieces, analysis.leaves
    known = np.flatnonzero(pieces['known'])
    centres = 0.5 * (leaves['lower'][pieces['leaf'][known]]
                     + leaves['upper'][pieces['leaf'][known]])
    quaternion = matrix_to_quaternion(rotation)
    rng = np.random.default_rng(5)
    for _ in range(40):
        middle = centres[rng.choice(len(centres), size=rng.integers(0, 5))]
        path = np.vstack([first, middle, second])
        report = check_path(robot, path, np.tile(quaternion, (len(path), 1)))
        assert not report.valid, path
    box = (*np.minimum(first, second) - 0.2, *np.maximum(first, second) + 0.2)
    part = analyse_workspace(robot, rotation, box, resolution=0.1)
    assert connect(robot, part, first, second).answer == UNDECIDED


@pytest.mark.parametrize('box, resolution, parameter', [
    ((0, 0, 0, 0, 1, 1), None, 'box'), ((0, 0, 0, 1, 1), None, 'box'),
    (None, 0.0, 'resolution'), (None, float('nan'), 'resolution'),
    (None, 1e-9, 'resolution')])
def test_a_bad_box_or_resolution_is_refused_by_name(box, resolution, parameter):
    with pytest.raises(InputError, match=f'^{parameter}: '):
        analyse_workspace(paper_robot(), np.eye(3), box, resolution)
