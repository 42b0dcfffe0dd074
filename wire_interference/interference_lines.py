"""
Interference lines (§3.2): the interference region of a pair cut by a horizontal plane Z = z.

For a GENERAL pair the line L = P ∩ {Z = z} is cut by the separating planes into intervals,
and an interval belongs to the region when an interior point satisfies 0 <= l_i, l_j <= 1:
the one-dimensional form of the §3.2 algorithm ("a similar algorithm may be derived"). The
result is exact: segments, rays or whole lines, never truncated. In the paper's eq. (2) case
where P is the plane Z = z itself, the section is the two-dimensional region.
"""

from dataclasses import dataclass
import math

import numpy as np

from wire_interference.tolerance import RELATIVE_TOLERANCE
from wire_interference.wire_pair import inside_values, PairKind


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
class PlanarWedge:
    """A wedge of the region lying in the section plane, in x, y: apex + a first + b second."""

    apex: np.ndarray
    first: np.ndarray
    second: np.ndarray


@dataclass(frozen=True, eq=False)
class PairSection:
    """
    The section of one pair's interference region at Z = z.

    ``pieces``: interference lines. ``points``: isolated points (a PARALLEL pair's rays
    crossing the plane). ``regions``: two-dimensional parts (the region lies in the plane).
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
    if pair.kind is PairKind.PARALLEL:
        return _parallel_section(pair, z, scale)
    plane = pair.plane
    if plane.height is not None:
        if abs(plane.height - z) > RELATIVE_TOLERANCE * scale:
            return PairSection(pair.i, pair.j, pair.kind)
        regions = tuple(PlanarWedge(w.apex[:2], w.first[:2], w.second[:2])
                        for w in pair.region.wedges)
        return PairSection(pair.i, pair.j, pair.kind, regions=regions)
    pieces, points = _cut_line(pair, z, RELATIVE_TOLERANCE * scale)
    return PairSection(pair.i, pair.j, pair.kind, pieces=pieces, points=points)


def _cut_line(pair, z, tolerance):
    """
    Cut L = P ∩ {Z = z} by the constraint planes and keep the intervals inside the region.

    Each of the five functions of ``ConstraintPlanes.inside`` is affine along L. One that
    vanishes on the whole of L within ``tolerance`` (the section runs along a border of the
    region, as at the anchors' height) is set to zero, so the closed region keeps that border.
    Roots closer than ``tolerance`` are one cut point, where all their functions are zero. A
    cut point inside the region between two intervals outside it (L touches a wedge at its
    apex only) is an isolated point.
    """
    normal, offset = pair.plane.normal, pair.plane.offset
    horizontal = math.hypot(normal[0], normal[1])
    direction = np.array([normal[1], -normal[0], 0.0]) / horizontal
    point = np.array([*((offset - normal[2] * z) * normal[:2] / horizontal ** 2), z])
    functions = pair.constraint_planes.functions()
    values = np.array([float(f(point)) for f in functions])
    slopes = np.array([float(f.gradient @ direction) for f in functions])
    sizes = np.array([float(np.linalg.norm(f.gradient)) for f in functions])
    along = np.abs(slopes) <= RELATIVE_TOLERANCE * sizes
    values[along & (np.abs(values) <= tolerance * sizes)] = 0.0
    slopes[along] = 0.0
    cuts = _cuts(values, slopes, tolerance)

    def inside(t, zero=()):
        at = values + t * slopes
        at[list(zero)] = 0.0
        return bool(inside_values(*at))

    stops = [(-math.inf, ())] + cuts + [(math.inf, ())]
    member = [inside(_interior(t0, t1)) for (t0, _), (t1, _) in zip(stops, stops[1:])]
    pieces, points = [], []
    for k, ((t0, zero), (t1, _)) in enumerate(zip(stops, stops[1:])):
        if member[k] and pieces and pieces[-1][1] == t0:
            pieces[-1][1] = t1
        elif member[k]:
            pieces.append([t0, t1])
        elif k > 0 and not member[k - 1] and inside(t0, zero):
            points.append((point + t0 * direction)[:2])
    return (tuple(LinePiece(point[:2], direction[:2], t0, t1) for t0, t1 in pieces),
            tuple(points))


def _cuts(values, slopes, tolerance):
    """Return the sorted cut points (t, indices of the functions vanishing there)."""
    roots = sorted((-values[k] / slopes[k], k) for k in range(len(values)) if slopes[k])
    cuts = []
    for t, k in roots:
        if cuts and t - cuts[-1][0] <= tolerance:
            cuts[-1][1].append(k)
        else:
            cuts.append((t, [k]))
    return [(t, tuple(indices)) for t, indices in cuts]


def _interior(t0, t1):
    if math.isinf(t0) and math.isinf(t1):
        return 0.0
    if math.isinf(t0):
        return t1 - 1.0
    if math.isinf(t1):
        return t0 + 1.0
    return 0.5 * (t0 + t1)


def _parallel_section(pair, z, scale):
    points, pieces = [], []
    for ray in pair.region.wedges:
        direction = ray.first
        if abs(direction[2]) > RELATIVE_TOLERANCE * np.linalg.norm(direction):
            t = (z - ray.apex[2]) / direction[2]
            if t >= 0.0:
                points.append((ray.apex + t * direction)[:2])
        elif abs(ray.apex[2] - z) <= RELATIVE_TOLERANCE * scale:
            planar = direction[:2] / np.linalg.norm(direction[:2])
            pieces.append(LinePiece(ray.apex[:2], planar, 0.0, math.inf))
    return PairSection(pair.i, pair.j, pair.kind, tuple(pieces), tuple(points))
