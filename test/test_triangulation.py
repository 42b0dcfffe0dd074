"""Triangles of non-convex facets: ear clipping (old shapely) against the polygon itself."""

from fractions import Fraction
import math

from bodies import prism, SHAPES
from hypothesis import example, given, strategies as st
import numpy as np
import pytest
import shapely
from shapely.geometry import Polygon

from wire_interference.errors import InputError
from wire_interference.geometry.triangulation import ear_clipping, polygon_triangles


@st.composite
def star_polygons(draw):
    """Draw a simple polygon: corners at increasing angles around the origin, random radii."""
    count = draw(st.integers(3, 24))
    angles = sorted(draw(st.lists(st.floats(0.0, 2.0 * math.pi, exclude_max=True),
                                  min_size=count, max_size=count, unique=True)))
    radii = draw(st.lists(st.floats(0.1, 2.0), min_size=count, max_size=count))
    corners = [(r * math.cos(a), r * math.sin(a)) for a, r in zip(angles, radii)]
    polygon = Polygon(corners)
    if draw(st.booleans()):
        corners.reverse()
    return corners, polygon


def orientation(a, b, c):
    """Return the exact sign of the turn a -> b -> c (rationals: no rounding)."""
    (ax, ay), (bx, by), (cx, cy) = ((Fraction(x), Fraction(y)) for x, y in (a, b, c))
    turn = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    return (turn > 0) - (turn < 0)


def crosses(p, q, r, s):
    """Whether segments pq and rs cross at a point interior to both (exact)."""
    return (orientation(p, q, r) * orientation(p, q, s) < 0
            and orientation(r, s, p) * orientation(r, s, q) < 0)


def inside(point, ring):
    """Whether a point strictly inside a triangle of the ring is inside the ring (exact)."""
    x, y = (Fraction(v) for v in point)
    count = 0
    for (x0, y0), (x1, y1) in zip(ring, ring[1:] + ring[:1]):
        x0, y0, x1, y1 = (Fraction(v) for v in (x0, y0, x1, y1))
        if (y0 > y) != (y1 > y) and x < x0 + (y - y0) * (x1 - x0) / (y1 - y0):
            count += 1
    return count % 2 == 1


def assert_tiles(corners, triangles, polygon):
    """
    Check exactly, with rationals, that the triangles tile the polygon.

    Counter-clockwise triangles (or slivers of zero area) whose edges cross no edge of the
    polygon, whose centroids lie inside it, whose interiors are disjoint (a separating edge
    for every two) and whose areas add up to the polygon's tile it. (GEOS is no oracle here:
    with a corner at 1e-207 it overlays two disjoint triangles as overlapping.)
    """
    assert len(triangles) == len(corners) - 2
    assert all(len(set(triple)) == 3 for triple in triangles)
    points = [[corners[k] for k in triple] for triple in triangles]
    assert all(orientation(*triangle) >= 0 for triangle in points)
    ring = list(corners)
    edges = list(zip(ring, ring[1:] + ring[:1]))
    solid = [t for t in points if orientation(*t) > 0]
    for triangle in solid:
        assert not any(crosses(p, q, r, s) for p, q in zip(triangle, triangle[1:] + triangle[:1])
                       for r, s in edges)
        assert inside([sum(Fraction(v[axis]) for v in triangle) / 3 for axis in (0, 1)], ring)
    for k, first in enumerate(solid):
        for second in solid[k + 1:]:
            assert any(all(orientation(a, b, p) <= 0 for p in other)
                       for one, other in ((first, second), (second, first))
                       for a, b in zip(one, one[1:] + one[:1]))

    def doubled_area(triangle):
        (ax, ay), (bx, by), (cx, cy) = ((Fraction(x), Fraction(y)) for x, y in triangle)
        return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)

    shoelace = abs(sum(Fraction(x0) * Fraction(y1) - Fraction(x1) * Fraction(y0)
                       for (x0, y0), (x1, y1) in edges))
    assert sum(doubled_area(t) for t in points) == shoelace
    assert float(shoelace) / 2 == pytest.approx(polygon.area, rel=1e-9)


#: A polygon with corners 1e-207 and 1e-138 from the x axis, drawn on a fresh hypothesis
#: database: GEOS overlays two of its triangles as overlapping.
SLIVER = [(2.0, 0.0), (1.0, 3.384206197498804e-207), (1.0, 2.998845345862215e-138),
          (0.5403023058681398, 0.8414709848078965), (-0.4161468365471424, 0.9092974268256817),
          (0.28366218546322625, -0.9589242746631385)]


@given(star_polygons())
@example((SLIVER, Polygon(SLIVER)))
def test_ear_clipping_tiles_any_simple_polygon(case):
    corners, polygon = case
    if not polygon.is_valid or polygon.area < 1e-3:
        return
    assert_tiles(corners, ear_clipping(corners), polygon)


@pytest.mark.parametrize('shape', sorted(SHAPES))
def test_the_test_prisms_get_the_same_body_without_constrained_delaunay(shape, monkeypatch):
    with_delaunay, _ = prism(shape)
    monkeypatch.delattr(shapely, 'constrained_delaunay_triangles', raising=False)
    with_ears, _ = prism(shape)
    assert len(with_ears.triangles) == len(with_delaunay.triangles)
    points = np.random.default_rng(1).uniform(-0.5, 3.5, (200, 3))
    assert np.array_equal(with_ears.winding_numbers(points) > 0.5,
                          with_delaunay.winding_numbers(points) > 0.5)


def test_a_large_non_convex_facet_without_constrained_delaunay_is_refused(monkeypatch):
    monkeypatch.delattr(shapely, 'constrained_delaunay_triangles', raising=False)
    corners = [(math.cos(a) * (1.0 + 0.5 * (k % 2)), math.sin(a) * (1.0 + 0.5 * (k % 2)))
               for k, a in enumerate(np.linspace(0.0, 2.0 * math.pi, 300, endpoint=False))]
    with pytest.raises(InputError, match='non-convex facet 3 has 300 corners: more than 256'):
        polygon_triangles(corners, 'platform_facets', 3)
