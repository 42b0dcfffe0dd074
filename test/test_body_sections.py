"""Sections of the end-effector and obstacle interference regions, against the pose check."""

import numpy as np
import pytest
from robots import paper_robot
from shapely.geometry import Point

from wire_interference.analysis.evaluation import PoseEvaluator
from wire_interference.analysis.robot import Obstacle, WireRobot
from wire_interference.analysis.section import analyse_section
from wire_interference.bodies.polyhedron import box_polyhedron
from wire_interference.geometry.rotation import euler_zxz_to_matrix


def grid(extent, count):
    xmin, xmax, ymin, ymax = extent
    xs, ys = np.meshgrid(np.linspace(xmin, xmax, count), np.linspace(ymin, ymax, count))
    return np.column_stack([xs.ravel(), ys.ravel()])


def assert_regions_match(robot, rotation, z, regions, flags_of, count=23):
    """At grid points away from region borders, inside a region means the check interferes."""
    evaluator = PoseEvaluator(robot)
    checked = 0
    for x, y in grid(EXTENT, count):
        report = evaluator.evaluate([x, y, z], rotation)
        for key, polygons in regions:
            point = Point(x, y)
            if polygons.boundary.distance(point) <= 1e-6:
                continue
            assert polygons.contains(point) == bool(flags_of(report, key)), (key, x, y)
            checked += 1
    assert checked > 0


EXTENT = (-3.0, 3.0, -3.0, 3.0)


@pytest.mark.parametrize('psi', [0.0, 25.0, 70.0])
def test_platform_regions_are_where_the_pose_check_finds_the_wire_in_the_plate(psi):
    robot = paper_robot()
    rotation = euler_zxz_to_matrix(psi, 30, 0)
    analysis = analyse_section(robot, rotation, 0.0, EXTENT)
    assert len(analysis.platform_regions) == robot.wire_count
    assert_regions_match(robot, rotation, 0.0, analysis.platform_regions,
                         lambda report, wire: report.body_interfering[0, wire])
    for cell in analysis.cells:
        for _, polygons in analysis.platform_regions:
            assert cell.polygon.intersection(polygons).area <= 1e-9


def test_obstacle_regions_are_where_the_pose_check_finds_the_wire_in_the_obstacle():
    paper = paper_robot()
    screen = Obstacle('screen', box_polyhedron([-1.0, 1.2, -0.5], [1.0, 1.3, 1.4], 'b'))
    robot = WireRobot(paper.anchors, paper.attachments, paper.min_lengths, paper.max_lengths,
                      obstacles=(screen,))
    rotation = euler_zxz_to_matrix(10, 20, 0)
    analysis = analyse_section(robot, rotation, 0.5, EXTENT)
    regions = [((wire, name), polygons) for wire, name, polygons in analysis.obstacle_regions]
    assert len(regions) == robot.wire_count and any(p.area > 0 for _, p in regions)
    assert_regions_match(robot, rotation, 0.5, regions,
                         lambda report, key: report.body_interfering[0, key[0]])
    assert analysis.platform_regions == ()
