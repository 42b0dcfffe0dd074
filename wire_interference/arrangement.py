"""
Steps 1–4 of the paper's §3.2 algorithm, for any set of lines in a plane.

Given lines and an exact membership test, find the pieces of the lines that border the region
(segments and rays, never truncated) and connect them into chains. A piece borders the region
when a point just to one side of it is inside and a point just to the other side is not. "Just"
is exact here: the two test points are closer to the piece than any other line, so they lie in
the two faces of the arrangement that share the piece.
"""

from dataclasses import dataclass
import itertools
import math

import numpy as np


@dataclass(frozen=True)
class Line:
    """The line ``point + t * direction`` of the plane; ``normal`` is its unit normal."""

    point: np.ndarray
    direction: np.ndarray

    @property
    def normal(self):
        """Return the unit normal: the direction turned by +90 degrees."""
        return np.array([-self.direction[1], self.direction[0]])

    def signed_distance(self, points):
        """Return the signed distance of points to the line, positive on the normal's side."""
        return (np.asarray(points) - self.point) @ self.normal


def line_from_coefficients(a, b, c):
    """Return the line ``a x + b y + c = 0``, or None when (a, b) is zero."""
    norm = math.hypot(a, b)
    if norm == 0.0:
        return None
    normal = np.array([a, b]) / norm
    return Line(point=-c / norm * normal, direction=np.array([normal[1], -normal[0]]))


@dataclass(frozen=True)
class Chain:
    """
    A connected part of a region's border: a polyline, possibly with rays at its ends.

    ``start_direction`` (``end_direction``) is None for a chain that starts (ends) at a
    vertex, else the direction of the ray that leaves ``vertices[0]`` (``vertices[-1]``)
    towards infinity. A closed chain repeats its first vertex at the end.
    """

    vertices: tuple
    start_direction: np.ndarray = None
    end_direction: np.ndarray = None


def region_border(lines, inside, tolerance):
    """
    Return the border of a region bounded by ``lines`` as a list of Chain.

    ``inside(points)`` is the exact membership test of the region for an (k, 2) array.
    ``tolerance`` is the distance below which two intersection points are one vertex
    (several lines through one point) and two lines coincide.
    """
    lines = _distinct(lines, tolerance)
    vertices, on_line = _vertices(lines, tolerance)
    pieces = []
    for k, line in enumerate(lines):
        params = sorted({float((vertices[v] - line.point) @ line.direction): v
                         for v in on_line[k]}.items())
        stops = [(-math.inf, None)] + [(t, v) for t, v in params] + [(math.inf, None)]
        for (t0, v0), (t1, v1) in zip(stops, stops[1:]):
            if _borders(lines, k, t0, t1, inside):
                pieces.append((k, t0, v0, t1, v1))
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
                      if np.linalg.norm(vertex - point) <= tolerance), None)
        if index is None:
            index = len(vertices)
            vertices.append(point)
        on_line[k].add(index)
        on_line[m].add(index)
    return vertices, on_line


def _intersection(first, second):
    cross = first.direction[0] * second.direction[1] - first.direction[1] * second.direction[0]
    if cross == 0.0:
        return None
    offset = second.point - first.point
    t = (offset[0] * second.direction[1] - offset[1] * second.direction[0]) / cross
    return first.point + t * first.direction


def _borders(lines, k, t0, t1, inside):
    line = lines[k]
    if math.isinf(t0) and math.isinf(t1):
        t = 0.0
    elif math.isinf(t0):
        t = t1 - 1.0
    elif math.isinf(t1):
        t = t0 + 1.0
    else:
        t = 0.5 * (t0 + t1)
    middle = line.point + t * line.direction
    others = [abs(float(other.signed_distance(middle))) for m, other in enumerate(lines)
              if m != k]
    others = [distance for distance in others if distance > 0.0]
    offset = 0.5 * min(others) if others else 1.0
    sides = inside(np.array([middle + offset * line.normal, middle - offset * line.normal]))
    return bool(sides[0]) != bool(sides[1])


def _connect(lines, vertices, pieces):
    """Step 4: join pieces that share a vertex into chains (rays at the open ends)."""
    unused = set(range(len(pieces)))
    at_vertex = {}
    for index, (_, _, v0, _, v1) in enumerate(pieces):
        for v in (v0, v1):
            if v is not None:
                at_vertex.setdefault(v, []).append(index)

    def walk(index, vertex):
        path = [vertex]
        while True:
            following = [p for p in at_vertex.get(vertex, []) if p in unused]
            if not following:
                return path, None
            index = following[0]
            unused.discard(index)
            _, t0, v0, t1, v1 = pieces[index]
            if vertex == v0:
                vertex, ray = v1, (lines[pieces[index][0]].direction if v1 is None else None)
            else:
                vertex, ray = v0, (-lines[pieces[index][0]].direction if v0 is None else None)
            if vertex is None:
                return path, ray
            path.append(vertex)

    chains = []
    rays = [p for p in sorted(unused) if pieces[p][2] is None or pieces[p][4] is None]
    for index in rays + sorted(unused):
        if index not in unused:
            continue
        unused.discard(index)
        k, t0, v0, t1, v1 = pieces[index]
        direction = lines[k].direction
        if v0 is None and v1 is None:
            chains.append(Chain((tuple(lines[k].point),), -direction, direction))
            continue
        if v0 is None:
            path, end = walk(index, v1)
            chains.append(_chain(vertices, path, -direction, end))
        elif v1 is None:
            path, end = walk(index, v0)
            chains.append(_chain(vertices, path, direction, end))
        else:
            path, _ = walk(index, v1)
            chains.append(_chain(vertices, [v0] + path, None, None))
    return chains


def _chain(vertices, path, start, end):
    return Chain(tuple(tuple(vertices[v]) for v in path), start, end)
