"""Triangles of non-convex facets: ear clipping (old shapely) against the polygon itself."""

import math

from bodies import prism, SHAPES
from hypothesis import given, strategies as st
import numpy as np
import pytest
import shapely
from shapely.geometry import Polygon
from shapely.ops import unary_union

from wire_interference.errors import InputError
from wire_interference.triangulation import ear_clipping, polygon_triangles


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


def assert_tiles(corners, triangles, polygon):
    pieces = [Polygon([corners[k] for k in triple]) for triple in triangles]
    assert len(triangles) == len(corners) - 2
    assert all(len(set(triple)) == 3 for triple in triangles)
    assert sum(p.area for p in pieces) == pytest.approx(polygon.area, rel=1e-9, abs=1e-12)
    assert unary_union(pieces).symmetric_difference(polygon).area <= 1e-9 * polygon.area


@given(star_polygons())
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
