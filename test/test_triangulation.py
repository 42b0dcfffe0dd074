"""Triangles of non-convex facets: ear clipping (old shapely) against the polygon itself."""

from fractions import Fraction
import math

from bodies import prism, SHAPES
from hypothesis import assume, example, given, strategies as st
import numpy as np
import pytest
import shapely
from shapely.geometry import Polygon

from wire_interference.errors import InputError
from wire_interference.geometry.triangulation import ear_clipping, polygon_triangles


@st.composite
def simple_polygons(draw):
    """
    Draw any simple polygon: distinct corners in any order, untangled by 2-opt moves.

    While two edges cross, the corners between them are reversed, which shortens the
    perimeter, so the loop ends, with a simple polygon; a drawn order that is simple
    already is kept as it is, so every simple polygon on the corners can be drawn, not
    only star-shaped ones. Orders with collinear corners that touch are left out.
    """
    count = draw(st.integers(3, 24))
    coordinate = st.floats(-2.0, 2.0, allow_nan=False, allow_subnormal=False)
    corners = draw(st.lists(st.tuples(coordinate, coordinate), min_size=count,
                            max_size=count, unique=True))
    order = list(range(count))
    untangled = False
    while not untangled:
        untangled = True
        for k in range(count):
            for m in range(k + 2, count if k else count - 1):
                p, q = corners[order[k]], corners[order[k + 1]]
                r, s = corners[order[m]], corners[order[(m + 1) % count]]
                if crosses(p, q, r, s):
                    order[k + 1:m + 1] = reversed(order[k + 1:m + 1])
                    untangled = False
    corners = [corners[k] for k in order]
    assume(simple(corners))
    return corners, Polygon(corners)


def simple(corners):
    """Whether the closed ring of corners is simple: edges meet only at shared corners."""
    count = len(corners)
    for k in range(count):
        p, q = corners[k], corners[(k + 1) % count]
        following = corners[(k + 2) % count]
        # Two consecutive edges share a corner and must not fold back onto each other.
        if orientation(p, q, following) == 0 and folds_back(p, q, following):
            return False
        for m in range(k + 2, count if k else count - 1):
            if touches(p, q, corners[m], corners[(m + 1) % count]):
                return False
    return ring_area(corners) != 0


def folds_back(a, b, c):
    """For collinear a, b, c: whether c lies on the side of b where a is."""
    return ((Fraction(a[0]) - Fraction(b[0])) * (Fraction(c[0]) - Fraction(b[0]))
            + (Fraction(a[1]) - Fraction(b[1])) * (Fraction(c[1]) - Fraction(b[1]))) > 0


def touches(p, q, r, s):
    """Whether closed segments pq and rs share a point (exact)."""
    d1, d2 = orientation(p, q, r), orientation(p, q, s)
    d3, d4 = orientation(r, s, p), orientation(r, s, q)
    if d1 * d2 < 0 and d3 * d4 < 0:
        return True
    return any(d == 0 and on_segment(a, b, c) for d, a, b, c in (
        (d1, p, q, r), (d2, p, q, s), (d3, r, s, p), (d4, r, s, q)))


def on_segment(a, b, c):
    """For c collinear with ab: whether c lies on the closed segment ab."""
    return (min(a[0], b[0]) <= c[0] <= max(a[0], b[0])
            and min(a[1], b[1]) <= c[1] <= max(a[1], b[1]))


def ring_area(corners):
    """Return twice the signed area of the ring, exactly."""
    return sum(Fraction(x0) * Fraction(y1) - Fraction(x1) * Fraction(y0)
               for (x0, y0), (x1, y1) in zip(corners, corners[1:] + corners[:1]))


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


#: Simple polygons with collinear corners 1e-233 and 1e-270 from an axis (found by
#: hypothesis): in floating point a turn's products underflow, and ear clipping found no
#: ear in the first and cut a clockwise triangle in the second.
UNDERFLOWING = (
    [(0.0, 2.0), (1.0, 2.0), (0.0, 0.75), (0.0, 0.5), (0.0, 4.167046794143121e-233),
     (1.0, 1.0), (1.0, 0.0), (0.0, -1.0), (0.0, -0.5), (0.5, 0.0), (0.0, 0.0), (0.0, -0.25),
     (-4.531364375159118e-270, 0.0), (-0.5, 0.0), (-1.0, -0.5), (0.0, 1.0), (0.0, 1.5),
     (-1.0, 0.0)],
    [(0.0, 0.0), (-4.531364375159118e-270, 0.0), (-0.5, 0.0), (-1.0, -1.0), (0.0, -0.25),
     (0.25, 0.0), (0.0, -0.5), (0.0, -1.0), (1.0, 0.0), (1.0, 1.0), (1.0, 2.0), (0.5, 1.0),
     (0.0, 0.75), (0.0, 1.0), (0.0, 2.0), (-1.0, 0.0), (0.0, 0.5),
     (0.0, 4.167046794143121e-233)])


@given(simple_polygons())
@example((SLIVER, Polygon(SLIVER)))
@example((UNDERFLOWING[0], Polygon(UNDERFLOWING[0])))
@example((UNDERFLOWING[1], Polygon(UNDERFLOWING[1])))
def test_ear_clipping_tiles_any_simple_polygon(case):
    corners, polygon = case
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
