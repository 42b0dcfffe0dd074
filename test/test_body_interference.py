"""§4: a wire against a polyhedral body, checked against a brute-force segment test."""

from bodies import brute_contact, prism, region_distance
from hypothesis import assume, given, strategies as st
import numpy as np
import pytest

from wire_interference.analysis.robot import Obstacle, WireRobot
from wire_interference.bodies.interference import (body_constraint_planes, body_interference,
                                                   convex_region_halfspaces,
                                                   segment_hits_triangle, surface_distances)
from wire_interference.bodies.polyhedron import box_polyhedron
from wire_interference.errors import InputError

#: The brute force leaves out this ball around the apex (an attached wire touches there).
EXCLUSION = 1e-3


def slack(body):
    """Contact within the body's tolerance counts as touching: grow and shrink by twice it."""
    return 2.0 * body.tolerance


@st.composite
def apexes(draw, body):
    """Draw an apex on a facet, on an edge, at a vertex, or outside the body."""
    kind = draw(st.sampled_from(['facet', 'edge', 'vertex', 'outside']))
    if kind == 'facet':
        triangle = body.triangles[draw(st.integers(0, len(body.triangles) - 1))]
        weights = np.array(draw(st.tuples(*[st.floats(0.05, 1.0)] * 3)))
        return kind, weights @ triangle / weights.sum()
    if kind == 'edge':
        start, end = body.edges[draw(st.integers(0, len(body.edges) - 1))]
        return kind, start + draw(st.floats(0.05, 0.95)) * (end - start)
    if kind == 'vertex':
        return kind, body.vertices[draw(st.integers(0, len(body.vertices) - 1))]
    point = np.array(draw(st.tuples(*[st.floats(-1.0, 4.0)] * 3)))
    assume(body.winding_numbers(point[None])[0] < 0.5)
    assume(surface_distances(body, point[None])[0] > 0.05)
    return kind, point


@st.composite
def cases(draw):
    shape = draw(st.sampled_from(['square', 'ell', 'you']))
    body, parts = prism(shape)
    kind, apex = draw(apexes(body))
    query = np.array(draw(st.tuples(*[st.floats(-2.0, 5.0)] * 3)))
    return shape, body, parts, kind, apex, query


@given(cases())
def test_interference_agrees_with_a_brute_force_segment_test(case):
    _, body, parts, _, apex, query = case
    region = body_interference(body, apex[None])
    interfering, margin = region.evaluate(query[None])
    expected = brute_contact(apex, query, parts, slack(body), EXCLUSION)
    if expected == 'hit':
        assert interfering[0] and margin[0] == 0.0
    elif expected == 'miss':
        assert not interfering[0] and margin[0] > 0.0


@given(cases())
def test_a_convex_bodys_region_is_its_halfspaces(case):
    """The half-spaces of T (convex bodies) against the brute-force segment test."""
    shape, body, parts, _, apex, query = case
    halfspaces = convex_region_halfspaces(apex, body)
    if shape != 'square':
        assert halfspaces is None  # the ell and the you are not convex
        return
    assume(halfspaces is not None)  # an apex in a facet's plane, off the body
    normals, offsets = halfspaces
    beyond = float(np.max(normals @ query - offsets, initial=-np.inf))
    expected = brute_contact(apex, query, parts, slack(body), EXCLUSION)
    # Every half-space holds at a point of T, one fails at a point outside (rounding aside).
    if expected == 'hit':
        assert beyond <= 1e-12
    elif expected == 'miss':
        assert beyond > -1e-12


@given(cases(), st.tuples(*[st.floats(-1.0, 1.0)] * 3))
def test_the_margin_is_a_distance_the_free_end_can_move_safely(case, direction):
    _, body, parts, _, apex, query = case
    interfering, margin = body_interference(body, apex[None]).evaluate(query[None])
    direction = np.array(direction)
    assume(not interfering[0] and margin[0] > 1e-3 and np.linalg.norm(direction) > 0.1)
    moved = query + 0.999 * margin[0] * direction / np.linalg.norm(direction)
    assert brute_contact(apex, moved, parts, slack(body), EXCLUSION) != 'hit'


@given(cases())
def test_the_margin_is_the_distance_to_the_region(case):
    """Not only safe to move by, but no smaller: the distance to T by brute force."""
    _, body, parts, _, apex, query = case
    interfering, margin = body_interference(body, apex[None]).evaluate(query[None])
    expected = region_distance(apex, query, parts)
    if interfering[0]:
        assert margin[0] == 0.0 and expected <= slack(body)
    else:
        assert margin[0] == pytest.approx(expected, rel=1e-7, abs=1e-9 * body.diagonal)


@pytest.fixture
def plate():
    return box_polyhedron([-1.0, -1.0, -0.1], [1.0, 1.0, 0.1], 'platform_vertices')


def evaluate(body, apex, query):
    interfering, margin = body_interference(body, np.array([apex], dtype=float)).evaluate(
        np.array([query], dtype=float))
    return bool(interfering[0]), float(margin[0])


def test_attachment_on_a_facet(plate):
    apex = [0.0, 0.0, 0.1]
    assert evaluate(plate, apex, [0.0, 0.0, 1.0]) == (False, pytest.approx(0.9))
    assert evaluate(plate, apex, [5.0, 0.0, 0.11]) == (False, pytest.approx(0.01))
    assert evaluate(plate, apex, [5.0, 0.0, 0.1])[0], 'a wire along its facet rubs on it'
    assert evaluate(plate, apex, [3.0, 0.0, -1.0])[0], 'a wire into the body'


def test_attachment_on_an_edge(plate):
    apex = [1.0, 0.0, 0.1]
    assert evaluate(plate, apex, [2.0, 0.0, 0.05]) == (False, pytest.approx(1.0))
    assert evaluate(plate, apex, [2.0, 0.0, 1.1]) == (False, pytest.approx(2 ** 0.5))
    assert evaluate(plate, apex, [0.5, 0.0, 0.05])[0]
    assert evaluate(plate, apex, [-3.0, 0.0, 0.0])[0]


def test_attachment_at_a_vertex(plate):
    apex = [1.0, 1.0, 0.1]
    assert not evaluate(plate, apex, [2.0, 2.0, 1.0])[0]
    assert not evaluate(plate, apex, [2.0, -5.0, 0.0])[0]
    assert evaluate(plate, apex, [0.0, 0.0, 0.0])[0]


def test_attachment_outside_the_body(plate):
    apex = [3.0, 0.0, 0.0]
    assert evaluate(plate, apex, [-3.0, 0.0, 0.0])[0]
    assert evaluate(plate, apex, [1.0, 0.5, 0.0])[0], 'the free end on the body touches it'
    interfering, margin = evaluate(plate, apex, [3.0, 5.0, 0.0])
    assert not interfering and margin > 0.0


def test_a_wire_between_the_prongs_of_a_non_convex_body():
    body, _ = prism('you')
    apex = np.array([1.0, 1.5, 0.5])  # on the inner face of the left prong
    assert not evaluate(body, apex, [1.5, 3.0, 0.5])[0]
    assert evaluate(body, apex, [2.5, 1.5, 0.5])[0], 'reaches into the right prong'
    assert evaluate(body, apex, [4.0, 1.5, 0.5])[0], 'passes through the right prong'
    interfering, margin = evaluate(body, apex, [1.5, 1.5, 0.5])
    assert not interfering and margin == pytest.approx(0.5)


def test_an_attachment_inside_the_end_effector_is_refused(plate):
    anchors = np.array([[0.0, 0.0, 2.0], [3.0, 0.0, 2.0], [0.0, 3.0, 2.0]])
    attachments = np.array([[0.0, 0.0, 0.1], [1.0, 0.0, 0.0], [0.2, 0.3, 0.0]])
    with pytest.raises(InputError) as raised:
        WireRobot(anchors, attachments, 0.5, 5.0, platform=plate)
    assert raised.value.parameter == 'attachments'
    assert 'B_3 lies inside the end-effector (0.1 from its surface)' in raised.value.problem


def test_an_anchor_may_lie_on_an_obstacle_but_not_inside():
    wall = Obstacle('wall', box_polyhedron([-5.0, 4.0, -1.0], [5.0, 5.0, 3.0], 'b'))
    anchors = np.array([[0.0, 4.0, 2.0], [3.0, 0.0, 2.0], [-3.0, 0.0, 2.0]])
    attachments = np.array([[0.0, 0.1, 0.0], [0.1, 0.0, 0.0], [-0.1, 0.0, 0.0]])
    WireRobot(anchors, attachments, 0.5, 5.0, obstacles=(wall,))
    with pytest.raises(InputError, match="A_1 lies inside obstacle 'wall'"):
        WireRobot(anchors + [0.0, 0.5, 0.0], attachments, 0.5, 5.0, obstacles=(wall,))


def test_the_papers_plane_count_per_wire():
    """Count Σ (4 m_k + 1) planes of §4 per wire, plus one facet plane per facet."""
    body = box_polyhedron([-1.0, -1.0, -0.1], [1.0, 1.0, 0.1], 'b')
    normals, offsets = body_constraint_planes(np.array([3.0, 2.0, 1.0]), body)
    assert len(normals) == 6 * (4 * 4 + 1) + 6 and len(offsets) == len(normals)
    on_edge, _ = body_constraint_planes(np.array([1.0, 0.0, 0.1]), body)
    assert len(on_edge) == len(normals) - 2 * 4, 'the edge through the apex gives no plane'


def test_a_segment_too_short_to_measure_meets_nothing_and_raises_no_warning():
    body = box_polyhedron([0.0, 0.0, 0.0], [1.0, 1.0, 0.2], 'platform_vertices')
    apex, end = np.zeros(3), np.array([5e-324, 1e-320, 0.0])
    with np.errstate(over='raise', divide='raise', invalid='raise'):
        triangles = body.triangles.reshape(-1, 9)
        hits = [segment_hits_triangle(*apex, *end, triangles, t) for t in range(len(triangles))]
    assert not any(hits)
