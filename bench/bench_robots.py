"""The robots of the benchmark: fixed, so that every run measures the same work."""

import dataclasses
import math
import pathlib
import sys

import numpy as np
from wire_interference.analysis.parameter_file import load_robot
from wire_interference.analysis.robot import Obstacle, WireRobot
from wire_interference.bodies.polyhedron import box_polyhedron, make_polyhedron
from wire_interference.geometry.rotation import euler_zxz_to_matrix, matrix_to_quaternion

ROOT = pathlib.Path(__file__).resolve().parents[1]
CONFIG = ROOT / 'config'
# The bodies of the tests are the bench's too.
sys.path.insert(0, str(ROOT / 'test'))
from bodies import sphere_parameters  # noqa: E402, I100 (a test module, on the path above)
#: Half sizes of the box end-effector of the per-pose benchmark.
PLATFORM = np.array([0.25, 0.15, 0.1])


def twelve_facet_box():
    """Return the box end-effector as 12 triangular facets (the 12-facet end-effector)."""
    corners = [[(-1) ** (1 + (k >> axis & 1)) * PLATFORM[axis] for axis in range(3)]
               for k in range(8)]
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    facets = [v for a, b, c, d in quads for v in (a, b, c, -1, a, c, d, -1)]
    return make_polyhedron(np.ravel(corners), facets, 'platform_vertices', 'platform_facets')


def uv_sphere(segments=20, rings=10, radius=0.2):
    """Return a polyhedral sphere with ``segments * rings`` facets (200 by default)."""
    vertices, facets = sphere_parameters(segments, rings, radius)
    return make_polyhedron(vertices, facets, 'platform_vertices', 'platform_facets')


def sphere_robot(n):
    """Return the ring robot with the 200-facet sphere, attached at its nearest vertices."""
    ring = ring_robot(n)
    sphere = uv_sphere()
    directions = ring.attachments / np.linalg.norm(ring.attachments, axis=1, keepdims=True)
    nearest = np.argmax(directions @ sphere.vertices.T, axis=1)
    return WireRobot(ring.anchors, sphere.vertices[nearest], 0.5, 6.0, platform=sphere)


def paper_robot():
    """Return the paper's robot (§3.2) without its plate: wires only."""
    robot = load_robot(CONFIG / 'merlet2004_6wire.yaml')
    return WireRobot(robot.anchors, robot.attachments, robot.min_lengths, robot.max_lengths)


def box_frame_robot(platform=None):
    """Return an 8-wire box-frame robot like IPAnema: frame 4 x 3 x 2.5 m, box platform."""
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)],
                     dtype=float)
    return WireRobot(signs * [2.0, 1.5, 1.25], signs * PLATFORM, 0.1, 6.0, platform=platform)


def path_robot():
    """Return the path benchmark's robot: the box frame, 12-facet box, a box obstacle (a table)."""
    robot = box_frame_robot(twelve_facet_box())
    table = box_polyhedron([-0.6, -0.5, -1.0], [0.6, 0.5, -0.9], 'obstacles.table')
    return dataclasses.replace(robot, obstacles=(Obstacle('table', table),))


def ring_robot(n, platform=None):
    """
    Return an n-wire robot with anchors on two rings (radius 3 m, Z = +-1.5 m).

    The attachments are where rays from C towards the anchors, turned by 40 degrees, leave
    the box end-effector.
    """
    angles = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    heights = np.where(np.arange(n) % 2, 1.5, -1.5)
    anchors = np.column_stack([3.0 * np.cos(angles), 3.0 * np.sin(angles), heights])
    directions = np.column_stack([np.cos(angles + 0.7), np.sin(angles + 0.7),
                                  np.sign(heights) * 0.4])
    attachments = directions / np.max(np.abs(directions) / PLATFORM, axis=1, keepdims=True)
    return WireRobot(anchors, attachments, 0.5, 6.0, platform=platform)


def section_robots():
    """Return the robots of the section benchmark, by wire count."""
    return {6: paper_robot(), 8: box_frame_robot(), 12: ring_robot(12), 16: ring_robot(16)}


def pose_robots():
    """Return the robots of the per-pose benchmark (12-facet box end-effector), by count."""
    box = twelve_facet_box()
    robots = {n: ring_robot(n, box) for n in (6, 12, 16, 32)}
    robots[8] = box_frame_robot(box)
    return dict(sorted(robots.items()))


def pose_path(count, seed=1):
    """Return ``count`` poses along a smooth path: C on a wavy loop, the platform turning."""
    rng = np.random.default_rng(seed)
    phase = rng.uniform(0.0, 2.0 * math.pi)
    t = np.linspace(0.0, 2.0 * math.pi, count)
    positions = np.column_stack([0.6 * np.cos(t + phase), 0.4 * np.sin(2 * t),
                                 0.3 * np.sin(3 * t)])
    quaternions = [matrix_to_quaternion(euler_zxz_to_matrix(10 * np.sin(s), 8 * np.cos(s), 0))
                   for s in t]
    return positions, quaternions
