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


def crossing_between(robot, rotation, z, start, end, steps=400):
    """Return True when, on the straight path, two wires pass through each other (brute)."""
    positions = [np.array([*(start + t * (end - start)), z]) for t in np.linspace(0, 1, steps)]
    for i, j in robot.pairs:
        distances = [wire_distance(robot, rotation, p, i, j) for p in positions]
        if min(distances) <= 2.0 * np.linalg.norm(end - start) / steps:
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
    inside = np.array(big[0].polygon.buffer(-0.05).representative_point().coords[0])
    assert not crossing_between(robot, rotation, 1.0, first, inside) or big[0].barriers
    assert sum(c.polygon.area for c in analysis.cells) == pytest.approx(
        analysis.workspace.area, rel=1e-9)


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
