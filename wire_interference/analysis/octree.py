"""
The octree of boxes of C that both certified workspaces subdivide, and what they share.

A root box ``lower`` to ``upper`` is halved along every axis; the box of key (level, i, j,
k) is ``lower + (i, j, k) s`` to ``+ s``, ``s = (upper - lower) / 2^level``. The analyses
(``workspace``, ``total_workspace``) push children with ``push_children``, keep their leaves
by key (``leaf_table``, ordered by ``packed_keys``), find the leaf of a point
(``leaves_of``, ``LeafTree``) and the connected parts of a graph of pieces (``components``).
"""

import math

import numpy as np

from wire_interference.errors import InputError
from wire_interference.geometry.jit import kernel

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
