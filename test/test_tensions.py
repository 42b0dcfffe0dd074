"""
The tension analysis (tensions.capacity) against oracles that share no code with it.

- The sign of the capacity margin is whether every required wrench is available: a linear
  program (HiGHS through scipy) decides each vertex of the required set, with W built here
  from the definitions.
- Its value: the least over every set of 5 wires and both sides of the hyperplane they span
  (its normal by numpy's SVD) of the support of the available set less the required set's.
- Its size: inside, the required wrench moved by just under the margin in any direction is
  still available, and moved by just over it along the limiting facet's normal is not.
- The distribution holds the platform (W t = r_0 within 1e-9 of the wrenches involved),
  respects the limits, and is no farther from the middle of the limits than the linear
  program's own feasible point.
- A closed form: a point mass at a cube's centre, 8 wires to its corners.
- Degenerate geometry is named: fewer wires than degrees of freedom, wires in one plane.
"""

import itertools
import math

from hypothesis import assume, event, given, strategies as st
import numpy as np
import pytest
from robots import CONFIG
from scipy.optimize import linprog

from wire_interference.analysis.parameter_file import load_robot
from wire_interference.analysis.parameters import robot_from_parameters
from wire_interference.errors import InputError
from wire_interference.tensions.capacity import (CapacityEvaluator, HELD, NOT_HELD, SINGULAR)
from wire_interference.tensions.statics import make_statics


def wrenches(anchors, attachments, position, rotation, moment_length, point_mass=False):
    """Return W (d, m) from its definition: unit vectors to the anchors and their moments."""
    arms = attachments @ rotation.T
    units = anchors - (position + arms)
    units /= np.linalg.norm(units, axis=1)[:, None]
    if point_mass:
        return units.T
    return np.vstack([units.T, np.cross(arms, units).T / moment_length])


def required_wrenches(statics, rotation, d):
    """Return the vertices (q, d) of the required set: -(gravity + box corner + vertex)."""
    weight = statics.mass * np.asarray(statics.gravity)
    gravity = np.concatenate([weight, np.cross(rotation @ statics.centre_of_mass, weight)])
    corners = [np.array(signs) * statics.external_box
               for signs in itertools.product((-1.0, 1.0), repeat=6)]
    vertices = [-(gravity + corner + vertex) for corner in corners
                for vertex in statics.external]
    scaled = np.array(vertices)
    scaled[:, 3:] /= statics.moment_length
    return np.unique(scaled[:, :d], axis=0)


def available(matrix, wrench, low, high):
    """Return whether W t = wrench for some t within the limits (HiGHS), or its tensions."""
    answer = linprog(np.zeros(matrix.shape[1]), A_eq=matrix, b_eq=wrench,
                     bounds=list(zip(low, high)), method='highs')
    assert answer.status in (0, 2), answer.message
    return answer.x if answer.status == 0 else None


coordinate = st.floats(-1.0, 1.0)


@st.composite
def loaded_robots(draw):
    """Draw a robot of 6 to 9 wires around a box, a load, limits and a pose inside."""
    m = draw(st.integers(6, 9))
    anchors = 3.0 * sphere_points(draw, m)
    attachments = 0.3 * sphere_points(draw, m)
    position = 0.5 * np.array(draw(st.tuples(coordinate, coordinate, coordinate)))
    rotation = rotation_of(draw(st.tuples(coordinate, coordinate, coordinate)))
    low = draw(st.floats(0.0, 50.0))
    high = low + draw(st.floats(10.0, 500.0))
    mass = draw(st.floats(0.0, 30.0))
    centre = np.array(draw(st.tuples(coordinate, coordinate, coordinate))) * 0.2
    box = [draw(st.sampled_from((0.0, 5.0, 20.0))) for _ in range(2)] + [0.0] * 4
    vertices = None
    if draw(st.booleans()):
        # A wrench planted inside the available set: W t* for t* within the limits, so that
        # the required set is -(gravity + e) = W t* (held, unless the box reaches out).
        share = np.array(draw(st.lists(st.floats(0.2, 0.8), min_size=m, max_size=m)))
        planted = wrenches(anchors, attachments, position, rotation, 1.0) @ (
            low + share * (high - low))
        weight = mass * np.array([0.0, 0.0, -9.80665])
        gravity = np.concatenate([weight, np.cross(rotation @ centre, weight)])
        vertices = list(-planted - gravity)
    statics = make_statics(m, mass, (low, high), centre_of_mass=list(centre), box=box,
                           vertices=vertices, moment_length=draw(st.sampled_from((1.0, 0.5))))
    return anchors, attachments, position, rotation, statics


#: Orders of a box's corners for the attachments of the wires from a cube's corners, of the
#: 13 % of the 40320 that hold a weightless platform at the centre (the others mostly do not).
HELD_ORDERS = ((0, 1, 2, 3, 5, 6, 7, 4), (1, 4, 7, 2, 0, 5, 3, 6), (2, 7, 4, 1, 3, 6, 0, 5),
               (4, 1, 3, 2, 0, 6, 5, 7), (5, 2, 0, 7, 6, 4, 1, 3), (6, 4, 5, 7, 0, 3, 2, 1))


@st.composite
def boxed_robots(draw):
    """Draw 8 wires from about a cube's corners to about a box's, crossed or not: held often."""
    corners = np.array(list(itertools.product((-1.0, 1.0), repeat=3)))
    noise = st.lists(st.tuples(coordinate, coordinate, coordinate), min_size=8, max_size=8)
    anchors = 3.0 * corners + 0.3 * np.array(draw(noise))
    order = list(draw(st.sampled_from(HELD_ORDERS)))
    attachments = 0.3 * corners[order] + 0.03 * np.array(draw(noise))
    position = 0.5 * np.array(draw(st.tuples(coordinate, coordinate, coordinate)))
    rotation = rotation_of(0.3 * np.array(draw(st.tuples(coordinate, coordinate, coordinate))))
    low = draw(st.floats(0.0, 50.0))
    high = low + draw(st.floats(100.0, 500.0))
    statics = make_statics(8, draw(st.floats(0.0, 5.0)), (low, high), centre_of_mass=list(
        0.2 * np.array(draw(st.tuples(coordinate, coordinate, coordinate)))))
    return anchors, attachments, position, rotation, statics


def sphere_points(draw, m):
    """Draw m points on the unit sphere, by longitude and latitude."""
    angles = np.array(draw(st.lists(st.tuples(st.floats(-math.pi, math.pi),
                                              st.floats(-1.4, 1.4)), min_size=m, max_size=m)))
    return np.column_stack([np.cos(angles[:, 0]) * np.cos(angles[:, 1]),
                            np.sin(angles[:, 0]) * np.cos(angles[:, 1]), np.sin(angles[:, 1])])


def rotation_of(angles):
    """Return a rotation from three angles (radians), by Rodrigues' formula."""
    axis = np.asarray(angles, dtype=float)
    angle = np.linalg.norm(axis)
    if angle == 0.0:
        return np.eye(3)
    k = axis / angle
    cross = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + math.sin(angle) * cross + (1.0 - math.cos(angle)) * cross @ cross


def evaluated(case):
    """Return the Capacity of a drawn case and its W, built here from the definitions."""
    anchors, attachments, position, rotation, statics = case
    capacity = CapacityEvaluator(anchors, attachments, statics, 6.0).evaluate(position, rotation)
    return capacity, wrenches(anchors, attachments, position, rotation, statics.moment_length)


@given(st.one_of(loaded_robots(), boxed_robots()))
def test_the_margin_says_whether_every_required_wrench_is_available(case):
    anchors, attachments, position, rotation, statics = case
    capacity, matrix = evaluated(case)
    assume(np.linalg.matrix_rank(matrix, tol=1e-6) == 6)
    assert capacity.state != SINGULAR
    size = float(statics.max_tensions.max())
    assume(abs(capacity.margin) > 1e-6 * size)  # the linear program's own tolerance
    low, high = statics.min_tensions, statics.max_tensions
    every = all(available(matrix, r, low, high) is not None
                for r in required_wrenches(statics, rotation, 6))
    event(f'every required wrench available: {every}')
    assert every == (capacity.margin > 0.0)
    assert capacity.state == (HELD if every else NOT_HELD)


@given(st.one_of(loaded_robots(), boxed_robots()))
def test_the_margin_is_the_least_over_every_facet_set(case):
    anchors, attachments, position, rotation, statics = case
    capacity, matrix = evaluated(case)
    low, high = statics.min_tensions, statics.max_tensions
    required = required_wrenches(statics, rotation, 6)
    least = math.inf
    for wires in itertools.combinations(range(len(anchors)), 5):
        values = np.linalg.svd(matrix[:, wires].T)
        # A set near dependence gives a normal of no facet: leave such cases out.
        assume(values[1][-1] > 1e-6 * values[1][0])
        normal = values[2][-1]
        for side in (normal, -normal):
            reach = side @ matrix
            least = min(least, np.maximum(low * reach, high * reach).sum()
                        - (required @ side).max())
    assert capacity.margin == pytest.approx(least, abs=1e-9 * (high.sum() + statics.mass * 10))


@given(st.one_of(loaded_robots(), boxed_robots()),
       st.lists(st.tuples(*[coordinate] * 6), min_size=4, max_size=4))
def test_inside_the_margin_is_the_distance_to_the_boundary(case, directions):
    anchors, attachments, position, rotation, statics = case
    statics = make_statics(len(anchors), statics.mass,
                           (statics.min_tensions, statics.max_tensions),
                           centre_of_mass=list(statics.centre_of_mass),
                           vertices=list(statics.external.ravel()),
                           moment_length=statics.moment_length)
    evaluator = CapacityEvaluator(anchors, attachments, statics, 6.0)
    capacity = evaluator.evaluate(position, rotation)
    assume(capacity.state == HELD and capacity.margin > 1e-3 * statics.max_tensions.max())
    matrix = wrenches(anchors, attachments, position, rotation, statics.moment_length)
    (required,) = required_wrenches(statics, rotation, 6)
    low, high = statics.min_tensions, statics.max_tensions
    for direction in directions:
        direction = np.asarray(direction)
        assume(np.linalg.norm(direction) > 0.1)
        moved = required + 0.999 * capacity.margin * direction / np.linalg.norm(direction)
        assert available(matrix, moved, low, high) is not None
    # The limiting facet's normal: the wires of its set are within it, the others at limits.
    free = [k for k in range(len(anchors)) if k not in capacity.at_max + capacity.at_min]
    (normal,) = np.linalg.svd(matrix[:, free].T)[2][-1:]
    if normal @ (matrix[:, list(capacity.at_max)].sum(axis=1)
                 - matrix[:, list(capacity.at_min)].sum(axis=1)) < 0.0:
        normal = -normal
    assert available(matrix, required + 1.001 * capacity.margin * normal, low, high) is None


@given(st.one_of(loaded_robots(), boxed_robots()))
def test_the_distribution_holds_the_platform_within_the_limits(case):
    anchors, attachments, position, rotation, statics = case
    capacity, matrix = evaluated(case)
    low, high = statics.min_tensions, statics.max_tensions
    weight = statics.mass * np.asarray(statics.gravity)
    nominal = -np.concatenate([weight, np.cross(rotation @ statics.centre_of_mass, weight)
                               / statics.moment_length])
    feasible = available(matrix, nominal, low, high)
    if capacity.state == SINGULAR:  # named, not a number: no distribution either
        assert capacity.tensions is None and capacity.static_margin == -math.inf
        return
    event(f'static margin > 0: {capacity.static_margin > 0.0}')
    if capacity.static_margin > 1e-6 * high.max():
        assert feasible is not None
        tensions = capacity.tensions
        assert tensions is not None
        assert (tensions >= low).all() and (tensions <= high).all()
        scale = np.linalg.norm(nominal) + high @ np.linalg.norm(matrix, axis=0)
        assert np.linalg.norm(matrix @ tensions - nominal) <= 1e-9 * scale
        middle = 0.5 * (low + high)
        assert np.linalg.norm(tensions - middle) <= np.linalg.norm(feasible - middle) + 1e-9 * (
            scale)
    if capacity.static_margin < 0.0:
        assert capacity.tensions is None
        if capacity.static_margin < -1e-6 * high.max():
            assert feasible is None


def test_a_point_mass_at_the_centre_of_a_cube():
    """
    Eight wires from a point mass at a cube's centre to its corners, t in [t_min, t_max].

    The corners' unit vectors u come in four opposite pairs, and the lower limits cancel
    (sum u = 0): the available set is the sum of four segments ``[-D u_j, D u_j]``,
    D = t_max - t_min, with support ``h(nu) = D sum_j |nu . u_j|``. A facet is spanned by two
    of the four, u_1 = (1, 1, 1)/sqrt 3 and u_2 = (1, -1, 1)/sqrt 3 say: nu = (1, 0, -1)/sqrt 2,
    along which the other two give |nu . u| = 2 / sqrt 6 each, so that every one of the 12
    facets (a rhombic dodecahedron) is at ``4 D / sqrt 6 = 2 sqrt 2 D / sqrt 3``. Holding
    m g needs (0, 0, m g), whose component along the facets' normals (1, 0, +-1)/sqrt 2 and
    (0, 1, +-1)/sqrt 2 is m g / sqrt 2: the margin is ``2 sqrt 2 D / sqrt 3 - m g / sqrt 2``.
    """
    corners = np.array(list(itertools.product((-1.0, 1.0), repeat=3)))
    low, high, mass, g = 10.0, 100.0, 1.0, 9.81
    statics = make_statics(8, mass, (low, high), gravity=[0.0, 0.0, -g])
    evaluator = CapacityEvaluator(corners, np.zeros((8, 3)), statics, 4.0)
    assert evaluator.dof == 3
    capacity = evaluator.evaluate(np.zeros(3), np.eye(3))
    expected = 2.0 * math.sqrt(2.0) * (high - low) / math.sqrt(3.0) - mass * g / math.sqrt(2.0)
    assert expected == pytest.approx(140.0327, abs=1e-4)
    assert capacity.margin == pytest.approx(expected, rel=1e-12)
    assert capacity.state == HELD
    units = corners / math.sqrt(3.0)
    assert units.T @ capacity.tensions == pytest.approx([0.0, 0.0, mass * g], abs=1e-9)
    # On a limiting facet the wires along u_1, u_2 and their opposites lie in its plane; of
    # the other four, two pull along its normal (at t_max) and two against it (at t_min).
    assert len(capacity.at_max) == len(capacity.at_min) == 2
    normal = units[list(capacity.at_max)].sum(axis=0) - units[list(capacity.at_min)].sum(axis=0)
    assert normal[2] > 0.0  # the facet that gravity's pull approaches


def test_fewer_wires_than_degrees_of_freedom_and_a_flat_robot_are_singular():
    statics = make_statics(5, 1.0, (0.0, 100.0))
    anchors = np.array([[3.0, 0.0, 2.0], [-3.0, 1.0, 2.0], [0.0, 3.0, 2.0], [0.0, -3.0, 2.0],
                        [1.0, 1.0, 3.0]])
    attachments = np.array([[0.2, 0.0, 0.0], [-0.2, 0.0, 0.0], [0.0, 0.2, 0.0],
                            [0.0, -0.2, 0.0], [0.0, 0.0, 0.2]])
    capacity = CapacityEvaluator(anchors, attachments, statics, 6.0).evaluate(
        np.zeros(3), np.eye(3))
    assert capacity.state == SINGULAR and capacity.margin == -math.inf
    assert capacity.tensions is None
    # Six wires in the plane z = 0: no wire pulls along z, W has rank 3.
    flat = np.array([[3.0 * math.cos(a), 3.0 * math.sin(a), 0.0]
                     for a in np.linspace(0.0, 2.0 * math.pi, 6, endpoint=False)])
    statics = make_statics(6, 1.0, (0.0, 100.0))
    evaluator = CapacityEvaluator(flat, 0.1 * flat, statics, 6.0)
    capacity = evaluator.evaluate(np.zeros(3), np.eye(3))
    assert capacity.state == SINGULAR and capacity.tensions is None


def test_cogiro_holds_its_own_mass_at_the_centre_of_its_box():
    robot = load_robot(CONFIG / 'cogiro.yaml')
    assert robot.statics.mass == pytest.approx(91.058)
    evaluator = CapacityEvaluator(robot.anchors, robot.attachments, robot.statics, robot.scale)
    capacity = evaluator.evaluate([0.0, 0.0, 2.0], np.eye(3))
    assert capacity.state == HELD and capacity.margin > 0.0
    matrix = wrenches(robot.anchors, robot.attachments, np.array([0.0, 0.0, 2.0]), np.eye(3),
                      1.0)
    weight = 91.058 * 9.80665
    nominal = [0.0, 0.0, weight] + list(-np.cross([-0.034, -0.013, 0.264], [0, 0, -weight]))
    assert matrix @ capacity.tensions == pytest.approx(nominal, abs=1e-8)


BASE = {'anchors': [0.0, 2.0, 1.5, 1.7, -1.0, 1.5, -1.7, -1.0, 1.5, -1.7, 1.0, -1.5,
                    1.7, 1.0, -1.5, 0.0, -2.0, -1.5],
        'attachments': [-0.26, 0.15, 0.0, 0.26, 0.15, 0.0, 0.0, -0.3, 0.0, -0.26, -0.15, 0.0,
                        0.0, 0.3, 0.0, 0.26, -0.15, 0.0],
        'min_wire_length': 1.0, 'max_wire_length': 5.0}


@pytest.mark.parametrize('values, parameter, words', [
    ({'platform_mass': 2.0}, 'max_tension', 'needs max_tension'),
    ({'max_tension': 100.0}, 'platform_mass', 'needs the platform mass'),
    ({'centre_of_mass': [0.0, 0.0, 0.1]}, 'centre_of_mass', 'set platform_mass'),
    ({'min_tension': 10.0}, 'min_tension', 'set platform_mass'),
    ({'platform_mass': 2.0, 'max_tension': 100.0, 'min_tension': 100.0}, 'max_tension',
     'not above'),
    ({'platform_mass': 2.0, 'max_tension': 100.0, 'min_tension': -1.0}, 'min_tension',
     'cannot push'),
    ({'platform_mass': 2.0, 'max_tension': [100.0, 100.0]}, 'max_tension', '2 values for 6'),
    ({'platform_mass': -2.0, 'max_tension': 100.0}, 'platform_mass', 'below 0'),
    ({'platform_mass': 2.0, 'max_tension': 100.0, 'external_wrench_box': [1.0] * 5},
     'external_wrench_box', '5 values'),
    ({'platform_mass': 2.0, 'max_tension': 100.0, 'external_wrench_box': [-1.0] + [0.0] * 5},
     'external_wrench_box', 'must be >= 0'),
    ({'platform_mass': 2.0, 'max_tension': 100.0, 'external_wrench_vertices': [1.0] * 7},
     'external_wrench_vertices', 'multiple of 6'),
    ({'platform_mass': 2.0, 'max_tension': 100.0, 'moment_length': 0.0}, 'moment_length',
     'must be > 0'),
    ({'platform_mass': 2.0, 'max_tension': 100.0, 'gravity': [0.0, 9.8]}, 'gravity',
     '2 values'),
])
def test_bad_tension_parameters_are_refused_by_name(values, parameter, words):
    with pytest.raises(InputError) as error:
        robot_from_parameters({**BASE, **values})
    assert error.value.parameter == parameter
    assert words in error.value.problem


def test_without_mass_and_limits_the_analysis_is_off():
    assert robot_from_parameters(BASE).statics is None
    robot = robot_from_parameters({**BASE, 'platform_mass': 2.0, 'max_tension': 100.0})
    assert robot.statics.min_tensions.tolist() == [0.0] * 6
    assert robot.statics.gravity.tolist() == [0.0, 0.0, -9.80665]
    # An empty list is a parameter not set, as elsewhere in a description.
    empty = robot_from_parameters({**BASE, 'platform_mass': 2.0, 'max_tension': 100.0,
                                   'external_wrench_box': [], 'external_wrench_vertices': []})
    assert empty.statics.external.tolist() == [[0.0] * 6]
