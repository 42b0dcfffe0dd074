"""
Steps 1–4 of the paper's §3.2 algorithm, for any set of lines in a plane.

Given lines and an exact membership test, find the pieces of the lines that border the region
(segments and rays, never truncated) and connect them into chains. A piece borders the region
when a point just to one side of it is inside and a point just to the other side is not. "Just"
is exact here: the two test points are closer to the piece than any other line, so they lie in
the two faces of the arrangement that share the piece. The handful of lines of a wire pair
makes plain Python floats faster than numpy here.
"""

from dataclasses import dataclass
import itertools
import math

import numpy as np


@dataclass(frozen=True)
class Line:
    """The line ``point + t * direction`` of the plane, with a unit ``direction``."""

    point: tuple
    direction: tuple

    @property
    def normal(self):
        """Return the unit normal: the direction turned by +90 degrees."""
        return (-self.direction[1], self.direction[0])

    def signed_distance(self, point):
        """Return the signed distance of a point to the line, positive on the normal's side."""
        return ((point[1] - self.point[1]) * self.direction[0]
                - (point[0] - self.point[0]) * self.direction[1])

    def at(self, t):
        """Return the point at parameter t."""
        return (self.point[0] + t * self.direction[0], self.point[1] + t * self.direction[1])

    def parameter(self, point):
        """Return the parameter of the projection of a point on the line."""
        return ((point[0] - self.point[0]) * self.direction[0]
                + (point[1] - self.point[1]) * self.direction[1])


def line_from_coefficients(a, b, c):
    """Return the line ``a x + b y + c = 0``, or None when (a, b) is zero."""
    norm = math.hypot(a, b)
    if norm == 0.0:
        return None
    nx, ny = a / norm, b / norm
    return Line(point=(-c / norm * nx, -c / norm * ny), direction=(ny, -nx))


@dataclass(frozen=True)
class Chain:
    """
    A connected part of a region's border: a polyline, possibly with rays at its ends.

    ``start_direction`` (``end_direction``) is None for a chain that starts (ends) at a
    vertex, else the direction of the ray that leaves ``vertices[0]`` (``vertices[-1]``)
    towards infinity. A closed chain repeats its first vertex at the end.
    """

    vertices: tuple
    start_direction: tuple = None
    end_direction: tuple = None


def region_border(lines, inside, tolerance):
    """
    Return the border of a region bounded by ``lines`` as a list of Chain.

    ``inside(points)`` is the exact membership test of the region for an (k, 2) array; it is
    called once, with the two test points of every piece of every line (step 3 (b)).
    ``tolerance`` is the distance below which two intersection points are one vertex
    (several lines through one point) and two lines coincide.
    """
    lines = _distinct(lines, tolerance)
    vertices, on_line = _vertices(lines, tolerance)
    candidates, tests = [], []
    for k, line in enumerate(lines):
        params = sorted({line.parameter(vertices[v]): v for v in on_line[k]}.items())
        stops = [(-math.inf, None)] + params + [(math.inf, None)]
        for (t0, v0), (t1, v1) in zip(stops, stops[1:]):
            candidates.append((k, t0, v0, t1, v1))
            tests.extend(_test_points(lines, k, t0, t1))
    sides = np.asarray(inside(np.array(tests, dtype=float).reshape(-1, 2)),
                       dtype=bool).reshape(-1, 2)
    pieces = [piece for piece, (one, other) in zip(candidates, sides) if one != other]
    return _connect(lines, vertices, pieces)


def _distinct(lines, tolerance):
    kept = []
    for line in lines:
        if line is None:
            continue
        duplicate = any(
            abs(line.direction[0] * other.direction[1] - line.direction[1] * other.direction[0])
            <= tolerance and abs(other.signed_distance(line.point)) <= tolerance
            for other in kept)
        if not duplicate:
            kept.append(line)
    return kept


def _vertices(lines, tolerance):
    vertices = []
    on_line = [set() for _ in lines]
    for k, m in itertools.combinations(range(len(lines)), 2):
        point = _intersection(lines[k], lines[m])
        if point is None:
            continue
        index = next((v for v, vertex in enumerate(vertices)
                      if math.hypot(vertex[0] - point[0], vertex[1] - point[1]) <= tolerance),
                     None)
        if index is None:
            index = len(vertices)
            vertices.append(point)
        on_line[k].add(index)
        on_line[m].add(index)
    return vertices, on_line


def _intersection(first, second):
    (dx, dy), (ex, ey) = first.direction, second.direction
    cross = dx * ey - dy * ex
    if cross == 0.0:
        return None
    ox, oy = second.point[0] - first.point[0], second.point[1] - first.point[1]
    return first.at((ox * ey - oy * ex) / cross)


def _test_points(lines, k, t0, t1):
    """Return the two points beside the middle of piece (t0, t1) of line k, one per side."""
    line = lines[k]
    if math.isinf(t0) and math.isinf(t1):
        t = 0.0
    elif math.isinf(t0):
        t = t1 - 1.0
    elif math.isinf(t1):
        t = t0 + 1.0
    else:
        t = 0.5 * (t0 + t1)
    middle = line.at(t)
    others = [abs(other.signed_distance(middle)) for m, other in enumerate(lines) if m != k]
    others = [distance for distance in others if distance > 0.0]
    offset = 0.5 * min(others) if others else 1.0
    nx, ny = line.normal
    return [(middle[0] + offset * nx, middle[1] + offset * ny),
            (middle[0] - offset * nx, middle[1] - offset * ny)]


def _connect(lines, vertices, pieces):
    """Step 4: join pieces that share a vertex into chains (rays at the open ends)."""
    unused = set(range(len(pieces)))
    at_vertex = {}
    for index, (_, _, v0, _, v1) in enumerate(pieces):
        for v in (v0, v1):
            if v is not None:
                at_vertex.setdefault(v, []).append(index)

    def walk(vertex):
        path = [vertex]
        while True:
            following = [p for p in at_vertex.get(vertex, []) if p in unused]
            if not following:
                return path, None
            index = following[0]
            unused.discard(index)
            k, _, v0, _, v1 = pieces[index]
            direction = lines[k].direction
            if vertex == v0:
                vertex, ray = v1, (direction if v1 is None else None)
            else:
                vertex, ray = v0, (_reversed(direction) if v0 is None else None)
            if vertex is None:
                return path, ray
            path.append(vertex)

    chains = []
    rays = [p for p in sorted(unused) if pieces[p][2] is None or pieces[p][4] is None]
    for index in rays + sorted(unused):
        if index not in unused:
            continue
        unused.discard(index)
        k, _, v0, _, v1 = pieces[index]
        direction = lines[k].direction
        if v0 is None and v1 is None:
            chains.append(Chain((lines[k].point,), _reversed(direction), direction))
        elif v0 is None:
            path, end = walk(v1)
            chains.append(_chain(vertices, path, _reversed(direction), end))
        elif v1 is None:
            path, end = walk(v0)
            chains.append(_chain(vertices, path, direction, end))
        else:
            path, _ = walk(v1)
            chains.append(_chain(vertices, [v0] + path, None, None))
    return chains


def _reversed(direction):
    return (-direction[0], -direction[1])


def _chain(vertices, path, start, end):
    return Chain(tuple(vertices[v] for v in path), start, end)
