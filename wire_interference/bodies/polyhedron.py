"""
Closed polyhedral bodies: the end-effector of §4 and fixed obstacles.

A body is given by vertices and facets; each facet lists vertex indices counter-clockwise seen
from outside, so that its outward normal n^i (§4) follows from the order. Facets may be
non-convex polygons and the body may be non-convex. Construction validates the mesh and
raises InputError naming the parameter: indices out of range, facets with fewer than 3
vertices, non-planar or zero-area or self-intersecting facets, a surface that is not closed or
not consistently oriented, or one oriented inwards.
"""

from collections import Counter
from dataclasses import dataclass
import math

import numpy as np
from shapely.geometry import Polygon

from wire_interference.errors import InputError
from wire_interference.geometry.jit import kernel
from wire_interference.geometry.tolerances import MESH_TOLERANCE
from wire_interference.geometry.triangulation import polygon_triangles

#: Largest accepted number of facets: the per-pose work grows with it.
MAX_FACETS = 1024
#: Largest accepted numbers of vertices and of facet index entries (-1 separators included).
MAX_VERTICES = 4096
MAX_FACET_INDICES = 8 * MAX_FACETS


@dataclass(frozen=True, eq=False)
class Polyhedron:
    """
    A validated closed body.

    ``triangles`` (t, 3, 3) decompose the facets (non-convex ones by
    ``geometry.triangulation.polygon_triangles``) with ``triangle_facets`` the facet of each;
    ``edges`` (k, 2, 3) are the distinct facet edges; ``facet_normals`` are unit and outward,
    and facet i lies on the plane ``facet_normals[i] . x = facet_offsets[i]``.
    """

    vertices: np.ndarray
    facets: tuple
    triangles: np.ndarray
    triangle_facets: np.ndarray
    edges: np.ndarray
    facet_normals: np.ndarray
    facet_offsets: np.ndarray
    diagonal: float
    convex: bool

    @property
    def tolerance(self):
        """Return the mesh tolerance as a length: MESH_TOLERANCE x the bounding diagonal."""
        return MESH_TOLERANCE * self.diagonal

    def winding_numbers(self, points):
        """Return the winding number of the surface around points (m, 3): 1 inside, 0 out."""
        return winding_numbers(np.ascontiguousarray(self.triangles.reshape(-1, 9)),
                               np.ascontiguousarray(points, dtype=float).reshape(-1, 3))


def make_polyhedron(vertices, facets, vertices_parameter, facets_parameter):
    """
    Return a validated Polyhedron from flat parameter values.

    ``vertices`` is a flat list of 3m doubles, ``facets`` a flat list of vertex indices with
    -1 ending each facet (a trailing -1 is optional).
    """
    if len(vertices) > 3 * MAX_VERTICES:
        raise InputError(vertices_parameter, f'{len(vertices)} values, more than the '
                                             f'{3 * MAX_VERTICES} of {MAX_VERTICES} vertices')
    if len(facets) > MAX_FACET_INDICES:
        raise InputError(facets_parameter, f'{len(facets)} indices, more than the '
                                           f'{MAX_FACET_INDICES} accepted')
    points = np.asarray(vertices, dtype=float).ravel()
    if points.size % 3 or points.size < 12:
        raise InputError(vertices_parameter,
                         f'{points.size} values: need 3 per vertex and at least 4 vertices')
    if not np.all(np.isfinite(points)):
        raise InputError(vertices_parameter, 'a coordinate is not finite')
    points = points.reshape(-1, 3)
    polygons = split_facets(facets, len(points), facets_parameter)
    diagonal = float(np.linalg.norm(np.ptp(points, axis=0)))
    if diagonal == 0.0:
        raise InputError(vertices_parameter, 'all vertices coincide')
    tolerance = MESH_TOLERANCE * diagonal
    normals, offsets, triangles, owners = [], [], [], []
    for index, polygon in enumerate(polygons):
        normal, offset = _facet_plane(points[list(polygon)], index, tolerance, facets_parameter)
        normals.append(normal)
        offsets.append(offset)
        for triangle in _triangulate(points, polygon, normal, index, facets_parameter):
            triangles.append(points[list(triangle)])
            owners.append(index)
    _check_closed_and_oriented(polygons, facets_parameter)
    triangles = np.array(triangles)
    volume = float(np.einsum('ij,ij->i', triangles[:, 0],
                             np.cross(triangles[:, 1], triangles[:, 2])).sum()) / 6.0
    if volume <= 0.0:
        raise InputError(facets_parameter,
                         'the facets are clockwise seen from outside (the enclosed volume is '
                         'negative): list each facet counter-clockwise')
    normals, offsets = np.array(normals), np.array(offsets)
    convex = bool(np.all(points @ normals.T - offsets <= tolerance))
    return Polyhedron(points, tuple(polygons), triangles, np.array(owners),
                      _edges(points, polygons), normals, offsets, diagonal, convex)


def box_polyhedron(minimum, maximum, parameter):
    """Return the axis-aligned box between two corners as a Polyhedron."""
    low, high = np.asarray(minimum, dtype=float), np.asarray(maximum, dtype=float)
    if not (np.all(np.isfinite(low)) and np.all(np.isfinite(high))):
        raise InputError(parameter, 'a coordinate is not finite')
    if not np.all(low < high):
        raise InputError(parameter, f'minimum {low.tolist()} is not below maximum '
                                    f'{high.tolist()} on every axis')
    corners = [[(low, high)[bit >> axis & 1][axis] for axis in range(3)] for bit in range(8)]
    facets = [0, 2, 3, 1, -1, 4, 5, 7, 6, -1, 0, 1, 5, 4, -1, 2, 6, 7, 3, -1,
              0, 4, 6, 2, -1, 1, 3, 7, 5, -1]
    return make_polyhedron(np.ravel(corners), facets, parameter, parameter)


def split_facets(flat, vertex_count, parameter):
    """Split a -1 separated index list into facets, checking counts and indices."""
    facets, current = [], []
    for value in list(flat) + ([-1] if len(flat) and flat[-1] != -1 else []):
        if value == -1:
            if len(current) < 3:
                raise InputError(parameter, f'facet {len(facets)} has {len(current)} '
                                            'vertices, at least 3 are needed')
            if len(set(current)) != len(current):
                raise InputError(parameter, f'facet {len(facets)} repeats a vertex')
            facets.append(tuple(current))
            current = []
        elif not 0 <= value < vertex_count:
            raise InputError(parameter, f'index {value} in facet {len(facets)} is out of range '
                                        f'(0..{vertex_count - 1}, or -1 to end a facet)')
        else:
            current.append(int(value))
    if len(facets) < 4:
        raise InputError(parameter, f'{len(facets)} facets cannot close a body (4 at least)')
    if len(facets) > MAX_FACETS:
        raise InputError(parameter, f'{len(facets)} facets, more than the {MAX_FACETS} accepted')
    return facets


@kernel
def winding_number(triangles, x, y, z):
    """
    Return the winding number of a closed mesh (t, 9) around a point: 1 inside, 0 outside.

    The sum of the solid angles of the triangles (van Oosterom and Strackee) over 2 pi.
    """
    total = 0.0
    for t in range(len(triangles)):
        ax, ay, az = triangles[t, 0] - x, triangles[t, 1] - y, triangles[t, 2] - z
        bx, by, bz = triangles[t, 3] - x, triangles[t, 4] - y, triangles[t, 5] - z
        cx, cy, cz = triangles[t, 6] - x, triangles[t, 7] - y, triangles[t, 8] - z
        la = math.sqrt(ax * ax + ay * ay + az * az)
        lb = math.sqrt(bx * bx + by * by + bz * bz)
        lc = math.sqrt(cx * cx + cy * cy + cz * cz)
        numerator = (ax * (by * cz - bz * cy) + ay * (bz * cx - bx * cz)
                     + az * (bx * cy - by * cx))
        denominator = (la * lb * lc + (ax * bx + ay * by + az * bz) * lc
                       + (ax * cx + ay * cy + az * cz) * lb + (bx * cx + by * cy + bz * cz) * la)
        total += math.atan2(numerator, denominator)
    return total / (2.0 * math.pi)


@kernel
def winding_numbers(triangles, points):
    """Return the winding numbers of a closed mesh (t, 9) around points (m, 3)."""
    numbers = np.empty(len(points))
    for m in range(len(points)):
        numbers[m] = winding_number(triangles, points[m, 0], points[m, 1], points[m, 2])
    return numbers


def _facet_plane(corners, index, tolerance, parameter):
    """Return the unit outward normal and offset of a facet (Newell's method), validated."""
    following = np.roll(corners, -1, axis=0)
    newell = np.array([
        np.sum((corners[:, 1] - following[:, 1]) * (corners[:, 2] + following[:, 2])),
        np.sum((corners[:, 2] - following[:, 2]) * (corners[:, 0] + following[:, 0])),
        np.sum((corners[:, 0] - following[:, 0]) * (corners[:, 1] + following[:, 1]))])
    area = 0.5 * float(np.linalg.norm(newell))
    if area <= tolerance ** 2:
        raise InputError(parameter, f'facet {index} has zero area')
    normal = newell / (2.0 * area)
    centre = corners.mean(axis=0)
    off_plane = float(np.abs((corners - centre) @ normal).max())
    if off_plane > tolerance:
        raise InputError(parameter, f'facet {index} is not planar: a vertex is {off_plane:.3g} '
                                    f'from its plane (tolerance {tolerance:.3g}, '
                                    f'{MESH_TOLERANCE:g} of the body diagonal)')
    return normal, float(normal @ centre)


def _triangulate(points, polygon, normal, index, parameter):
    """Return the triangles (vertex index triples, counter-clockwise) of a planar facet."""
    corners = points[list(polygon)]
    turns = np.cross(corners - np.roll(corners, 1, axis=0),
                     np.roll(corners, -1, axis=0) - corners) @ normal
    axis = int(np.argmax(np.abs(normal)))
    kept = [k for k in range(3) if k != axis]
    flat = [tuple(xy) for xy in corners[:, kept]]
    shape = Polygon(flat)
    if not shape.is_valid:
        raise InputError(parameter, f'facet {index} is self-intersecting')
    if np.all(turns >= 0.0):
        triangles = [(polygon[0], polygon[k], polygon[k + 1])
                     for k in range(1, len(polygon) - 1)]
    else:
        triangles = []
        for triple in polygon_triangles(flat, parameter, index):
            corner = [polygon[k] for k in triple]
            a, b, c = points[corner]
            triangles.append(tuple(corner if np.cross(b - a, c - a) @ normal > 0.0
                                   else corner[::-1]))
    return [t for t in triangles if _area(points[list(t)]) > 0.0]


def _area(triangle):
    a, b, c = triangle
    return 0.5 * float(np.linalg.norm(np.cross(b - a, c - a)))


def _check_closed_and_oriented(polygons, parameter):
    directed = Counter((p[k], p[(k + 1) % len(p)]) for p in polygons for k in range(len(p)))
    for (a, b), count in directed.items():
        if count > 1:
            raise InputError(parameter, f'edge {a}-{b} runs the same way in {count} facets: '
                                        'the facets are not consistently oriented')
        if (b, a) not in directed:
            raise InputError(parameter, f'edge {a}-{b} borders one facet only: the surface is '
                                        'not closed')


def _edges(points, polygons):
    pairs = sorted({tuple(sorted((p[k], p[(k + 1) % len(p)])))
                    for p in polygons for k in range(len(p))})
    return np.array([[points[a], points[b]] for a, b in pairs])
