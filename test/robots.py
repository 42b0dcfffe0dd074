"""Robots used by the tests: the paper's, a box-frame robot, and random ones (hypothesis)."""

import dataclasses
import functools

from bodies import prism_parameters, SHAPES, sphere_parameters
from conftest import CONFIG
from hypothesis import assume, strategies as st
import numpy as np

from wire_interference.analysis.parameter_file import load_robot
from wire_interference.analysis.robot import Obstacle, WireRobot
from wire_interference.bodies.polyhedron import box_polyhedron, make_polyhedron
from wire_interference.errors import InputError
from wire_interference.geometry.rotation import (euler_zxz_to_matrix, matrix_to_quaternion,
                                                 quaternion_to_matrix)

PAPER_FILE = CONFIG / 'merlet2004_6wire.yaml'
#: A pose (C, quaternion) of the paper's robot where every pair, wire and length is clear.
CLEAR_POSE = (np.zeros(3), matrix_to_quaternion(euler_zxz_to_matrix(0, 30, 0)))


def paper_robot(bodies=True):
    """Return the example robot of the paper's §3.2 (metres), with its plate unless not."""
    robot = load_robot(PAPER_FILE)
    return robot if bodies else dataclasses.replace(robot, platform=None)


#: Wires that CoGiRo can gain: anchors on the floor, attachments under the platform.
FLOOR_ANCHORS = [[0.0, -5.0, 0.0], [0.0, 5.0, 0.0], [-5.0, 0.0, 0.0], [5.0, 0.0, 0.0]]
FLOOR_ATTACHMENTS = [[0.0, -0.3, 0.0], [0.0, 0.3, 0.0], [-0.3, 0.0, 0.0], [0.3, 0.0, 0.0]]


def cogiro_with_floor_wires(count=2):
    """
    Return CoGiRo (config/cogiro.yaml) with ``count`` (up to 4) wires from the floor.

    With 10 wires (252 facet sets) or 12 (792) its tensions are more than the monitor
    computes per pose (deferred tensions). It holds its mass at the centre of its box.
    """
    robot = load_robot(CONFIG / 'cogiro.yaml')
    n = robot.wire_count + count
    statics = dataclasses.replace(robot.statics, min_tensions=np.full(n, 100.0),
                                  max_tensions=np.full(n, 5000.0))
    return dataclasses.replace(
        robot, anchors=np.vstack([robot.anchors, FLOOR_ANCHORS[:count]]),
        attachments=np.vstack([robot.attachments, FLOOR_ATTACHMENTS[:count]]),
        min_lengths=np.full(n, 0.1), max_lengths=np.full(n, 20.0),
        wire_names=tuple(str(k + 1) for k in range(n)), statics=statics)


def box_frame_robot(crossed=False):
    """
    Return an 8-wire box-frame robot (IPAnema-like).

    Anchors are the corners of a 4 x 3 x 2.5 box frame, attachments those of a 0.5 x 0.3 x 0.2
    box platform. Wire k joins corner k of the frame to corner k of the platform, so at
    identity the 12 edge pairs are parallel. With ``crossed`` every wire
    goes to the platform corner on the other side in x: the 4 pairs along x are antiparallel.
    """
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)],
                     dtype=float)
    anchors = signs * [2.0, 1.5, 1.25]
    platform = signs * [0.25, 0.15, 0.1]
    if crossed:
        platform[:, 0] *= -1.0
    return WireRobot(anchors, platform, 0.1, 6.0)


@st.composite
def nearly_coincident(draw, points, coincident=False):
    """
    Return ``points`` (n, 3), one of them moved to within 1e-7 to 1e-3 of another, or not.

    With ``coincident``, a third of the moves put it on the other (attachments may coincide:
    a shared pair, ``analysis.margins``).
    """
    points = np.array(points, dtype=float)
    if len(points) < 2 or not draw(st.booleans()):
        return points
    moved, near = draw(st.lists(st.integers(0, len(points) - 1), min_size=2, max_size=2,
                                unique=True))
    if coincident and draw(st.integers(0, 2)) == 0:
        points[moved] = points[near]
        return points
    direction = np.array(draw(st.tuples(*[st.floats(-1.0, 1.0)] * 3)))
    assume(np.linalg.norm(direction) > 0.1)
    distance = 10.0 ** draw(st.floats(-7.0, -3.0))
    points[moved] = points[near] + distance * direction / np.linalg.norm(direction)
    return points


@st.composite
def random_robots(draw, min_wires=6, max_wires=16, shared=False):
    """
    Draw a valid robot: anchors in a 6 m box, attachments within 0.6 m of C.

    Half the time two anchors, and half the time two attachment points, lie within 1e-7 to
    1e-3 of each other (the robot refuses anchors closer than 1e-9 of its size): near-coincident
    points, whose pairs are ill-conditioned, are drawn as often as any; with ``shared``, a
    third of those attachments coincide.
    """
    n = draw(st.integers(min_wires, max_wires))
    coordinate = st.floats(-3.0, 3.0, allow_nan=False)
    small = st.floats(-0.6, 0.6, allow_nan=False)
    anchors = draw(nearly_coincident(draw(st.lists(
        st.tuples(coordinate, coordinate, coordinate), min_size=n, max_size=n))))
    attachments = draw(nearly_coincident(draw(st.lists(
        st.tuples(small, small, small), min_size=n, max_size=n)), shared))
    try:
        return WireRobot(anchors, attachments, 0.2, 8.0)
    except InputError:
        assume(False)


@st.composite
def robots_with_bodies(draw):
    """
    Draw a random robot, an end-effector and up to two box obstacles.

    The end-effector is a box (then, half the time, every attachment is moved onto its
    surface: its region is a tangent cone) or a small non-convex prism.
    """
    robot = draw(random_robots(max_wires=10, shared=True))
    attachments = robot.attachments.copy()
    platform = None
    shape = draw(st.sampled_from(['none', 'box', 'ell', 'you']))
    if shape == 'box':
        half = np.array(draw(st.tuples(*[st.floats(0.05, 0.4)] * 3)))
        platform = box_polyhedron(-half, half, 'platform_vertices')
        if draw(st.booleans()):
            # Onto the surface: the largest coordinate relative to the box goes to its face.
            ratios = attachments / half
            axis = np.argmax(np.abs(ratios), axis=1)
            scale = np.abs(ratios[np.arange(len(ratios)), axis])[:, None]
            attachments = attachments / np.maximum(scale, 1e-9)
    elif shape != 'none':
        polygon = [(0.15 * x - 0.2, 0.15 * y - 0.2) for x, y in SHAPES[shape][0]]
        vertices, facets = prism_parameters(polygon, -0.1, 0.1)
        platform = make_polyhedron(vertices, facets, 'platform_vertices', 'platform_facets')
    obstacles = []
    for k in range(draw(st.integers(0, 2))):
        low = np.array(draw(st.tuples(*[st.floats(-2.0, 1.5)] * 3)))
        size = np.array(draw(st.tuples(*[st.floats(0.05, 1.0)] * 3)))
        obstacles.append(Obstacle(f'o{k}', box_polyhedron(low, low + size, 'b')))
    try:
        return WireRobot(robot.anchors, attachments, robot.min_lengths, robot.max_lengths,
                         platform=platform, obstacles=tuple(obstacles))
    except InputError:
        assume(False)


@st.composite
def rotations(draw):
    """Draw a rotation matrix from a random non-zero quaternion."""
    component = st.floats(-1.0, 1.0, allow_nan=False)
    q = np.array(draw(st.tuples(component, component, component, component)))
    assume(np.linalg.norm(q) > 0.1)
    return quaternion_to_matrix(q)


def sphere_robot(n, segments, rings):
    """
    Return an n-wire robot with a ``segments * rings`` facet sphere end-effector (0.2 m).

    Anchors on two rings (radius 3 m, Z = +-1.5 m), each wire attached at the sphere's
    vertex nearest the direction of its anchor turned by 40 degrees.
    """
    angles = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    heights = np.where(np.arange(n) % 2, 1.5, -1.5)
    anchors = np.column_stack([3.0 * np.cos(angles), 3.0 * np.sin(angles), heights])
    vertices, facets = sphere_parameters(segments, rings, 0.2)
    sphere = make_polyhedron(vertices, facets, 'platform_vertices', 'platform_facets')
    directions = np.column_stack([np.cos(angles + 0.7), np.sin(angles + 0.7),
                                  0.4 * np.sign(heights)])
    nearest = np.argmax(directions @ sphere.vertices.T, axis=1)
    return WireRobot(anchors, sphere.vertices[nearest], 0.5, 6.0, platform=sphere)


def conditioning(d, e, size):
    """
    Return how much a pair's construction amplifies rounding, for d = A_iA_j and e = R b_ij.

    The plane normal d x e loses relative accuracy as eps / sin(angle(d, e)), and d and e
    are differences of points of the robot's ``size``, accurate to eps x size: both show in
    every figure of the pair (docs/analysis.md).
    """
    lengths = np.linalg.norm(d), np.linalg.norm(e)
    sine = np.linalg.norm(np.cross(d, e)) / (lengths[0] * lengths[1])
    return (size / min(lengths)) / sine


@functools.cache
def plate_thresholds(warning_distance):
    """
    Return (y at warning, y at contact): C at (0, y, 0) at CLEAR_POSE's orientation.

    There wire 3 of the paper's robot is ``warning_distance`` from its plate, and 1e-4 from
    touching it (the margin grows with y on [-0.95, -0.8]); nothing else of the robot is near
    a threshold there. Two poses either side of one make a stream that flips its levels.
    """
    from wire_interference.live.monitor import Monitor
    from wire_interference.live.settings import MonitorSettings
    monitor = Monitor(paper_robot(), MonitorSettings(max_stamp_skew=0.0))

    def y_where(margin):
        low, high = -0.95, -0.8
        for _ in range(60):
            middle = 0.5 * (low + high)
            update = monitor.pose('world', 1.0, 1.0, [0.0, middle, 0.0], CLEAR_POSE[1])
            low, high = (middle, high) if update.report.body_margins[0, 2] < margin else (
                low, middle)
        return 0.5 * (low + high)

    return y_where(warning_distance), y_where(1e-4)
