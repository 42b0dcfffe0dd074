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
does not list); ``body_constraint_planes`` returns all of them.
"""

import dataclasses
from dataclasses import dataclass

import numpy as np

from wire_interference.bodies.planar_pieces import (concatenated, edge_shadow_pieces,
                                                    edge_shadow_pieces_per_apex, triangle_pieces)
from wire_interference.bodies.polyhedron import winding_numbers
from wire_interference.geometry.tolerances import BARYCENTRIC_SLACK, IN_PLANE, UNDERFLOW
from wire_interference.geometry.vectors import cross, dot


@dataclass(frozen=True, eq=False)
class BodyInterference:
    """
    The interference regions of n wires with one body, in the body's frame.

    ``incident[k, t]`` tells that apex k lies on triangle t (within the body's tolerance);
    the border of region k is covered by ``pieces[k]``: the body's triangles and the edge
    shadows seen from apex k (``planar_pieces.edge_shadow_pieces``). When the body is convex
    and every apex lies on its surface, T is exactly the apex plus the tangent cone of the
    body there, the intersection of the half-spaces of the facets through the apex, and
    ``cone_normals`` (n, f) holds their normals (zero rows pad): membership is then one
    comparison per facet instead of the segment and winding tests.
    """

    body: object
    apexes: np.ndarray
    incident: np.ndarray
    pieces: object
    cone_normals: np.ndarray = None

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
        near = self.pieces.distances(queries[..., None, :]).min(axis=-1)
        if self.cone_normals is not None:
            inside = dot(self.cone_normals, (queries - self.apexes)[..., None, :]).max(
                axis=-1) <= 0.0
        else:
            inside = segment_hits(self.apexes, queries, self.body.triangles,
                                  self.incident).any(axis=-1)
            inside |= winding_numbers(0.5 * (self.apexes + queries), self.body.triangles) > 0.5
        interfering = inside | (near <= self.tolerance)
        return interfering, np.where(interfering, 0.0, near)


def body_interference(body, apexes):
    """
    Return the BodyInterference of a body with wires fixed at ``apexes`` (n, 3).

    For a tangent cone (see BodyInterference) only the pieces in the planes of the facets
    through the apex border T, the facets' triangles and the shadows of their edges; the
    others are dropped.
    """
    apexes = np.asarray(apexes, dtype=float)
    incident = triangle_pieces(body.triangles).distances(apexes[:, None, :]) <= body.tolerance
    triangles = np.broadcast_to(body.triangles, (len(apexes),) + body.triangles.shape)
    edges = np.broadcast_to(body.edges, (len(apexes),) + body.edges.shape)
    through = _facets_through(body, incident)
    if through is None:
        pieces = concatenated([triangle_pieces(triangles),
                               edge_shadow_pieces(apexes, body.edges, body.tolerance)])
        return BodyInterference(body, apexes, incident, pieces)
    kept_triangles = through[:, body.triangle_facets]
    kept_edges = (_edge_facets(body)[None, :, :] & through[:, None, :]).any(axis=-1)
    width = int(max(kept_triangles.sum(axis=1).max(), 1)), int(max(kept_edges.sum(axis=1).max(),
                                                                   1))
    triangle_rows = _padded_rows(kept_triangles, width[0])
    edge_rows = _padded_rows(kept_edges, width[1])
    rows = np.arange(len(apexes))[:, None]
    kept = concatenated([
        _masked(triangle_pieces(triangles[rows, triangle_rows]), triangle_rows >= 0),
        _masked(edge_shadow_pieces_per_apex(apexes, edges[rows, edge_rows], body.tolerance),
                edge_rows >= 0)])
    normals = np.zeros((len(apexes), int(through.sum(axis=1).max()), 3))
    for k, row in enumerate(through):
        facets = np.flatnonzero(row)
        normals[k, :len(facets)] = body.facet_normals[facets]
    return BodyInterference(body, apexes, incident, kept, normals)


def _facets_through(body, incident):
    """Return (n, facets) facets through each apex when T is a tangent cone, else None."""
    if not body.convex or not incident.any(axis=1).all():
        return None
    through = np.zeros((len(incident), len(body.facets)), dtype=bool)
    apex, triangle = np.nonzero(incident)
    through[apex, body.triangle_facets[triangle]] = True
    return through


def _edge_facets(body):
    """Return (edges, facets): whether each distinct edge belongs to each facet."""
    index = {tuple(sorted(map(tuple, edge))): k for k, edge in enumerate(body.edges)}
    table = np.zeros((len(body.edges), len(body.facets)), dtype=bool)
    for f, facet in enumerate(body.facets):
        corners = body.vertices[list(facet)]
        for k in range(len(facet)):
            key = tuple(sorted((tuple(corners[k]), tuple(corners[(k + 1) % len(facet)]))))
            table[index[key], f] = True
    return table


def _padded_rows(mask, width):
    """Return, per row of a boolean mask, the indices of its true entries padded with -1."""
    rows = np.full((len(mask), width), -1)
    for k, row in enumerate(mask):
        kept = np.flatnonzero(row)
        rows[k, :len(kept)] = kept
    return rows


def _masked(pieces, present):
    """Return pieces with those not ``present`` marked invalid."""
    return dataclasses.replace(pieces, valid=pieces.valid & present)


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
    p = cross(np.broadcast_to(direction, direction.shape[:-2] + edge2.shape), edge2)
    determinant = dot(p, edge1)
    scale = (np.sqrt(dot(direction, direction)) * np.sqrt(dot(edge1, edge1))
             * np.sqrt(dot(edge2, edge2)))
    # A segment so short that the scale underflows cannot reach past its start.
    usable = (np.abs(determinant) > IN_PLANE * scale) & (scale > UNDERFLOW)
    inverse = np.where(usable, 1.0 / np.where(usable, determinant, 1.0), 0.0)
    offset = origin - v0
    u = dot(offset, p) * inverse
    q = cross(offset, np.broadcast_to(edge1, offset.shape))
    v = dot(direction, q) * inverse
    t = dot(q, edge2) * inverse
    slack = BARYCENTRIC_SLACK
    return (usable & ~excluded & (u >= -slack) & (v >= -slack) & (u + v <= 1.0 + slack)
            & (t >= 0.0) & (t <= 1.0))


def body_constraint_planes(apex, body):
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
