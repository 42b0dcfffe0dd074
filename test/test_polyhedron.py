"""Polyhedral bodies: validation of meshes, triangulation, winding numbers."""

from bodies import prism, prism_parameters, SHAPES
import numpy as np
import pytest

from wire_interference.bodies.polyhedron import box_polyhedron, make_polyhedron, MAX_FACETS
from wire_interference.errors import InputError


def build(vertices, facets):
    return make_polyhedron(vertices, facets, 'platform_vertices', 'platform_facets')


def test_a_box_has_outward_normals_and_twelve_triangles():
    body = box_polyhedron([0, 0, 0], [1, 2, 3], 'obstacles.b.box')
    assert body.convex and len(body.triangles) == 12 and len(body.edges) == 12
    centre = np.array([0.5, 1.0, 1.5])
    for normal, offset in zip(body.facet_normals, body.facet_offsets):
        assert normal @ centre < offset


def shoelace(polygon):
    x, y = np.array(polygon, dtype=float).T
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


@pytest.mark.parametrize('shape', ['ell', 'you'])
def test_non_convex_prisms_are_accepted_and_triangulated(shape):
    body, _ = prism(shape)
    assert not body.convex
    top = [t for t in body.triangles if np.allclose(t[:, 2], 1.0)]
    area = sum(0.5 * np.linalg.norm(np.cross(t[1] - t[0], t[2] - t[0])) for t in top)
    assert area == pytest.approx(shoelace(SHAPES[shape][0]))
    for triangle in body.triangles:
        normal = np.cross(triangle[1] - triangle[0], triangle[2] - triangle[0])
        centre = triangle.mean(axis=0)
        outside, inside = centre + 1e-6 * normal, centre - 1e-6 * normal
        assert body.winding_numbers(outside[None])[0] == pytest.approx(0.0, abs=1e-6)
        assert body.winding_numbers(inside[None])[0] == pytest.approx(1.0, abs=1e-6)


def test_winding_numbers_agree_with_the_convex_parts():
    body, parts = prism('you')
    rng = np.random.default_rng(5)
    points = rng.uniform(-0.5, 3.5, (2000, 3))
    inside = body.winding_numbers(points) > 0.5
    expected = np.zeros(len(points), dtype=bool)
    for low, high in parts:
        expected |= np.all((points > low) & (points < high), axis=1)
    assert np.array_equal(inside, expected)


SQUARE_VERTICES, SQUARE_FACETS = prism_parameters(SHAPES['square'][0])


def groups(facets):
    """Split a -1 separated facet list into lists of indices."""
    result, current = [], []
    for value in facets:
        if value == -1:
            result.append(current)
            current = []
        else:
            current.append(value)
    return result


def joined(facet_groups):
    return [v for group in facet_groups for v in group + [-1]]


def reversed_facets(facets, indices):
    return joined([g[::-1] if k in indices else g for k, g in enumerate(groups(facets))])


def without_facet(facets, index):
    return joined([g for k, g in enumerate(groups(facets)) if k != index])


@pytest.mark.parametrize('vertices, facets, parameter, problem', [
    (SQUARE_VERTICES[:-1], SQUARE_FACETS, 'platform_vertices', 'need 3 per vertex'),
    (SQUARE_VERTICES[:9], [0, 1, 2, -1], 'platform_vertices', 'at least 4 vertices'),
    ([float('nan')] + SQUARE_VERTICES[1:], SQUARE_FACETS, 'platform_vertices', 'not finite'),
    (SQUARE_VERTICES, [0, 1, 99, -1] + SQUARE_FACETS, 'platform_facets', 'index 99'),
    (SQUARE_VERTICES, [0, 1, -1] + SQUARE_FACETS, 'platform_facets', 'has 2 vertices'),
    (SQUARE_VERTICES, [0, 1, 1, 2, -1] + SQUARE_FACETS, 'platform_facets', 'repeats a vertex'),
    (SQUARE_VERTICES, [0, 1, 2, -1, 0, 2, 3, -1], 'platform_facets', 'cannot close'),
    (SQUARE_VERTICES, without_facet(SQUARE_FACETS, 2), 'platform_facets', 'not closed'),
    (SQUARE_VERTICES, reversed_facets(SQUARE_FACETS, {3}), 'platform_facets',
     'not consistently oriented'),
    (SQUARE_VERTICES, reversed_facets(SQUARE_FACETS, set(range(6))), 'platform_facets',
     'clockwise seen from outside'),
    (SQUARE_VERTICES[:2] + [1.1] + SQUARE_VERTICES[3:], SQUARE_FACETS, 'platform_facets',
     'not planar: a vertex is'),
])
def test_invalid_meshes_name_the_parameter_and_the_problem(vertices, facets, parameter,
                                                           problem):
    with pytest.raises(InputError) as raised:
        build(vertices, facets)
    assert raised.value.parameter == parameter and problem in raised.value.problem


def test_non_planar_facets_state_the_tolerance():
    vertices = SQUARE_VERTICES[:2] + [1.001] + SQUARE_VERTICES[3:]
    with pytest.raises(InputError, match=r'tolerance 3e-06, 1e-06 of the body diagonal'):
        build(vertices, SQUARE_FACETS)


def test_zero_area_and_self_intersecting_facets_are_refused():
    flat = [0.0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0]
    with pytest.raises(InputError, match='zero area'):
        build(flat, [0, 1, 2, -1, 0, 3, 1, -1, 1, 3, 2, -1, 0, 2, 3, -1])
    bow_tie = [0.0, 0, 0, 2, 2, 0, 2, 0, 0, 0, 1, 0, 0.5, 0.5, 1]
    with pytest.raises(InputError, match='self-intersecting'):
        build(bow_tie, [0, 1, 2, 3, -1, 0, 4, 1, -1, 1, 4, 2, -1, 2, 4, 3, -1, 3, 4, 0, -1])


def test_too_many_facets_are_refused():
    with pytest.raises(InputError, match=f'more than the {MAX_FACETS} accepted'):
        build(SQUARE_VERTICES, [0, 1, 2, -1] * (MAX_FACETS + 1))


def test_a_mesh_of_millions_is_refused_by_its_size_before_its_items_are_read():
    with pytest.raises(InputError, match='platform_facets: 4000000 indices, more than the 8192'):
        build(SQUARE_VERTICES, [0, 1, 2, -1] * 1_000_000)
    with pytest.raises(InputError, match='platform_vertices: 3000000 values, more than the '
                                         '12288 of 4096 vertices'):
        build([0.5] * 3_000_000, [0, 1, 2, -1])


def test_box_corners_must_be_ordered():
    with pytest.raises(InputError, match='not below maximum'):
        box_polyhedron([0, 0, 0], [1, -1, 1], 'obstacles.b.box')
