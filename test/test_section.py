"""The section of Fig. 1: workspace outline, interference-free cells, clipping."""

import math

from brute_force import wire_distance
import numpy as np
import pytest
from robots import box_frame_robot, paper_robot
from shapely.geometry import LineString, Point

from wire_interference.analysis.section import analyse_section, clip_piece, wedge_polygon
from wire_interference.geometry.rotation import euler_zxz_to_matrix
from wire_interference.wires.interference_lines import LinePiece
from wire_interference.wires.pair import Wedge

FIG1 = euler_zxz_to_matrix(70, 30, 0)


def wire_lengths(robot, rotation, position):
    return np.linalg.norm(robot.attachment_points(position, rotation) - robot.anchors, axis=1)


def test_workspace_section_is_inside_the_exact_one_and_within_the_arc_error():
    robot = paper_robot()
    analysis = analyse_section(robot, FIG1, 0.0)
    assert 0.0 < analysis.arc_error < 1e-3
    xmin, xmax, ymin, ymax = analysis.extent
    rng = np.random.default_rng(4)
    for x, y in rng.uniform([xmin, ymin], [xmax, ymax], (3000, 2)):
        lengths = wire_lengths(robot, FIG1, np.array([x, y, 0.0]))
        inside = analysis.workspace.contains(Point(x, y))
        if inside:
            assert np.all(lengths >= robot.min_lengths) and np.all(lengths <= robot.max_lengths)
        margin = analysis.arc_error
        if np.all(lengths >= robot.min_lengths + margin) and np.all(
                lengths <= robot.max_lengths - margin):
            assert inside


def test_an_unreachable_height_has_an_empty_workspace_and_no_cells():
    analysis = analyse_section(paper_robot(), FIG1, 7.0)
    assert analysis.workspace.is_empty and analysis.cells == ()


def test_fig1_cells_cover_the_workspace_and_keep_dangling_lines_as_barriers():
    analysis = analyse_section(paper_robot(bodies=False), FIG1, 0.0)
    assert len(analysis.cells) == 1
    cell = analysis.cells[0]
    assert cell.polygon.area == pytest.approx(analysis.workspace.area)
    assert len(cell.barriers) == 4
    assert analysis.locate((0.0, 0.0)) == 0
    assert analysis.locate((10.0, 0.0)) is None
    barrier = cell.barriers[0]
    on_line = barrier.interpolate(0.5, normalized=True)
    assert analysis.locate((on_line.x, on_line.y)) is None


def crossing_between(robot, rotation, z, start, end, steps=2000):
    """
    Return True when, on the straight path, two wires pass through each other (brute force).

    Between two samples the coplanarity determinant det(A_j - A_i, B_i - A_i, B_j - A_i) of a
    pair changes sign, and at its root (interpolated) the two wire segments meet: their
    distance, by direct minimisation, is a small fraction of the step.
    """
    ts = np.linspace(0.0, 1.0, steps)
    rotated = robot.attachments @ rotation.T
    step = float(np.linalg.norm(end - start)) / steps
    for i, j in robot.pairs:
        positions = np.column_stack([start + ts[:, None] * (end - start), np.full(steps, z)])
        d = robot.anchors[j] - robot.anchors[i]
        u = positions + rotated[i] - robot.anchors[i]
        v = positions + rotated[j] - robot.anchors[i]
        determinant = np.cross(u, v) @ d
        for k in np.flatnonzero(np.sign(determinant[:-1]) != np.sign(determinant[1:])):
            t = determinant[k] / (determinant[k] - determinant[k + 1])
            root = positions[k] + t * (positions[k + 1] - positions[k])
            if wire_distance(robot, rotation, root, i, j) <= 0.01 * step:
                return True
    return False


def test_points_in_different_cells_are_separated_by_a_crossing():
    """ψ = 70°, θ = 45°, Z = 1: an interference line cuts the workspace in two."""
    robot, rotation = paper_robot(bodies=False), euler_zxz_to_matrix(70, 45, 0)
    analysis = analyse_section(robot, rotation, 1.0)
    big = [cell for cell in analysis.cells if cell.polygon.area > 1.0]
    assert len(big) == 2
    first, second = (np.array(c.polygon.representative_point().coords[0]) for c in big)
    assert analysis.locate(first) != analysis.locate(second)
    assert crossing_between(robot, rotation, 1.0, first, second)
    for cell, start in zip(big, (first, second)):
        end = farthest_clear_point(cell, start)
        assert not crossing_between(robot, rotation, 1.0, start, end)
        # A barrier is a crossing too, though it does not split its cell.
        lines = [b for b in cell.barriers if b.geom_type == 'LineString']
        assert lines
        for barrier in lines:
            (x0, y0), (x1, y1) = barrier.coords[0], barrier.coords[-1]
            middle = np.array(barrier.interpolate(0.5, normalized=True).coords[0])
            normal = np.array([y0 - y1, x1 - x0]) / np.hypot(x1 - x0, y1 - y0)
            assert crossing_between(robot, rotation, 1.0, middle - 0.02 * normal,
                                    middle + 0.02 * normal)
    assert sum(c.polygon.area for c in analysis.cells) == pytest.approx(
        analysis.workspace.area, rel=1e-9)


def farthest_clear_point(cell, start):
    """Return the grid point of a cell farthest from ``start`` along a path that stays in it."""
    xmin, ymin, xmax, ymax = cell.polygon.bounds
    clear = []
    for x, y in np.stack(np.meshgrid(np.linspace(xmin, xmax, 15),
                                     np.linspace(ymin, ymax, 15)), axis=-1).reshape(-1, 2):
        path = LineString([start, (x, y)])
        if path.length > 0.0 and path.within(cell.polygon) and not any(
                path.distance(barrier) < 0.01 for barrier in cell.barriers):
            clear.append((path.length, np.array([x, y])))
    assert clear and max(clear, key=lambda c: c[0])[0] > 0.5, 'a long path within the cell'
    return max(clear, key=lambda c: c[0])[1]


def test_a_pair_crossing_everywhere_leaves_no_interference_free_cell():
    analysis = analyse_section(box_frame_robot(crossed=True), np.eye(3), 0.0)
    assert not analysis.workspace.is_empty
    assert analysis.cells == ()


def test_in_plane_regions_are_removed_from_the_cells():
    robot = paper_robot(bodies=False)
    analysis = analyse_section(robot, np.eye(3), 1.5)
    regions = [w for s in analysis.pair_sections for w in s.regions]
    assert len(regions) == 6
    removed = sum(c.polygon.area for c in analysis.cells)
    assert removed < analysis.workspace.area
    for cell in analysis.cells:
        for wedge in regions:
            assert cell.polygon.intersection(wedge_polygon(wedge, analysis.extent)).area \
                <= 1e-9


def test_clip_piece_keeps_rays_exact_within_the_box():
    extent = (-1.0, 1.0, -1.0, 1.0)
    ray = LinePiece(np.array([0.0, 0.0]), np.array([1.0, 0.0]), 0.5, math.inf)
    assert clip_piece(ray, extent) == ((0.5, 0.0), (1.0, 0.0))
    line = LinePiece(np.array([0.0, 0.0]), np.array([1.0, 1.0]) / math.sqrt(2), -math.inf,
                     math.inf)
    start, end = clip_piece(line, extent)
    assert start == pytest.approx((-1.0, -1.0)) and end == pytest.approx((1.0, 1.0))
    outside = LinePiece(np.array([0.0, 5.0]), np.array([1.0, 0.0]), -math.inf, math.inf)
    assert clip_piece(outside, extent) is None


def test_wedge_polygon_is_the_exact_intersection_with_the_box():
    extent = (-1.0, 1.0, -1.0, 1.0)
    quadrant = Wedge(np.array([0.0, 0.0]), np.array([1.0, 0.0]), np.array([0.0, 3.0]))
    assert wedge_polygon(quadrant, extent).area == pytest.approx(1.0)
    wide = Wedge(np.array([0.0, 0.0]), np.array([1.0, 0.0]), np.array([-1.0, 1e-9]))
    assert wedge_polygon(wide, extent).area == pytest.approx(2.0, rel=1e-6)
    away = Wedge(np.array([5.0, 5.0]), np.array([1.0, 0.0]), np.array([0.0, 1.0]))
    assert wedge_polygon(away, extent).is_empty
    assert LineString([(0, 0), (1, 1)]).within(wedge_polygon(quadrant, extent).buffer(1e-12))
