"""
Closed convex planar pieces in space, and the distance from a point to one.

Each piece lies in a plane and is bounded by three elements, each a segment or a ray: a
triangle, or the "edge shadow" ``{apex + s (x - apex) : x on an edge, s >= 1}`` seen from a
point (§4: the positions of a wire's free end for which the wire passes through that edge).
The pieces are built with numpy once per geometry, in batches of leading shape S, and packed
as rows of PIECE_WIDTH numbers for the kernel ``piece_distance``.
"""

from dataclasses import dataclass
import math

import numpy as np

from wire_interference.geometry.jit import kernel

#: Offsets of a packed piece's fields: normal (3), origin (3), then per element k = 0, 1, 2
#: its start (3 each), direction (3 each), limit, inward normal (3 each), squared length.
NORMAL, ORIGIN, STARTS, DIRECTIONS, LIMITS, INWARD, LENGTHS = 0, 3, 6, 15, 24, 27, 36
PIECE_WIDTH = 39


@dataclass(frozen=True, eq=False)
class PlanarPieces:
    """
    A batch of closed convex planar pieces, shape S.

    ``normal`` (*S, 3) is a unit normal and ``origin`` (*S, 3) a point of the plane. Element k
    of a piece is ``starts + t directions`` for t in [0, limits] (1 for a segment, inf for a
    ray); ``inward`` is its in-plane normal pointing into the piece; ``lengths`` are the
    squared lengths of the directions. ``valid`` masks pieces that exist (a degenerate edge
    shadow is kept as an invalid slot so that shapes stay rectangular).
    """

    normal: np.ndarray
    origin: np.ndarray
    starts: np.ndarray
    directions: np.ndarray
    limits: np.ndarray
    inward: np.ndarray
    valid: np.ndarray
    lengths: np.ndarray

    def packed(self):
        """Return the pieces as rows (*S, PIECE_WIDTH) for ``piece_distance``."""
        shape = self.valid.shape
        return np.concatenate([
            np.broadcast_to(self.normal, shape + (3,)),
            np.broadcast_to(self.origin, shape + (3,)),
            np.broadcast_to(self.starts, shape + (3, 3)).reshape(shape + (9,)),
            np.broadcast_to(self.directions, shape + (3, 3)).reshape(shape + (9,)),
            np.broadcast_to(self.limits, shape + (3,)),
            np.broadcast_to(self.inward, shape + (3, 3)).reshape(shape + (9,)),
            np.broadcast_to(self.lengths, shape + (3,))], axis=-1)


@kernel(inline=True)
def piece_distance(pieces, row, x, y, z):
    """
    Return the distance from the point (x, y, z) to the packed piece ``pieces[row]``.

    Inside the piece's three half-planes the distance is the height over its plane, outside
    it the distance to the nearest element (a segment, or a ray where the limit is inf).
    The table and the row are passed, not the row as an array, so that no array is made.
    """
    inside = True
    element = math.inf
    for k in range(3):
        ox = x - pieces[row, STARTS + 3 * k]
        oy = y - pieces[row, STARTS + 3 * k + 1]
        oz = z - pieces[row, STARTS + 3 * k + 2]
        dx = pieces[row, DIRECTIONS + 3 * k]
        dy = pieces[row, DIRECTIONS + 3 * k + 1]
        dz = pieces[row, DIRECTIONS + 3 * k + 2]
        t = min(max((ox * dx + oy * dy + oz * dz) / pieces[row, LENGTHS + k], 0.0),
                pieces[row, LIMITS + k])
        nx, ny, nz = ox - t * dx, oy - t * dy, oz - t * dz
        element = min(element, nx * nx + ny * ny + nz * nz)
        if (ox * pieces[row, INWARD + 3 * k] + oy * pieces[row, INWARD + 3 * k + 1]
                + oz * pieces[row, INWARD + 3 * k + 2]) < 0.0:
            inside = False
    if inside:
        return abs((x - pieces[row, ORIGIN]) * pieces[row, NORMAL]
                   + (y - pieces[row, ORIGIN + 1]) * pieces[row, NORMAL + 1]
                   + (z - pieces[row, ORIGIN + 2]) * pieces[row, NORMAL + 2])
    return math.sqrt(element)


@kernel
def distances_to_pieces(points, pieces):
    """Return the distances (m, P) of points (m, 3) to packed pieces (P, PIECE_WIDTH)."""
    distances = np.empty((len(points), len(pieces)))
    for m in range(len(points)):
        for k in range(len(pieces)):
            distances[m, k] = piece_distance(pieces, k, points[m, 0], points[m, 1],
                                             points[m, 2])
    return distances


def triangle_pieces(triangles):
    """Return the pieces of triangles (*S, 3, 3)."""
    a, b, c = triangles[..., 0, :], triangles[..., 1, :], triangles[..., 2, :]
    normal = _unit(np.cross(b - a, c - a))
    starts = np.stack([a, b, c], axis=-2)
    directions = np.stack([b - a, c - b, a - c], axis=-2)
    centre = (a + b + c) / 3.0
    limits = np.ones(starts.shape[:-1])
    return _with_inward(normal, a, starts, directions, limits, centre,
                        np.ones(normal.shape[:-1], dtype=bool))


def edge_shadow_pieces(apexes, edges, tolerance):
    """
    Return the edge shadows of edges (E, 2, 3) seen from apexes (n, 3): shape (n, E).

    A shadow is degenerate (invalid) when the apex lies within ``tolerance`` of the edge's
    line; the neighbouring facets' pieces then cover what it would.
    """
    return edge_shadow_pieces_per_apex(apexes, np.broadcast_to(
        edges, (len(apexes),) + edges.shape), tolerance)


def edge_shadow_pieces_per_apex(apexes, edges, tolerance):
    """Return the edge shadows of edges (n, E, 2, 3), row k seen from apex k: shape (n, E)."""
    apex = apexes[:, None, :]
    start, end = edges[:, :, 0, :], edges[:, :, 1, :]
    to_start, to_end = start - apex, end - apex
    cross = np.cross(to_start, to_end)
    edge_length = np.linalg.norm(end - start, axis=-1)
    valid = np.linalg.norm(cross, axis=-1) > tolerance * edge_length
    normal = _unit(np.where(valid[..., None], cross, [1.0, 0.0, 0.0]))
    shape = normal.shape[:-1]
    starts = np.stack(np.broadcast_arrays(start, start, end), axis=-2)
    directions = np.stack(np.broadcast_arrays(end - start, to_start, to_end), axis=-2)
    limits = np.broadcast_to(np.array([1.0, np.inf, np.inf]), (*shape, 3))
    inside = apex + 1.5 * (0.5 * (start + end) - apex)
    return _with_inward(normal, np.broadcast_to(start, normal.shape), starts, directions,
                        limits, inside, valid)


def _with_inward(normal, origin, starts, directions, limits, inside_point, valid):
    inward = np.cross(normal[..., None, :], directions)
    side = np.einsum('...kj,...kj->...k', inside_point[..., None, :] - starts, inward)
    inward = np.where((side < 0.0)[..., None], -inward, inward)
    directions = np.where(valid[..., None, None], directions, 1.0)
    return PlanarPieces(normal, origin, starts, directions, limits, inward, valid,
                        np.einsum('...i,...i->...', directions, directions))


def _unit(vectors):
    norm = np.linalg.norm(vectors, axis=-1, keepdims=True)
    return vectors / np.where(norm > 0.0, norm, 1.0)
