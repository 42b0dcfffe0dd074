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

from wire_interference.geometry.jit import kernel
from wire_interference.geometry.tolerances import LEVEL_SLOPE, RELATIVE_TOLERANCE
from wire_interference.geometry.vectors import difference, dot, scaled, sum_of
from wire_interference.wires.pair import (ANTIPARALLEL_CODE, PAIR_KINDS, PairKind,
                                          PARALLEL_CODE, regions_into, Wedge, WireSet)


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


#: What the plane Z = z cuts from a wedge (``section_of_wedge``).
NO_SECTION, PIECE, POINT, REGION = range(4)


def pair_sections(robot: WireSet, rotation, z):
    """
    Return the PairSection of every pair of a robot at orientation ``rotation``, height z.

    The regions and their cuts by compiled kernels (``wires.pair.regions_into``,
    ``section_of_wedge``), for all pairs at once.
    """
    rotated = np.ascontiguousarray(robot.attachments @ np.asarray(rotation, dtype=float).T)
    pairs = np.array(robot.pairs, dtype=np.int64).reshape(-1, 2)
    kinds = np.empty(len(pairs), dtype=np.int64)
    levels = np.empty(len(pairs), dtype=np.bool_)
    wedges = np.empty((len(pairs), 2, 9))
    regions_into(robot.anchors, rotated, pairs, kinds, levels, wedges)
    cuts = np.empty((len(pairs), 2, 7))
    sections_into(kinds, levels, wedges, float(z), RELATIVE_TOLERANCE * robot.scale, cuts)
    return tuple(_pair_section(i, j, PAIR_KINDS[kind], cut)
                 for (i, j), kind, cut in zip(robot.pairs, kinds.tolist(), cuts))


def pair_section(pair, z, scale):
    """Return the PairSection of a WirePair at height z (``scale``: the robot's size)."""
    if pair.kind is PairKind.ANTIPARALLEL:
        return PairSection(pair.i, pair.j, pair.kind, everywhere=True)
    cut = np.array([section_of_wedge(np.concatenate([w.apex, w.first, w.second]), z,
                                     RELATIVE_TOLERANCE * scale, pair.level,
                                     pair.kind is PairKind.PARALLEL)
                    for w in pair.region.wedges])
    return _pair_section(pair.i, pair.j, pair.kind, cut)


def _pair_section(i, j, kind, cut):
    """Return the PairSection of a pair from the cuts (2, 7) of its wedges."""
    if kind is PairKind.ANTIPARALLEL:
        return PairSection(i, j, kind, everywhere=True)
    pieces, points, regions = [], [], []
    for code, a, b, c, d, e, f in cut.tolist():
        if code == PIECE:
            pieces.append(LinePiece(np.array([a, b]), np.array([c, d]), 0.0, e))
        elif code == POINT:
            points.append(np.array([a, b]))
        elif code == REGION:
            regions.append(Wedge(np.array([a, b]), np.array([c, d]), np.array([e, f])))
    return PairSection(i, j, kind, tuple(pieces), tuple(points), tuple(regions))


@kernel
def sections_into(kinds, levels, wedges, z, tolerance, cuts):
    """Fill ``cuts`` (p, 2, 7) with ``section_of_wedge`` of every pair's two wedges."""
    for k in range(len(kinds)):
        for w in range(2):
            if kinds[k] == ANTIPARALLEL_CODE:
                cuts[k, w, 0] = NO_SECTION
                continue
            code, a, b, c, d, e, f = section_of_wedge(wedges[k, w], z, tolerance, levels[k],
                                                      kinds[k] == PARALLEL_CODE)
            cuts[k, w, 0], cuts[k, w, 1], cuts[k, w, 2], cuts[k, w, 3] = code, a, b, c
            cuts[k, w, 4], cuts[k, w, 5], cuts[k, w, 6] = d, e, f


@kernel(inline=True)
def section_of_wedge(wedge, z, tolerance, level, ray):
    """
    Return the section of a closed wedge (apex, first, second: (9,)) by Z = z.

    As (code, six numbers): PIECE (x, y, unit direction, t_max: ``point + t direction``
    for t in [0, t_max], inf for a ray, then 0), POINT (x, y, then zeros), REGION (the wedge
    in x, y: apex, first, second) or NO_SECTION. ``level`` tells that the wedge lies in a
    horizontal plane (eq. (2)); it is then the section if within ``tolerance`` of Z = z,
    the ray itself when ``ray`` (a PARALLEL pair's wedge is a ray).
    Otherwise the cut is exact; an edge whose slope is below LEVEL_SLOPE is level (its
    slope is rounding noise, as from a rotation matrix), and a plane within ``tolerance``
    of touching the wedge (at its apex, or along an edge) counts as touching it, so that a
    border is never lost to rounding.
    """
    apex = (wedge[0], wedge[1], wedge[2])
    first, second = (wedge[3], wedge[4], wedge[5]), (wedge[6], wedge[7], wedge[8])
    height = z - apex[2]
    if level:
        if abs(height) > tolerance:
            return NO_SECTION, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        if ray:
            return _ray(apex, first)
        return REGION, apex[0], apex[1], first[0], first[1], second[0], second[1]
    p = 0.0 if abs(first[2]) <= LEVEL_SLOPE * math.sqrt(dot(first, first)) else first[2]
    q = 0.0 if abs(second[2]) <= LEVEL_SLOPE * math.sqrt(dot(second, second)) else second[2]
    if q == 0.0:
        p, q, first, second = q, p, second, first
    # Now q != 0: on the section b = (height - a p) / q, with a, b >= 0.
    if p == 0.0:
        b = height / q
        if b < 0.0 and -b * math.sqrt(dot(second, second)) > tolerance:
            return NO_SECTION, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        return _ray(sum_of(apex, scaled(second, max(b, 0.0))), first)
    if p * q > 0.0:
        if height / q < 0.0:
            if abs(height) <= tolerance:
                return POINT, apex[0], apex[1], 0.0, 0.0, 0.0, 0.0
            return NO_SECTION, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        start = sum_of(apex, scaled(second, height / q))
        end = sum_of(apex, scaled(first, height / p))
        if math.hypot(end[0] - start[0], end[1] - start[1]) <= tolerance:
            return POINT, start[0], start[1], 0.0, 0.0, 0.0, 0.0
        length = math.hypot(end[0] - start[0], end[1] - start[1])
        return (PIECE, start[0], start[1], (end[0] - start[0]) / length,
                (end[1] - start[1]) / length, length, 0.0)
    # Opposite slopes: a ray from the edge the plane crosses, along first - (p / q) second.
    if height / q >= 0.0:
        origin = sum_of(apex, scaled(second, height / q))
    else:
        origin = sum_of(apex, scaled(first, height / p))
    return _ray(origin, difference(first, scaled(second, p / q)))


@kernel(inline=True)
def _ray(origin, direction):
    length = math.hypot(direction[0], direction[1])
    return (PIECE, origin[0], origin[1], direction[0] / length, direction[1] / length,
            math.inf, 0.0)
