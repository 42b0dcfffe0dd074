"""
Everything about one pose, for all wires and pairs at once: lengths, distances, margins.

``PoseEvaluator`` precomputes what depends on the geometry only; ``evaluate`` then does a
fixed, small number of numpy operations over all pairs and wires (the per-pose path of the
monitor and of ``wire-interference check``).

Figures, all in the frame's units:

- length margin of wire i: ``min(l_i - l_min, l_max - l_i)``, negative outside the limits;
- wire distance of a pair: the distance between the two wire segments minus
  ``wire_diameter``; the pair is *interfering* when it is at most RELATIVE_TOLERANCE x the
  robot's scale (contact);
- translational margin of a pair: the distance from C to the pair's interference region at
  the current orientation (§3): how far the platform can translate before the wires meet. It
  is never below the wire distance with ``wire_diameter`` 0, and 0 for a pair crossing
  everywhere;
- end-effector and obstacle margins of a wire: the distance the platform can translate before
  the wire touches the body (``body_interference``), 0 when it does.
"""

from dataclasses import dataclass

import numpy as np

from wire_interference.body_interference import body_interference
from wire_interference.tolerance import RELATIVE_TOLERANCE
from wire_interference.wire_pair import PairKind

#: Names of the pair kinds of ``PoseReport.pair_kinds``, as in ``wire_pair.PairKind``.
PAIR_KINDS = tuple(kind.value for kind in PairKind)


@dataclass(frozen=True, eq=False)
class PoseReport:
    """
    The figures of one pose; pair arrays follow ``robot.pairs``.

    ``pair_kinds`` index ``PAIR_KINDS`` (general, parallel, antiparallel at this
    orientation). ``platform_*`` are None without an end-effector model; ``obstacle_*`` have
    one row per obstacle.
    """

    attachment_points: np.ndarray
    lengths: np.ndarray
    length_margins: np.ndarray
    pair_distances: np.ndarray
    pair_margins: np.ndarray
    pair_interfering: np.ndarray
    pair_kinds: np.ndarray
    platform_interfering: np.ndarray
    platform_margins: np.ndarray
    obstacle_interfering: np.ndarray
    obstacle_margins: np.ndarray

    @property
    def within_limits(self):
        """Return, per wire, whether its length lies within its limits."""
        return self.length_margins >= 0.0

    @property
    def interfering(self):
        """Return True when any pair, or any wire with the end-effector or an obstacle, is."""
        platform = self.platform_interfering
        return bool(self.pair_interfering.any() or self.obstacle_interfering.any()
                    or (platform is not None and platform.any()))


class PoseEvaluator:
    """The per-pose computations of one robot (see the module documentation)."""

    def __init__(self, robot):
        self.robot = robot
        pairs = np.array(robot.pairs, dtype=int).reshape(-1, 2)
        self._first, self._second = pairs[:, 0], pairs[:, 1]
        self._anchors = robot.anchors
        self._d = robot.anchors[self._second] - robot.anchors[self._first]
        self._d_norm = np.linalg.norm(self._d, axis=1)
        self._contact = RELATIVE_TOLERANCE * robot.scale
        self._platform = (None if robot.platform is None
                          else body_interference(robot.platform, robot.attachments))
        self._obstacles = [body_interference(o.body, robot.anchors) for o in robot.obstacles]

    def evaluate(self, position, rotation):
        """Return the PoseReport of C = ``position`` (3,) at orientation ``rotation`` (3, 3)."""
        position = np.asarray(position, dtype=float)
        rotation = np.asarray(rotation, dtype=float)
        rotated = self.robot.attachments @ rotation.T
        points = position + rotated
        wires = points - self._anchors
        lengths = np.sqrt(np.einsum('ij,ij->i', wires, wires))
        length_margins = np.minimum(lengths - self.robot.min_lengths,
                                    self.robot.max_lengths - lengths)
        first, second = self._first, self._second
        distances = segment_distances(self._anchors[first], wires[first],
                                      self._anchors[second], wires[second])
        distances = distances - self.robot.wire_diameter
        margins, kinds = self._pair_margins(position, rotated)
        obstacle_interfering, obstacle_margins = _bodies(self._obstacles, points,
                                                         len(lengths))
        platform_interfering = platform_margins = None
        if self._platform is not None:
            seen = (self._anchors - position) @ rotation
            platform_interfering, platform_margins = self._platform.evaluate(seen)
        return PoseReport(points, lengths, length_margins, distances, margins,
                          distances <= self._contact, kinds, platform_interfering,
                          platform_margins, obstacle_interfering, obstacle_margins)

    def _pair_margins(self, position, rotated):
        """
        Return the distance from C to every pair's region, and the pairs' kinds.

        The region is two wedges, or two rays for a parallel pair; kinds index PAIR_KINDS.
        """
        first, second, d = self._first, self._second, self._d
        e = rotated[second] - rotated[first]
        normal = np.cross(d, e)
        area = np.einsum('ij,ij->i', normal, normal)
        e_norm = np.sqrt(np.einsum('ij,ij->i', e, e))
        degenerate = area <= (RELATIVE_TOLERANCE * self._d_norm * e_norm) ** 2
        antiparallel = degenerate & (np.einsum('ij,ij->i', d, e) < 0.0)
        safe_area = np.where(degenerate, 1.0, area)
        near = self._anchors[second] - rotated[first] - position
        far = self._anchors[first] - rotated[second] - position
        wedges = np.minimum(_wedge_distances(-near, d, e, normal, safe_area, degenerate),
                            _wedge_distances(-far, -d, -e, normal, safe_area, degenerate))
        kinds = np.where(antiparallel, 2, np.where(degenerate, 1, 0))
        return np.where(antiparallel, 0.0, wedges), kinds


def segment_distances(starts_a, vectors_a, starts_b, vectors_b):
    """
    Return the distances between segments ``s + t v`` (t in [0, 1]) of two arrays, row-wise.

    Closest points after Ericson (Real-Time Collision Detection, 5.1.9): the lines' closest
    point, then the clamping that handles the segments' ends, parallel segments and segments
    of zero length.
    """
    r = starts_a - starts_b
    a = np.einsum('ij,ij->i', vectors_a, vectors_a)
    e = np.einsum('ij,ij->i', vectors_b, vectors_b)
    b = np.einsum('ij,ij->i', vectors_a, vectors_b)
    c = np.einsum('ij,ij->i', vectors_a, r)
    f = np.einsum('ij,ij->i', vectors_b, r)
    point_a, point_b = a <= 1e-300, e <= 1e-300
    a_safe, e_safe = np.where(point_a, 1.0, a), np.where(point_b, 1.0, e)
    # The closest point of the two lines, from cross products: accurate to eps / angle even
    # for nearly parallel segments, where a e - b^2 would lose everything to cancellation.
    normal = np.cross(vectors_a, vectors_b)
    area = np.einsum('ij,ij->i', normal, normal)
    general = area > 0.0
    s = np.where(general, np.clip(np.einsum('ij,ij->i', np.cross(-r, vectors_b), normal)
                                  / np.where(general, area, 1.0), 0.0, 1.0), 0.0)
    t = (b * s + f) / e_safe
    s = np.where(t < 0.0, np.clip(-c / a_safe, 0.0, 1.0),
                 np.where(t > 1.0, np.clip((b - c) / a_safe, 0.0, 1.0), s))
    t = np.clip(t, 0.0, 1.0)
    # Zero-length segments: a point against a segment, or two points.
    s = np.where(point_a, 0.0, np.where(point_b, np.clip(-c / a_safe, 0.0, 1.0), s))
    t = np.where(point_b, 0.0, np.where(point_a, np.clip(f / e_safe, 0.0, 1.0), t))
    gap = r + s[:, None] * vectors_a - t[:, None] * vectors_b
    return np.sqrt(np.einsum('ij,ij->i', gap, gap))


def _wedge_distances(offset, u, v, normal, area, degenerate):
    """Distance of points at ``offset`` from the apex to the wedges apex + cone(u, v)."""
    a = np.einsum('ij,ij->i', np.cross(offset, v), normal) / area
    b = np.einsum('ij,ij->i', np.cross(u, offset), normal) / area
    inside = (a >= 0.0) & (b >= 0.0) & ~degenerate
    height = np.abs(np.einsum('ij,ij->i', offset, normal)) / np.sqrt(area)
    return np.where(inside, height, np.minimum(_ray_distances(offset, u),
                                               _ray_distances(offset, v)))


def _ray_distances(offset, direction):
    t = np.maximum(np.einsum('ij,ij->i', offset, direction)
                   / np.einsum('ij,ij->i', direction, direction), 0.0)
    gap = offset - t[:, None] * direction
    return np.sqrt(np.einsum('ij,ij->i', gap, gap))


def _bodies(regions, queries, wires):
    if not regions:
        empty = np.zeros((0, wires))
        return empty.astype(bool), empty
    results = [region.evaluate(queries) for region in regions]
    return (np.array([r[0] for r in results]), np.array([r[1] for r in results]))
