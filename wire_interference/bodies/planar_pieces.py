"""
Closed convex planar pieces in space and the distance from points to them, vectorised.

Each piece lies in a plane and is bounded by three elements, each a segment or a ray: a
triangle, or the "edge shadow" ``{apex + s (x - apex) : x on an edge, s >= 1}`` seen from a
point (§4: the positions of a wire's free end for which the wire passes through that edge).
Arrays have a leading batch shape S; ``distances`` broadcasts points of shape (..., 3)
against it.
"""

from dataclasses import dataclass

import numpy as np

from wire_interference.geometry.vectors import clip, dot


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

    def distances(self, points):
        """Return the distance of points (broadcasting to (*S, 3)) to each piece (*S)."""
        offset = points[..., None, :] - self.starts
        t = clip(dot(offset, self.directions) / self.lengths, 0.0, self.limits)
        nearest = offset - t[..., None] * self.directions
        element = np.sqrt(dot(nearest, nearest).min(axis=-1))
        inside = (dot(offset, self.inward) >= 0.0).all(axis=-1)
        height = np.abs(dot(points - self.origin, self.normal))
        return np.where(self.valid, np.where(inside, height, element), np.inf)


def concatenated(pieces, axis=-1):
    """Return the pieces of several batches joined along a batch axis (shapes broadcast)."""
    shape = np.broadcast_shapes(*(p.valid.shape[:-1] for p in pieces))

    def join(name):
        arrays = [getattr(p, name) for p in pieces]
        extra = arrays[0].ndim - pieces[0].valid.ndim
        return np.concatenate([np.broadcast_to(a, shape + a.shape[a.ndim - extra - 1:])
                               for a in arrays], axis=axis - extra)

    return PlanarPieces(*(join(name) for name in (
        'normal', 'origin', 'starts', 'directions', 'limits', 'inward', 'valid', 'lengths')))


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
                        dot(directions, directions))


def _unit(vectors):
    norm = np.linalg.norm(vectors, axis=-1, keepdims=True)
    return vectors / np.where(norm > 0.0, norm, 1.0)
