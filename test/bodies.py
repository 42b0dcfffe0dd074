"""Test bodies: prisms over convex and non-convex polygons, and a brute-force contact test."""

import numpy as np

from wire_interference.bodies.polyhedron import make_polyhedron

#: Polygons (counter-clockwise) and their decomposition into axis-aligned rectangles.
SHAPES = {
    'square': ([(0, 0), (2, 0), (2, 2), (0, 2)], [((0, 0), (2, 2))]),
    'ell': ([(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)],
            [((0, 0), (2, 1)), ((0, 0), (1, 2))]),
    'you': ([(0, 0), (3, 0), (3, 2), (2, 2), (2, 1), (1, 1), (1, 2), (0, 2)],
            [((0, 0), (3, 1)), ((0, 0), (1, 2)), ((2, 0), (3, 2))]),
}


def prism_parameters(polygon, low=0.0, high=1.0):
    """Return flat vertices and -1 separated facets of the prism over a polygon."""
    m = len(polygon)
    vertices = [float(v) for x, y in polygon for v in (x, y, high)]
    vertices += [float(v) for x, y in polygon for v in (x, y, low)]
    facets = list(range(m)) + [-1] + list(range(2 * m - 1, m - 1, -1)) + [-1]
    for k in range(m):
        following = (k + 1) % m
        facets += [m + k, m + following, following, k, -1]
    return vertices, facets


def prism(shape, low=0.0, high=1.0):
    """Return the Polyhedron of a named prism and its convex parts (boxes as corner pairs)."""
    polygon, rectangles = SHAPES[shape]
    vertices, facets = prism_parameters(polygon, low, high)
    body = make_polyhedron(vertices, facets, 'platform_vertices', 'platform_facets')
    parts = [(np.array([*a, low], dtype=float), np.array([*b, high], dtype=float))
             for a, b in rectangles]
    return body, parts


def segment_box_interval(start, end, low, high):
    """Return the parameter interval [t0, t1] of the segment inside a box, or None (Cyrus–Beck)."""
    t0, t1 = 0.0, 1.0
    start, end, low, high = (np.asarray(v, dtype=float).tolist()
                             for v in (start, end, low, high))
    direction = [b - a for a, b in zip(start, end)]
    for axis in range(3):
        if direction[axis] == 0.0:
            if not low[axis] <= start[axis] <= high[axis]:
                return None
            continue
        a = (low[axis] - start[axis]) / direction[axis]
        b = (high[axis] - start[axis]) / direction[axis]
        t0, t1 = max(t0, min(a, b)), min(t1, max(a, b))
        if t0 > t1:
            return None
    return t0, t1


def brute_contact(apex, query, parts, slack, exclusion):
    """
    Classify the wire [apex, query] against a union of boxes.

    A ball of radius ``exclusion`` around the apex, where an attached wire always touches, is
    left out.
    Returns 'hit' when the rest of the wire passes through a box shrunk by ``slack``,
    'miss' when it does not touch any box grown by ``slack``, and None in between.
    """
    length = float(np.linalg.norm(query - apex))
    if length <= exclusion:
        return None
    start = apex + (query - apex) * (exclusion / length)
    grown = [segment_box_interval(start, query, low - slack, high + slack)
             for low, high in parts]
    if all(interval is None for interval in grown):
        return 'miss'
    shrunk = [segment_box_interval(start, query, low + slack, high - slack)
              for low, high in parts]
    if any(interval is not None and interval[1] - interval[0] > 0.0 for interval in shrunk):
        return 'hit'
    return None


def region_distance(apex, query, parts):
    """
    Return the distance from ``query`` to the region T of a wire fixed at ``apex``.

    T, the free ends for which the wire [apex, q] touches the union of boxes ``parts`` at a
    point other than the apex, is closed up the union over the boxes of
    ``{apex + s (x - apex) : x in the box, s >= 1}``, each a convex set. Its distance to the
    query: for a given s the point ranges over the box ``apex + s (box - apex)``, so the
    nearest is a clamp per axis, and the squared distance is a sum of squared positive parts
    of affine functions of s: convex in s. A golden-section search
    over s in [1, 1e9] finds its minimum, box by box. Shares nothing with the package.
    """
    apex, query = (np.asarray(v, dtype=float) for v in (apex, query))
    offset = query - apex

    def squared(s, low, high):
        # Per axis, how far q - apex lies outside s (box - apex): no cancellation at large s.
        gap = np.maximum(0.0, np.maximum(s * (low - apex) - offset, offset - s * (high - apex)))
        return float(gap @ gap)

    ratio = (np.sqrt(5.0) - 1.0) / 2.0
    best = np.inf
    for low, high in parts:
        a, b = 1.0, 1e9
        c, d = b - ratio * (b - a), a + ratio * (b - a)
        fc, fd = squared(c, low, high), squared(d, low, high)
        for _ in range(200):
            if fc <= fd:
                b, d, fd = d, c, fc
                c = b - ratio * (b - a)
                fc = squared(c, low, high)
            else:
                a, c, fc = c, d, fd
                d = a + ratio * (b - a)
                fd = squared(d, low, high)
        best = min(best, fc, fd, squared(1.0, low, high))
    return float(np.sqrt(best))


def sphere_parameters(segments, rings, radius):
    """
    Return flat vertices and -1 separated facets of a polyhedral sphere.

    ``segments * rings`` facets: quadrilaterals between parallels (planar: two parallels and
    two meridians) and triangles at the poles, counter-clockwise seen from outside.
    """
    longitudes = np.linspace(0.0, 2.0 * np.pi, segments, endpoint=False)
    latitudes = np.linspace(-0.5 * np.pi, 0.5 * np.pi, rings + 1)[1:-1]
    vertices = [[0.0, 0.0, -radius]] + [
        [radius * np.cos(b) * np.cos(a), radius * np.cos(b) * np.sin(a), radius * np.sin(b)]
        for b in latitudes for a in longitudes] + [[0.0, 0.0, radius]]
    top = len(vertices) - 1

    def ring(r, k):
        return 1 + r * segments + k % segments

    facets = []
    for k in range(segments):
        facets += [0, ring(0, k + 1), ring(0, k), -1]
        for r in range(rings - 2):
            facets += [ring(r, k), ring(r, k + 1), ring(r + 1, k + 1), ring(r + 1, k), -1]
        facets += [ring(rings - 2, k), ring(rings - 2, k + 1), top, -1]
    return [float(v) for v in np.ravel(vertices)], facets
