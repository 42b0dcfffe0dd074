"""
Interference between a wire and a polyhedral body (Merlet 2004, §4), exact.

One end of the wire is fixed relative to the body (the *apex*), the other end q moves:

- end-effector: in the platform frame the wire runs from its attachment b_j (apex) to the
  anchor seen from the platform, ``q = R^T (A_j - C)``;
- obstacle: in the base frame the wire runs from its anchor A_j (apex) to ``q = B_j``.

The *interference region* of the wire is ``T = {q : the segment [apex, q] touches the body at
a point other than the apex}``. An apex on the surface (on a facet, an edge or a vertex) is
where the wire is attached or anchored: touching there alone is not interference, but a
wire that runs along a facet, grazes an edge or enters the interior anywhere is. An apex
outside the body makes every contact count. An apex inside the body is refused by the robot's
validation. The border of T lies on the paper's constraint planes: the planes through the
apex and a body edge (eq. (4)), and the facet planes (the anchor reaching the body, which §4
does not list); ``constraint_planes`` returns all of them.
"""

from dataclasses import dataclass

import numpy as np

from wire_interference.planar_pieces import edge_shadow_pieces, triangle_pieces
from wire_interference.polyhedron import winding_numbers

#: Barycentric slack of the segment–triangle test, so that a wire through a mesh edge or
#: vertex hits at least one of the triangles that share it.
BARYCENTRIC_SLACK = 1e-12


@dataclass(frozen=True, eq=False)
class BodyInterference:
    """
    The interference regions of n wires with one body, in the body's frame.

    ``incident[k, t]`` tells that apex k lies on triangle t (within the body's tolerance);
    the border of region k is covered by the triangles and by ``shadows[k]``, the edge
    shadows seen from apex k (``planar_pieces.edge_shadow_pieces``).
    """

    body: object
    apexes: np.ndarray
    incident: np.ndarray
    triangles: object
    shadows: object

    @property
    def tolerance(self):
        """Return the contact tolerance: the body's mesh tolerance."""
        return self.body.tolerance

    def evaluate(self, queries):
        """
        Return (interfering, margin) for free ends ``queries`` of shape (..., n, 3).

        ``margin`` is the distance from q to the region T (0 inside): how far the free end,
        and so the platform point C at fixed orientation, can move before the wire touches the
        body. ``interfering`` is q in T, contact within the tolerance included.
        """
        queries = np.asarray(queries, dtype=float)
        near = np.minimum(
            self.triangles.distances(queries[..., None, :]).min(axis=-1),
            self.shadows.distances(queries[..., None, :]).min(axis=-1))
        crossing = segment_hits(self.apexes, queries, self.body.triangles,
                                self.incident).any(axis=-1)
        middle = winding_numbers(0.5 * (self.apexes + queries), self.body.triangles) > 0.5
        interfering = crossing | middle | (near <= self.tolerance)
        return interfering, np.where(interfering, 0.0, near)


def body_interference(body, apexes):
    """Return the BodyInterference of a body with wires fixed at ``apexes`` (n, 3)."""
    apexes = np.asarray(apexes, dtype=float)
    triangles = triangle_pieces(body.triangles)
    incident = triangles.distances(apexes[:, None, :]) <= body.tolerance
    shadows = edge_shadow_pieces(apexes, body.edges, body.tolerance)
    return BodyInterference(body, apexes, incident, triangles, shadows)


def surface_distances(body, points):
    """Return the distance of points (k, 3) to the surface of a body."""
    return triangle_pieces(body.triangles).distances(
        np.asarray(points, dtype=float)[:, None, :]).min(axis=-1)


def segment_hits(starts, ends, triangles, excluded):
    """
    Return whether segments [starts, ends] (..., n, 3) meet triangles (t, 3, 3): (..., n, t).

    Möller–Trumbore, closed triangles (with BARYCENTRIC_SLACK), segments from their start
    on. A segment lying in a triangle's plane does not count (its contact is a distance 0,
    which the margin reports). ``excluded`` (n, t) masks triangles that carry the start.
    """
    origin = np.broadcast_to(starts, np.shape(ends))[..., None, :]
    direction = (ends - starts)[..., None, :]
    v0 = triangles[:, 0, :]
    edge1, edge2 = triangles[:, 1, :] - v0, triangles[:, 2, :] - v0
    p = np.cross(direction, edge2)
    determinant = np.einsum('...j,...j->...', p, edge1)
    scale = (np.linalg.norm(direction, axis=-1) * np.linalg.norm(edge1, axis=-1)
             * np.linalg.norm(edge2, axis=-1))
    usable = np.abs(determinant) > 1e-12 * scale
    inverse = np.where(usable, 1.0 / np.where(usable, determinant, 1.0), 0.0)
    offset = origin - v0
    u = np.einsum('...j,...j->...', offset, p) * inverse
    q = np.cross(offset, edge1)
    v = np.einsum('...j,...j->...', direction, q) * inverse
    t = np.einsum('...j,...j->...', q, edge2) * inverse
    slack = BARYCENTRIC_SLACK
    return (usable & ~excluded & (u >= -slack) & (v >= -slack) & (u + v <= 1.0 + slack)
            & (t >= 0.0) & (t <= 1.0))


def constraint_planes(apex, body):
    """
    Return the constraint planes of §4 for a wire fixed at ``apex``: (normals, offsets).

    In the body's frame, with q the free end and f = V_{k+1} - V_k for facet edge k, and
    ``nu = (V_k - apex) x f``: eq. (4)'s condition ``nu . (q - apex) = 0`` (q, apex and the
    edge coplanar), the numerators N(l_l) (plane through the edge, normal ``f x nu``) and
    N(l_m) (through V_k and the apex, normal ``(apex - V_k) x nu``), the denominator
    D(l_l) (through the apex, normal ``f x nu``); per facet eq. (3), ``n^i . (q - apex) = 0``;
    and, beyond §4, the facet planes themselves (the free end reaching the body). A plane is
    ``normal . q = offset``. Degenerate planes (apex on an edge's line) are left out.
    """
    normals, offsets = [], []

    def add(normal, point):
        length = np.linalg.norm(normal)
        if length > 0.0:
            normals.append(normal / length)
            offsets.append(float(normal @ point) / length)

    tolerance = body.tolerance
    for index, facet in enumerate(body.facets):
        corners = body.vertices[list(facet)]
        for k in range(len(facet)):
            start, end = corners[k], corners[(k + 1) % len(facet)]
            edge = end - start
            nu = np.cross(start - apex, edge)
            if np.linalg.norm(nu) <= tolerance * np.linalg.norm(edge):
                continue
            add(nu, apex)
            add(np.cross(edge, nu), start)
            add(np.cross(apex - start, nu), start)
            add(np.cross(edge, nu), apex)
        add(body.facet_normals[index], apex)
        add(body.facet_normals[index], corners[0])
    return np.array(normals).reshape(-1, 3), np.array(offsets)
