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
import math

import numpy as np

from wire_interference.bodies.planar_pieces import (distances_to_pieces, edge_shadow_pieces,
                                                    edge_shadow_pieces_per_apex, piece_distance,
                                                    PIECE_WIDTH, triangle_pieces)
from wire_interference.bodies.polyhedron import winding_number
from wire_interference.geometry.jit import kernel
from wire_interference.geometry.tolerances import BARYCENTRIC_SLACK, IN_PLANE, UNDERFLOW

#: Columns of a wire's row of ``BodyInterference.ranges``: the half-open ranges of its edge
#: shadows, tangent-cone normals, triangle pieces (indices) and excluded triangles.
SHADOWS, CONES, TRIANGLES, EXCLUDED = 0, 2, 4, 6
RANGE_WIDTH = 8


@dataclass(frozen=True, eq=False)
class BodyInterference:
    """
    The interference regions T of n wires with one body, in the body's frame, as tables.

    Wire k is fixed at ``apexes[k]``; row k of ``ranges`` (n, RANGE_WIDTH) gives its entries
    of the other tables. The border of its T is covered by the packed pieces
    (``planar_pieces``) ``triangle_pieces[triangle_list[TRIANGLES range]]`` (the body's
    triangles) and ``shadow_pieces[SHADOWS range]`` (the edge shadows seen from the apex).
    When the body is convex and every apex lies on its surface, T is exactly the apex plus
    the tangent cone of the body there, the intersection of the half-spaces of the facets
    through the apex: ``cone_normals[CONES range]`` holds their normals, and membership is
    one comparison per facet; only the pieces in the planes of those facets border T. Else
    (an empty CONES range) membership is the segment [apex, q] against ``triangles`` (t, 9),
    less those carrying the apex (``excluded[EXCLUDED range]``), and the winding number of
    the body at the wire's middle.
    """

    body: object
    apexes: np.ndarray
    triangles: np.ndarray
    triangle_pieces: np.ndarray
    shadow_pieces: np.ndarray
    cone_normals: np.ndarray
    triangle_list: np.ndarray
    excluded: np.ndarray
    ranges: np.ndarray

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
        queries = np.ascontiguousarray(queries, dtype=float)
        flat = queries.reshape(-1, len(self.apexes), 3)
        interfering = np.empty(flat.shape[:2], dtype=np.bool_)
        margins = np.empty(flat.shape[:2])
        _evaluate_queries(self.apexes, self.tolerance, self.triangles, self.triangle_pieces,
                          self.shadow_pieces, self.cone_normals, self.triangle_list,
                          self.excluded, self.ranges, flat, interfering, margins)
        return interfering.reshape(queries.shape[:-1]), margins.reshape(queries.shape[:-1])


def body_interference(body, apexes):
    """
    Return the BodyInterference of a body with wires fixed at ``apexes`` (n, 3).

    Built once per geometry, with numpy: which triangles carry each apex, whether T is a
    tangent cone, and the pieces that border each T.
    """
    apexes = np.ascontiguousarray(apexes, dtype=float)
    n = len(apexes)
    packed_triangles = np.ascontiguousarray(triangle_pieces(body.triangles).packed())
    incident = distances_to_pieces(apexes, packed_triangles) <= body.tolerance
    through = _facets_through(body, incident)
    if through is None:
        kept_triangles = np.ones(incident.shape, dtype=bool)
        shadows = edge_shadow_pieces(apexes, body.edges, body.tolerance)
        cones = [np.zeros((0, 3))] * n
    else:
        kept_triangles = through[:, body.triangle_facets]
        kept_edges = (_edge_facets(body)[None, :, :] & through[:, None, :]).any(axis=-1)
        edge_rows = _padded_rows(kept_edges, int(max(kept_edges.sum(axis=1).max(), 1)))
        edges = np.broadcast_to(body.edges, (n,) + body.edges.shape)
        shadows = _masked(edge_shadow_pieces_per_apex(
            apexes, edges[np.arange(n)[:, None], edge_rows], body.tolerance), edge_rows >= 0)
        cones = [body.facet_normals[np.flatnonzero(row)] for row in through]
    packed_shadows = shadows.packed()
    tables = [_csr([packed_shadows[k][shadows.valid[k]] for k in range(n)], (PIECE_WIDTH,)),
              _csr(cones, (3,)),
              _csr([np.flatnonzero(row) for row in kept_triangles], ()),
              _csr([np.flatnonzero(row) for row in incident], ())]
    ranges = np.ascontiguousarray(np.column_stack(
        [column for _, starts in tables for column in (starts[:-1], starts[1:])]))
    (shadow_rows, cone_rows, triangle_list, excluded) = (values for values, _ in tables)
    return BodyInterference(body, apexes, np.ascontiguousarray(body.triangles.reshape(-1, 9)),
                            packed_triangles, shadow_rows, cone_rows,
                            triangle_list.astype(np.int64), excluded.astype(np.int64), ranges)


def _csr(entries, row_shape):
    """Return (the entries concatenated, their start offsets (len + 1,)) for a table."""
    starts = np.cumsum([0] + [len(entry) for entry in entries]).astype(np.int64)
    values = np.concatenate([np.asarray(e).reshape((-1,) + row_shape) for e in entries])
    return np.ascontiguousarray(values), starts


@kernel(inline=True)
def wire_body_contact(apexes, wire, x, y, z, tolerance, triangles, triangle_pieces,
                      shadow_pieces, cone_normals, triangle_list, excluded, ranges,
                      needed_below):
    """
    Return (interfering, margin) of the wire [apex, q = (x, y, z)] against a body.

    The apex is ``apexes[wire]`` and ``ranges[wire]`` (RANGE_WIDTH) its row of the body's
    tables (see BodyInterference); ``triangle_list`` and ``excluded`` hold indices into
    ``triangles`` and ``triangle_pieces``. Tables and rows are passed, never a row as an
    array, so that the per-pose path makes no array.

    Where T is a tangent cone and q lies beyond one of its facets' planes by more than
    ``needed_below`` (and the contact tolerance), that height is a lower bound of the margin
    (the cone lies behind each of its facets), and the margin is not computed: it is
    returned as minus the bound (``inf`` computes every margin).
    """
    ax, ay, az = apexes[wire, 0], apexes[wire, 1], apexes[wire, 2]
    cones = ranges[wire, CONES + 1] > ranges[wire, CONES]
    if cones:
        beyond = -math.inf
        for k in range(ranges[wire, CONES], ranges[wire, CONES + 1]):
            beyond = max(beyond, cone_normals[k, 0] * (x - ax) + cone_normals[k, 1] * (y - ay)
                         + cone_normals[k, 2] * (z - az))
        if beyond > needed_below and beyond > tolerance:
            return False, -beyond
        inside = beyond <= 0.0
    else:
        inside = _through_body(ax, ay, az, x, y, z, triangles, excluded,
                               ranges[wire, EXCLUDED], ranges[wire, EXCLUDED + 1])
    near = math.inf
    for k in range(ranges[wire, TRIANGLES], ranges[wire, TRIANGLES + 1]):
        near = min(near, piece_distance(triangle_pieces, triangle_list[k], x, y, z))
    for k in range(ranges[wire, SHADOWS], ranges[wire, SHADOWS + 1]):
        near = min(near, piece_distance(shadow_pieces, k, x, y, z))
    interfering = inside or near <= tolerance
    return interfering, 0.0 if interfering else near


@kernel
def _through_body(ax, ay, az, x, y, z, triangles, excluded, first, last):
    """
    Whether the wire [apex, q] passes through the body: the general test (not inlined).

    Its middle inside the body (winding number), or the segment through a triangle that
    does not carry the apex (not in ``excluded[first:last]``).
    """
    if winding_number(triangles, 0.5 * (ax + x), 0.5 * (ay + y), 0.5 * (az + z)) > 0.5:
        return True
    for t in range(len(triangles)):
        skip = False
        for k in range(first, last):
            skip = skip or excluded[k] == t
        if not skip and segment_hits_triangle(ax, ay, az, x, y, z, triangles, t):
            return True
    return False


@kernel
def _evaluate_queries(apexes, tolerance, triangles, triangle_pieces, shadow_pieces,
                      cone_normals, triangle_list, excluded, ranges, queries, interfering,
                      margins):
    """Fill (m, n) interfering and margins for queries (m, n, 3) of the n wires."""
    for m in range(queries.shape[0]):
        for k in range(queries.shape[1]):
            interfering[m, k], margins[m, k] = wire_body_contact(
                apexes, k, queries[m, k, 0], queries[m, k, 1], queries[m, k, 2], tolerance,
                triangles, triangle_pieces, shadow_pieces, cone_normals, triangle_list,
                excluded, ranges, math.inf)


@kernel(inline=True)
def segment_hits_triangle(sx, sy, sz, ex, ey, ez, triangles, t):
    """
    Return whether the segment [s, e] meets triangle ``triangles[t]`` (corners, 9 values).

    Möller–Trumbore: closed triangles (with BARYCENTRIC_SLACK), the segment from its start
    on. A segment lying in the triangle's plane does not count (its contact is a distance 0,
    which the margin reports), nor one so short that its scale underflows.
    """
    dx, dy, dz = ex - sx, ey - sy, ez - sz
    ax = triangles[t, 3] - triangles[t, 0]
    ay = triangles[t, 4] - triangles[t, 1]
    az = triangles[t, 5] - triangles[t, 2]
    bx = triangles[t, 6] - triangles[t, 0]
    by = triangles[t, 7] - triangles[t, 1]
    bz = triangles[t, 8] - triangles[t, 2]
    px, py, pz = dy * bz - dz * by, dz * bx - dx * bz, dx * by - dy * bx
    determinant = px * ax + py * ay + pz * az
    scale = (math.sqrt(dx * dx + dy * dy + dz * dz) * math.sqrt(ax * ax + ay * ay + az * az)
             * math.sqrt(bx * bx + by * by + bz * bz))
    if not (abs(determinant) > IN_PLANE * scale and scale > UNDERFLOW):
        return False
    inverse = 1.0 / determinant
    ox, oy, oz = sx - triangles[t, 0], sy - triangles[t, 1], sz - triangles[t, 2]
    u = (ox * px + oy * py + oz * pz) * inverse
    qx, qy, qz = oy * az - oz * ay, oz * ax - ox * az, ox * ay - oy * ax
    v = (dx * qx + dy * qy + dz * qz) * inverse
    along = (qx * bx + qy * by + qz * bz) * inverse
    slack = BARYCENTRIC_SLACK
    return (u >= -slack and v >= -slack and u + v <= 1.0 + slack and along >= 0.0
            and along <= 1.0)


def convex_region_halfspaces(apex, body):
    """
    Return (normals (k, 3), offsets (k,)) with T = {q : normals q <= offsets}, or None.

    For a convex body T is convex. An apex on the surface: T is the tangent cone there, the
    half-spaces of the facets through the apex. An apex outside: T is the body's shadow seen
    from it, {apex + t (x - apex) : x in the body, t >= 1}, the half-spaces of the facets
    that face the apex and of the planes through the apex and each silhouette edge (between
    a facet facing it and one that does not). None for a non-convex body, or an apex off the
    body but within the tolerance of a facet's plane (the silhouette is not decided).
    """
    if not body.convex:
        return None
    apex = np.asarray(apex, dtype=float)
    tolerance = body.tolerance
    heights = body.facet_normals @ apex - body.facet_offsets
    if np.all(heights <= tolerance):
        through = np.abs(heights) <= tolerance
        return body.facet_normals[through], body.facet_normals[through] @ apex
    if np.any(np.abs(heights) <= tolerance):
        return None
    front = heights > tolerance
    normals = list(body.facet_normals[front])
    offsets = list(body.facet_offsets[front])
    for edge, facets in zip(body.edges, _edge_facets(body)):
        if front[facets].sum() != 1:
            continue
        normal = np.cross(edge[0] - apex, edge[1] - edge[0])
        normal /= np.linalg.norm(normal)
        # The body lies behind the plane: orient it by its farthest vertex.
        sides = (body.vertices - apex) @ normal
        if sides[np.argmax(np.abs(sides))] > 0.0:
            normal = -normal
        normals.append(normal)
        offsets.append(float(normal @ apex))
    return np.array(normals).reshape(-1, 3), np.array(offsets)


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
    pieces = np.ascontiguousarray(triangle_pieces(body.triangles).packed())
    return distances_to_pieces(np.ascontiguousarray(points, dtype=float), pieces).min(axis=1)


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
