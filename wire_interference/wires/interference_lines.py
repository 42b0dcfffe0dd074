"""
Interference lines (§3.2): the interference region of a pair cut by a horizontal plane Z = z.

The region (two wedges, or two rays for a parallel pair, from ``wires.pair``) is cut in the
coordinates of each wedge, ``C = apex + a first + b second`` with a, b >= 0: the plane is the
line ``a first_z + b second_z = z - apex_z`` of the (a, b) quadrant, whose part in the
quadrant is a segment, a ray, a point or nothing. The result is exact (segments and rays,
never truncated) and stays well conditioned for near-parallel pairs, whose wedges are thin.
A region lying in a horizontal plane (the paper's eq. (2) case) is a two-dimensional section
at that height; a plane along a border of the region (at the anchors' height, say) keeps
that border; a plane through an apex only gives an isolated point.
"""

from dataclasses import dataclass
import math

import numpy as np

from wire_interference.geometry.tolerances import LEVEL_SLOPE, RELATIVE_TOLERANCE
from wire_interference.wires.pair import PairKind, Wedge


@dataclass(frozen=True, eq=False)
class LinePiece:
    """``point + t * direction`` (2-D, unit direction) for t in [t_min, t_max]; ±inf: a ray."""

    point: np.ndarray
    direction: np.ndarray
    t_min: float
    t_max: float

    def at(self, t):
        """Return the point at parameter t."""
        return self.point + t * self.direction


@dataclass(frozen=True, eq=False)
class PairSection:
    """
    The section of one pair's interference region at Z = z.

    ``pieces``: interference lines. ``points``: isolated points (a PARALLEL pair's rays
    crossing the plane). ``regions``: two-dimensional parts (the region lies in the plane),
    as wedges in x, y.
    ``everywhere``: the wires cross at every position of C (ANTIPARALLEL pair).
    """

    i: int
    j: int
    kind: PairKind
    pieces: tuple = ()
    points: tuple = ()
    regions: tuple = ()
    everywhere: bool = False

    @property
    def empty(self):
        """Return True when the wires cannot meet anywhere on this section."""
        return not (self.pieces or self.points or self.regions or self.everywhere)


def pair_section(pair, z, scale):
    """Return the PairSection of a WirePair at height z (``scale``: the robot's size)."""
    if pair.kind is PairKind.ANTIPARALLEL:
        return PairSection(pair.i, pair.j, pair.kind, everywhere=True)
    if pair.kind is PairKind.GENERAL:
        level = pair.plane.height is not None
    else:
        level = abs(pair.d[2]) <= RELATIVE_TOLERANCE * np.linalg.norm(pair.d)
    pieces, points, regions = [], [], []
    for wedge in pair.region.wedges:
        kind, value = wedge_section(wedge, z, RELATIVE_TOLERANCE * scale, level)
        {'piece': pieces, 'point': points, 'region': regions}.get(kind, []).append(value)
    return PairSection(pair.i, pair.j, pair.kind, tuple(pieces), tuple(points), tuple(regions))


def wedge_section(wedge, z, tolerance, level):
    """
    Return the section of a closed wedge by Z = z as (kind, value).

    kind is 'piece' (a LinePiece), 'point' (x, y), 'region' (a Wedge in x, y) or None.
    ``level`` tells that the wedge lies in a horizontal plane (eq. (2)); it is then the
    section if within ``tolerance`` of Z = z. Otherwise the cut is exact; an edge whose slope
    is below LEVEL_SLOPE is level (its slope is rounding noise, as from a rotation matrix),
    and a plane within ``tolerance`` of touching the wedge (at its apex, or along an edge)
    counts as touching it, so that a border is never lost to rounding.
    """
    first, second = wedge.first, wedge.second
    height = z - wedge.apex[2]
    if level:
        if abs(height) > tolerance:
            return None, None
        if np.linalg.norm(np.cross(first, second)) <= RELATIVE_TOLERANCE * np.linalg.norm(
                first) * np.linalg.norm(second):
            return 'piece', _ray(wedge.apex, first)
        return 'region', Wedge(wedge.apex[:2], first[:2], second[:2])
    p, q = (0.0 if abs(w[2]) <= LEVEL_SLOPE * np.linalg.norm(w) else w[2]
            for w in (first, second))
    if q == 0.0:
        p, q, first, second = q, p, second, first
    # Now q != 0: on the section b = (height - a p) / q, with a, b >= 0.
    if p == 0.0:
        b = height / q
        if b < 0.0 and -b * np.linalg.norm(second) > tolerance:
            return None, None
        return 'piece', _ray(wedge.apex + max(b, 0.0) * second, first)
    if p * q > 0.0:
        if height / q < 0.0:
            return ('point', wedge.apex[:2].copy()) if abs(height) <= tolerance else (None, None)
        start, end = wedge.apex + (height / q) * second, wedge.apex + (height / p) * first
        if np.linalg.norm(end[:2] - start[:2]) <= tolerance:
            return 'point', start[:2].copy()
        return 'piece', _segment(start, end)
    # Opposite slopes: a ray from the edge the plane crosses, along first - (p / q) second.
    origin = wedge.apex + (height / q) * second if height / q >= 0.0 else wedge.apex + (
        height / p) * first
    return 'piece', _ray(origin, first - (p / q) * second)


def _ray(origin, direction):
    planar = np.asarray(direction[:2], dtype=float)
    length = float(np.linalg.norm(planar))
    return LinePiece(np.asarray(origin[:2], dtype=float), planar / length, 0.0, math.inf)


def _segment(start, end):
    planar = end[:2] - start[:2]
    length = float(np.linalg.norm(planar))
    return LinePiece(start[:2].copy(), planar / length, 0.0, length)
