"""
The per-pose figures computed the slow, obvious way: numpy, pair by pair, body by body.

It began as the numpy code the package ran before its compiled kernels (issue 12) and is
changed with every rule the kernels change (the crossing check's end test and flat branch,
for instance): the obvious form of the same rules, which the kernels are tested against. It
shares only the robot's and the bodies' construction with them. The body test is the general
one for every wire (segment against every triangle, winding number, distance to every
triangle and edge shadow), without the tangent-cone shortcut the kernels take for convex
bodies.
"""

import math

import numpy as np

from wire_interference.bodies.planar_pieces import (edge_shadow_pieces, PlanarPieces,
                                                    triangle_pieces)
from wire_interference.geometry.tolerances import (BARYCENTRIC_SLACK, FLAT_DETERMINANT, IN_PLANE,
                                                   RELATIVE_TOLERANCE, TINY, UNDERFLOW)
from wire_interference.wires.pair import PairKind


def cross(a, b):
    """Return the cross products of arrays of 3-vectors (last axis)."""
    return np.cross(a, b)


def dot(a, b):
    """Return the dot products along the last axis."""
    return np.einsum('...i,...i->...', a, b)


def clip(values, low, high):
    """Return values clipped to [low, high]."""
    return np.minimum(np.maximum(values, low), high)


def segment_distances(starts_a, vectors_a, starts_b, vectors_b):
    """Return the distances between segments ``s + t v`` (t in [0, 1]) of two arrays, row-wise."""
    r = starts_a - starts_b
    a = dot(vectors_a, vectors_a)
    e = dot(vectors_b, vectors_b)
    b = dot(vectors_a, vectors_b)
    c = dot(vectors_a, r)
    f = dot(vectors_b, r)
    point_a, point_b = a <= TINY, e <= TINY
    a_safe, e_safe = np.where(point_a, 1.0, a), np.where(point_b, 1.0, e)
    normal = cross(vectors_a, vectors_b)
    area = dot(normal, normal)
    general = area > 0.0
    s = np.where(general, clip(dot(cross(vectors_b, r), normal) / np.where(general, area, 1.0),
                               0.0, 1.0), 0.0)
    t = (b * s + f) / e_safe
    s = np.where(t < 0.0, clip(-c / a_safe, 0.0, 1.0),
                 np.where(t > 1.0, clip((b - c) / a_safe, 0.0, 1.0), s))
    t = clip(t, 0.0, 1.0)
    s = np.where(point_a, 0.0, np.where(point_b, clip(-c / a_safe, 0.0, 1.0), s))
    t = np.where(point_b, 0.0, np.where(point_a, clip(f / e_safe, 0.0, 1.0), t))
    gap = r + s[:, None] * vectors_a - t[:, None] * vectors_b
    return np.sqrt(dot(gap, gap))


def wire_distances(starts_a, vectors_a, starts_b, vectors_b, shared):
    """
    Return the distances of pairs of wires ``s + t v`` (row-wise), ``shared`` (k,) bool.

    Wires that share their free end s + v are apart by the smaller distance from one's start
    (its anchor) to the other wire; others by their segments' distance.
    """
    zero = np.zeros_like(vectors_a)
    tips = np.minimum(segment_distances(starts_a, zero, starts_b, vectors_b),
                      segment_distances(starts_b, zero, starts_a, vectors_a))
    return np.where(shared, tips, segment_distances(starts_a, vectors_a, starts_b, vectors_b))


def shared_pairs(robot, first, second):
    """Return, per pair (indices ``first``, ``second`` (p,)), whether its attachments coincide."""
    apart = np.sqrt(dot(robot.attachments[first] - robot.attachments[second],
                        robot.attachments[first] - robot.attachments[second]))
    return apart <= RELATIVE_TOLERANCE * robot.scale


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


def piece_distances(pieces, points):
    """Return the distance of points (broadcasting to (*S, 3)) to each piece (*S)."""
    offset = points[..., None, :] - pieces.starts
    t = clip(dot(offset, pieces.directions) / pieces.lengths, 0.0, pieces.limits)
    nearest = offset - t[..., None] * pieces.directions
    element = np.sqrt(dot(nearest, nearest).min(axis=-1))
    inside = (dot(offset, pieces.inward) >= 0.0).all(axis=-1)
    height = np.abs(dot(points - pieces.origin, pieces.normal))
    return np.where(pieces.valid, np.where(inside, height, element), np.inf)


def winding_numbers(points, triangles):
    """Return the winding numbers of a closed triangle mesh around points (k, 3)."""
    a, b, c = (triangles[None, :, k, :] - points[:, None, :] for k in range(3))
    la, lb, lc = (np.sqrt(dot(v, v)) for v in (a, b, c))
    numerator = dot(a, cross(b, c))
    denominator = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la
    return np.arctan2(numerator, denominator).sum(axis=-1) / (2.0 * math.pi)


def segment_hits(starts, ends, triangles, excluded):
    """Return whether segments [starts, ends] (n, 3) meet triangles (t, 3, 3): (n, t)."""
    origin = starts[:, None, :]
    direction = (ends - starts)[:, None, :]
    v0 = triangles[:, 0, :]
    edge1, edge2 = triangles[:, 1, :] - v0, triangles[:, 2, :] - v0
    p = cross(np.broadcast_to(direction, (len(starts),) + edge2.shape), edge2)
    determinant = dot(p, edge1)
    scale = (np.sqrt(dot(direction, direction)) * np.sqrt(dot(edge1, edge1))
             * np.sqrt(dot(edge2, edge2)))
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


def body_contact(body, apexes, queries):
    """Return (interfering, margin) (n,) of wires [apex_k, query_k] against a body."""
    triangles = np.broadcast_to(body.triangles, (len(apexes),) + body.triangles.shape)
    pieces = concatenated([triangle_pieces(triangles),
                           edge_shadow_pieces(apexes, body.edges, body.tolerance)])
    incident = piece_distances(triangle_pieces(body.triangles), apexes[:, None, :]) <= \
        body.tolerance
    near = piece_distances(pieces, queries[:, None, :]).min(axis=-1)
    inside = segment_hits(apexes, queries, body.triangles, incident).any(axis=-1)
    inside |= winding_numbers(0.5 * (apexes + queries), body.triangles) > 0.5
    interfering = inside | (near <= body.tolerance)
    return interfering, np.where(interfering, 0.0, near)


class ReferencePose:
    """Every figure of one pose, computed with numpy (see the module documentation)."""

    def __init__(self, robot, position, rotation):
        position, rotation = np.asarray(position, dtype=float), np.asarray(rotation)
        pairs = np.array(robot.pairs, dtype=int).reshape(-1, 2)
        first, second = pairs[:, 0], pairs[:, 1]
        rotated = robot.attachments @ rotation.T
        points = position + rotated
        wires = points - robot.anchors
        self.attachment_points = points
        self.lengths = np.sqrt(dot(wires, wires))
        self.length_margins = np.minimum(self.lengths - robot.min_lengths,
                                         robot.max_lengths - self.lengths)
        self.pair_distances = wire_distances(
            robot.anchors[first], wires[first], robot.anchors[second], wires[second],
            shared_pairs(robot, first, second)) - robot.wire_diameter
        self.pair_interfering = self.pair_distances <= RELATIVE_TOLERANCE * robot.scale
        rows = []
        if robot.platform is not None:
            rows.append(body_contact(robot.platform, robot.attachments,
                                     (robot.anchors - position) @ rotation))
        rows += [body_contact(o.body, robot.anchors, points) for o in robot.obstacles]
        self.body_interfering = np.array([r[0] for r in rows]).reshape(-1, robot.wire_count)
        self.body_margins = np.array([r[1] for r in rows]).reshape(-1, robot.wire_count)
        self.pair_margins, self.pair_kinds = pair_margins(robot, position, rotated, first,
                                                          second)


def pair_margins(robot, position, rotated, first, second):
    """Return the distance from C to every pair's region, and the pairs' kinds (codes)."""
    d = robot.anchors[second] - robot.anchors[first]
    e = rotated[second] - rotated[first]
    normal = cross(d, e)
    area = dot(normal, normal)
    degenerate = area <= (RELATIVE_TOLERANCE * np.sqrt(dot(d, d)) * np.sqrt(dot(e, e))) ** 2
    antiparallel = degenerate & (dot(d, e) < 0.0)
    safe_area = np.where(degenerate, 1.0, area)
    near = position - (robot.anchors[second] - rotated[first])
    far = position - (robot.anchors[first] - rotated[second])
    wedges = np.minimum(_wedge_distances(near, d, e, normal, safe_area, degenerate),
                        _wedge_distances(far, -d, -e, normal, safe_area, degenerate))
    kinds = np.where(antiparallel, PairKind.ANTIPARALLEL.code,
                     np.where(degenerate, PairKind.PARALLEL.code, PairKind.GENERAL.code))
    return np.where(antiparallel, 0.0, wedges), kinds


def _wedge_distances(offset, first, second, normal, area, degenerate):
    a = dot(cross(offset, second), normal) / area
    b = dot(cross(first, offset), normal) / area
    inside = (a >= 0.0) & (b >= 0.0) & ~degenerate
    height = np.abs(dot(offset, normal)) / np.sqrt(area)
    return np.where(inside, height, np.minimum(_ray_distances(offset, first),
                                               _ray_distances(offset, second)))


def _ray_distances(offset, direction):
    squared = dot(direction, direction)  # 0: the ray of a shared pair's e, its origin
    t = np.where(squared > 0.0, np.maximum(dot(offset, direction) / np.where(
        squared > 0.0, squared, 1.0), 0.0), 0.0)
    gap = offset - t[:, None] * direction
    return np.sqrt(dot(gap, gap))


def crossed_pairs(robot, start, end, rotation_start, rotation_end):
    """
    Return, per pair, whether the wires passed through each other between two poses.

    The attachment points move on their chords; every pair is tested (no shortcut).
    """
    pairs = np.array(robot.pairs, dtype=int).reshape(-1, 2)
    first, second = pairs[:, 0], pairs[:, 1]
    anchors = robot.anchors
    previous_points = robot.attachment_points(start, rotation_start)
    points = robot.attachment_points(end, rotation_end)
    rotated = points - np.asarray(end)
    threshold = RELATIVE_TOLERANCE * robot.scale + robot.wire_diameter
    a_i, a_j = anchors[first], anchors[second]
    d = a_j - a_i
    u0, w0 = previous_points[first] - a_i, previous_points[second] - a_i
    moves = points - previous_points
    du, dw = moves[first], moves[second]
    c0 = dot(d, cross(u0, w0))
    c1 = dot(d, cross(u0, dw) + cross(du, w0))
    c2 = dot(d, cross(du, dw))
    size = np.sqrt(dot(d, d)) * robot.scale * robot.scale
    zero = FLAT_DETERMINANT * size
    flat = np.abs(c0) + np.abs(c1) + np.abs(c2) <= zero
    roots = _roots_in_unit_interval(c0, c1, c2, size)
    # An end of the motion where the determinant is zero to rounding is a root there too.
    roots = np.column_stack([roots, np.where(np.abs(c0) <= zero, 0.0, np.nan),
                             np.where(np.abs(c0 + c1 + c2) <= zero, 1.0, np.nan)])
    valid = np.isfinite(roots) & ~flat[:, None]
    crossed = np.zeros(len(first), dtype=bool)
    if valid.any():
        t = np.where(valid, roots, 0.0).reshape(-1, 1)
        count = roots.shape[1]
        tip_i = np.repeat(u0, count, axis=0) + t * np.repeat(du, count, axis=0)
        tip_j = np.repeat(w0 - d, count, axis=0) + t * np.repeat(dw, count, axis=0)
        meet = segment_distances(np.repeat(a_i, count, axis=0), tip_i,
                                 np.repeat(a_j, count, axis=0),
                                 tip_j).reshape(-1, count) <= threshold
        crossed = (valid & meet).any(axis=1)
    for k in np.flatnonzero(flat):
        i, j = first[k], second[k]
        crossed[k] = _motion_meets_region(np.asarray(start, dtype=float),
                                          np.asarray(end, dtype=float), anchors[i],
                                          anchors[j], rotated[i], rotated[j], threshold)
    return crossed


def _roots_in_unit_interval(c0, c1, c2, size):
    roots = np.full((len(c0), 2), np.nan)
    with np.errstate(divide='ignore', invalid='ignore', over='ignore'):
        linear = np.abs(c2) <= FLAT_DETERMINANT * size
        discriminant = c1 * c1 - 4.0 * c2 * c0
        root = np.sqrt(np.maximum(discriminant, 0.0))
        q = -0.5 * (c1 + np.where(c1 >= 0.0, root, -root))
        quadratic = ~linear & (discriminant >= 0.0)
        touching = ~linear & (discriminant < 0.0) & (
            discriminant >= -FLAT_DETERMINANT * c1 * c1)
        roots[:, 0] = np.where(linear, -c0 / c1,
                               np.where(quadratic, q / c2,
                                        np.where(touching, -c1 / (2.0 * c2), np.nan)))
        roots[:, 1] = np.where(quadratic & (q != 0.0), c0 / q, np.nan)
    roots[~((roots >= 0.0) & (roots <= 1.0))] = np.nan
    return roots


def _motion_meets_region(start, end, a_i, a_j, p_i, p_j, threshold):
    d, e = a_j - a_i, p_j - p_i
    normal = np.cross(d, e)
    area = float(normal @ normal)
    if area <= (RELATIVE_TOLERANCE * np.linalg.norm(d) * np.linalg.norm(e)) ** 2:
        if float(d @ e) < 0.0:
            return False
        return min(_segment_ray_distance(start, end, a_j - p_i, d),
                   _segment_ray_distance(start, end, a_i - p_j, -d)) <= threshold
    # Only the part of the motion within the threshold of P can meet the region.
    heights = [float(normal @ (c - (a_j - p_i))) / np.sqrt(area) for c in (start, end)]
    if heights[0] == heights[1]:
        within = (0.0, 1.0) if abs(heights[0]) <= threshold else (1.0, 0.0)
    else:
        ends = sorted((sign * threshold - heights[0]) / (heights[1] - heights[0])
                      for sign in (-1.0, 1.0))
        within = (max(0.0, ends[0]), min(1.0, ends[1]))
    for apex, first, second in ((a_j - p_i, d, e), (a_i - p_j, -d, -e)):
        low, high = within
        for edge, other in ((first, second), (second, first)):
            tolerance = threshold / np.linalg.norm(edge)
            side = np.cross(other, normal) * np.sign(float(np.cross(other, normal) @ edge))
            scale = float(side @ edge)
            c0, c1 = float(side @ (start - apex)) / scale, float(side @ (end - apex)) / scale
            if c0 < -tolerance and c1 < -tolerance:
                low, high = 1.0, 0.0
            elif c0 < -tolerance:
                low = max(low, (-tolerance - c0) / (c1 - c0))
            elif c1 < -tolerance:
                high = min(high, (-tolerance - c0) / (c1 - c0))
        if low <= high:
            return True
    return False


def _segment_ray_distance(start, end, origin, direction):
    reach = max(0.0, float((start - origin) @ direction), float((end - origin) @ direction))
    reach /= float(direction @ direction)
    return float(segment_distances(start[None], (end - start)[None], origin[None],
                                   (reach * direction)[None])[0])
