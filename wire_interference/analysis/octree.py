"""
The octree of boxes of C that both certified workspaces subdivide, and what they share.

A root box ``lower`` to ``upper`` is halved along every axis; the box of key (level, i, j,
k) is ``lower + (i, j, k) s`` to ``+ s``, ``s = (upper - lower) / 2^level``. The analyses
(``workspace``, ``total_workspace``) push children with ``push_children`` and take them
back with ``box_of``, keep their leaves
by key (``leaf_table``, ordered by ``packed_keys``), find the leaf of a point
(``leaves_of``, ``LeafTree``), the volume of a box's part beyond a plane (``half_volume``),
the faces that join the pieces of neighbouring leaves (``faces_into``) and the connected
parts of a graph of pieces (``components``).
"""

from dataclasses import dataclass
import math
from typing import NamedTuple

import numpy as np

from wire_interference.errors import InputError
from wire_interference.geometry.jit import kernel
from wire_interference.geometry.tolerances import FACE_AREA_SHARE, RELATIVE_TOLERANCE

#: The deepest subdivision (levels below the root box): 2^18 boxes along an axis.
MAX_LEVEL = 18
#: Leaves kept before an analysis gives up (memory: about 60 bytes each).
MAX_LEAVES = 20_000_000


class LeafTree:
    """What an analysis whose ``leaves`` are a tree of boxes (``leaves_of``) answers of them."""

    def leaf_at(self, point):
        """Return the index of a leaf whose closed box holds ``point`` (3,), or None."""
        leaf = int(leaves_of(self.leaves, point)[0])
        return None if leaf < 0 else leaf

    def witness_path(self, start, end):
        """
        Return positions (m, 3) from ``start`` to ``end`` through the pieces of one part.

        The part's pieces are joined across the faces they surely share (``faces_into``,
        ``pieces['sure']``), breadth first from the piece of ``start`` (``piece_at``); the
        path goes through each piece's ``piece_point`` and each face's ``via``, so that
        each segment joins two points of one piece's closed box. Raise ValueError when the
        two points are not in one part.
        """
        first, last = self.piece_at(start), self.piece_at(end)
        parts, ends = self.pieces['part'], self.pieces['ends']
        if first is None or last is None or parts[first] < 0 or parts[first] != parts[last]:
            raise ValueError('the two points are not in one part')
        links = {}  # a face may join a piece of the part to a piece of none: left out
        for row in np.flatnonzero(self.pieces['sure'] & (parts[ends[:, 0]] == parts[first])
                                  & (parts[ends[:, 1]] == parts[first])):
            a, b = ends[row]
            links.setdefault(a, []).append((b, row))
            links.setdefault(b, []).append((a, row))
        previous, frontier = {first: None}, [first]
        while last not in previous:
            reached = []
            for piece in frontier:
                for other, row in links.get(piece, ()):
                    if other not in previous:
                        previous[other] = (piece, row)
                        reached.append(other)
            frontier = reached
        points, piece = [np.asarray(end, dtype=float)], last
        while previous[piece] is not None:
            points.append(self.piece_point(piece))
            piece, row = previous[piece]
            points.append(self.pieces['vias'][row])
        points.append(np.asarray(start, dtype=float))
        return np.array(points[::-1])


def default_box(robot, rotation):
    """
    Return (lower, upper): a box that holds every length-feasible position of C.

    The intersection of the boxes of the balls |C - (A_i - R b_i)| <= l_max,i: exact for
    each ball, and the feasible set lies in every ball.
    """
    centres = robot.anchors - robot.attachments @ np.asarray(rotation, dtype=float).T
    lower = np.max(centres - robot.max_lengths[:, None], axis=0)
    upper = np.min(centres + robot.max_lengths[:, None], axis=0)
    return lower, upper


def checked_box(robot, rotation, box):
    """
    Return (lower, upper) (3,) each of the box of C asked for, or ``default_box`` for None.

    Raise InputError (``box``) for a box that is not six finite numbers, lower below upper.
    """
    if box is None:
        lower, upper = default_box(robot, rotation)
        if np.any(lower >= upper):
            raise InputError('box', 'no position of C is within every maximum length')
        return lower, upper
    values = np.asarray(box, dtype=float).ravel()
    if values.size != 6 or not np.all(np.isfinite(values)):
        raise InputError('box', f'expected six finite numbers X0 Y0 Z0 X1 Y1 Z1, got {box!r}')
    lower, upper = values[:3], values[3:]
    if np.any(lower >= upper):
        raise InputError('box', f'each of X0 Y0 Z0 must be below X1 Y1 Z1, got {box!r}')
    return lower, upper


def checked_positive(parameter, value, default, zero_allowed=False):
    """Return ``value`` as a float (``default`` for None); InputError unless it is positive."""
    if value is None:
        return float(default)
    if not (isinstance(value, (int, float)) and math.isfinite(value)
            and (value > 0.0 or (zero_allowed and value == 0.0))):
        raise InputError(parameter, f'{value!r} is not a positive number')
    return float(value)


def subdivision_levels(lower, upper, resolution):
    """Return the levels of halving that bring the box's longest edge to ``resolution``."""
    levels = max(0, math.ceil(math.log2(float((upper - lower).max()) / resolution)))
    if levels > MAX_LEVEL:
        raise InputError('resolution', f'{resolution!r} needs {levels} levels of subdivision'
                         f' of the box (at most {MAX_LEVEL})')
    return levels


def leaf_table(keys, lower, upper, levels, columns):
    """
    Return the leaves of the box ``lower`` to ``upper`` by their (level, i, j, k) ``keys``.

    Sorted by ``packed_keys`` (for ``leaves_of``), with each leaf's box and the columns of
    ``columns`` (name: array (k, ...)) in the same order.
    """
    size = (upper - lower) / (2.0 ** keys[:, 0])[:, None]
    low = lower + keys[:, 1:] * size
    order = np.argsort(packed_keys(keys))
    table = {name: column[order] for name, column in columns.items()}
    table.update({'key': keys[order], 'packed': packed_keys(keys[order]), 'lower': low[order],
                  'upper': (low + size)[order], 'levels': levels, 'origin': lower,
                  'span': upper - lower})
    return table


def packed_keys(keys):
    """Return one int64 per (level, i, j, k) row of ``keys`` (k, 4), ordered by level."""
    return (keys[:, 0] << (3 * MAX_LEVEL)) | (keys[:, 1] << (2 * MAX_LEVEL)) | (
        keys[:, 2] << MAX_LEVEL) | keys[:, 3]


def leaves_of(leaves, points):
    """Return the index of a leaf whose closed box holds each point (m, 3); -1 if none."""
    points = np.atleast_2d(np.asarray(points, dtype=float))
    found = np.full(len(points), -1, dtype=np.int64)
    relative = (points - leaves['origin']) / leaves['span']
    inside = np.all((relative >= 0.0) & (relative <= 1.0), axis=1)
    for level in range(leaves['levels'], -1, -1):
        cells = np.clip(np.floor(relative * (1 << level)).astype(np.int64), 0,
                        (1 << level) - 1)
        keys = packed_keys(np.column_stack([np.full(len(points), level), cells]))
        at = np.searchsorted(leaves['packed'], keys)
        at = np.minimum(at, len(leaves['packed']) - 1)
        hit = inside & (found < 0) & (leaves['packed'][at] == keys)
        found[hit] = at[hit]
    return found


@kernel(inline=True)
def box_of(stack, top, lower, span, low, size):
    """
    Write the corner ``low`` and the ``size`` (3,) of the box in row ``top`` of ``stack``.

    Its key (level, i, j, k), returned, is in the tree whose root is ``lower + [0, span]``.
    """
    level = stack[top, 0]
    for axis in range(3):
        size[axis] = span[axis] / (1 << level)
        low[axis] = lower[axis] + stack[top, 1 + axis] * size[axis]
    return level, stack[top, 1], stack[top, 2], stack[top, 3]


@kernel(inline=True)
def push_children(stack, top, level, i, j, k, inherited):
    """
    Push the eight children of box (level, i, j, k) onto ``stack`` at ``top``; return it.

    Each row is (level, i, j, k, what the children inherit: ``_inherited_code``).
    """
    for child in range(8):
        stack[top, 4] = inherited
        stack[top, 0] = level + 1
        stack[top, 1] = 2 * i + (child & 1)
        stack[top, 2] = 2 * j + ((child >> 1) & 1)
        stack[top, 3] = 2 * k + ((child >> 2) & 1)
        top += 1
    return top


@kernel
def components(count, ends):
    """Return a root label per node of the graph with edges ``ends`` (e, 2) (union-find)."""
    parent = np.arange(count)
    for e in range(len(ends)):
        a, b = ends[e, 0], ends[e, 1]
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        while parent[b] != b:
            parent[b] = parent[parent[b]]
            b = parent[b]
        if a != b:
            parent[max(a, b)] = min(a, b)
    for node in range(count):
        root = node
        while parent[root] != root:
            root = parent[root]
        parent[node] = root
    return parent


@kernel(inline=True)
def plane_range(low, size, plane):
    """Return (least, most) of plane[:3] . x + plane[3] over the box ``low + [0, size]``."""
    least, most = plane[3], plane[3]
    for axis in range(3):
        start, end = plane[axis] * low[axis], plane[axis] * (low[axis] + size[axis])
        least += min(start, end)
        most += max(start, end)
    return least, most


@kernel
def half_volume(low, size, plane):
    """Return the volume of {x in the box : plane[:3] . x + plane[3] > 0} (closed form)."""
    weights = np.zeros(3)
    threshold = -plane[3]
    for axis in range(3):
        threshold -= plane[axis] * low[axis]
        weights[axis] = plane[axis] * size[axis]
    # sum w_a u_a > threshold on the unit cube; flip the axes whose weight is negative.
    for axis in range(3):
        if weights[axis] < 0.0:
            threshold -= weights[axis]
            weights[axis] = -weights[axis]
    largest = max(weights[0], max(weights[1], weights[2]))
    kept = np.zeros(3)
    dimension = 0
    for axis in range(3):
        if weights[axis] > RELATIVE_TOLERANCE * largest:
            kept[dimension] = weights[axis]
            dimension += 1
    below = 0.0  # the fraction of the cube where the sum is at most the threshold
    if dimension == 0:
        below = 1.0 if threshold >= 0.0 else 0.0
    else:
        product = 1.0
        for axis in range(dimension):
            product *= kept[axis]
        factorial = 1.0 if dimension == 1 else (2.0 if dimension == 2 else 6.0)
        for subset in range(1 << dimension):
            shift, parity = 0.0, 1.0
            for axis in range(dimension):
                if (subset >> axis) & 1:
                    shift += kept[axis]
                    parity = -parity
            reach = threshold - shift
            if reach > 0.0:
                below += parity * reach ** dimension
        below = min(1.0, max(0.0, below / (factorial * product)))
    return (1.0 - below) * size[0] * size[1] * size[2]


class FaceTables(NamedTuple):
    """
    The pieces of a leaf table (``faces_into``) and the faces it finds between them.

    Leaf k (``keys``, ``packed``, ``lower``, ``upper`` of the leaf table) has ``counts[k]``
    pieces from ``first[k]``; a piece with ``side`` 0 is its whole box, else the part where
    ``planes[piece] . (C, 1) > 0``, the plane lying ``slack[piece]`` inside what may be free
    on that side. Written: ``ends`` (e, 2), ``vias`` (e, 3) and ``sure`` (e,).
    """

    keys: np.ndarray
    packed: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    first: np.ndarray
    counts: np.ndarray
    side: np.ndarray
    planes: np.ndarray
    slack: np.ndarray
    ends: np.ndarray
    vias: np.ndarray
    sure: np.ndarray


@kernel
def faces_into(t):
    """
    Write the (piece, piece) pairs whose free points may meet across a face; return the count.

    Each leaf looks across its six faces for the leaf of the same size or larger beyond
    (the smaller ones beyond a face look for it in turn). Two pieces may meet when the face
    holds a part of positive area on the side of each one's plane moved out by its slack
    (what may be free there); ``sure`` when it does with the planes as they are (the
    pieces' own points: a motion between them is free), ``vias`` a point of that part.
    Return -1 when ``ends`` is too small.
    """
    count = 0
    polygon, clipped = np.zeros((8, 3)), np.zeros((8, 3))
    probe, wide = np.zeros(4, dtype=np.int64), np.zeros(4)
    keys, packed, lower, upper = t.keys, t.packed, t.lower, t.upper
    first, counts, side, planes = t.first, t.counts, t.side, t.planes
    for leaf in range(len(keys)):
        if counts[leaf] == 0:
            continue
        level = keys[leaf, 0]
        for face in range(6):
            axis, step = face // 2, 1 if face % 2 else -1
            other = -1
            for up in range(level + 1):
                probe[0] = level - up
                for a in range(3):
                    probe[1 + a] = keys[leaf, 1 + a] >> up
                probe[1 + axis] = (keys[leaf, 1 + axis] + step) >> up
                if probe[1 + axis] < 0 or probe[1 + axis] >= (1 << probe[0]):
                    break
                if up > 0 and ((keys[leaf, 1 + axis] >> up) == probe[1 + axis]):
                    break  # the same ancestor: the face is inside a larger, subdivided box
                key = ((probe[0] << (3 * MAX_LEVEL)) | (probe[1] << (2 * MAX_LEVEL))
                       | (probe[2] << MAX_LEVEL) | probe[3])
                at = np.searchsorted(packed, key)
                if at < len(packed) and packed[at] == key:
                    other = at
                    break
            if other < 0 or counts[other] == 0 or (keys[other, 0] == level and other < leaf):
                continue  # none, or a pair of equal leaves seen from the other one
            for x in range(first[leaf], first[leaf] + counts[leaf]):
                for y in range(first[other], first[other] + counts[other]):
                    corners = _face_polygon(lower[leaf], upper[leaf], axis, step, polygon)
                    for piece in (x, y):
                        wide[:] = planes[piece]
                        wide[3] += t.slack[piece]
                        corners = _clip(polygon, corners, wide, side[piece], clipped)
                    if corners < 3 or not _positive_area(polygon, corners, lower[leaf],
                                                         upper[leaf], axis):
                        continue
                    if count == len(t.ends):
                        return -1
                    t.ends[count, 0], t.ends[count, 1] = x, y
                    corners = _face_polygon(lower[leaf], upper[leaf], axis, step, polygon)
                    corners = _clip(polygon, corners, planes[x], side[x], clipped)
                    corners = _clip(polygon, corners, planes[y], side[y], clipped)
                    t.sure[count] = corners >= 3 and _positive_area(
                        polygon, corners, lower[leaf], upper[leaf], axis)
                    if not t.sure[count]:
                        corners = 0
                    for a in range(3):
                        total = 0.0
                        for c in range(corners):
                            total += polygon[c, a]
                        t.vias[count, a] = total / max(corners, 1)
                    count += 1
    return count


@kernel(inline=True)
def _face_polygon(low, high, axis, step, polygon):
    """Write the face of the box on side ``step`` of ``axis`` into ``polygon``; return 4."""
    u, v = (axis + 1) % 3, (axis + 2) % 3
    for c in range(4):
        polygon[c, axis] = high[axis] if step > 0 else low[axis]
        polygon[c, u] = high[u] if c == 1 or c == 2 else low[u]
        polygon[c, v] = high[v] if c >= 2 else low[v]
    return 4


@kernel(inline=True)
def _clip(polygon, corners, plane, side, scratch):
    """Clip a convex polygon in place to ``plane . (x, 1) >= 0`` (side 0: not); return its size."""
    if side == 0:
        return corners
    kept = 0
    for c in range(corners):
        previous = (c + corners - 1) % corners
        a = (plane[0] * polygon[previous, 0] + plane[1] * polygon[previous, 1]
             + plane[2] * polygon[previous, 2] + plane[3])
        b = (plane[0] * polygon[c, 0] + plane[1] * polygon[c, 1] + plane[2] * polygon[c, 2]
             + plane[3])
        if (a >= 0.0) != (b >= 0.0) and kept < 8:
            t = a / (a - b)
            for axis in range(3):
                scratch[kept, axis] = polygon[previous, axis] + t * (
                    polygon[c, axis] - polygon[previous, axis])
            kept += 1
        if b >= 0.0 and kept < 8:
            for axis in range(3):
                scratch[kept, axis] = polygon[c, axis]
            kept += 1
    polygon[:kept] = scratch[:kept]
    return kept


@kernel(inline=True)
def _positive_area(polygon, corners, low, high, axis):
    """Return whether a polygon in a face of the box has FACE_AREA_SHARE of its area."""
    u, v = (axis + 1) % 3, (axis + 2) % 3
    area = 0.0
    for c in range(corners):
        following = (c + 1) % corners
        area += polygon[c, u] * polygon[following, v] - polygon[following, u] * polygon[c, v]
    face = (high[u] - low[u]) * (high[v] - low[v])
    return abs(area) > 2.0 * FACE_AREA_SHARE * face


@dataclass(frozen=True, eq=False)
class Cell:
    """
    A connected part of what an analysis proved free: a cell, or a fragment of one.

    ``volume`` is the proved volume of its ``pieces`` (indices into the analysis' pieces),
    ``volume_upper`` adds everything its group holds besides (what may belong to it: the
    group's unproved volume and its fragments); ``bounds`` (x0, y0, z0, x1, y1, z1) and
    ``point``, a point inside it.
    """

    volume: float
    volume_upper: float
    bounds: tuple
    point: tuple
    pieces: np.ndarray


def grouped_parts(known, volume, surely, possibly):
    """
    Return (part, group) per piece, and the parts sorted into cells and fragments.

    The pieces of an analysis are nodes: ``known`` (k,) those proved free, ``volume`` (k,)
    their proved volumes; ``surely`` (e, 2) joins two known pieces that share a face of
    positive area within both (a motion between them is free), ``possibly`` (f, 2) any two
    pieces (proved free or not) whose free points may meet across a face. The *parts* are
    the connected known pieces by ``surely``; the *groups* the connected pieces by
    ``possibly``: parts of different groups are proved separate. The largest part of a
    group is its *cell*; its other parts are *fragments*, not proved separate from it.

    Return (part (k,) int, -1 for an unknown piece; group (k,) int; cells; fragments), the
    last two lists of (part index, group) largest first.
    """
    total = len(known)
    part = np.where(known, components(total, surely), -1) if total else np.zeros(0, np.int64)
    group = components(total, possibly) if total else np.zeros(0, dtype=np.int64)
    roots = np.unique(part[known])
    sizes = np.bincount(part[known], weights=volume[known], minlength=total)
    largest = {}
    for root in roots[np.argsort(-sizes[roots], kind='stable')]:
        largest.setdefault(int(group[root]), int(root))
    cells = [(root, g) for g, root in largest.items()]
    fragments = [(int(root), int(group[root])) for root in roots
                 if largest[int(group[root])] != root]
    order = (lambda items: sorted(items, key=lambda item: -sizes[item[0]]))
    return part, group, order(cells), order(fragments)
